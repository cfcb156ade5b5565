//! Pigment mixing: a small spectral Kubelka–Munk model.
//!
//! Paint mixes subtractively: blue into yellow gives green, not grey. A [`Pigment`] is
//! stored as the Kubelka–Munk absorption/scattering ratio `K/S` in [`BANDS`] spectral
//! bands across the visible range, because in that form mixing is linear: the `K/S` of a
//! mixture is the concentration-weighted mean of its parts' `K/S`. Canvas pixels keep
//! their colour in this form (see [`crate::canvas`]), and brushes mix by plain
//! interpolation of `K/S`; RGB appears only on the way in ([`Pigment::from_linear_rgb`])
//! and on the way out ([`Pigment::to_linear_rgb`]).
//!
//! RGB to spectrum: three smooth, non-negative basis reflectances (a blue, a green and a
//! red bump, built from logistic curves of wavelength) that sum to one in every band, so
//! white is a flat reflectance of 1 and black of 0. The blue and the red-plus-green
//! ("yellow") bases cross at 520 nm, so a blue and a yellow each reflect a little of the
//! green that the other reflects strongly: their mixture keeps the green, as real
//! ultramarine and cadmium yellow do. Spectrum to RGB is the least-squares inverse of
//! that basis, so any RGB in `[0, 1]³` round-trips (to float precision), and a colour
//! mixed with itself is unchanged.
//!
//! Reflectance is single-constant Kubelka–Munk for an opaque layer:
//! `K/S = (1 - R)² / 2R` and back `R = 1 + K/S - sqrt((K/S)² + 2 K/S)`. Reflectances are
//! kept in `[R_MIN, 1]` so `K/S` stays finite.
//!
//! This module knows nothing of canvases or strokes; it must stay cheap: brushes convert
//! a stroke's colour once per stroke and mix `K/S` arrays per pixel.

use std::sync::OnceLock;

use crate::simd::{self, F32x8, I32x8, Kernel, Simd};

/// Number of spectral bands.
pub const BANDS: usize = 8;

/// Band centre wavelengths in nanometres.
pub const WAVELENGTHS: [f32; BANDS] = [410.0, 450.0, 490.0, 530.0, 570.0, 610.0, 650.0, 690.0];

/// Smallest reflectance kept (black), so that `K/S` stays finite.
/// The smallest reflectance a band may have, so that `K/S` stays finite.
pub const R_MIN: f32 = 1e-3;

/// A paint colour as Kubelka–Munk `K/S` per spectral band.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pigment {
    ks: [f32; BANDS],
}

struct Spectral {
    /// Basis reflectance of each RGB primary per band.
    basis: [[f32; BANDS]; 3],
    /// Least-squares inverse: RGB = proj · R.
    proj: [[f32; BANDS]; 3],
}

fn logistic(x: f32) -> f32 {
    1.0 / (1.0 + (-x).exp())
}

fn spectral() -> &'static Spectral {
    static S: OnceLock<Spectral> = OnceLock::new();
    S.get_or_init(|| {
        let mut basis = [[0.0f32; BANDS]; 3];
        for (i, &l) in WAVELENGTHS.iter().enumerate() {
            let blue = logistic((520.0 - l) / 22.0);
            let red = logistic((l - 600.0) / 22.0);
            basis[2][i] = blue;
            basis[0][i] = red;
            basis[1][i] = (1.0 - blue - red).max(0.0);
        }
        // Gram matrix G = Bᵀ B (3×3), then proj = G⁻¹ Bᵀ.
        let mut g = [[0.0f64; 3]; 3];
        for a in 0..3 {
            for b in 0..3 {
                g[a][b] = (0..BANDS)
                    .map(|i| basis[a][i] as f64 * basis[b][i] as f64)
                    .sum();
            }
        }
        let gi = invert3(g);
        let mut proj = [[0.0f32; BANDS]; 3];
        for (c, row) in proj.iter_mut().enumerate() {
            for (i, v) in row.iter_mut().enumerate() {
                *v = (0..3).map(|k| gi[c][k] * basis[k][i] as f64).sum::<f64>() as f32;
            }
        }
        Spectral { basis, proj }
    })
}

