//! The SIMD seam: which instruction set the hot loops run with, and the lane types they
//! are written in.
//!
//! Every hot kernel (the bristle hair sums and block phases, the row clipping and the
//! nearest-segment pass of the footprint engine, the pigment conversion of a row, the
//! depth raster, the preview raster) is written once, generic over a [`Simd`] token,
//! with lane operators only: no `unsafe`, no `core::arch`. This module owns the tokens
//! and the lanes:
//!
//! - [`Portable`]: eight `f32`s in an array, each operation a loop over the lanes; what
//!   every CPU runs, and the reference the others must match bit for bit.
//! - `Avx2` (x86-64): the same operations on 256-bit registers, each an
//!   `#[inline(always)]` body around one or two AVX2 instructions, so that a kernel
//!   inlined into [`dispatch`]'s AVX2 entry compiles to those instructions.
//!
//! **One dispatch, decided once.** [`isa`] picks the instruction set on first use: AVX2
//! where the CPU has it, unless `IMPASTO_PORTABLE` is set to a non-empty value other
//! than `0`. [`dispatch`] runs a [`Kernel`] with that token, inside a function compiled
//! for it. Nothing else in the crate detects CPU features.
//!
//! **One soundness rule: a safe function is sound on every CPU.** An `Avx2` token can only
//! be made by `Avx2::try_new`, which checks the CPU, and AVX2 lane values can only be
//! made from a token; so holding a lane proves the CPU runs its instructions. The only
//! `unsafe` and the only `core::arch` in the crate are in this module, each with its
//! SAFETY argument.
//!
//! **Same bits everywhere.** Every lane operation is exactly rounded IEEE arithmetic
//! lane by lane (add, subtract, multiply, divide, square root), a comparison, a select
//! or a move of bits, with the x86 semantics spelled out on each method (for example
//! [`F32x8::min`] is `a < b ? a : b`, whatever is NaN), and the portable twin computes
//! exactly that. No fused multiply-add, no approximate reciprocals. So the choice of
//! token is a speed switch only; `tests/canvas_hashes.rs` pins the output of both.
//!
//! **Adding a kernel.** Write it as a struct implementing [`Kernel`], whose `run` is
//! `#[inline(always)]` and generic over `S: Simd`, and whose helpers are
//! `#[inline(always)]` too (a helper that is not inlined is compiled for the baseline
//! CPU). No closures in the loop, nor `array::from_fn`/`map` over lanes: a closure is a
//! function of its own, compiled for the baseline CPU, and the lane operations inside it
//! become calls. Call it through [`dispatch`]. If it needs an operation the lanes lack, add it
//! to both [`F32x8`]/[`I32x8`] implementations with a test against the portable twin in
//! `simd/tests.rs`, edge values included.

use std::ops::{Add, BitAnd, BitOr, BitXor, Div, Mul, Sub};
use std::sync::OnceLock;

#[cfg(target_arch = "x86_64")]
mod avx2;
mod pack;
mod portable;
#[cfg(test)]
mod tests;

#[cfg(target_arch = "x86_64")]
pub use avx2::Avx2;
pub use portable::Portable;

/// The instruction set the hot loops run with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Isa {
    /// The baseline build: [`Portable`] lanes.
    Portable,
    /// AVX2 on x86-64.
    Avx2,
}

impl Isa {
    /// A short name, as reports print it.
    pub fn name(self) -> &'static str {
        match self {
            Isa::Portable => "portable",
            Isa::Avx2 => "avx2",
        }
    }
}

/// Whether `IMPASTO_PORTABLE` asks for the baseline build.
fn forced_portable() -> bool {
    std::env::var("IMPASTO_PORTABLE")
        .map(|v| !v.is_empty() && v != "0")
        .unwrap_or(false)
}

/// The AVX2 token of this process, if it runs AVX2 lanes: decided once, on first use
/// (the CPU has AVX2 and `IMPASTO_PORTABLE` does not ask for the baseline).
#[cfg(target_arch = "x86_64")]
fn avx2_token() -> Option<Avx2> {
    static TOKEN: OnceLock<Option<Avx2>> = OnceLock::new();
    *TOKEN.get_or_init(|| Avx2::try_new().filter(|_| !forced_portable()))
}

/// The instruction set of this process, decided on first use (see the module docs).
pub fn isa() -> Isa {
    #[cfg(target_arch = "x86_64")]
    if avx2_token().is_some() {
        return Isa::Avx2;
    }
    Isa::Portable
}

/// Whether this CPU has AVX-512F, for reports and for tests that say what they skip.
pub fn cpu_has_avx512f() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx512f")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// A hot loop written once for every [`Simd`] token. `run` and everything it calls in
/// the loop must be `#[inline(always)]`, so that they are compiled for the token's
/// instruction set inside [`dispatch`].
pub trait Kernel {
    /// What the kernel returns.
    type Output;
    /// Runs the kernel with lanes of `simd`.
    fn run<S: Simd>(self, simd: S) -> Self::Output;
}

/// Runs `kernel` with the token of [`isa`], compiled for that instruction set.
#[inline]
pub fn dispatch<K: Kernel>(kernel: K) -> K::Output {
    #[cfg(target_arch = "x86_64")]
    if let Some(t) = avx2_token() {
        return avx2::run(t, kernel);
    }
    kernel.run(Portable)
}

