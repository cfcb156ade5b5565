//! Which instruction set the hot loops run with.
//!
//! The brush inner loops are written once, in portable Rust, and compiled twice: for the
//! baseline x86-64 target and, where the CPU has it, for AVX2, which doubles the lanes of
//! the loops the compiler vectorises. Both builds compute the same bits: Rust never fuses
//! a multiply and an add, and every operation involved (add, multiply, divide, square
//! root, min, max, compare) is exactly rounded IEEE arithmetic lane by lane. So the choice
//! is a speed switch only, and output stays identical from machine to machine; the test
//! `tests/simd_portable.rs` renders with both and compares the bytes.
//!
//! A few loops are written out for AVX2 by hand, because the compiler does not vectorise
//! them well by itself. Each uses the same IEEE operations per lane, in the same order,
//! as the portable loop beside it, so the same bits:
//!
//! - the nearest-segment pass of a row (`brush::path`), whose selects the compiler turns
//!   into masked stores that the next loads cannot forward from;
//! - in `brush::bristle`: the hair sums of two pixels at once, and their transpose into
//!   the block's fields; the interpolation of the path tables, eight pixels at a time
//!   with a transpose; and the gather of a row's
//!   candidate pixels into a block, which packs the kept lanes of eight pixels to the
//!   front with one permutation from a table (no arithmetic at all).
//!
//! Set `IMPASTO_PORTABLE=1` in the environment to force the baseline build. This module
//! must not offer anything that changes results: no fused multiply-add, no approximate
//! reciprocals.

use std::sync::OnceLock;

/// Whether the AVX2 builds of the hot loops are used: the CPU has AVX2 and
/// `IMPASTO_PORTABLE` is not set to a non-empty value other than `0`. Decided once.
pub fn use_avx2() -> bool {
    static AVX2: OnceLock<bool> = OnceLock::new();
    *AVX2.get_or_init(|| {
        let forced = std::env::var("IMPASTO_PORTABLE")
            .map(|v| !v.is_empty() && v != "0")
            .unwrap_or(false);
        !forced && cpu_has_avx2()
    })
}

#[cfg(target_arch = "x86_64")]
fn cpu_has_avx2() -> bool {
    std::arch::is_x86_feature_detected!("avx2")
}

#[cfg(not(target_arch = "x86_64"))]
fn cpu_has_avx2() -> bool {
    false
}