fn invert3(m: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let c = |r: usize, k: usize| {
        let (r1, r2) = ((r + 1) % 3, (r + 2) % 3);
        let (k1, k2) = ((k + 1) % 3, (k + 2) % 3);
        m[r1][k1] * m[r2][k2] - m[r1][k2] * m[r2][k1]
    };
    let det = m[0][0] * c(0, 0) + m[0][1] * c(0, 1) + m[0][2] * c(0, 2);
    let mut out = [[0.0; 3]; 3];
    for (r, row) in out.iter_mut().enumerate() {
        for (k, v) in row.iter_mut().enumerate() {
            *v = c(k, r) / det;
        }
    }
    out
}

/// `K/S` of reflectance `r`.
#[inline]
pub fn ks_of_reflectance(r: f32) -> f32 {
    let r = r.clamp(R_MIN, 1.0);
    (1.0 - r) * (1.0 - r) / (2.0 * r)
}

/// Reflectance of `K/S` value `ks` (≥ 0).
#[inline]
pub fn reflectance_of_ks(ks: f32) -> f32 {
    let ks = ks.max(0.0);
    1.0 + ks - (ks * ks + 2.0 * ks).sqrt()
}

impl Pigment {
    /// From linear RGB reflectance in `[0, 1]` (values outside, and NaN, are clamped).
    #[inline(always)]
    pub fn from_linear_rgb(rgb: [f32; 3]) -> Pigment {
        let sp = spectral();
        let rgb = rgb.map(|c| if c.is_nan() { 0.0 } else { c.clamp(0.0, 1.0) });
        let mut ks = [0.0; BANDS];
        for (i, k) in ks.iter_mut().enumerate() {
            let r = rgb[0] * sp.basis[0][i] + rgb[1] * sp.basis[1][i] + rgb[2] * sp.basis[2][i];
            *k = ks_of_reflectance(R_MIN + (1.0 - R_MIN) * r);
        }
        Pigment { ks }
    }

    /// Back to linear RGB reflectance, clamped to `[0, 1]`.
    pub fn to_linear_rgb(self) -> [f32; 3] {
        rgb_of_ks(&self.ks)
    }

    /// Mixes `self` with `other`, `t` being `other`'s share (concentration) in `[0, 1]`.
    pub fn mix(self, other: Pigment, t: f32) -> Pigment {
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        let mut ks = self.ks;
        for (k, o) in ks.iter_mut().zip(other.ks) {
            *k += (o - *k) * t;
        }
        Pigment { ks }
    }

    /// The `K/S` per band.
    pub fn ks(&self) -> &[f32; BANDS] {
        &self.ks
    }

    /// A pigment from `K/S` values (negative and NaN values become 0, i.e. white).
    pub fn from_ks(ks: [f32; BANDS]) -> Pigment {
        Pigment {
            ks: ks.map(|k| if k > 0.0 { k.min(1e6) } else { 0.0 }),
        }
    }

    /// Reflectance per band.
    pub fn reflectance(&self) -> [f32; BANDS] {
        self.ks.map(reflectance_of_ks)
    }
}

/// Linear RGB of a `K/S` spectrum (as stored in canvas pixels), clamped to `[0, 1]`.
#[inline(always)]
pub fn rgb_of_ks(ks: &[f32; BANDS]) -> [f32; 3] {
    let sp = spectral();
    let r = ks.map(reflectance_of_ks);
    let mut out = [0.0; 3];
    for (c, o) in out.iter_mut().enumerate() {
        let v: f32 = (0..BANDS).map(|i| sp.proj[c][i] * r[i]).sum();
        *o = ((v - R_MIN) / (1.0 - R_MIN)).clamp(0.0, 1.0);
    }
    out
}

