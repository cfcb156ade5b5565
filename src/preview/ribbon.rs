//! The preview raster's footprint: a stroke as a short polyline of tapered segments.
//!
//! The production stamp measures every pixel against the stroke's full path (about eight
//! points on the bench strokes) with its pressure and taper curves. The preview needs
//! the same strokes in the same places, not the same last tenth of a pixel, so a
//! [`Ribbon`] approximates that footprint with far fewer numbers:
//!
//! - The path is simplified (Douglas–Peucker on position *and* pressure half-width) so
//!   that no dropped point lies more than [`TOLERANCE`] pixels off the kept polyline or
//!   off its linearly interpolated half-width. A straight stroke of even pressure is one
//!   segment.
//! - Each pixel takes the nearest segment of those that can reach its row, and there the
//!   pressure half-width (linear along the segment) and the arc length along the
//!   stroke's own path (also linear), through which the stamp's own taper narrows the
//!   ends. Coverage is the stamp's edge ramp on that distance, times the stroke's
//!   opacity: the same feather, hardness, pressure spread, taper and opacity rules as
//!   [`crate::brush::stamp::StampShape`], only the geometry is the simplified one.
//!
//! The per-pixel work is a handful of multiplies per segment and one square root, in the
//! [`crate::simd`] lanes of the raster's kernel ([`Ribbon::chunk_with`]: a chunk of
//! [`LANES`] pixels is [`HALVES`] eight-lane vectors). Each pixel's value is a function
//! of its own centre, its row and the stroke alone (never of a tile or a chunk start),
//! so a raster painted with it is the same for any tiling. This module must not depend
//! on a canvas, and must stay conservative: beyond [`Ribbon::bounds`] and outside
//! [`Ribbon::row_columns`] its coverage is exactly 0.

use glam::Vec2;

use crate::brush::geometry::finite_or;
use crate::brush::BrushParams;
use crate::simd::{self, F32x8, I32x8, Kernel, Simd};
use crate::strokes::Stroke;

/// Lanes of one coverage chunk: pixels evaluated together along a row.
pub const LANES: usize = 16;

/// Vectors of eight lanes in one coverage chunk.
pub const HALVES: usize = LANES / 8;

/// Rows of one [`Ribbon::row_block`].
pub const ROW_BLOCK: usize = 16;

/// Largest distance, pixels, between the simplified spine (and its half-width) and the
/// points it drops.
pub const TOLERANCE: f32 = 0.35;

/// Coordinates beyond this are clamped (as the production brushes do).
const MAX_COORD: f32 = 1.0e6;

/// One segment of a ribbon's spine, ready for per-pixel queries.
#[derive(Clone, Copy, Debug)]
pub struct Seg {
    a: Vec2,
    /// `b − a`.
    d: Vec2,
    /// `1 / |b − a|²`, 0 for a point.
    inv_len2: f32,
    /// Pressure half-width at `a`, pixels (before the taper).
    w0: f32,
    /// Pressure half-width at `b` minus at `a`.
    dw: f32,
    /// Arc length of `a` along the stroke's path.
    s0: f32,
    /// Arc length of `b` minus that of `a`.
    ds: f32,
    /// The box beyond which this segment's coverage is 0: `(x0, y0, x1, y1)`, the
    /// segment's box grown by [`Seg::cover`].
    reach_box: [f32; 4],
    /// The distance beyond which this segment's coverage is exactly 0, tight (the
    /// widest pressure half-width plus half the feather) plus a rounding allowance,
    /// pixels; the radius of the capsule [`Ribbon::row_block`] cuts each row with.
    cover: f32,
}

/// The `X` where `k·X + c` lies in `[lo, hi]`, without a branch: an interval, all of
/// the line (`k` = 0 and `c` inside), or an empty one (`lo > hi`).
#[inline(always)]
fn interval(k: f32, c: f32, lo: f32, hi: f32) -> (f32, f32) {
    let (u, v) = ((lo - c) / k, (hi - c) / k);
    let inside = lo <= c && c <= hi;
    let flat = if inside {
        (f32::NEG_INFINITY, f32::INFINITY)
    } else {
        (f32::INFINITY, f32::NEG_INFINITY)
    };
    if k != 0.0 {
        (u.min(v), u.max(v))
    } else {
        flat
    }
}

