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
    /// The code of `i / COARSE`, a lower bound for every value in `[i, i+1) / COARSE`
    /// (as words, so that lanes can gather them).
    coarse: Box<[u32; COARSE + 1]>,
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
            linear_to_srgb8(i as f32 / COARSE as f32) as u32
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
        let k = self.coarse[((v * COARSE as f32) as usize).min(COARSE)];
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
    /// length).
    #[inline(always)]
    pub fn pack_row(&self, r: &[f32], g: &[f32], b: &[f32], out: &mut [u32]) {
        for (px, ((&x, &y), &z)) in out.iter_mut().zip(r.iter().zip(g).zip(b)) {
            *px = self.pack(x, y, z);
        }
    }

    /// [`Srgb8::pack_row`] sixteen pixels at a time in AVX-512 registers, the tables
    /// gathered per lane: the same operations, so the same words.
    ///
    /// # Safety
    ///
    /// The CPU must have AVX-512F.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    #[inline]
    pub unsafe fn pack_row_avx512(&self, r: &[f32], g: &[f32], b: &[f32], out: &mut [u32]) {
        use std::arch::x86_64::*;
        let n = out.len().min(r.len()).min(g.len()).min(b.len());
        let zero = _mm512_setzero_ps();
        let code = |v: __m512| {
            let pos = _mm512_cmp_ps_mask::<_CMP_GT_OQ>(v, zero);
            let v = _mm512_maskz_min_ps(pos, v, _mm512_set1_ps(1.0));
            let i = _mm512_min_epi32(
                _mm512_cvttps_epi32(_mm512_mul_ps(v, _mm512_set1_ps(COARSE as f32))),
                _mm512_set1_epi32(COARSE as i32),
            );
            // SAFETY: every index is in 0..=COARSE, within the table.
            let k = unsafe { _mm512_i32gather_epi32::<4>(i, self.coarse.as_ptr().cast()) };
            let up = _mm512_min_epi32(
                _mm512_add_epi32(k, _mm512_set1_epi32(1)),
                _mm512_set1_epi32(255),
            );
            // SAFETY: every index is in 0..=255, within the table.
            let next = unsafe { _mm512_i32gather_ps::<4>(up, self.lower.as_ptr()) };
            let step = _mm512_cmp_epi32_mask::<_MM_CMPINT_LT>(k, _mm512_set1_epi32(255))
                & _mm512_cmp_ps_mask::<_CMP_GE_OQ>(v, next);
            _mm512_mask_add_epi32(k, step, k, _mm512_set1_epi32(1))
        };
        let mut c = 0;
        while c + 16 <= n {
            // SAFETY: `c + 16 <= n`, within every slice.
            unsafe {
                let x = code(_mm512_loadu_ps(r.as_ptr().add(c)));
                let y = code(_mm512_loadu_ps(g.as_ptr().add(c)));
                let z = code(_mm512_loadu_ps(b.as_ptr().add(c)));
                let w = _mm512_or_si512(
                    _mm512_or_si512(_mm512_slli_epi32::<16>(x), _mm512_slli_epi32::<8>(y)),
                    z,
                );
                _mm512_storeu_si512(out.as_mut_ptr().add(c).cast(), w);
            }
            c += 16;
        }
        self.pack_row(&r[c..n], &g[c..n], &b[c..n], &mut out[c..n]);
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
            f32::INFINITY,
            f32::NEG_INFINITY,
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
        lut.pack_row(r, g, b, &mut got);
        assert!(got == want, "portable row");
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx512f") {
            got.fill(0);
            // SAFETY: the CPU has AVX-512F.
            unsafe { lut.pack_row_avx512(r, g, b, &mut got) };
            assert!(got == want, "AVX-512 row");
        }
    }
}
