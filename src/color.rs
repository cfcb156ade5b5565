//! Colour transfer functions.
//!
//! impasto works in linear-light RGB (Rec. 709 primaries) from particle lighting through
//! compositing. Only output converts to sRGB-encoded values. This module is the single
//! place those transfer curves live; nothing else may apply a gamma.

use std::sync::OnceLock;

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

/// Entries of the coarse table over `[0, 1]`.
const COARSE: usize = 4096;

/// Exact 8-bit sRGB encoding and decoding without `powf`.
///
/// [`linear_to_srgb8`] calls `powf` per channel, which dominates wherever many colours
/// are encoded: window pixels, and every stroke colour quantised to what a Painter
/// script stores. [`Srgb8`] gives the same code values from a table of the 255
/// thresholds where the code steps up (found once by bisection on `linear_to_srgb8`
/// itself), entered through a coarse table indexed by the value, so an encode is a
/// multiply, a load and at most one step along the thresholds; decoding is one
/// load from the 256 values of [`srgb_to_linear`]. It must stay a pure speed-up: a test
/// checks it against the curves across `[0, 1]`.
pub struct Srgb8 {
    /// `lower[k]`: the smallest value whose code is at least `k` (`lower[0]` is 0).
    lower: [f32; 256],
    /// The code of `i / COARSE`, a lower bound for every value in `[i, i+1) / COARSE`.
    coarse: Vec<u8>,
    /// `decode[c]`: [`srgb_to_linear`] of code `c / 255`.
    decode: [f32; 256],
}

impl Srgb8 {
    /// The shared encoder (tables built on first use).
    pub fn get() -> &'static Srgb8 {
        static LUT: OnceLock<Srgb8> = OnceLock::new();
        LUT.get_or_init(Srgb8::build)
    }

    fn build() -> Srgb8 {
        let mut lower = [0.0f32; 256];
        for (k, t) in lower.iter_mut().enumerate().skip(1) {
            // Positive floats order like their bit patterns: bisect on the bits.
            let (mut lo, mut hi) = (0u32, 1.0f32.to_bits());
            while lo < hi {
                let mid = lo + (hi - lo) / 2;
                if (linear_to_srgb8(f32::from_bits(mid)) as usize) >= k {
                    hi = mid;
                } else {
                    lo = mid + 1;
                }
            }
            *t = f32::from_bits(lo);
        }
        let coarse = (0..=COARSE)
            .map(|i| linear_to_srgb8(i as f32 / COARSE as f32))
            .collect();
        let decode = std::array::from_fn(|c| srgb_to_linear(c as f32 / 255.0));
        Srgb8 {
            lower,
            coarse,
            decode,
        }
    }

    /// [`linear_to_srgb8`] of `v`.
    #[inline]
    pub fn encode(&self, v: f32) -> u8 {
        if !(v > 0.0) {
            return 0; // negative, zero and NaN
        }
        if v >= 1.0 {
            return 255;
        }
        // `v · COARSE` is exact (a power of two), so `k` is the code at the start of
        // `v`'s cell. A cell is narrower than one code step everywhere (the curve is
        // steepest at its knee, about 0.8 codes per cell), so the code is `k` or `k + 1`.
        let k = self.coarse[(v * COARSE as f32) as usize];
        let next = self.lower[(k as usize + 1).min(255)];
        k + (k < 255 && v >= next) as u8
    }

    /// The linear value of 8-bit code `c`: exactly `srgb_to_linear(c / 255)`.
    #[inline]
    pub fn decode(&self, c: u8) -> f32 {
        self.decode[c as usize]
    }

    /// `0x00RRGGBB` of a linear RGB triple.
    #[inline]
    pub fn pack(&self, r: f32, g: f32, b: f32) -> u32 {
        ((self.encode(r) as u32) << 16) | ((self.encode(g) as u32) << 8) | self.encode(b) as u32
    }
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

    #[test]
    fn encodes_exactly_like_linear_to_srgb8() {
        let lut = Srgb8::get();
        // Every 61st float in [0, 1], every threshold and its neighbours, and the edges.
        let mut checked = 0;
        for bits in (0..=1.0f32.to_bits()).step_by(61) {
            let v = f32::from_bits(bits);
            assert_eq!(lut.encode(v), linear_to_srgb8(v), "{v:e}");
            checked += 1;
        }
        for &t in &lut.lower[1..] {
            for v in [
                t,
                f32::from_bits(t.to_bits() - 1),
                f32::from_bits(t.to_bits() + 1),
            ] {
                assert_eq!(lut.encode(v), linear_to_srgb8(v), "{v:e}");
            }
        }
        for v in [-1.0, -0.0, 0.0, 1.0, 1.5, f32::NAN, f32::INFINITY] {
            assert_eq!(lut.encode(v), linear_to_srgb8(v), "{v}");
        }
        assert!(checked > 10_000_000);
        for c in 0..=255u8 {
            assert_eq!(
                lut.decode(c).to_bits(),
                srgb_to_linear(c as f32 / 255.0).to_bits()
            );
        }
    }
}