/// A token for an instruction set: the only way to make its lanes. Implementations are
/// `Copy` and zero-sized, and exist only where their instructions run.
pub trait Simd: Copy + Send + Sync + 'static {
    /// Eight `f32` lanes.
    type F: F32x8<I = Self::I>;
    /// Eight `i32` lanes.
    type I: I32x8<F = Self::F>;

    /// Which instruction set this is.
    const ISA: Isa;

    /// Every lane `v`.
    fn splat(self, v: f32) -> Self::F;
    /// The lanes of `a`, in order.
    fn lanes(self, a: [f32; 8]) -> Self::F;
    /// The first eight values of `src` (panics if it is shorter).
    fn load(self, src: &[f32]) -> Self::F;
    /// The first `min(n, 8)` values of `src`, then zeros; reads only those values
    /// (panics if `src` holds fewer than `min(n, 8)`).
    fn load_first(self, src: &[f32], n: usize) -> Self::F;
    /// `lo` in lanes 0–3 and `hi` in lanes 4–7.
    fn join(self, lo: [f32; 4], hi: [f32; 4]) -> Self::F;
    /// All ones in every lane if `b`, else all zeros: a mask.
    fn mask(self, b: bool) -> Self::F;
    /// Every lane `v`.
    fn splat_i(self, v: i32) -> Self::I;
    /// The lane indices `0, 1, …, 7`.
    fn iota(self) -> Self::I;
    /// The first eight values of `src` as `i32` bits (panics if it is shorter).
    fn load_u32(self, src: &[u32]) -> Self::I;
    /// `table[min(idx, table.len() - 1)]` per lane, the index compared as unsigned (so a
    /// negative index takes the last entry). Panics if `table` is empty.
    fn gather(self, table: &[f32], idx: Self::I) -> Self::F;
    /// The permutation that moves the lanes whose bit is set in `keep` (bit `l` for lane
    /// `l`, as [`F32x8::movemask`] gives it) to the front, in order, for
    /// [`F32x8::permute`]; the lanes after them take lane 0.
    fn pack_order(self, keep: u32) -> Self::I;
    /// `x.floor()` for finite `x` well inside the `i32` range, never `-0`. The portable
    /// token rounds by two conversions (SSE2 has no rounding instruction, and the libm
    /// call is slower); the AVX2 token uses the rounding instruction. Same values.
    fn floor(self, x: f32) -> f32;
    /// `x.ceil()` for finite `x` well inside the `i32` range: `-floor(-x)`.
    #[inline(always)]
    fn ceil(self, x: f32) -> f32 {
        -self.floor(-x)
    }
}

/// Eight `f32` lanes. Masks are lanes too: all ones (true) or all zeros (false), as the
/// comparisons give them; [`F32x8::select`] reads only each lane's sign bit.
pub trait F32x8:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + BitAnd<Output = Self>
    + BitOr<Output = Self>
    + BitXor<Output = Self>
{
    /// The matching integer lanes.
    type I: I32x8<F = Self>;

    /// The lanes, in order.
    fn to_array(self) -> [f32; 8];
    /// Writes the lanes to `dst[..8]` (panics if it is shorter).
    fn store(self, dst: &mut [f32]);
    /// Lanes 0–3 and 4–7.
    fn halves(self) -> ([f32; 4], [f32; 4]);
    /// Square root per lane (exactly rounded).
    fn sqrt(self) -> Self;
    /// `a < b ? a : b` per lane (so `b` when either is NaN).
    fn min(self, b: Self) -> Self;
    /// `a > b ? a : b` per lane (so `b` when either is NaN).
    fn max(self, b: Self) -> Self;
    /// Mask of `a < b` (false when either is NaN).
    fn lt(self, b: Self) -> Self;
    /// Mask of `a > b` (false when either is NaN).
    fn gt(self, b: Self) -> Self;
    /// Mask of `a <= b` (false when either is NaN).
    fn le(self, b: Self) -> Self;
    /// Mask of `a >= b` (false when either is NaN).
    fn ge(self, b: Self) -> Self;
    /// Mask of `!(a > b)` (true when either is NaN).
    fn not_gt(self, b: Self) -> Self;
    /// Mask of `!(a >= b)` (true when either is NaN).
    fn not_ge(self, b: Self) -> Self;
    /// Per lane, `t` where this mask's sign bit is set, else `f`.
    fn select(self, t: Self, f: Self) -> Self;
    /// `!self & b`, bitwise.
    fn and_not(self, b: Self) -> Self;
    /// The lanes' sign bits, lane `l` at bit `l`.
    fn movemask(self) -> u32;
    /// Lane `l` of the result is lane `idx[l] & 7` of `self`.
    fn permute(self, idx: Self::I) -> Self;
    /// Conversion to `i32` by truncation; NaN and values out of range give `i32::MIN`.
    fn trunc(self) -> Self::I;
    /// The lanes' bits as integers.
    fn to_bits(self) -> Self::I;
    /// The 4×4 transpose within each half of four vectors: lane `i` of output `k` in a
    /// half is lane `k` of input `i` in that half. Moves bits only.
    fn transpose_halves(m: [Self; 4]) -> [Self; 4];
    /// The 8×8 transpose: lane `i` of output `k` is lane `k` of input `i`. Moves bits
    /// only.
    fn transpose(m: [Self; 8]) -> [Self; 8];
}

/// Eight `i32` lanes.
pub trait I32x8: Copy + Add<Output = Self> {
    /// The matching float lanes.
    type F: F32x8<I = Self>;

    /// The lanes, in order.
    fn to_array(self) -> [i32; 8];
    /// Writes the lanes' bits to `dst[..8]` (panics if it is shorter).
    fn store_u32(self, dst: &mut [u32]);
    /// Exact conversion to `f32` per lane (rounded to nearest, ties to even).
    fn to_f32(self) -> Self::F;
    /// The lanes' bits as floats.
    fn to_f32_bits(self) -> Self::F;
    /// Mask of `a > b`, signed.
    fn gt(self, b: Self) -> Self::F;
    /// Lane `l` of the result is lane `idx[l] & 7` of `self`.
    fn permute(self, idx: Self) -> Self;
}