/// The optical blend of a film of `over` with coverage `a` (`[0, 1]`) on `under`, both
/// as `K/S` spectra: what a thin or broken film shows, where the ground or the paint
/// beneath shows through (no pigment mixes). The two colours are blended in the cube
/// roots of CIE XYZ, the space in which CIELAB is linear, so the result lies on the
/// line between them in L*a*b* and never swings to a third hue (blending reflectance
/// linearly bends the line from grey to red by about ΔE 12 in a*b*). The result is
/// returned as the spectrum of its colour ([`Pigment::from_linear_rgb`]).
#[inline(always)]
pub fn blend_optical(under: &[f32; BANDS], over: &[f32; BANDS], a: f32) -> [f32; BANDS] {
    let (u, o) = (perceptual(rgb_of_ks(under)), perceptual(rgb_of_ks(over)));
    let a = if a.is_nan() { 0.0 } else { a.clamp(0.0, 1.0) };
    let m = [
        u[0] + (o[0] - u[0]) * a,
        u[1] + (o[1] - u[1]) * a,
        u[2] + (o[2] - u[2]) * a,
    ];
    Pigment::from_linear_rgb(from_perceptual(m)).ks
}

/// The inverse of [`blend_optical`] in linear RGB: the colour of the film that, laid with
/// coverage `a` on `under`, shows `seen`. Exact for one film, and for several films
/// over one ground (their optical blends compose into one of the total coverage);
/// channels outside `[0, 1]` clip. `seen` itself when `a` is not in `(0, 1)`.
pub fn unblend_optical(under: [f32; 3], seen: [f32; 3], a: f32) -> [f32; 3] {
    if !(a > 0.0 && a < 1.0) {
        return seen;
    }
    let (u, s) = (perceptual(under), perceptual(seen));
    from_perceptual([
        u[0] + (s[0] - u[0]) / a,
        u[1] + (s[1] - u[1]) / a,
        u[2] + (s[2] - u[2]) / a,
    ])
}

/// Linear sRGB (D65) to CIE XYZ.
const XYZ_OF_RGB: [[f32; 3]; 3] = [
    [0.412_456_4, 0.357_576_1, 0.180_437_5],
    [0.212_672_9, 0.715_152_2, 0.072_175],
    [0.019_333_9, 0.119_192, 0.950_304_1],
];

/// CIE XYZ to linear sRGB (D65), the inverse of [`XYZ_OF_RGB`].
const RGB_OF_XYZ: [[f32; 3]; 3] = [
    [3.240_454_2, -1.537_138_5, -0.498_531_4],
    [-0.969_266, 1.876_010_8, 0.041_556],
    [0.055_643_4, -0.204_025_9, 1.057_225_2],
];

/// The cube roots of the CIE XYZ of a linear RGB colour (CIELAB up to a linear map).
#[inline(always)]
fn perceptual(rgb: [f32; 3]) -> [f32; 3] {
    let mut out = [0.0; 3];
    for (o, row) in out.iter_mut().zip(&XYZ_OF_RGB) {
        *o = cbrt(row[0] * rgb[0] + row[1] * rgb[1] + row[2] * rgb[2]);
    }
    out
}

/// The exponent bias of the bit-level cube root guess: a third of the bits of `x`
/// plus this are the bits of about `∛x`.
const CBRT_BIAS: f32 = 709_921_077.0;

/// [`cbrt`] on lanes, with the same operations, so each lane gets [`cbrt`]'s bits.
#[inline(always)]
fn cbrt_lanes<S: Simd>(s: S, x: S::F) -> S::F {
    let guess = (x.to_bits().to_f32() * s.splat(1.0 / 3.0) + s.splat(CBRT_BIAS)).trunc();
    let y = guess.to_f32_bits();
    let y3 = y * y * y;
    let r = y * (y3 + s.splat(2.0) * x) / (s.splat(2.0) * y3 + x);
    x.gt(s.splat(1.0e-30)).select(r, s.splat(0.0))
}

