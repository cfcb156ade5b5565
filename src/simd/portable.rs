//! The portable token: eight lanes in an array, each operation a loop that the compiler
//! turns into whatever vectors the baseline CPU has. The reference semantics of every
//! lane operation: the other tokens must give exactly these bits.

use std::ops::{Add, BitAnd, BitOr, BitXor, Div, Mul, Sub};

use super::pack::PACK;
use super::{F32x8, I32x8, Isa, Simd};

/// The portable token; always available.
#[derive(Clone, Copy, Debug, Default)]
pub struct Portable;

/// Eight `f32` lanes of the [`Portable`] token.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(32))]
pub struct PF32x8([f32; 8]);

/// Eight `i32` lanes of the [`Portable`] token.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(C, align(32))]
pub struct PI32x8([i32; 8]);

#[inline(always)]
fn map(a: PF32x8, f: impl Fn(f32) -> f32) -> PF32x8 {
    PF32x8(a.0.map(f))
}

#[inline(always)]
fn zip(a: PF32x8, b: PF32x8, f: impl Fn(f32, f32) -> f32) -> PF32x8 {
    PF32x8(std::array::from_fn(|l| f(a.0[l], b.0[l])))
}

#[inline(always)]
fn zip_bits(a: PF32x8, b: PF32x8, f: impl Fn(u32, u32) -> u32) -> PF32x8 {
    zip(a, b, |x, y| f32::from_bits(f(x.to_bits(), y.to_bits())))
}

#[inline(always)]
fn mask_of(b: bool) -> f32 {
    f32::from_bits(if b { u32::MAX } else { 0 })
}

impl Simd for Portable {
    type F = PF32x8;
    type I = PI32x8;
    const ISA: Isa = Isa::Portable;

    #[inline(always)]
    fn splat(self, v: f32) -> PF32x8 {
        PF32x8([v; 8])
    }
    #[inline(always)]
    fn lanes(self, a: [f32; 8]) -> PF32x8 {
        PF32x8(a)
    }
    #[inline(always)]
    fn load(self, src: &[f32]) -> PF32x8 {
        PF32x8(src[..8].try_into().expect("eight lanes"))
    }
    #[inline(always)]
    fn load_first(self, src: &[f32], n: usize) -> PF32x8 {
        let n = n.min(8);
        let mut v = [0.0; 8];
        v[..n].copy_from_slice(&src[..n]);
        PF32x8(v)
    }
    #[inline(always)]
    fn join(self, lo: [f32; 4], hi: [f32; 4]) -> PF32x8 {
        PF32x8([lo[0], lo[1], lo[2], lo[3], hi[0], hi[1], hi[2], hi[3]])
    }
    #[inline(always)]
    fn mask(self, b: bool) -> PF32x8 {
        PF32x8([mask_of(b); 8])
    }
    #[inline(always)]
    fn splat_i(self, v: i32) -> PI32x8 {
        PI32x8([v; 8])
    }
    #[inline(always)]
    fn iota(self) -> PI32x8 {
        PI32x8([0, 1, 2, 3, 4, 5, 6, 7])
    }
    #[inline(always)]
    fn load_u32(self, src: &[u32]) -> PI32x8 {
        PI32x8(std::array::from_fn(|l| src[..8][l] as i32))
    }
    #[inline(always)]
    fn gather(self, table: &[f32], idx: PI32x8) -> PF32x8 {
        let last = table.len().checked_sub(1).expect("a non-empty table") as u32;
        PF32x8(idx.0.map(|i| table[(i as u32).min(last) as usize]))
    }
    #[inline(always)]
    fn pack_order(self, keep: u32) -> PI32x8 {
        let p = PACK[(keep & 0xff) as usize];
        PI32x8(std::array::from_fn(|l| ((p >> (8 * l)) & 0xff) as i32))
    }
    #[inline(always)]
    fn floor(self, x: f32) -> f32 {
        let i = x as i32 as f32;
        if i > x {
            i - 1.0
        } else {
            i
        }
    }
}

macro_rules! binop {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for PF32x8 {
            type Output = PF32x8;
            #[inline(always)]
            fn $f(self, b: PF32x8) -> PF32x8 {
                zip(self, b, |x, y| x $op y)
            }
        }
    };
}
binop!(Add, add, +);
binop!(Sub, sub, -);
binop!(Mul, mul, *);
binop!(Div, div, /);

macro_rules! bitop {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for PF32x8 {
            type Output = PF32x8;
            #[inline(always)]
            fn $f(self, b: PF32x8) -> PF32x8 {
                zip_bits(self, b, |x, y| x $op y)
            }
        }
    };
}
bitop!(BitAnd, bitand, &);
bitop!(BitOr, bitor, |);
bitop!(BitXor, bitxor, ^);

impl F32x8 for PF32x8 {
    type I = PI32x8;

