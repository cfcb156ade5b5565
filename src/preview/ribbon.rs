//! The preview raster's footprint: the stamp's footprint on a simplified path.
//!
//! The production stamp ([`crate::brush::stamp::StampShape`]) measures every pixel
//! against the stroke's full path (about eight points on the bench strokes). The preview
//! needs the same strokes in the same places, not the same last tenth of a pixel, so a
//! [`Ribbon`] keeps one thing of its own, the simplification, and takes everything else
//! from the footprint engine ([`crate::brush::geometry`]) and the stamp's rules:
//!
//! - The path is simplified (Douglas–Peucker on position *and* pressure half-width) so
//!   that no dropped point lies more than [`TOLERANCE`] pixels off the kept polyline or
//!   off its linearly interpolated half-width. A straight stroke of even pressure is one
//!   segment.
//! - The kept points are a [`PathFrame`]: the engine's row clipping
//!   ([`PathFrame::foot_block`], eight rows at a time) cuts each row to the segments'
//!   capsules, and its nearest-segment pass ([`FootBlock::nearest`]) gives each pixel its
//!   distance to the simplified path, and the arc length and pressure at its foot point.
//! - Coverage is then the stamp's own per-pixel rule on those numbers: the pressure
//!   half-width, narrowed at the ends by the engine's [`Taper`] (on the simplified path's
//!   arc length), the edge ramp of the feather, the reach cut and the opacity. A path the
//!   simplification keeps whole is covered exactly as the stamp covers it (tested).
//!
//! The per-pixel coverage runs in the [`crate::simd`] lanes of the raster's kernel
//! ([`Ribbon::chunk_with`]: a chunk of [`LANES`] pixels is [`HALVES`] eight-lane
//! vectors), the nearest segment kept in registers on the way. Each pixel's coverage is
//! a function of its own centre, its row and the stroke alone (never of a tile, a block
//! of rows, a row's start or a chunk start), so a raster painted with it is the same for
//! any tiling. This module must not depend on a canvas, must not grow its own copy of
//! the engine's geometry or taper, and must stay conservative: beyond
//! [`Ribbon::bounds`] and outside the row cuts, its coverage is exactly 0 (a pixel there
//! is beyond the reach of every segment), whichever chunk it falls in.

use glam::Vec2;

use crate::brush::geometry::{
    finite_or, point_bounds, sanitized_point, FootBlock, PathFrame, Taper,
};

pub use crate::brush::geometry::ROW_BLOCK;
use crate::brush::BrushParams;
use crate::simd::{self, F32x8, Kernel, Simd};
use crate::strokes::{Stroke, StrokePoint};

/// Lanes of one coverage chunk: pixels evaluated together along a row.
pub const LANES: usize = 16;

/// Vectors of eight lanes in one coverage chunk.
pub const HALVES: usize = LANES / 8;

/// Largest distance, pixels, between the simplified spine (and its half-width) and the
/// points it drops.
pub const TOLERANCE: f32 = 0.35;

/// One stroke's footprint and film for the preview raster.
#[derive(Clone, Debug)]
pub struct Ribbon {
    /// The simplified path.
    frame: PathFrame,
    /// Distance from the path beyond which coverage is exactly 0, pixels, and its square.
    reach: f32,
    reach2: f32,
    /// Half the brush width at full pressure, pixels (at least 0.5).
    half_width: f32,
    /// How much pressure narrows the stroke, `[0, 1]`.
    spread: f32,
    half_feather: f32,
    inv_feather: f32,
    taper: Taper,
    /// Conservative absolute pixel bounds `(x0, y0, x1, y1)`, high end exclusive.
    pub bounds: (i32, i32, i32, i32),
    /// Peak coverage, `[0, 1]`.
    pub opacity: f32,
    /// Paint volume per unit coverage, height units.
    pub thickness: f32,
    /// Wetness of the laid film, `[0, 1]`.
    pub wetness: f32,
    /// Share of the brush's own colour in the film, `[0, 1]` (the brush's `tint`).
    pub tint: f32,
}

