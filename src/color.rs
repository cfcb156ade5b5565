//! Colour transfer functions.
//!
//! impasto works in linear-light RGB (Rec. 709 primaries) from particle lighting through
//! compositing. Only output converts to sRGB-encoded values. This module is the single
//! place those transfer curves live; nothing else may apply a gamma.

use std::sync::OnceLock;

use crate::simd::{self, F32x8, I32x8, Kernel, Simd};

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
    /// The code of `i / COARSE`, a lower bound for every value in `[i, i+1) / COARSE`
    /// (as an exact `f32`, so that lanes can gather it).
    coarse: Box<[f32; COARSE + 1]>,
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
        let coarse = Box::new(std::array::from_fn(|i| {
            linear_to_srgb8(i as f32 / COARSE as f32) as f32
        }));
        let decode = std::array::from_fn(|c| srgb_to_linear(c as f32 / 255.0));
        Srgb8 {
            lower,
            coarse,
            decode,
        }
    }

    /// [`linear_to_srgb8`] of `v`.
    #[inline(always)]
    pub fn encode(&self, v: f32) -> u8 {
        self.code(v) as u8
    }

    /// [`Srgb8::encode`] as a word, without a branch (so that a row of them runs in
    /// lanes): negative values, zero and NaN encode as 0, values of 1 and more as 255.
    #[inline(always)]
    fn code(&self, v: f32) -> u32 {
        let v = if v > 0.0 { v.min(1.0) } else { 0.0 };
        // `v · COARSE` is exact (a power of two), so `k` is the code at the start of
        // `v`'s cell. A cell is narrower than one code step everywhere (the curve is
        // steepest at its knee, about 0.8 codes per cell), so the code is `k` or `k + 1`.
        let k = self.coarse[((v * COARSE as f32) as usize).min(COARSE)] as u32;
        let next = self.lower[(k as usize + 1).min(255)];
        k + (k < 255 && v >= next) as u32
    }

    /// The linear value of 8-bit code `c`: exactly `srgb_to_linear(c / 255)`.
    #[inline]
    pub fn decode(&self, c: u8) -> f32 {
        self.decode[c as usize]
    }

    /// `0x00RRGGBB` of a linear RGB triple.
    #[inline(always)]
    pub fn pack(&self, r: f32, g: f32, b: f32) -> u32 {
        (self.code(r) << 16) | (self.code(g) << 8) | self.code(b)
    }

    /// [`Srgb8::pack`] of each pixel of a planar row (`r`, `g`, `b` and `out` of one
    /// length; extra values in the longer ones are left alone).
    pub fn pack_row(&self, r: &[f32], g: &[f32], b: &[f32], out: &mut [u32]) {
        simd::dispatch(PackRow {
            lut: self,
            r,
            g,
            b,
            out,
        })
    }

    /// [`Srgb8::pack_row`] with lanes of `s`, eight pixels at a time, the tables gathered
    /// per lane: the operations of [`Srgb8::encode`], so the same words. For kernels that
    /// encode as they go (inline, so it is compiled for their instruction set).
    #[inline(always)]
    pub fn pack_row_with<S: Simd>(&self, s: S, r: &[f32], g: &[f32], b: &[f32], out: &mut [u32]) {
        let n = out.len().min(r.len()).min(g.len()).min(b.len());
        let (r, g, b, out) = (&r[..n], &g[..n], &b[..n], &mut out[..n]);
        let mut c = 0;
        while c + 8 <= n {
            let w = self.words(s, s.load(&r[c..]), s.load(&g[c..]), s.load(&b[c..]));
            w.store_u32(&mut out[c..]);
            c += 8;
        }
        if c < n {
            let m = n - c;
            let w = self.words(
                s,
                s.load_first(&r[c..], m),
                s.load_first(&g[c..], m),
                s.load_first(&b[c..], m),
            );
            let mut words = [0u32; 8];
            w.store_u32(&mut words);
            out[c..].copy_from_slice(&words[..m]);
        }
    }

    /// [`Srgb8::pack`] of each lane.
    #[inline(always)]
    fn words<S: Simd>(&self, s: S, r: S::F, g: S::F, b: S::F) -> S::I {
        // The codes are integers below 256 in `f32`, so `r·2¹⁶ + g·2⁸ + b` is exact.
        let w = self.codes(s, r) * s.splat(65536.0) + self.codes(s, g) * s.splat(256.0);
        (w + self.codes(s, b)).trunc()
    }

    /// [`Srgb8::code`] of each lane, as an `f32`.
    #[inline(always)]
    fn codes<S: Simd>(&self, s: S, v: S::F) -> S::F {
        let (zero, one) = (s.splat(0.0), s.splat(1.0));
        // `v > 0 ? min(v, 1) : 0`; the minimum only ever sees a positive `v`.
        let v = v.gt(zero).select(v.min(one), zero);
        // `v · COARSE` lies in `[0, COARSE]`, an index of `coarse`.
        let k = s.gather(&self.coarse[..], (v * s.splat(COARSE as f32)).trunc());
        // `lower[min(k + 1, 255)]`: the gather clamps to the table's last entry.
        let next = s.gather(&self.lower, k.trunc() + s.splat_i(1));
        // `k < 255 && v >= next`; neither is NaN, so `v >= next` is `!(next > v)`.
        let step = k.lt(s.splat(255.0)) & next.not_gt(v);
        k + (step & one)
    }
}

/// The kernel of [`Srgb8::pack_row`].
struct PackRow<'a> {
    lut: &'a Srgb8,
    r: &'a [f32],
    g: &'a [f32],
    b: &'a [f32],
    out: &'a mut [u32],
}

impl Kernel for PackRow<'_> {
    type Output = ();

    #[inline(always)]
    fn run<S: Simd>(self, s: S) {
        self.lut.pack_row_with(s, self.r, self.g, self.b, self.out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simd::Portable;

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

    #[test]
    fn rows_pack_like_single_pixels_in_every_build() {
        let lut = Srgb8::get();
        let mut vals: Vec<f32> = (0..=1.0f32.to_bits())
            .step_by(997)
            .map(f32::from_bits)
            .collect();
        for &t in &lut.lower[1..] {
            vals.extend([t, f32::from_bits(t.to_bits() - 1)]);
        }
        vals.extend([
            -1.0,
            -0.0,
            1.0,
            1.5,
            f32::NAN,
            -f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::from_bits(1.0f32.to_bits() + 1),
        ]);
        // Three channels from rotated copies; a length that leaves a tail.
        let n = vals.len() - 5;
        let (r, g, b) = (&vals[..n], &vals[1..n + 1], &vals[2..n + 2]);
        let want: Vec<u32> = (0..n).map(|i| lut.pack(r[i], g[i], b[i])).collect();
        for i in (0..n).step_by(101) {
            let [x, y, z] = [r[i], g[i], b[i]].map(|v| linear_to_srgb8(v) as u32);
            assert_eq!(want[i], x << 16 | y << 8 | z, "{i}");
        }
        let mut got = vec![0; n];
        lut.pack_row_with(Portable, r, g, b, &mut got);
        assert!(got == want, "portable row");
        got.fill(0);
        lut.pack_row(r, g, b, &mut got);
        assert!(got == want, "{} row", simd::isa().name());
        // Every tail length, and rows whose slices differ in length.
        for m in 0..=17 {
            let mut got = vec![7; m + 1];
            lut.pack_row(&r[..m], &g[..m + 3], &b[..m + 1], &mut got);
            assert_eq!(&got[..m], &want[..m], "{m} pixels");
            assert_eq!(got[m], 7, "{m} pixels: written past the row");
        }
    }
}