/// [`blend_optical`] of eight pixels at once on `s`'s lanes, band-major: lane `l` of
/// `under[i]` is band `i` of pixel `l`, and so is the result's. The same operations in
/// the same order as [`blend_optical`], so every lane gets its bits (tested).
#[inline(always)]
pub fn blend_optical_lanes<S: Simd>(
    s: S,
    under: [S::F; BANDS],
    over: [S::F; BANDS],
    a: S::F,
) -> [S::F; BANDS] {
    let sp = spectral();
    let (zero, one) = (s.splat(0.0), s.splat(1.0));
    let (u, o) = (
        perceptual_lanes(s, rgb_lanes(s, sp, under)),
        perceptual_lanes(s, rgb_lanes(s, sp, over)),
    );
    let a = one.min(zero.max(a));
    let mut xyz = [zero; 3];
    for c in 0..3 {
        let m = u[c] + (o[c] - u[c]) * a;
        xyz[c] = m * m * m;
    }
    let mut rgb = [zero; 3];
    for (v, row) in rgb.iter_mut().zip(&RGB_OF_XYZ) {
        let x = s.splat(row[0]) * xyz[0] + s.splat(row[1]) * xyz[1] + s.splat(row[2]) * xyz[2];
        *v = one.min(zero.max(x));
    }
    // `Pigment::from_linear_rgb` of the (already clamped) colour.
    let mut out = [zero; BANDS];
    for (i, o) in out.iter_mut().enumerate() {
        let r = rgb[0] * s.splat(sp.basis[0][i])
            + rgb[1] * s.splat(sp.basis[1][i])
            + rgb[2] * s.splat(sp.basis[2][i]);
        let r = s.splat(R_MIN) + s.splat(1.0 - R_MIN) * r;
        let r = one.min(s.splat(R_MIN).max(r));
        *o = (one - r) * (one - r) / (s.splat(2.0) * r);
    }
    out
}

/// [`perceptual`] on lanes, with the same operations.
#[inline(always)]
fn perceptual_lanes<S: Simd>(s: S, rgb: [S::F; 3]) -> [S::F; 3] {
    let mut out = [s.splat(0.0); 3];
    for (o, row) in out.iter_mut().zip(&XYZ_OF_RGB) {
        let x = s.splat(row[0]) * rgb[0] + s.splat(row[1]) * rgb[1] + s.splat(row[2]) * rgb[2];
        *o = cbrt_lanes(s, x);
    }
    out
}

/// Linear RGB of eight pixels' band-major `K/S` (lane `l` of `ks[i]` is band `i` of
/// pixel `l`), as [`rgb_of_ks`] computes it: reflectance per band, the projection
/// summed in band order from `-0.0` (as `Iterator::sum` folds), the clamp.
#[inline(always)]
fn rgb_lanes<S: Simd>(s: S, sp: &Spectral, ks: [S::F; BANDS]) -> [S::F; 3] {
    let (zero, one) = (s.splat(0.0), s.splat(1.0));
    let mut r = ks;
    for k in &mut r {
        // `reflectance_of_ks`: `k.max(0.0)` is `k > 0 ? k : 0` (a NaN gives 0; a -0 gives
        // +0, which gives the same reflectance).
        let x = k.max(zero);
        *k = one + x - (x * x + s.splat(2.0) * x).sqrt();
    }
    let mut out = [zero; 3];
    for (o, proj) in out.iter_mut().zip(&sp.proj) {
        let mut v = s.splat(-0.0);
        for (&p, band) in proj.iter().zip(&r) {
            v = v + s.splat(p) * *band;
        }
        // `clamp(0.0, 1.0)`, which keeps a NaN: `1 < x ? 1 : (0 > x ? 0 : x)`.
        let x = (v - s.splat(R_MIN)) / s.splat(1.0 - R_MIN);
        *o = one.min(zero.max(x));
    }
    out
}

/// The cube root of `x` for `x` in `[0, 1.1]` (0 below, NaN as 0), to about 1e-4
/// relative (far below an 8-bit code): a bit-level first guess (within a few percent)
/// and one Halley step, which triples the correct digits. Plain arithmetic, so every build gives the
/// same bits.
#[inline(always)]
fn cbrt(x: f32) -> f32 {
    if !(x > 1.0e-30) {
        return 0.0;
    }
    let y = f32::from_bits(((x.to_bits() as i32 as f32) * (1.0 / 3.0) + CBRT_BIAS) as i32 as u32);
    let y3 = y * y * y;
    y * (y3 + 2.0 * x) / (2.0 * y3 + x)
}