/// A path point before simplification, with its pressure half-width (before the taper).
#[derive(Clone, Copy, Debug)]
struct Knot {
    pt: StrokePoint,
    w: f32,
}

/// Reusable scratch space for [`Ribbon::new_in`].
#[derive(Default)]
pub struct RibbonScratch {
    knots: Vec<Knot>,
    keep: Vec<bool>,
    points: Vec<StrokePoint>,
}

/// The footprint of a block of rows and of one row of it: the capsule cuts of
/// [`Ribbon::clip_rows`], the row [`Ribbon::row_with`] measures and [`Ribbon::chunk_with`]
/// reads. Reused from row to row.
#[derive(Clone, Debug, Default)]
pub struct RibbonRow {
    block: FootBlock,
    /// The block's row that [`Ribbon::row_with`] measured last.
    j: usize,
}

/// The stroke's points made finite and in range as every brush makes them
/// ([`sanitized_point`]), as knots with their pressure half-width (`pw` of the
/// pressure), into `out`.
fn clean_path(stroke: &Stroke, pw: impl Fn(f32) -> f32, out: &mut Vec<Knot>) {
    out.clear();
    out.reserve(stroke.points.len());
    for p in &stroke.points {
        if let Some(pt) = sanitized_point(p) {
            let pt = StrokePoint { tilt: 0.0, ..pt };
            out.push(Knot {
                pt,
                w: pw(pt.pressure),
            });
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
    let d = b.pt.pos - a.pt.pos;
    let l2 = d.length_squared();
    let (mut worst, mut at) = (0.0f32, lo);
    for (i, q) in k.iter().enumerate().take(hi).skip(lo + 1) {
        let u = if l2 > 0.0 {
            ((q.pt.pos - a.pt.pos).dot(d) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let off = q.pt.pos - (a.pt.pos + d * u);
        let err = off.length() + (q.w - (a.w + (b.w - a.w) * u)).abs();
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
        let mut r = Ribbon {
            frame: PathFrame::new(&[]),
            reach: 0.0,
            reach2: 0.0,
            half_width: 0.0,
            spread: 0.0,
            half_feather: 0.0,
            inv_feather: 0.0,
            taper: Taper::new(0.0, 0.0),
            bounds: (0, 0, 0, 0),
            opacity: 0.0,
            thickness: 0.0,
            tint: 1.0,
            wetness: 0.0,
        };
        r.renew_in(stroke, params, scratch);
        r
    }

    /// Makes this the footprint of `stroke` under `params`, as [`Ribbon::new`] would,
    /// keeping the memory it holds ([`PathFrame::rebuild`]): a raster that keeps its
    /// ribbons from frame to frame allocates none once they are large enough.
    pub fn renew_in(&mut self, stroke: &Stroke, params: &BrushParams, scratch: &mut RibbonScratch) {
        // The stamp's width, feather, spread and opacity (`StampShape::new`).
        let w = finite_or(stroke.width, 0.0);
        let width = (w * params.width_scale).clamp(0.0, 4096.0);
        let half_width = (width * 0.5).max(0.5);
        let feather = 1.0 + (1.0 - params.hardness) * half_width;
        let spread = params.pressure_spread;
        // The pressure half-width, the taper aside: what the simplification keeps.
        let pw = |p: f32| half_width * (1.0 - spread + spread * p);
        let knots = &mut scratch.knots;
        clean_path(stroke, pw, knots);
        if knots.is_empty() {
            // As the engine takes a path without points: one at the origin, full pressure.
            let pt = StrokePoint {
                pos: Vec2::ZERO,
                pressure: 1.0,
                tilt: 0.0,
            };
            knots.push(Knot { pt, w: pw(1.0) });
        }
        let keep = &mut scratch.keep;
        keep.clear();
        keep.resize(knots.len(), false);
        keep[0] = true;
        *keep.last_mut().expect("a knot") = true;
        simplify(knots, 0, knots.len() - 1, keep);
        let points = &mut scratch.points;
        points.clear();
        for (k, &kept) in knots.iter().zip(keep.iter()) {
            if kept {
                points.push(k.pt);
            }
        }
        // Coverage is exactly 0 beyond the widest half-width plus half the feather; the
        // pressure is linear along each segment, so its largest value is at a point.
        let p_max = points.iter().map(|p| p.pressure).fold(0.0f32, f32::max);
        let w_max = half_width * (1.0 - spread + spread * p_max).max(1.0 - spread);
        let reach = w_max + 0.5 * feather + 0.01;
        self.frame.rebuild_segments(points);
        self.taper = Taper::new(self.frame.length, params.taper);
        self.bounds = point_bounds(points, reach);
        (self.reach, self.reach2) = (reach, reach * reach);
        (self.half_width, self.spread) = (half_width, spread);
        (self.half_feather, self.inv_feather) = (0.5 * feather, 1.0 / feather);
        self.opacity = (params.opacity * finite_or(stroke.opacity, 0.0)).clamp(0.0, 1.0);
        (self.thickness, self.wetness) = (params.thickness, params.wetness);
        self.tint = params.tint.clamp(0.0, 1.0);
    }

    /// Number of segments of the simplified path.
    pub fn segment_count(&self) -> usize {
        self.frame.segment_count()
    }

    /// The rows `[y0, y1)` narrowed to those where the stroke can reach the columns
    /// `[x0, x1)`, or `None` if there are none: a tile that holds only a corner of the
    /// stroke's bounds skips the other rows without clipping them. Conservative (the
    /// engine's [`PathFrame::rows_near_columns`]); columns that hold the stroke's whole
    /// bounds keep every row.
    #[inline(always)]
    pub fn rows_near<S: Simd>(
        &self,
        s: S,
        (x0, x1): (i32, i32),
        (y0, y1): (i32, i32),
    ) -> Option<(i32, i32)> {
        let (y0, y1) = if x0 <= self.bounds.0 && self.bounds.2 <= x1 {
            (y0, y1)
        } else {
            let (ry0, ry1) =
                self.frame
                    .rows_near_columns(x0 as f32 + 0.5, x1 as f32 - 0.5, self.reach)?;
            // Rows whose centre `y + 0.5` lies in `[ry0, ry1]`, widened by a row.
            (
                y0.max(s.floor(ry0.max(-1.0e9) - 0.5) as i32),
                y1.min(s.ceil(ry1.min(1.0e9) - 0.5) as i32 + 1),
            )
        };
        (y0 < y1).then_some((y0, y1))
    }

    /// Cuts the [`ROW_BLOCK`] rows `y0, y0 + 1, …` to the segments' capsules, into
    /// `row`, for [`Ribbon::row_with`] (the engine's [`PathFrame::foot_block`]).
    #[inline(always)]
    pub fn clip_rows<S: Simd>(&self, s: S, y0: i32, row: &mut RibbonRow) {
        self.frame.foot_block(s, y0, self.reach, &mut row.block);
    }

    /// Measures row `y` of the block last cut into `row` ([`Ribbon::clip_rows`]),
    /// columns `[x0, x1)`: the columns `[rx0, rx1)` within them and within the hull of
    /// the row's cuts ([`FootBlock::row`]), or `None` if there are none. Coverage of the
    /// other columns is exactly 0; [`Ribbon::chunk_with`] gives it for these.
    #[inline(always)]
    pub fn row_with(&self, y: i32, x0: i32, x1: i32, row: &mut RibbonRow) -> Option<(i32, i32)> {
        let j = y.wrapping_sub(row.block.y0()) as u32 as usize;
        assert!(j < ROW_BLOCK, "row {y} is not in the block cut last");
        row.j = j;
        row.block.row(j, x0, x1)
    }

    /// Coverage (opacity included) of the [`LANES`] pixels `x, x + 1, …` of the row last
    /// measured into `row` ([`Ribbon::row_with`]), any of them (0 outside the row's
    /// cuts). As [`HALVES`] vectors of `s`'s lanes, for the raster's kernel (inline, so
    /// it is compiled for the kernel's instruction set): the engine's foot pass
    /// ([`FootBlock::nearest`]) and the coverage rule, in registers. The foot pass does
    /// not mask pixels that no cut holds; they are beyond the reach, where this rule
    /// gives exactly 0 whatever segment is nearest.
    #[inline(always)]
    pub fn chunk_with<S: Simd>(&self, s: S, row: &RibbonRow, x: i32) -> [S::F; HALVES] {
        let near = row.block.nearest::<S, HALVES>(s, row.j, x);
        let mut cov = [s.splat(0.0); HALVES];
        for (c, n) in cov.iter_mut().zip(&near) {
            *c = self.coverage(s, n.d2, n.s, n.pressure);
        }
        cov
    }

    /// The coverage of lanes at squared distance `d2` from the path, whose foot points
    /// have arc length `sl` and pressure `p`: `StampShape::row_coverage`'s rule, term
    /// for term, so equal inputs give the stamp's bits.
    #[inline(always)]
    fn coverage<S: Simd>(&self, s: S, d2: S::F, sl: S::F, p: S::F) -> S::F {
        let (one, two, three) = (s.splat(1.0), s.splat(2.0), s.splat(3.0));
        let pressure = clamp01(s, p);
        let press = s.splat(1.0 - self.spread) + s.splat(self.spread) * pressure;
        let w = s.splat(self.half_width) * press * self.taper.at_lanes(s, sl);
        let e = (d2.sqrt() - w + s.splat(self.half_feather)) * s.splat(self.inv_feather);
        let e = clamp01(s, e);
        let c = one - e * e * (three - two * e);
        // `d2 ≤ reach² && c > 1e-4 ? c·opacity : 0`.
        let keep = d2.le(s.splat(self.reach2)) & c.gt(s.splat(1e-4));
        keep & (c * s.splat(self.opacity))
    }

    /// Coverage (opacity included) of row `y`, columns `[x0, x1)`: the first column the
    /// stroke can reach and one value per pixel from there to the last, with the
    /// process's lanes; `None` if it reaches none of them. [`Ribbon::row_with`] and
    /// [`Ribbon::chunk_with`] as one call, for tests and tools.
    pub fn row_coverage(&self, y: i32, x0: i32, x1: i32) -> Option<(i32, Vec<f32>)> {
        simd::dispatch(RowCoverage {
            ribbon: self,
            y,
            x0,
            x1,
        })
    }
}

/// `v.clamp(0.0, 1.0)` per lane, which keeps a NaN: `1 < v ? 1 : (0 > v ? 0 : v)`.
#[inline(always)]
fn clamp01<S: Simd>(s: S, v: S::F) -> S::F {
    s.splat(1.0).min(s.splat(0.0).max(v))
}

/// The kernel of [`Ribbon::row_coverage`].
struct RowCoverage<'a> {
    ribbon: &'a Ribbon,
    y: i32,
    x0: i32,
    x1: i32,
}

impl Kernel for RowCoverage<'_> {
    type Output = Option<(i32, Vec<f32>)>;

    #[inline(always)]
    fn run<S: Simd>(self, s: S) -> Self::Output {
        let mut row = RibbonRow::default();
        self.ribbon.clip_rows(s, self.y, &mut row);
        let (rx0, rx1) = self.ribbon.row_with(self.y, self.x0, self.x1, &mut row)?;
        let n = (rx1 - rx0) as usize;
        let mut out = vec![0.0; n + LANES];
        for k in (0..n).step_by(LANES) {
            let x = rx0 + k as i32;
            for (h, v) in self.ribbon.chunk_with(s, &row, x).iter().enumerate() {
                v.store(&mut out[k + 8 * h..]);
            }
        }
        out.truncate(n);
        Some((rx0, out))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brush::geometry::{FootRow, RowSpan};
    use crate::brush::stamp::{StampRow, StampShape};
    use crate::simd::Portable;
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

    /// Coverage of row `y`, columns `[x0, x1)`, measured against every segment over the
    /// whole row (no capsule cut), with the portable lanes.
    fn uncut_row(r: &Ribbon, y: i32, x0: i32, x1: i32) -> Vec<f32> {
        let (lo, hi) = (x0 as f32 - 8.0, x1 as f32 + 8.0);
        let spans: Vec<RowSpan> = (0..r.segment_count())
            .map(|seg| RowSpan { lo, hi, seg })
            .collect();
        let mut foot = FootRow::default();
        let yc = y as f32 + 0.5;
        r.frame.foot_row(Portable, yc, &spans, x0, x1, &mut foot);
        let n = (x1 - x0) as usize;
        let mut out = vec![0.0; n + 8];
        for k in (0..n).step_by(8) {
            let [n] = foot.nearest::<_, 1>(Portable, x0 + k as i32);
            r.coverage(Portable, n.d2, n.s, n.pressure)
                .store(&mut out[k..]);
        }
        out.truncate(n);
        out
    }

    /// Coverage of row `y` through the raster's steps, with the portable lanes: the
    /// block of rows cut from `y0` (`y0 ≤ y < y0 + ROW_BLOCK`), the row's columns within
    /// `[x0, x1)`, and whole chunks from the first of them; the first column and every
    /// lane of the chunks.
    fn chunked_row(r: &Ribbon, y0: i32, y: i32, x0: i32, x1: i32) -> Option<(i32, Vec<f32>)> {
        let mut row = RibbonRow::default();
        r.clip_rows(Portable, y0, &mut row);
        let (rx0, rx1) = r.row_with(y, x0, x1, &mut row)?;
        let mut out = Vec::new();
        for x in (rx0..rx1).step_by(LANES) {
            for v in r.chunk_with(Portable, &row, x) {
                out.extend(v.to_array());
            }
        }
        Some((rx0, out))
    }

    #[test]
    fn a_straight_stroke_is_one_segment_and_covers_its_body() {
        let pts: Vec<(f32, f32)> = (0..8).map(|i| (10.0 + 3.0 * i as f32, 20.0)).collect();
        let r = Ribbon::new(&stroke(&pts, 10.0), &BrushParams::default());
        assert!(r.segment_count() == 1, "{}", r.segment_count());
        let (x0, c) = r.row_coverage(20, 0, 100).unwrap();
        assert!(x0 <= 5 && x0 + c.len() as i32 >= 37, "{x0}+{}", c.len());
        assert!(
            c[(16 - x0) as usize..(32 - x0) as usize]
                .iter()
                .all(|&v| v > 0.5),
            "{c:?}"
        );
        // Far rows and columns are exactly bare.
        assert!(r.row_coverage(40, 0, 100).is_none());
        assert!(r.row_coverage(20, 60, 100).is_none());
    }

    #[test]
    fn degenerate_strokes_do_not_panic() {
        for pts in [vec![], vec![(5.0, 5.0)], vec![(5.0, 5.0), (5.0, 5.0)]] {
            let r = Ribbon::new(&stroke(&pts, 4.0), &BrushParams::default());
            let (_, c) = r.row_coverage(5, 0, 10).unwrap_or_default();
            assert!(c.iter().all(|v| v.is_finite()));
        }
        let mut s = stroke(&[(f32::NAN, 1.0), (2.0, 3.0)], f32::INFINITY);
        s.opacity = f32::NAN;
        let r = Ribbon::new(&s, &BrushParams::default());
        assert_eq!(r.opacity, 0.0);
    }

    /// A path the simplification keeps whole is the stamp's own footprint: the same
    /// columns and the same coverage bits, row by row.
    #[test]
    fn an_unsimplified_path_is_covered_as_the_stamp_covers_it() {
        let mut s = stroke(&[], 9.0);
        s.points = (0..7)
            .map(|i| StrokePoint {
                pos: Vec2::new(
                    20.0 + 9.0 * i as f32,
                    30.0 + if i % 2 == 0 { 0.0 } else { 7.0 },
                ),
                pressure: 0.3 + 0.1 * i as f32,
                tilt: 0.0,
            })
            .collect();
        let params = BrushParams {
            taper: 0.3,
            pressure_spread: 0.6,
            hardness: 0.4,
            ..BrushParams::default()
        };
        let r = Ribbon::new(&s, &params);
        assert_eq!(r.segment_count(), 6, "the test path must be kept whole");
        let stamp = StampShape::new(&s, &params);
        assert_eq!(r.bounds, stamp.bounds);
        let mut row = StampRow::default();
        let (bx0, by0, bx1, by1) = r.bounds;
        let w = (bx1 - bx0) as usize;
        // A row's coverage over the bounds, 0 outside the columns returned, as bits.
        let full = |got: Option<(i32, &[f32])>| {
            let mut out = vec![0u32; w];
            if let Some((x0, c)) = got {
                for (i, v) in c.iter().enumerate() {
                    out[(x0 - bx0) as usize + i] = v.to_bits();
                }
            }
            out
        };
        let mut painted = 0;
        for y in by0..by1 {
            let want = full(stamp.row_coverage(Portable, y, bx0, bx1, &mut row));
            let ribbon = r.row_coverage(y, bx0, bx1);
            let got = full(ribbon.as_ref().map(|(x0, c)| (*x0, &c[..])));
            assert_eq!(got, want, "row {y}");
            painted += got.iter().filter(|&&b| b != 0).count();
        }
        assert!(painted > 300, "{painted} pixels painted");
    }

    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(96))]
        /// The row cuts are conservative: with any stamp parameters in their ranges and
        /// any path (repeated points, axis-parallel and steep segments, coordinates far
        /// from the origin), each row's coverage through its capsule cuts is, bit for
        /// bit, the coverage measured against every segment over the whole row (with the
        /// portable lanes), and 0 outside the cut columns and the bounds: with the
        /// process's lanes, and with the portable ones in the raster's own steps from
        /// any block start, every lane of the row's chunks (past its last column too).
        #[test]
        fn row_cuts_miss_no_painted_pixel(
            shares in proptest::collection::vec(0.0f32..=1.0, crate::brush::PARAMS.len()),
            pts in proptest::collection::vec((0u8..4, 0.0f32..40.0, 0.0f32..40.0, 0.0f32..=1.0), 1..8),
            width in 0.5f32..40.0,
            far in prop_oneof![Just(0.0f32), Just(3000.5f32), Just(900_000.25f32)],
            shift in 0i32..LANES as i32, block in 0i32..ROW_BLOCK as i32,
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
                path.push((x, y, p));
            }
            let mut s = stroke(&[], width);
            s.points = path
                .iter()
                .map(|&(x, y, p)| StrokePoint { pos: Vec2::new(x + far, y + far), pressure: p, tilt: 0.0 })
                .collect();
            let r = Ribbon::new(&s, &params);
            let (bx0, by0, bx1, by1) = r.bounds;
            let (cx0, cx1) = (bx0 - 3 - shift, bx1 + 3);
            let n = (cx1 + LANES as i32 - cx0) as usize;
            // A row's values laid over `cx0..cx1 + LANES`, 0 elsewhere.
            let place = |got: Option<(i32, Vec<f32>)>| {
                let mut out = vec![0.0f32; n];
                if let Some((x0, v)) = got {
                    let k = (x0 - cx0) as usize;
                    let m = v.len().min(n - k);
                    out[k..k + m].copy_from_slice(&v[..m]);
                }
                out
            };
            for y in by0 - 3..by1 + 3 {
                // Past the columns too, for the lanes of a row's last chunk.
                let uncut = uncut_row(&r, y, cx0, cx1 + LANES as i32);
                let cut = place(r.row_coverage(y, cx0, cx1));
                let chunks = place(chunked_row(&r, y - block, y, cx0, cx1));
                let bits = |v: &[f32]| v.iter().map(|c| c.to_bits()).collect::<Vec<_>>();
                let w = (cx1 - cx0) as usize;
                prop_assert_eq!(bits(&cut[..w]), bits(&uncut[..w]), "row {}, cut", y);
                prop_assert_eq!(bits(&chunks), bits(&uncut), "row {}, by chunks", y);
                let inside = y >= by0 && y < by1;
                for (i, &u) in uncut.iter().enumerate() {
                    let x = cx0 + i as i32;
                    prop_assert!(
                        u == 0.0 || (inside && x >= bx0 && x < bx1),
                        "pixel ({x}, {y}) has coverage {u} outside the bounds {:?}", r.bounds
                    );
                }
            }
        }
    }
}
