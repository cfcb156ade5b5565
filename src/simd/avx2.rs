//! The AVX2 token and its lanes: each operation one or two AVX2 instructions with the
//! semantics [`super::portable`] spells out.
//!
//! SAFETY, for every `unsafe` block below that runs an AVX or AVX2 instruction: an
//! [`Avx2`] token is made only by [`Avx2::try_new`], after the CPU reported AVX2, and
//! lane values ([`AF32x8`], [`AI32x8`]) are made only from a token or from other lane
//! values. So when such a block runs, the CPU has AVX2. Memory accesses are argued where
//! they happen.

use std::arch::x86_64::*;
use std::ops::{Add, BitAnd, BitOr, BitXor, Div, Mul, Sub};

use super::pack::PACK;
use super::{F32x8, I32x8, Isa, Kernel, Simd};

/// The AVX2 token: proof that this CPU runs AVX2.
#[derive(Clone, Copy, Debug)]
pub struct Avx2 {
    _proof: (),
}

impl Avx2 {
    /// The token, if the CPU has AVX2 (whatever `IMPASTO_PORTABLE` says: that is
    /// [`super::isa`]'s business).
    #[inline]
    pub fn try_new() -> Option<Avx2> {
        std::arch::is_x86_feature_detected!("avx2").then_some(Avx2 { _proof: () })
    }
}

/// Runs `k` with token `t`, compiled for AVX2.
#[inline]
pub(super) fn run<K: Kernel>(t: Avx2, k: K) -> K::Output {
    #[target_feature(enable = "avx2")]
    fn entry<K: Kernel>(t: Avx2, k: K) -> K::Output {
        k.run(t)
    }
    // SAFETY: the token proves the CPU has AVX2, the entry's only requirement.
    unsafe { entry(t, k) }
}

/// Eight `f32` lanes in an AVX register.
#[derive(Clone, Copy, Debug)]
#[repr(transparent)]
pub struct AF32x8(__m256);

/// Eight `i32` lanes in an AVX register.
#[derive(Clone, Copy, Debug)]
#[repr(transparent)]
pub struct AI32x8(__m256i);

impl Simd for Avx2 {
    type F = AF32x8;
    type I = AI32x8;
    const ISA: Isa = Isa::Avx2;

    #[inline(always)]
    fn splat(self, v: f32) -> AF32x8 {
        AF32x8(unsafe { _mm256_set1_ps(v) })
    }
    #[inline(always)]
    fn lanes(self, a: [f32; 8]) -> AF32x8 {
        // SAFETY: reads the eight `f32`s of `a`.
        AF32x8(unsafe { _mm256_loadu_ps(a.as_ptr()) })
    }
    #[inline(always)]
    fn load(self, src: &[f32]) -> AF32x8 {
        let src = &src[..8];
        // SAFETY: `src` holds eight `f32`s (sliced above).
        AF32x8(unsafe { _mm256_loadu_ps(src.as_ptr()) })
    }
    #[inline(always)]
    fn load_first(self, src: &[f32], n: usize) -> AF32x8 {
        let n = n.min(8);
        let src = &src[..n];
        // SAFETY: the mask enables lanes `0..n`, and `src` holds `n` `f32`s; a masked
        // lane is not read.
        AF32x8(unsafe {
            let on = _mm256_cmpgt_epi32(
                _mm256_set1_epi32(n as i32),
                _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7),
            );
            _mm256_maskload_ps(src.as_ptr(), on)
        })
    }
    #[inline(always)]
    fn join(self, lo: [f32; 4], hi: [f32; 4]) -> AF32x8 {
        // SAFETY: reads the four `f32`s of each array.
        AF32x8(unsafe { _mm256_set_m128(_mm_loadu_ps(hi.as_ptr()), _mm_loadu_ps(lo.as_ptr())) })
    }
    #[inline(always)]
    fn mask(self, b: bool) -> AF32x8 {
        AF32x8(unsafe { _mm256_castsi256_ps(_mm256_set1_epi32(-(b as i32))) })
    }
    #[inline(always)]
    fn splat_i(self, v: i32) -> AI32x8 {
        AI32x8(unsafe { _mm256_set1_epi32(v) })
    }
    #[inline(always)]
    fn iota(self) -> AI32x8 {
        AI32x8(unsafe { _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7) })
    }
    #[inline(always)]
    fn load_u32(self, src: &[u32]) -> AI32x8 {
        let src = &src[..8];
        // SAFETY: `src` holds eight `u32`s (sliced above).
        AI32x8(unsafe { _mm256_loadu_si256(src.as_ptr().cast()) })
    }
    #[inline(always)]
    fn gather(self, table: &[f32], idx: AI32x8) -> AF32x8 {
        let last = table.len().checked_sub(1).expect("a non-empty table");
        let last = last.min(i32::MAX as usize) as i32;
        // SAFETY: every index is clamped (unsigned) to `last`, inside `table`.
        AF32x8(unsafe {
            let i = _mm256_min_epu32(idx.0, _mm256_set1_epi32(last));
            _mm256_i32gather_ps::<4>(table.as_ptr(), i)
        })
    }
    #[inline(always)]
    fn pack_order(self, keep: u32) -> AI32x8 {
        let p = PACK[(keep & 0xff) as usize];
        AI32x8(unsafe { _mm256_cvtepu8_epi32(_mm_cvtsi64_si128(p as i64)) })
    }
    #[inline(always)]
    fn floor(self, x: f32) -> f32 {
        // The rounding instruction (SSE4.1, part of every AVX2 CPU) once inlined into
        // an AVX2 kernel; `+ 0.0` turns `-0` into `+0`, as the portable floor gives.
        x.floor() + 0.0
    }
}