/// The linear RGB of [`perceptual`] coordinates, clamped to `[0, 1]`.
#[inline(always)]
fn from_perceptual(p: [f32; 3]) -> [f32; 3] {
    let xyz = [p[0] * p[0] * p[0], p[1] * p[1] * p[1], p[2] * p[2] * p[2]];
    let mut out = [0.0; 3];
    for (o, row) in out.iter_mut().zip(&RGB_OF_XYZ) {
        *o = (row[0] * xyz[0] + row[1] * xyz[1] + row[2] * xyz[2]).clamp(0.0, 1.0);
    }
    out
}

/// [`rgb_of_ks`] of every pixel of a row: `ks` holds `BANDS` values per pixel, `rgb`
/// receives 3 per pixel (both as long as the row). The same bits as calling
/// [`rgb_of_ks`] pixel by pixel: each pixel's bands are summed in the same order; only
/// the work is laid out eight pixels at a time, one pixel per lane (a [`crate::simd`]
/// kernel).
pub fn rgb_of_ks_row(ks: &[f32], rgb: &mut [f32]) {
    simd::dispatch(KsRow { ks, rgb })
}

/// The kernel of [`rgb_of_ks_row`].
struct KsRow<'a> {
    ks: &'a [f32],
    rgb: &'a mut [f32],
}

impl Kernel for KsRow<'_> {
    type Output = ();

    #[inline(always)]
    fn run<S: Simd>(self, s: S) {
        let sp = spectral();
        let n = (self.ks.len() / BANDS).min(self.rgb.len() / 3);
        let (ks, rgb) = (&self.ks[..n * BANDS], &mut self.rgb[..n * 3]);
        let mut pixels = ks.chunks_exact(8 * BANDS);
        let mut out = rgb.chunks_exact_mut(8 * 3);
        for (px, o) in (&mut pixels).zip(&mut out) {
            let mut v = [s.splat(0.0); 8];
            for (l, v) in v.iter_mut().enumerate() {
                *v = s.load(&px[l * BANDS..]);
            }
            o.copy_from_slice(&rgb_of_eight(s, sp, v));
        }
        // The last pixels through the same lanes, the missing ones zero.
        let (px, o) = (pixels.remainder(), out.into_remainder());
        if !px.is_empty() {
            let mut v = [s.splat(0.0); 8];
            for (l, v) in v.iter_mut().take(px.len() / BANDS).enumerate() {
                *v = s.load(&px[l * BANDS..]);
            }
            o.copy_from_slice(&rgb_of_eight(s, sp, v)[..o.len()]);
        }
    }
}

/// Linear RGB of eight pixels, one per input vector (its `BANDS` `K/S` values), as
/// [`rgb_of_ks`] computes it: reflectance per band, the projection summed in band order
/// from `-0.0` (as `Iterator::sum` folds), the clamp. Pixel-major out, three per pixel.
#[inline(always)]
fn rgb_of_eight<S: Simd>(s: S, sp: &Spectral, px: [S::F; 8]) -> [f32; 24] {
    const _: () = assert!(BANDS == 8);
    let rgb = rgb_lanes(s, sp, F32x8::transpose(px));
    let mut out = [0.0; 24];
    for (c, v) in rgb.iter().enumerate() {
        for (l, x) in v.to_array().into_iter().enumerate() {
            out[3 * l + c] = x;
        }
    }
    out
}

