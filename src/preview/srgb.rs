//! Fast 8-bit sRGB encoding for reading the preview out to window pixels.
//!
//! [`crate::color::linear_to_srgb8`] calls `powf` per channel, which is most of the cost
//! of turning a frame into window pixels. [`Srgb8`] gives the same code values without
//! it: a table of the 255 thresholds where the code steps up (found once by bisection on
//! `linear_to_srgb8` itself), entered through a coarse table indexed by the value, so an
//! encode is a multiply, a load and at most a step or two along the thresholds. It must
//! stay a pure speed-up: a test checks it against `linear_to_srgb8` across `[0, 1]`.

use std::sync::OnceLock;

use crate::color::linear_to_srgb8;

/// Entries of the coarse table over `[0, 1]`.
const COARSE: usize = 4096;

/// The encoder's tables.
pub struct Srgb8 {
    /// `lower[k]`: the smallest value whose code is at least `k` (`lower[0]` is 0).
    lower: [f32; 256],
    /// The code of `i / COARSE`, a lower bound for every value in `[i, i+1) / COARSE`.
    coarse: Vec<u8>,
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
        Srgb8 { lower, coarse }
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
        let mut k = self.coarse[(v * COARSE as f32) as usize];
        while k < 255 && v >= self.lower[k as usize + 1] {
            k += 1;
        }
        k
    }

    /// `0x00RRGGBB` of a linear RGB triple.
    #[inline]
    pub fn pack(&self, r: f32, g: f32, b: f32) -> u32 {
        ((self.encode(r) as u32) << 16) | ((self.encode(g) as u32) << 8) | self.encode(b) as u32
    }
}

/// An 8-bit sRGB image from `0x00RRGGBB` words (row-major, `width × height`), as the
/// preview painters write them for the window.
pub fn image_of_words(width: u32, height: u32, words: &[u32]) -> image::RgbImage {
    let mut img = image::RgbImage::new(width, height);
    for (px, v) in img.pixels_mut().zip(words) {
        *px = image::Rgb([(v >> 16) as u8, (v >> 8) as u8, *v as u8]);
    }
    img
}

#[cfg(test)]
mod tests {
    use super::*;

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
    }
}
