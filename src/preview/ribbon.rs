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
//! The per-pixel work is a handful of multiplies per segment and one square root, on
//! fixed-size lane arrays that the compiler vectorises. Each pixel's value is a function
//! of its own centre, its row and the stroke alone (never of a tile or a chunk start),
//! so a raster painted with it is the same for any tiling. This module must not depend
//! on a canvas, and must stay conservative: beyond [`Ribbon::bounds`] and outside
//! [`Ribbon::row_columns`] its coverage is exactly 0.

use glam::Vec2;

use crate::brush::path::Taper;
use crate::brush::BrushParams;
use crate::strokes::Stroke;

/// Lanes of one coverage chunk: pixels evaluated together along a row.
pub const LANES: usize = 16;

/// Largest distance, pixels, between the simplified spine (and its half-width) and the
/// points it drops.
pub const TOLERANCE: f32 = 0.2;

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
    /// The box beyond which this segment's coverage is 0: `(x0, y0, x1, y1)`.
    reach_box: [f32; 4],
}

/// One stroke's footprint and film for the preview raster.
#[derive(Clone, Debug)]
pub struct Ribbon {
    segs: Vec<Seg>,
    /// Conservative absolute pixel bounds `(x0, y0, x1, y1)`, high end exclusive.
    pub bounds: (i32, i32, i32, i32),
    half_feather: f32,
    inv_feather: f32,
    taper: Taper,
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

fn finite_or(v: f32, d: f32) -> f32 {
    if v.is_finite() {
        v
    } else {
        d
    }
}

/// The stroke's points made finite and in range, zero-length steps dropped, each with its
/// arc length and pressure.
fn clean_path(stroke: &Stroke) -> Vec<(Vec2, f32, f32)> {
    let mut out: Vec<(Vec2, f32, f32)> = Vec::with_capacity(stroke.points.len());
    for p in stroke.points.iter().filter(|p| p.pos.is_finite()) {
        let pos = p.pos.clamp(Vec2::splat(-MAX_COORD), Vec2::splat(MAX_COORD));
        let pressure = finite_or(p.pressure, 0.0).clamp(0.0, 1.0);
        match out.last() {
            None => out.push((pos, 0.0, pressure)),
            Some(&(q, s, _)) => {
                let len = (pos - q).length();
                if len.is_finite() && len > 1e-4 {
                    out.push((pos, s + len, pressure));
                }
            }
        }
    }
    out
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
        let w = finite_or(stroke.width, 0.0);
        let width = (w * params.width_scale).clamp(0.0, 4096.0);
        let half_width = (width * 0.5).max(0.5);
        let feather = 1.0 + (1.0 - params.hardness) * half_width;
        let spread = params.pressure_spread;
        let opacity = (params.opacity * finite_or(stroke.opacity, 0.0)).clamp(0.0, 1.0);
        let mut path = clean_path(stroke);
        if path.is_empty() {
            path.push((Vec2::ZERO, 0.0, 1.0));
        }
        let len = path.last().map_or(0.0, |k| k.1);
        let taper = Taper::new(len, params.taper);
        // The pressure part of the half-width; the taper is applied per pixel.
        let pw = |p: f32| half_width * (1.0 - spread + spread * p);
        let knots: Vec<Knot> = path
            .iter()
            .map(|&(p, s, pr)| Knot { p, s, w: pw(pr) })
            .collect();
        let mut keep = vec![false; knots.len()];
        keep[0] = true;
        *keep.last_mut().expect("a knot") = true;
        simplify(&knots, 0, knots.len() - 1, &mut keep);
        let spine: Vec<Knot> = knots
            .iter()
            .zip(&keep)
            .filter(|(_, &k)| k)
            .map(|(k, _)| *k)
            .collect();
        let half_feather = 0.5 * feather;
        // Beyond `w + feather/2` the ramp is exactly 0; half a pixel more of margin.
        let margin = half_feather + 0.5;
        let seg = |a: Knot, b: Knot| {
            let d = b.p - a.p;
            let l2 = d.length_squared();
            let r = a.w.max(b.w) + margin;
            Seg {
                a: a.p,
                d,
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
        let segs: Vec<Seg> = if spine.len() == 1 {
            vec![seg(spine[0], spine[0])]
        } else {
            spine.windows(2).map(|p| seg(p[0], p[1])).collect()
        };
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
            taper,
            opacity,
            thickness: params.thickness,
            wetness: params.wetness,
        }
    }

    /// Number of spine segments.
    pub fn segment_count(&self) -> usize {
        self.segs.len()
    }

    /// The segments that can reach row `y` (appended to `out`, which is cleared first)
    /// and the pixel columns `[x0, x1)` they can reach, clipped to `[cx0, cx1)`; `None`
    /// if none can. Coverage of the row outside those columns is exactly 0.
    #[inline]
    pub fn row_columns(
        &self,
        y: i32,
        cx0: i32,
        cx1: i32,
        out: &mut Vec<Seg>,
    ) -> Option<(i32, i32)> {
        let yc = y as f32 + 0.5;
        out.clear();
        let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
        for s in &self.segs {
            let r = s.reach_box;
            if yc >= r[1] && yc <= r[3] {
                out.push(*s);
                lo = lo.min(r[0]);
                hi = hi.max(r[2]);
            }
        }
        if out.is_empty() {
            return None;
        }
        // Pixel x covers centres in [x + 0.5]: columns floor(lo − 0.5) ..= ceil(hi − 0.5).
        let x0 = ((lo - 0.5).floor().max(cx0 as f32)) as i32;
        let x1 = ((hi - 0.5).ceil() + 1.0).min(cx1 as f32) as i32;
        (x0 < x1).then_some((x0, x1))
    }

    /// Coverage (opacity included) of the [`LANES`] pixels `x, x+1, …` of row `y`,
    /// measured against `segs` (from [`Ribbon::row_columns`] for that row).
    #[inline(always)]
    pub fn chunk(&self, segs: &[Seg], x: i32, y: i32) -> [f32; LANES] {
        let yc = y as f32 + 0.5;
        let mut xs = [0.0f32; LANES];
        for (l, v) in xs.iter_mut().enumerate() {
            *v = (x + l as i32) as f32 + 0.5;
        }
        let mut best = [f32::INFINITY; LANES];
        let mut wb = [0.0f32; LANES];
        let mut sb = [0.0f32; LANES];
        for s in segs {
            let dy = yc - s.a.y;
            let (ddx, ddy, il2, w0, dw) = (s.d.x, s.d.y, s.inv_len2, s.w0, s.dw);
            let (s0, ds) = (s.s0, s.ds);
            let uy = dy * ddy;
            for l in 0..LANES {
                let dx = xs[l] - s.a.x;
                let u = ((dx * ddx + uy) * il2).clamp(0.0, 1.0);
                let px = dx - u * ddx;
                let py = dy - u * ddy;
                let d2 = px * px + py * py;
                let nearer = d2 < best[l];
                best[l] = if nearer { d2 } else { best[l] };
                wb[l] = if nearer { w0 + u * dw } else { wb[l] };
                sb[l] = if nearer { s0 + u * ds } else { sb[l] };
            }
        }
        let (hf, invf, op) = (self.half_feather, self.inv_feather, self.opacity);
        let mut cov = [0.0f32; LANES];
        let taper = self.taper;
        for l in 0..LANES {
            let w = wb[l] * taper.at(sb[l]);
            let e = ((best[l].sqrt() - w + hf) * invf).clamp(0.0, 1.0);
            let c = 1.0 - e * e * (3.0 - 2.0 * e);
            cov[l] = if c > 1e-4 { c * op } else { 0.0 };
        }
        cov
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
        let mut segs = Vec::new();
        let (x0, x1) = r.row_columns(20, 0, 100, &mut segs).unwrap();
        assert!(x0 <= 5 && x1 >= 37, "{x0}..{x1}");
        let c = r.chunk(&segs, 16, 20);
        assert!(c.iter().all(|&v| v > 0.5), "{c:?}");
        // Far rows and columns are exactly bare.
        assert!(r.row_columns(40, 0, 100, &mut segs).is_none());
        assert_eq!(r.chunk(&r.segs, 60, 20), [0.0; LANES]);
    }

    #[test]
    fn degenerate_strokes_do_not_panic() {
        for pts in [vec![], vec![(5.0, 5.0)], vec![(5.0, 5.0), (5.0, 5.0)]] {
            let r = Ribbon::new(&stroke(&pts, 4.0), &BrushParams::default());
            let mut segs = Vec::new();
            let _ = r.row_columns(5, 0, 10, &mut segs);
            let c = r.chunk(&segs, 0, 5);
            assert!(c.iter().all(|v| v.is_finite()));
        }
        let mut s = stroke(&[(f32::NAN, 1.0), (2.0, 3.0)], f32::INFINITY);
        s.opacity = f32::NAN;
        let r = Ribbon::new(&s, &BrushParams::default());
        assert_eq!(r.opacity, 0.0);
    }
}
