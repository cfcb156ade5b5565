//! Every lane operation of every token against its portable twin, bit for bit, on edge
//! values: NaN (quiet, with payload, negative), ±0, ±∞, denormals, the extremes, rounding
//! ties and values at the `i32` conversion limits.

use super::*;

/// Edge values, then ordinary ones, as many as make whole vectors.
fn edges() -> Vec<f32> {
    let mut v = vec![
        f32::NAN,
        -f32::NAN,
        f32::from_bits(0x7fc0_1234),
        0.0,
        -0.0,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::MIN_POSITIVE,
        f32::from_bits(1),
        -f32::from_bits(1),
        f32::from_bits(0x007f_ffff),
        f32::MAX,
        f32::MIN,
        0.5,
        -0.5,
        1.5,
        -1.5,
        2.5,
        -2.5,
        2_147_483_520.0,
        2_147_483_648.0,
        -2_147_483_648.0,
        -2_147_483_904.0,
        1.0e-40,
        1.0,
        -1.0,
        3.0,
        0.1,
        -7.75,
        1.0e6,
        16_777_217.0,
        -16_777_215.0,
    ];
    let mut x = 0x1234_5678u32;
    while v.len() < 64 {
        x = x.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        v.push(f32::from_bits(x) % 1.0e4);
    }
    v
}

/// Every rotation pairing of the edge values into vectors `(a, b)`.
fn pairs() -> Vec<([f32; 8], [f32; 8])> {
    let e = edges();
    let mut out = Vec::new();
    for shift in 0..e.len() {
        for c in (0..e.len()).step_by(8) {
            let a: [f32; 8] = std::array::from_fn(|l| e[c + l]);
            let b: [f32; 8] = std::array::from_fn(|l| e[(c + l + shift) % e.len()]);
            out.push((a, b));
        }
    }
    out
}

/// The lanes' bits, every NaN as the canonical quiet NaN: Rust leaves the payload and
/// sign of a NaN that arithmetic produces open (the compiler may swap the operands of an
/// add), so no build can pin them. Non-NaN results must match to the bit.
fn bits(v: [f32; 8]) -> [u32; 8] {
    v.map(|x| if x.is_nan() { 0x7fc0_0000 } else { x.to_bits() })
}

/// The lanes' exact bits, NaN payloads included: for moves, masks and selects.
fn raw(v: [f32; 8]) -> [u32; 8] {
    v.map(f32::to_bits)
}

/// Runs `f` on the portable token and, where it runs, on every other; the outputs
/// (as bit patterns) must agree.
fn agree<T: PartialEq + std::fmt::Debug>(what: &str, f: impl Fn(&dyn Fn() -> Token) -> T) {
    let want = f(&|| Token::Portable);
    #[cfg(target_arch = "x86_64")]
    if let Some(t) = Avx2::try_new() {
        let got = f(&move || Token::Avx2(t));
        assert_eq!(got, want, "{what}: AVX2 differs from portable");
    } else {
        eprintln!("note: no AVX2 on this CPU; {what} checked on the portable token only");
    }
}

/// A token chosen at run time, so one test body serves every token.
#[derive(Clone, Copy)]
enum Token {
    Portable,
    #[cfg(target_arch = "x86_64")]
    Avx2(Avx2),
}

/// Calls `$body` (an expression using the token `$s`) with the token `$t` as a generic.
macro_rules! with {
    ($t:expr, |$s:ident| $body:expr) => {
        match $t {
            Token::Portable => {
                let $s = Portable;
                $body
            }
            #[cfg(target_arch = "x86_64")]
            Token::Avx2(t) => {
                let $s = t;
                $body
            }
        }
    };
}

#[test]
fn arithmetic_matches_portable() {
    for (a, b) in pairs() {
        agree("add/sub/mul/div/sqrt", |t| {
            with!(t(), |s| {
                let (x, y) = (s.lanes(a), s.lanes(b));
                [
                    bits((x + y).to_array()),
                    bits((x - y).to_array()),
                    bits((x * y).to_array()),
                    bits((x / y).to_array()),
                    bits(x.sqrt().to_array()),
                ]
            })
        });
    }
}

#[test]
fn comparisons_min_max_match_portable() {
    for (a, b) in pairs() {
        agree("min/max/compare", |t| {
            with!(t(), |s| {
                let (x, y) = (s.lanes(a), s.lanes(b));
                (
                    [
                        bits(x.min(y).to_array()),
                        bits(x.max(y).to_array()),
                        bits(x.lt(y).to_array()),
                        bits(x.gt(y).to_array()),
                        bits(x.le(y).to_array()),
                        bits(x.ge(y).to_array()),
                        bits(x.not_gt(y).to_array()),
                        bits(x.not_ge(y).to_array()),
                    ],
                    x.lt(y).movemask(),
                    x.movemask(),
                )
            })
        });
    }
}

#[test]
fn bitwise_and_select_match_portable() {
    for (a, b) in pairs() {
        agree("and/or/xor/andnot/select", |t| {
            with!(t(), |s| {
                let (x, y) = (s.lanes(a), s.lanes(b));
                // `x` itself as a mask: select reads only its sign bits.
                [
                    raw((x & y).to_array()),
                    raw((x | y).to_array()),
                    raw((x ^ y).to_array()),
                    raw(x.and_not(y).to_array()),
                    raw(x.select(x, y).to_array()),
                    raw(x.lt(y).select(x, y).to_array()),
                    raw((s.mask(true) & x).to_array()),
                    raw((s.mask(false) | y).to_array()),
                ]
            })
        });
    }
}