    #[inline(always)]
    fn to_array(self) -> [f32; 8] {
        self.0
    }
    #[inline(always)]
    fn store(self, dst: &mut [f32]) {
        dst[..8].copy_from_slice(&self.0);
    }
    #[inline(always)]
    fn halves(self) -> ([f32; 4], [f32; 4]) {
        let v = self.0;
        ([v[0], v[1], v[2], v[3]], [v[4], v[5], v[6], v[7]])
    }
    #[inline(always)]
    fn sqrt(self) -> PF32x8 {
        map(self, f32::sqrt)
    }
    #[inline(always)]
    fn min(self, b: PF32x8) -> PF32x8 {
        zip(self, b, |x, y| if x < y { x } else { y })
    }
    #[inline(always)]
    fn max(self, b: PF32x8) -> PF32x8 {
        zip(self, b, |x, y| if x > y { x } else { y })
    }
    #[inline(always)]
    fn lt(self, b: PF32x8) -> PF32x8 {
        zip(self, b, |x, y| mask_of(x < y))
    }
    #[inline(always)]
    fn gt(self, b: PF32x8) -> PF32x8 {
        zip(self, b, |x, y| mask_of(x > y))
    }
    #[inline(always)]
    fn le(self, b: PF32x8) -> PF32x8 {
        zip(self, b, |x, y| mask_of(x <= y))
    }
    #[inline(always)]
    fn ge(self, b: PF32x8) -> PF32x8 {
        zip(self, b, |x, y| mask_of(x >= y))
    }
    #[inline(always)]
    fn not_gt(self, b: PF32x8) -> PF32x8 {
        zip(self, b, |x, y| mask_of(!(x > y)))
    }
    #[inline(always)]
    fn not_ge(self, b: PF32x8) -> PF32x8 {
        zip(self, b, |x, y| mask_of(!(x >= y)))
    }
    #[inline(always)]
    fn select(self, t: PF32x8, f: PF32x8) -> PF32x8 {
        PF32x8(std::array::from_fn(|l| {
            if self.0[l].to_bits() >> 31 != 0 {
                t.0[l]
            } else {
                f.0[l]
            }
        }))
    }
    #[inline(always)]
    fn and_not(self, b: PF32x8) -> PF32x8 {
        zip_bits(self, b, |x, y| !x & y)
    }
    #[inline(always)]
    fn movemask(self) -> u32 {
        (0..8).fold(0, |m, l| m | ((self.0[l].to_bits() >> 31) << l))
    }
    #[inline(always)]
    fn permute(self, idx: PI32x8) -> PF32x8 {
        PF32x8(std::array::from_fn(|l| self.0[(idx.0[l] & 7) as usize]))
    }
    #[inline(always)]
    fn trunc(self) -> PI32x8 {
        PI32x8(self.0.map(|x| {
            if (-2_147_483_648.0..2_147_483_648.0).contains(&x) {
                x as i32
            } else {
                i32::MIN
            }
        }))
    }
    #[inline(always)]
    fn to_bits(self) -> PI32x8 {
        PI32x8(self.0.map(|x| x.to_bits() as i32))
    }
    #[inline(always)]
    fn transpose_halves(m: [PF32x8; 4]) -> [PF32x8; 4] {
        std::array::from_fn(|k| {
            PF32x8(std::array::from_fn(|l| {
                let (half, i) = (l / 4, l % 4);
                m[i].0[4 * half + k]
            }))
        })
    }
    #[inline(always)]
    fn transpose(m: [PF32x8; 8]) -> [PF32x8; 8] {
        std::array::from_fn(|k| PF32x8(std::array::from_fn(|i| m[i].0[k])))
    }
}

impl Add for PI32x8 {
    type Output = PI32x8;
    #[inline(always)]
    fn add(self, b: PI32x8) -> PI32x8 {
        PI32x8(std::array::from_fn(|l| self.0[l].wrapping_add(b.0[l])))
    }
}

impl I32x8 for PI32x8 {
    type F = PF32x8;

    #[inline(always)]
    fn to_array(self) -> [i32; 8] {
        self.0
    }
    #[inline(always)]
    fn store_u32(self, dst: &mut [u32]) {
        for (d, v) in dst[..8].iter_mut().zip(self.0) {
            *d = v as u32;
        }
    }
    #[inline(always)]
    fn to_f32(self) -> PF32x8 {
        PF32x8(self.0.map(|v| v as f32))
    }
    #[inline(always)]
    fn to_f32_bits(self) -> PF32x8 {
        PF32x8(self.0.map(|v| f32::from_bits(v as u32)))
    }
    #[inline(always)]
    fn gt(self, b: PI32x8) -> PF32x8 {
        PF32x8(std::array::from_fn(|l| mask_of(self.0[l] > b.0[l])))
    }
    #[inline(always)]
    fn permute(self, idx: PI32x8) -> PI32x8 {
        PI32x8(std::array::from_fn(|l| self.0[(idx.0[l] & 7) as usize]))
    }
}