/// One stroke's footprint and film for the preview raster.
#[derive(Clone, Debug)]
pub struct Ribbon {
    segs: Vec<Seg>,
    /// Conservative absolute pixel bounds `(x0, y0, x1, y1)`, high end exclusive.
    pub bounds: (i32, i32, i32, i32),
    half_feather: f32,
    inv_feather: f32,
    /// The taper as `(length, 1 / span, floor)`: `Taper::at` (`crate::brush::path`) without its branch (the
    /// floor is 1 when there is no taper, else 0).
    taper_terms: (f32, f32, f32),
    /// Peak coverage, `[0, 1]`.
    pub opacity: f32,
    /// Paint volume per unit coverage, height units.
    pub thickness: f32,
    /// Wetness of the laid film, `[0, 1]`.
    pub wetness: f32,
}

/// A spine point before simplification: position, arc length along the stroke's own
/// path, pressure half-width (before the taper).
#[derive(Clone, Copy, Debug)]
struct Knot {
    p: Vec2,
    s: f32,
    w: f32,
}

/// Reusable scratch space for [`Ribbon::new_in`].
#[derive(Default)]
pub struct RibbonScratch {
    knots: Vec<Knot>,
    keep: Vec<bool>,
}

/// The stroke's points made finite and in range, zero-length steps dropped, as knots
/// with their arc length and pressure half-width (`pw` of the pressure), into `out`.
fn clean_path(stroke: &Stroke, pw: impl Fn(f32) -> f32, out: &mut Vec<Knot>) {
    out.clear();
    for p in stroke.points.iter().filter(|p| p.pos.is_finite()) {
        let pos = p.pos.clamp(Vec2::splat(-MAX_COORD), Vec2::splat(MAX_COORD));
        let w = pw(finite_or(p.pressure, 0.0).clamp(0.0, 1.0));
        match out.last() {
            None => out.push(Knot { p: pos, s: 0.0, w }),
            Some(q) => {
                let len = (pos - q.p).length();
                if len.is_finite() && len > 1e-4 {
                    out.push(Knot {
                        p: pos,
                        s: q.s + len,
                        w,
                    });
                }
            }
        }
    }
}