#[test]
fn conversions_match_portable() {
    for (a, _) in pairs() {
        agree("trunc/bits/to_f32", |t| {
            with!(t(), |s| {
                let x = s.lanes(a);
                let i = x.trunc();
                (
                    i.to_array(),
                    x.to_bits().to_array(),
                    bits(i.to_f32().to_array()),
                    bits(x.to_bits().to_f32_bits().to_array()),
                    bits(x.to_bits().to_f32().to_array()),
                )
            })
        });
    }
    // Truncation is toward zero, and out of range (or NaN) is `i32::MIN`.
    let x = Portable.lanes([1.5, -1.5, 2.0e9, 3.0e9, f32::NAN, -0.0, -2.5e9, 0.99]);
    assert_eq!(
        x.trunc().to_array(),
        [1, -1, 2_000_000_000, i32::MIN, i32::MIN, 0, i32::MIN, 0]
    );
}

#[test]
fn moves_match_portable() {
    for (a, b) in pairs() {
        for keep in [0u32, 1, 0x80, 0x55, 0xaa, 0xff, 0x3c, 0x81] {
            agree("permute/pack/halves/transpose", |t| {
                with!(t(), |s| {
                    let (x, y) = (s.lanes(a), s.lanes(b));
                    let perm = s.pack_order(keep);
                    let (lo, hi) = x.halves();
                    // Moves only: no arithmetic, whose NaN payloads Rust leaves open.
                    let (z, w) = (x.permute(s.iota() + s.splat_i(3)), y.permute(perm));
                    let m4 = [x, y, z, w];
                    let t4 = <_ as F32x8>::transpose_halves(m4).map(|v| raw(v.to_array()));
                    let m8 = [x, y, z, w, x.min(y), x.max(y), y.min(x), x.and_not(y)];
                    let t8 = <_ as F32x8>::transpose(m8).map(|v| raw(v.to_array()));
                    (
                        perm.to_array(),
                        raw(x.permute(perm).to_array()),
                        y.to_bits().permute(perm).to_array(),
                        (bits_4(lo), bits_4(hi)),
                        raw(s.join(hi, lo).to_array()),
                        t4,
                        t8,
                    )
                })
            });
        }
    }
}

fn bits_4(v: [f32; 4]) -> [u32; 4] {
    v.map(f32::to_bits)
}

#[test]
fn loads_stores_and_integers_match_portable() {
    let e = edges();
    let table: Vec<f32> = e[..13].to_vec();
    let u: Vec<u32> = e.iter().map(|x| x.to_bits()).collect();
    for n in 0..=9 {
        agree("load/load_first/store/gather/integers", |t| {
            with!(t(), |s| {
                let idx = s.load_u32(&u[n..]);
                let small = s.iota() + s.splat_i(n as i32 - 3);
                let mut out = [0.0f32; 9];
                s.load(&e[n..]).store(&mut out[1..]);
                let mut ou = [0u32; 8];
                (small + idx).store_u32(&mut ou);
                (
                    bits(s.load_first(&e[..n.min(8)], n).to_array()),
                    out.map(f32::to_bits),
                    bits(s.gather(&table, idx).to_array()),
                    bits(s.gather(&table, small).to_array()),
                    bits(small.gt(s.splat_i(2)).to_array()),
                    ou,
                    bits(s.splat(e[n]).to_array()),
                )
            })
        });
    }
}

#[test]
fn floor_and_ceil_match_libm_in_range() {
    for x in edges()
        .into_iter()
        .filter(|x| x.is_finite() && x.abs() < 1.0e9)
    {
        agree("floor/ceil", |t| {
            with!(t(), |s| (s.floor(x).to_bits(), s.ceil(x).to_bits()))
        });
        let want = x.floor() + 0.0;
        assert_eq!(Portable.floor(x).to_bits(), want.to_bits(), "floor {x}");
        assert_eq!(Portable.ceil(x), x.ceil(), "ceil {x}");
    }
}

#[test]
fn pack_order_packs_kept_lanes_in_order() {
    for keep in 0u32..256 {
        let p = Portable.pack_order(keep).to_array();
        let kept: Vec<i32> = (0..8).filter(|l| keep & (1 << l) != 0).collect();
        assert_eq!(&p[..kept.len()], &kept[..], "mask {keep:#x}");
        assert!(p[kept.len()..].iter().all(|&l| l == 0));
    }
}

#[test]
fn dispatch_runs_the_chosen_token() {
    struct Which;
    impl Kernel for Which {
        type Output = Isa;
        #[inline(always)]
        fn run<S: Simd>(self, _: S) -> Isa {
            S::ISA
        }
    }
    assert_eq!(dispatch(Which), isa());
    if cpu_has_avx512f() {
        eprintln!("note: this CPU has AVX-512F; the seam runs AVX2 lanes on it");
    } else {
        eprintln!("note: this CPU has no AVX-512F");
    }
}