/// Hue in degrees `[0, 360)` of a linear RGB colour (HSV hue; 0 for greys).
pub fn hue_degrees(rgb: [f32; 3]) -> f32 {
    let [r, g, b] = rgb;
    let max = r.max(g).max(b);
    let min = r.min(g).min(b);
    let d = max - min;
    if d <= 1e-6 {
        return 0.0;
    }
    let h = if max == r {
        ((g - b) / d).rem_euclid(6.0)
    } else if max == g {
        (b - r) / d + 2.0
    } else {
        (r - g) / d + 4.0
    };
    h * 60.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simd::Portable;

    fn close(a: [f32; 3], b: [f32; 3], tol: f32) -> bool {
        a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
    }

    /// The row conversion gives exactly `rgb_of_ks` per pixel, with the portable token
    /// and the process's, for rows of every length around the chunk size and for
    /// extreme `K/S` values.
    #[test]
    fn row_conversion_matches_per_pixel_bits() {
        let mut state = 0x9e37_79b9_u32;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            state
        };
        for n in [0usize, 1, 7, 8, 9, 16, 23, 64] {
            let ks: Vec<f32> = (0..n * BANDS)
                .map(|i| match i % 13 {
                    0 => 0.0,
                    1 => 1e6,
                    2 => -1.0,
                    3 => -0.0,
                    4 => f32::NAN,
                    5 => f32::INFINITY,
                    6 => 1e-40,
                    _ => (next() % 100_000) as f32 * 1e-3,
                })
                .collect();
            let want: Vec<f32> = ks
                .chunks_exact(BANDS)
                .flat_map(|p| rgb_of_ks(p.try_into().unwrap()))
                .collect();
            // Every NaN as one: Rust leaves the payload of an arithmetic NaN open.
            let bits = |v: &[f32]| {
                v.iter()
                    .map(|x| if x.is_nan() { u32::MAX } else { x.to_bits() })
                    .collect::<Vec<_>>()
            };
            let mut got = vec![f32::NAN; n * 3];
            KsRow {
                ks: &ks,
                rgb: &mut got,
            }
            .run(Portable);
            assert_eq!(bits(&got), bits(&want), "portable, {n} pixels");
            let mut got = vec![f32::NAN; n * 3];
            rgb_of_ks_row(&ks, &mut got);
            assert_eq!(
                bits(&got),
                bits(&want),
                "{}, {n} pixels",
                simd::isa().name()
            );
        }
    }

    /// The eight-pixel optical blend gives each lane exactly the scalar blend's bits,
    /// with the portable token and the process's, over colours from black to white,
    /// K/S extremes and coverages from 0 to 1.
    #[test]
    fn lane_blend_matches_scalar_bits() {
        struct Blend<'a>(&'a [[f32; BANDS]; 8], &'a [[f32; BANDS]; 8], [f32; 8]);
        impl Kernel for Blend<'_> {
            type Output = [[f32; BANDS]; 8];
            fn run<S: Simd>(self, s: S) -> Self::Output {
                let load = |p: &[[f32; BANDS]; 8]| {
                    let mut v = [s.splat(0.0); 8];
                    for (v, p) in v.iter_mut().zip(p) {
                        *v = s.load(p);
                    }
                    F32x8::transpose(v)
                };
                let out = blend_optical_lanes(s, load(self.0), load(self.1), s.lanes(self.2));
                F32x8::transpose(out).map(|v| v.to_array())
            }
        }
        let colours = [
            [0.0, 0.0, 0.0],
            [1.0, 1.0, 1.0],
            [1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.9, 0.8, 0.0],
            [0.216, 0.216, 0.216],
            [0.02, 0.3, 0.05],
            [0.5, 0.1, 0.7],
        ];
        let mut under = [[0.0; BANDS]; 8];
        let mut over = [[0.0; BANDS]; 8];
        for (k, c) in colours.iter().enumerate() {
            under[k] = *Pigment::from_linear_rgb(*c).ks();
            over[(k + 3) % 8] = *Pigment::from_linear_rgb(*c).ks();
        }
        over[7][2] = 1e6;
        under[6][0] = 0.0;
        let a = [0.0, 1e-6, 0.1, 0.25, 0.5, 0.75, 0.999, 1.0];
        let want: Vec<[f32; BANDS]> = (0..8)
            .map(|l| blend_optical(&under[l], &over[l], a[l]))
            .collect();
        let portable = Blend(&under, &over, a).run(Portable);
        let native = simd::dispatch(Blend(&under, &over, a));
        for l in 0..8 {
            assert_eq!(
                portable[l].map(f32::to_bits),
                want[l].map(f32::to_bits),
                "portable lane {l}"
            );
            assert_eq!(
                native[l].map(f32::to_bits),
                want[l].map(f32::to_bits),
                "native lane {l}"
            );
        }
    }

    /// A thin film lies on the CIELAB line from what is under it to the paint: its
    /// hue never swings to a third one (red over grey does not turn orange or olive).
    #[test]
    fn optical_blend_follows_the_lab_line() {
        let lab = |rgb: [f32; 3]| {
            let p = perceptual(rgb);
            // CIELAB up to scale: a* ∝ fx − fy, b* ∝ fy − fz with the D65 white.
            let w = perceptual([1.0; 3]);
            let f = [p[0] / w[0], p[1] / w[1], p[2] / w[2]];
            (500.0 * (f[0] - f[1]), 200.0 * (f[1] - f[2]))
        };
        let grey = Pigment::from_linear_rgb([0.216; 3]);
        for paint in [
            [1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0],
            [1.0, 0.85, 0.0],
            [0.1, 0.6, 0.2],
        ] {
            let p = Pigment::from_linear_rgb(paint);
            let (pa, pb) = lab(paint);
            let n = pa.hypot(pb);
            for a in [0.1, 0.3, 0.5, 0.7, 0.9] {
                let mixed = Pigment::from_ks(blend_optical(grey.ks(), p.ks(), a)).to_linear_rgb();
                let (ma, mb) = lab(mixed);
                let off = (ma * pb - mb * pa).abs() / n;
                assert!(off < 1.0, "{paint:?} at {a}: {off} off the line");
            }
        }
    }

    #[test]
    fn basis_is_a_partition_of_unity() {
        let sp = spectral();
        for i in 0..BANDS {
            let s: f32 = (0..3).map(|c| sp.basis[c][i]).sum();
            assert!((s - 1.0).abs() < 1e-5, "band {i}: {s}");
        }
    }

    #[test]
    fn rgb_round_trips() {
        for rgb in [
            [0.0, 0.0, 0.0],
            [1.0, 1.0, 1.0],
            [0.5, 0.2, 0.9],
            [0.02, 0.7, 0.1],
            [0.18, 0.18, 0.18],
            [1.0, 0.0, 0.0],
        ] {
            let back = Pigment::from_linear_rgb(rgb).to_linear_rgb();
            assert!(close(rgb, back, 2e-4), "{rgb:?} -> {back:?}");
        }
    }

    #[test]
    fn self_mix_is_identity_and_white_black_behave() {
        let p = Pigment::from_linear_rgb([0.3, 0.6, 0.1]);
        assert_eq!(p.mix(p, 0.37), p);
        let white = Pigment::from_linear_rgb([1.0; 3]);
        let black = Pigment::from_linear_rgb([0.0; 3]);
        assert!(close(white.mix(white, 0.5).to_linear_rgb(), [1.0; 3], 1e-5));
        assert!(close(black.mix(black, 0.5).to_linear_rgb(), [0.0; 3], 1e-5));
        // White and black mix to a neutral grey, darker than the mean (subtractive).
        let grey = white.mix(black, 0.5).to_linear_rgb();
        assert!((grey[0] - grey[1]).abs() < 1e-3 && (grey[1] - grey[2]).abs() < 1e-3);
        assert!(grey[0] > 0.0 && grey[0] < 0.5, "{grey:?}");
        // Mixing with white lightens, with black darkens.
        let t = p.mix(white, 0.5).to_linear_rgb();
        let d = p.mix(black, 0.5).to_linear_rgb();
        let base = p.to_linear_rgb();
        assert!(t[1] > base[1] && d[1] < base[1]);
    }

    #[test]
    fn blue_and_yellow_make_green() {
        let blue = Pigment::from_linear_rgb([0.02, 0.05, 0.6]);
        let yellow = Pigment::from_linear_rgb([0.8, 0.65, 0.02]);
        for t in [0.3, 0.5, 0.7] {
            let rgb = yellow.mix(blue, t).to_linear_rgb();
            let h = hue_degrees(rgb);
            assert!((80.0..=160.0).contains(&h), "t={t}: {rgb:?} hue {h}");
        }
    }

    #[test]
    fn hue_known_values() {
        assert_eq!(hue_degrees([1.0, 0.0, 0.0]), 0.0);
        assert_eq!(hue_degrees([0.0, 1.0, 0.0]), 120.0);
        assert_eq!(hue_degrees([0.0, 0.0, 1.0]), 240.0);
        assert_eq!(hue_degrees([1.0, 1.0, 0.0]), 60.0);
    }
}