/// Douglas–Peucker on position and half-width: marks in `keep` the knots of
/// `k[lo..=hi]` needed to stay within [`TOLERANCE`].
fn simplify(k: &[Knot], lo: usize, hi: usize, keep: &mut [bool]) {
    if hi <= lo + 1 {
        return;
    }
    let (a, b) = (k[lo], k[hi]);
    let d = b.p - a.p;
    let l2 = d.length_squared();
    let (mut worst, mut at) = (0.0f32, lo);
    for (i, q) in k.iter().enumerate().take(hi).skip(lo + 1) {
        let u = if l2 > 0.0 {
            ((q.p - a.p).dot(d) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let err = (q.p - (a.p + d * u)).length() + (q.w - (a.w + (b.w - a.w) * u)).abs();
        if err > worst {
            (worst, at) = (err, i);
        }
    }
    if worst > TOLERANCE {
        keep[at] = true;
        simplify(k, lo, at, keep);
        simplify(k, at, hi, keep);
    }
}

impl Ribbon {
    /// The footprint of `stroke` under `params` (the stamp's width, taper, pressure
    /// spread, hardness and opacity rules).
    pub fn new(stroke: &Stroke, params: &BrushParams) -> Ribbon {
        Ribbon::new_in(stroke, params, &mut RibbonScratch::default())
    }

    /// [`Ribbon::new`] with reused scratch space.
    pub fn new_in(stroke: &Stroke, params: &BrushParams, scratch: &mut RibbonScratch) -> Ribbon {
        let w = finite_or(stroke.width, 0.0);
        let width = (w * params.width_scale).clamp(0.0, 4096.0);
        let half_width = (width * 0.5).max(0.5);
        let feather = 1.0 + (1.0 - params.hardness) * half_width;
        let spread = params.pressure_spread;
        let opacity = (params.opacity * finite_or(stroke.opacity, 0.0)).clamp(0.0, 1.0);
        // The pressure part of the half-width; the taper is applied per pixel.
        let pw = |p: f32| half_width * (1.0 - spread + spread * p);
        let knots = &mut scratch.knots;
        clean_path(stroke, pw, knots);
        if knots.is_empty() {
            knots.push(Knot {
                p: Vec2::ZERO,
                s: 0.0,
                w: pw(1.0),
            });
        }
        let len = knots.last().map_or(0.0, |k| k.s);
        let taper_span = if params.taper > 0.0 && len > 0.0 {
            params.taper * len
        } else {
            0.0
        };
        let keep = &mut scratch.keep;
        keep.clear();
        keep.resize(knots.len(), false);
        keep[0] = true;
        *keep.last_mut().expect("a knot") = true;
        simplify(knots, 0, knots.len() - 1, keep);
        let mut spine = knots
            .iter()
            .zip(keep.iter())
            .filter(|(_, &k)| k)
            .map(|(k, _)| *k);
        let half_feather = 0.5 * feather;
        let seg = |a: Knot, b: Knot| {
            let d = b.p - a.p;
            let l2 = d.length_squared();
            // Coverage is 0 once `e ≥ 1` in `chunk`, i.e. at a distance of
            // `w·taper + feather/2` or more, and the taper never widens. The allowance
            // covers f32 rounding in `chunk` and in the row cuts (relative to the
            // coordinates' size).
            let exact = a.w.max(b.w) + half_feather;
            let size = a.p.abs().max(b.p.abs()).max_element() + exact.abs();
            let r = exact + 1e-2 + 1e-5 * size;
            Seg {
                a: a.p,
                d,
                cover: r,
                inv_len2: if l2 > 1e-12 { 1.0 / l2 } else { 0.0 },
                w0: a.w,
                dw: b.w - a.w,
                s0: a.s,
                ds: b.s - a.s,
                reach_box: [
                    a.p.x.min(b.p.x) - r,
                    a.p.y.min(b.p.y) - r,
                    a.p.x.max(b.p.x) + r,
                    a.p.y.max(b.p.y) + r,
                ],
            }
        };
        let first = spine.next().expect("a knot");
        let mut segs: Vec<Seg> = Vec::with_capacity(keep.iter().filter(|&&k| k).count());
        let mut prev = first;
        for k in spine {
            segs.push(seg(prev, k));
            prev = k;
        }
        if segs.is_empty() {
            segs.push(seg(first, first));
        }
        let bb = segs.iter().fold(
            [
                f32::INFINITY,
                f32::INFINITY,
                f32::NEG_INFINITY,
                f32::NEG_INFINITY,
            ],
            |b, s| {
                let r = s.reach_box;
                [
                    b[0].min(r[0]),
                    b[1].min(r[1]),
                    b[2].max(r[2]),
                    b[3].max(r[3]),
                ]
            },
        );
        let lim = 1.0e9_f32;
        let f = |v: f32| v.clamp(-lim, lim) as i32;
        Ribbon {
            segs,
            bounds: (
                f(bb[0].floor()),
                f(bb[1].floor()),
                f(bb[2].ceil()) + 1,
                f(bb[3].ceil()) + 1,
            ),
            half_feather,
            inv_feather: 1.0 / feather,
            taper_terms: if taper_span > 0.0 {
                (len, 1.0 / taper_span, 0.0)
            } else {
                (len, 0.0, 1.0)
            },
            opacity,
            thickness: params.thickness,
            wetness: params.wetness,
        }
    }

    /// Number of spine segments.
    pub fn segment_count(&self) -> usize {
        self.segs.len()
    }

    /// The pixel columns `[x0, x1)` of row `y` that the stroke can reach, clipped to
    /// `[cx0, cx1)`; `None` if it reaches none. Coverage of the row outside those columns
    /// is exactly 0. One row of [`Ribbon::row_block`].
    pub fn row_columns(&self, y: i32, cx0: i32, cx1: i32) -> Option<(i32, i32)> {
        let (x0, x1) = self.row_block(y, cx0, cx1)[0];
        (x0 < x1).then_some((x0, x1))
    }

    /// The pixel columns `[x0, x1)` that the stroke can reach in each of the
    /// [`ROW_BLOCK`] rows `y, y+1, …`, clipped to `[cx0, cx1)`; `x0 ≥ x1` where a row
    /// reaches none. Coverage outside those columns is exactly 0.
    ///
    /// Each segment reaches a row where the row crosses its capsule: the points within
    /// its widest pressure half-width plus half the feather (plus a rounding allowance)
    /// of it, two end discs and the band between them, cut exactly. A pixel can only be
    /// painted within the capsule of the segment nearest to it, so the union over the
    /// segments is conservative. The rows of a block are lanes: the same few operations
    /// for all of them, without branches.
    #[inline(always)]
    pub fn row_block(&self, y: i32, cx0: i32, cx1: i32) -> [(i32, i32); ROW_BLOCK] {
        let mut yc = [0.0f32; ROW_BLOCK];
        for (j, v) in yc.iter_mut().enumerate() {
            *v = (y + j as i32) as f32 + 0.5;
        }
        let mut lo = [f32::INFINITY; ROW_BLOCK];
        let mut hi = [f32::NEG_INFINITY; ROW_BLOCK];
        for s in &self.segs {
            let r = s.cover;
            if !(r > 0.0) || yc[0] > s.reach_box[3] || yc[ROW_BLOCK - 1] < s.reach_box[1] {
                continue;
            }
            let (r2, l2) = (r * r, s.d.length_squared());
            let rl = r * l2.sqrt();
            let band = s.inv_len2 > 0.0;
            let bx = s.a.x + s.d.x;
            for j in 0..ROW_BLOCK {
                let ey = yc[j] - s.a.y;
                // The end discs.
                let eb = ey - s.d.y;
                let (ha2, hb2) = (r2 - ey * ey, r2 - eb * eb);
                let (ha, hb) = (ha2.max(0.0).sqrt(), hb2.max(0.0).sqrt());
                let (mut l, mut h) = (lo[j], hi[j]);
                if ha2 >= 0.0 {
                    l = l.min(s.a.x - ha);
                    h = h.max(s.a.x + ha);
                }
                if hb2 >= 0.0 {
                    l = l.min(bx - hb);
                    h = h.max(bx + hb);
                }
                // The band: with X = x − a.x, the foot lies inside the segment,
                // 0 ≤ X·d.x + ey·d.y ≤ |d|², and the distance to its line is within
                // reach, |d.x·ey − d.y·X| ≤ r·|d|.
                let (a0, a1) = interval(s.d.x, ey * s.d.y, 0.0, l2);
                let (b0, b1) = interval(-s.d.y, s.d.x * ey, -rl, rl);
                let (x0, x1) = (a0.max(b0), a1.min(b1));
                if band && x0 <= x1 {
                    l = l.min(s.a.x + x0);
                    h = h.max(s.a.x + x1);
                }
                (lo[j], hi[j]) = (l, h);
            }
        }
        // Pixel x has its centre at x + 0.5: columns ceil(lo − 0.5) ..= floor(hi − 0.5).
        let lim = 1.0e9_f32;
        let mut out = [(0, 0); ROW_BLOCK];
        for j in 0..ROW_BLOCK {
            let x0 = (lo[j] - 0.5).ceil().clamp(-lim, lim).max(cx0 as f32);
            let x1 = ((hi[j] - 0.5).floor().clamp(-lim, lim) + 1.0).min(cx1 as f32);
            out[j] = (x0 as i32, x1 as i32);
        }
        out
    }

    /// Coverage (opacity included) of the [`LANES`] pixels `x, x+1, …` of row `y`,
    /// measured against the segments that can reach the row (the nearest of them wins):
    /// [`Ribbon::chunk_with`] with the process's lanes.
    pub fn chunk(&self, x: i32, y: i32) -> [f32; LANES] {
        simd::dispatch(Chunk { ribbon: self, x, y })
    }

    /// [`Ribbon::chunk`] as lanes of `s`, [`HALVES`] vectors of eight pixels, for the
    /// raster's kernel (inline, so it is compiled for the kernel's instruction set).
    #[inline(always)]
    pub fn chunk_with<S: Simd>(&self, s: S, x: i32, y: i32) -> [S::F; HALVES] {
        let yc = y as f32 + 0.5;
        let zero = s.splat(0.0);
        let mut xs = [zero; HALVES];
        for (h, v) in xs.iter_mut().enumerate() {
            *v = (s.splat_i(x + 8 * h as i32) + s.iota()).to_f32() + s.splat(0.5);
        }
        let mut best = [s.splat(f32::INFINITY); HALVES];
        let mut wb = [zero; HALVES];
        let mut sb = [zero; HALVES];
        if let [g] = &self.segs[..] {
            for h in 0..HALVES {
                (best[h], wb[h], sb[h]) = g.foot(s, xs[h], yc);
            }
        } else {
            for g in &self.segs {
                if yc < g.reach_box[1] || yc > g.reach_box[3] {
                    continue;
                }
                for h in 0..HALVES {
                    let (d2, w, sl) = g.foot(s, xs[h], yc);
                    let nearer = d2.lt(best[h]);
                    best[h] = nearer.select(d2, best[h]);
                    wb[h] = nearer.select(w, wb[h]);
                    sb[h] = nearer.select(sl, sb[h]);
                }
            }
        }
        let mut cov = [zero; HALVES];
        for h in 0..HALVES {
            cov[h] = self.coverage(s, best[h], wb[h], sb[h]);
        }
        cov
    }

    /// Coverage of the lanes at squared distance `d2` from their nearest segment, whose
    /// pressure half-width and arc length at the foot points are `w` and `sl`: the
    /// stamp's taper, edge ramp and opacity.
    #[inline(always)]
    fn coverage<S: Simd>(&self, s: S, d2: S::F, w: S::F, sl: S::F) -> S::F {
        let (one, two, three) = (s.splat(1.0), s.splat(2.0), s.splat(3.0));
        let (len, inv_span, floor) = self.taper_terms;
        // The stamp's taper (`Taper::at`), branch-free: `floor` is 1 with no taper.
        // `min(1)` takes 1 for a NaN, as `f32::min` does, so `ta` and `tb` are never NaN
        // and their minimum is `f32::min`'s.
        let ta = (sl * s.splat(inv_span)).min(one);
        let tb = ((s.splat(len) - sl) * s.splat(inv_span)).min(one);
        let t = clamp01(s, ta.min(tb));
        let smooth = s.splat(0.75) * t * t * (three - two * t);
        let taper = (s.splat(0.25) + smooth).min(one).max(s.splat(floor));
        let w = w * taper;
        let e = (d2.sqrt() - w + s.splat(self.half_feather)) * s.splat(self.inv_feather);
        let e = clamp01(s, e);
        let c = one - e * e * (three - two * e);
        // `c > 1e-4 ? c·opacity : 0`.
        c.gt(s.splat(1e-4)) & (c * s.splat(self.opacity))
    }
}

impl Seg {
    /// The squared distance of the pixel centres `(xs, yc)` to this segment, with the
    /// pressure half-width and the arc length at their foot points.
    #[inline(always)]
    fn foot<S: Simd>(&self, s: S, xs: S::F, yc: f32) -> (S::F, S::F, S::F) {
        let dy = yc - self.a.y;
        let (gx, gy) = (s.splat(self.d.x), s.splat(self.d.y));
        let dx = xs - s.splat(self.a.x);
        let u = clamp01(
            s,
            (dx * gx + s.splat(dy * self.d.y)) * s.splat(self.inv_len2),
        );
        let px = dx - u * gx;
        let py = s.splat(dy) - u * gy;
        (
            px * px + py * py,
            s.splat(self.w0) + u * s.splat(self.dw),
            s.splat(self.s0) + u * s.splat(self.ds),
        )
    }
}

/// `v.clamp(0.0, 1.0)` per lane, which keeps a NaN: `1 < v ? 1 : (0 > v ? 0 : v)`.
#[inline(always)]
fn clamp01<S: Simd>(s: S, v: S::F) -> S::F {
    s.splat(1.0).min(s.splat(0.0).max(v))
}

/// The kernel of [`Ribbon::chunk`].
struct Chunk<'a> {
    ribbon: &'a Ribbon,
    x: i32,
    y: i32,
}

impl Kernel for Chunk<'_> {
    type Output = [f32; LANES];

    #[inline(always)]
    fn run<S: Simd>(self, s: S) -> [f32; LANES] {
        let mut out = [0.0; LANES];
        for (h, v) in self.ribbon.chunk_with(s, self.x, self.y).iter().enumerate() {
            v.store(&mut out[8 * h..]);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::strokes::StrokePoint;

    fn stroke(pts: &[(f32, f32)], width: f32) -> Stroke {
        Stroke {
            id: 1,
            width,
            color: [0.5; 3],
            opacity: 1.0,
            depth: 1.0,
            brush: 0,
            seed: 0,
            points: pts
                .iter()
                .map(|&(x, y)| StrokePoint {
                    pos: Vec2::new(x, y),
                    pressure: 1.0,
                    tilt: 0.0,
                })
                .collect(),
        }
    }

    #[test]
    fn a_straight_stroke_is_a_few_segments_and_covers_its_body() {
        let pts: Vec<(f32, f32)> = (0..8).map(|i| (10.0 + 3.0 * i as f32, 20.0)).collect();
        let r = Ribbon::new(&stroke(&pts, 10.0), &BrushParams::default());
        assert!(r.segment_count() == 1, "{}", r.segment_count());
        let (x0, x1) = r.row_columns(20, 0, 100).unwrap();
        assert!(x0 <= 5 && x1 >= 37, "{x0}..{x1}");
        let c = r.chunk(16, 20);
        assert!(c.iter().all(|&v| v > 0.5), "{c:?}");
        // Far rows and columns are exactly bare.
        assert!(r.row_columns(40, 0, 100).is_none());
        assert_eq!(r.chunk(60, 20), [0.0; LANES]);
    }

    #[test]
    fn degenerate_strokes_do_not_panic() {
        for pts in [vec![], vec![(5.0, 5.0)], vec![(5.0, 5.0), (5.0, 5.0)]] {
            let r = Ribbon::new(&stroke(&pts, 4.0), &BrushParams::default());
            let _ = r.row_columns(5, 0, 10);
            let c = r.chunk(0, 5);
            assert!(c.iter().all(|v| v.is_finite()));
        }
        let mut s = stroke(&[(f32::NAN, 1.0), (2.0, 3.0)], f32::INFINITY);
        s.opacity = f32::NAN;
        let r = Ribbon::new(&s, &BrushParams::default());
        assert_eq!(r.opacity, 0.0);
    }

    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(96))]
        /// The row cuts are conservative: with any stamp parameters in their ranges and
        /// any path (repeated points, axis-parallel and steep segments, coordinates far
        /// from the origin), every pixel outside a row's columns, from any block start,
        /// has coverage exactly 0.
        #[test]
        fn row_cuts_miss_no_painted_pixel(
            shares in proptest::collection::vec(0.0f32..=1.0, crate::brush::PARAMS.len()),
            pts in proptest::collection::vec((0u8..4, 0.0f32..40.0, 0.0f32..40.0, 0.0f32..=1.0), 1..8),
            width in 0.5f32..40.0, far in prop_oneof![Just(0.0f32), Just(3000.5f32)],
            start in 0i32..ROW_BLOCK as i32,
        ) {
            let params = crate::brush::params::params_at_shares(&shares);
            // Kind 0 repeats the last point, 1 keeps its x, 2 its y, 3 moves freely.
            let mut path: Vec<(f32, f32, f32)> = Vec::new();
            for &(kind, x, y, p) in &pts {
                let (lx, ly) = path.last().map_or((x, y), |q| (q.0, q.1));
                let (x, y) = match kind {
                    0 => (lx, ly),
                    1 => (lx, y),
                    2 => (x, ly),
                    _ => (x, y),
                };
                path.push((x + far, y + far, p));
            }
            let mut s = stroke(&[], width);
            s.points = path
                .iter()
                .map(|&(x, y, p)| StrokePoint { pos: Vec2::new(x, y), pressure: p, tilt: 0.0 })
                .collect();
            let r = Ribbon::new(&s, &params);
            let (bx0, by0, bx1, by1) = r.bounds;
            let (cx0, cx1) = (bx0 - 3, bx1 + 3);
            let mut yb = by0 - 3 - start;
            while yb < by1 + 3 {
                let spans = r.row_block(yb, cx0, cx1);
                for (j, &(x0, x1)) in spans.iter().enumerate() {
                    let y = yb + j as i32;
                    for xc in (cx0..cx1).step_by(LANES) {
                        let cov = r.chunk(xc, y);
                        for (l, &c) in cov.iter().enumerate() {
                            let x = xc + l as i32;
                            let inside = x >= x0 && x < x1;
                            prop_assert!(
                                inside || c == 0.0,
                                "pixel ({x}, {y}) has coverage {c} outside columns {x0}..{x1}"
                            );
                        }
                    }
                }
                yb += ROW_BLOCK as i32;
            }
        }
    }
}