macro_rules! binop {
    ($tr:ident, $f:ident, $ins:ident) => {
        impl $tr for AF32x8 {
            type Output = AF32x8;
            #[inline(always)]
            fn $f(self, b: AF32x8) -> AF32x8 {
                AF32x8(unsafe { $ins(self.0, b.0) })
            }
        }
    };
}
binop!(Add, add, _mm256_add_ps);
binop!(Sub, sub, _mm256_sub_ps);
binop!(Mul, mul, _mm256_mul_ps);
binop!(Div, div, _mm256_div_ps);
binop!(BitAnd, bitand, _mm256_and_ps);
binop!(BitOr, bitor, _mm256_or_ps);
binop!(BitXor, bitxor, _mm256_xor_ps);

impl F32x8 for AF32x8 {
    type I = AI32x8;

    #[inline(always)]
    fn to_array(self) -> [f32; 8] {
        let mut a = [0.0; 8];
        // SAFETY: writes the eight `f32`s of `a`.
        unsafe { _mm256_storeu_ps(a.as_mut_ptr(), self.0) };
        a
    }
    #[inline(always)]
    fn store(self, dst: &mut [f32]) {
        let dst = &mut dst[..8];
        // SAFETY: `dst` holds eight `f32`s (sliced above).
        unsafe { _mm256_storeu_ps(dst.as_mut_ptr(), self.0) };
    }
    #[inline(always)]
    fn halves(self) -> ([f32; 4], [f32; 4]) {
        let (mut lo, mut hi) = ([0.0; 4], [0.0; 4]);
        // SAFETY: writes the four `f32`s of each array.
        unsafe {
            _mm_storeu_ps(lo.as_mut_ptr(), _mm256_castps256_ps128(self.0));
            _mm_storeu_ps(hi.as_mut_ptr(), _mm256_extractf128_ps::<1>(self.0));
        }
        (lo, hi)
    }
    #[inline(always)]
    fn sqrt(self) -> AF32x8 {
        AF32x8(unsafe { _mm256_sqrt_ps(self.0) })
    }
    #[inline(always)]
    fn min(self, b: AF32x8) -> AF32x8 {
        AF32x8(unsafe { _mm256_min_ps(self.0, b.0) })
    }
    #[inline(always)]
    fn max(self, b: AF32x8) -> AF32x8 {
        AF32x8(unsafe { _mm256_max_ps(self.0, b.0) })
    }
    #[inline(always)]
    fn lt(self, b: AF32x8) -> AF32x8 {
        AF32x8(unsafe { _mm256_cmp_ps::<_CMP_LT_OQ>(self.0, b.0) })
    }
    #[inline(always)]
    fn gt(self, b: AF32x8) -> AF32x8 {
        AF32x8(unsafe { _mm256_cmp_ps::<_CMP_GT_OQ>(self.0, b.0) })
    }
    #[inline(always)]
    fn le(self, b: AF32x8) -> AF32x8 {
        AF32x8(unsafe { _mm256_cmp_ps::<_CMP_LE_OQ>(self.0, b.0) })
    }
    #[inline(always)]
    fn ge(self, b: AF32x8) -> AF32x8 {
        AF32x8(unsafe { _mm256_cmp_ps::<_CMP_GE_OQ>(self.0, b.0) })
    }
    #[inline(always)]
    fn not_gt(self, b: AF32x8) -> AF32x8 {
        AF32x8(unsafe { _mm256_cmp_ps::<_CMP_NGT_UQ>(self.0, b.0) })
    }
    #[inline(always)]
    fn not_ge(self, b: AF32x8) -> AF32x8 {
        AF32x8(unsafe { _mm256_cmp_ps::<_CMP_NGE_UQ>(self.0, b.0) })
    }
    #[inline(always)]
    fn select(self, t: AF32x8, f: AF32x8) -> AF32x8 {
        AF32x8(unsafe { _mm256_blendv_ps(f.0, t.0, self.0) })
    }
    #[inline(always)]
    fn and_not(self, b: AF32x8) -> AF32x8 {
        AF32x8(unsafe { _mm256_andnot_ps(self.0, b.0) })
    }
    #[inline(always)]
    fn movemask(self) -> u32 {
        unsafe { _mm256_movemask_ps(self.0) as u32 }
    }
    #[inline(always)]
    fn permute(self, idx: AI32x8) -> AF32x8 {
        AF32x8(unsafe { _mm256_permutevar8x32_ps(self.0, idx.0) })
    }
    #[inline(always)]
    fn trunc(self) -> AI32x8 {
        AI32x8(unsafe { _mm256_cvttps_epi32(self.0) })
    }
    #[inline(always)]
    fn to_bits(self) -> AI32x8 {
        AI32x8(unsafe { _mm256_castps_si256(self.0) })
    }
    #[inline(always)]
    fn transpose_halves(m: [AF32x8; 4]) -> [AF32x8; 4] {
        unsafe {
            let (t0, t1) = (
                _mm256_unpacklo_ps(m[0].0, m[1].0),
                _mm256_unpackhi_ps(m[0].0, m[1].0),
            );
            let (t2, t3) = (
                _mm256_unpacklo_ps(m[2].0, m[3].0),
                _mm256_unpackhi_ps(m[2].0, m[3].0),
            );
            [
                AF32x8(_mm256_shuffle_ps::<0x44>(t0, t2)),
                AF32x8(_mm256_shuffle_ps::<0xEE>(t0, t2)),
                AF32x8(_mm256_shuffle_ps::<0x44>(t1, t3)),
                AF32x8(_mm256_shuffle_ps::<0xEE>(t1, t3)),
            ]
        }
    }
    #[inline(always)]
    fn transpose(m: [AF32x8; 8]) -> [AF32x8; 8] {
        let u = Self::transpose_halves([m[0], m[1], m[2], m[3]]);
        let v = Self::transpose_halves([m[4], m[5], m[6], m[7]]);
        // Output k < 4 is the low halves of u[k] and v[k]; k ≥ 4 their high halves.
        unsafe {
            let lo = |a: AF32x8, b: AF32x8| AF32x8(_mm256_permute2f128_ps::<0x20>(a.0, b.0));
            let hi = |a: AF32x8, b: AF32x8| AF32x8(_mm256_permute2f128_ps::<0x31>(a.0, b.0));
            [
                lo(u[0], v[0]),
                lo(u[1], v[1]),
                lo(u[2], v[2]),
                lo(u[3], v[3]),
                hi(u[0], v[0]),
                hi(u[1], v[1]),
                hi(u[2], v[2]),
                hi(u[3], v[3]),
            ]
        }
    }
}

