//! Colour transfer functions.
//!
//! impasto works in linear-light RGB (Rec. 709 primaries) from particle lighting through
//! compositing. Only output converts to sRGB-encoded values. This module is the single
//! place those transfer curves live; nothing else may apply a gamma.

/// sRGB encoding of one linear-light value (IEC 61966-2-1), clamped to `[0, 1]`.
pub fn linear_to_srgb(v: f32) -> f32 {
    let v = if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) };
    if v <= 0.003_130_8 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

/// sRGB decoding of one encoded value in `[0, 1]` to linear light.
pub fn srgb_to_linear(v: f32) -> f32 {
    let v = v.clamp(0.0, 1.0);
    if v <= 0.040_45 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

/// Linear value to an 8-bit sRGB code value, rounded to nearest.
pub fn linear_to_srgb8(v: f32) -> u8 {
    (linear_to_srgb(v) * 255.0 + 0.5) as u8
}

/// Linear value to a 16-bit sRGB code value, rounded to nearest.
pub fn linear_to_srgb16(v: f32) -> u16 {
    (linear_to_srgb(v) * 65535.0 + 0.5) as u16
}

/// An 8-bit sRGB triple (0–255, as artists write colours) to linear RGB.
pub fn srgb8_to_linear(rgb: [f32; 3]) -> [f32; 3] {
    rgb.map(|c| srgb_to_linear(c / 255.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_values() {
        assert_eq!(linear_to_srgb8(0.0), 0);
        assert_eq!(linear_to_srgb8(1.0), 255);
        // 18% grey encodes to 118 (0.4613 * 255 = 117.6).
        assert_eq!(linear_to_srgb8(0.18), 118);
        // Middle code value 128 decodes to 0.2158.
        assert!((srgb_to_linear(128.0 / 255.0) - 0.215_861).abs() < 1e-5);
        // The linear segment.
        assert!((linear_to_srgb(0.002) - 0.025_84).abs() < 1e-6);
    }

    #[test]
    fn round_trip_all_codes() {
        for c in 0..=255u8 {
            let lin = srgb_to_linear(c as f32 / 255.0);
            assert_eq!(linear_to_srgb8(lin), c);
        }
    }
}