impl Add for AI32x8 {
    type Output = AI32x8;
    #[inline(always)]
    fn add(self, b: AI32x8) -> AI32x8 {
        AI32x8(unsafe { _mm256_add_epi32(self.0, b.0) })
    }
}

impl I32x8 for AI32x8 {
    type F = AF32x8;

    #[inline(always)]
    fn to_array(self) -> [i32; 8] {
        let mut a = [0i32; 8];
        // SAFETY: writes the eight `i32`s of `a`.
        unsafe { _mm256_storeu_si256(a.as_mut_ptr().cast(), self.0) };
        a
    }
    #[inline(always)]
    fn store_u32(self, dst: &mut [u32]) {
        let dst = &mut dst[..8];
        // SAFETY: `dst` holds eight `u32`s (sliced above).
        unsafe { _mm256_storeu_si256(dst.as_mut_ptr().cast(), self.0) };
    }
    #[inline(always)]
    fn to_f32(self) -> AF32x8 {
        AF32x8(unsafe { _mm256_cvtepi32_ps(self.0) })
    }
    #[inline(always)]
    fn to_f32_bits(self) -> AF32x8 {
        AF32x8(unsafe { _mm256_castsi256_ps(self.0) })
    }
    #[inline(always)]
    fn gt(self, b: AI32x8) -> AF32x8 {
        AF32x8(unsafe { _mm256_castsi256_ps(_mm256_cmpgt_epi32(self.0, b.0)) })
    }
    #[inline(always)]
    fn permute(self, idx: AI32x8) -> AI32x8 {
        AI32x8(unsafe { _mm256_permutevar8x32_epi32(self.0, idx.0) })
    }
}
