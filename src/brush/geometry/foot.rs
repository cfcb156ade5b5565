//! The footprint engine's foot pass, for brushes that need only a pixel's distance to
//! the path and, at its foot point on the nearest segment, the arc length and the
//! pressure (the stamp and the preview ribbon).
//!
//! A [`FootRow`] is one row's spans ready for the pass: per span, its segment's
//! constants on that row and the pixels it holds. [`PathFrame::foot_row`] makes it from
//! one row's spans (the row clipping of `super::rows`); [`PathFrame::foot_block`] makes
//! those of [`ROW_BLOCK`] rows at once, its lanes over the rows, for a path of few
//! segments (the preview's), where clipping eight segments' lanes on every row would
//! mostly clip padding. [`FootRow::nearest`] then gives the nearest segment for groups
//! of eight pixels, in registers, for a consumer that goes straight on to its coverage
//! ([`FootBlock::nearest`] the same from a block, for the pixels within the reach);
//! [`PathFrame::nearest_row_foot`] stores it for a whole row. Each pixel's answer is
//! computed from its own centre `x + 0.5`, so it does not depend on where the row, the
//! block or a chunk starts. Written once on [`crate::simd`] lanes; it must not look at a
//! canvas.

use super::path::PathFrame;
use super::rows::{RowSpan, ROW_CHUNK};
use super::segments::{clip_rows, Segment};
use crate::simd::{F32x8, I32x8, Simd};

/// Rows [`PathFrame::foot_block`] prepares together, one per vector lane.
pub const ROW_BLOCK: usize = 8;

/// One row's spans ready for the foot pass: see [`PathFrame::foot_row`].
#[derive(Clone, Debug, Default)]
pub struct FootRow {
    pub(super) lanes: Vec<FootLane>,
}

/// The spans of [`ROW_BLOCK`] consecutive rows, from [`PathFrame::foot_block`].
#[derive(Clone, Debug, Default)]
pub struct FootBlock {
    y0: i32,
    /// The segments that meet some row of the block, in segment order: the first `n`
    /// (the rest is room kept from earlier blocks, written in place).
    chords: Vec<BlockChord>,
    n: usize,
    /// Per row, the hull `[lo, hi)` of its spans' pixels (empty, `lo > hi`, if none).
    lo: [i32; ROW_BLOCK],
    hi: [i32; ROW_BLOCK],
}

/// One segment's spans on the rows of a block: lane `j` for row `y0 + j`, meaningful
/// where bit `j` of `keep` is set.
#[derive(Clone, Copy, Debug, Default)]
struct BlockChord {
    /// The segment's constants (its row terms and pixels are the lanes below).
    lane: FootLane,
    al_c: [f32; ROW_BLOCK],
    pp_c: [f32; ROW_BLOCK],
    /// The pixels `[a, b)` the span holds, before the cut to a row's columns.
    a: [i32; ROW_BLOCK],
    b: [i32; ROW_BLOCK],
    keep: u32,
}

#[cfg(test)]
impl FootBlock {
    /// Row `y0 + j`'s spans as [`PathFrame::foot_row`] would keep them for the columns
    /// `x0..x1`, for the tests.
    pub(super) fn row_lanes(&self, j: usize, x0: i32, x1: i32) -> Vec<FootLane> {
        let mut out = Vec::new();
        for c in self.chords() {
            let (a, b) = (c.a[j].max(x0), c.b[j].min(x1));
            if c.keep & (1 << j) != 0 && a < b {
                out.push(FootLane {
                    a,
                    b,
                    ..c.row_lane(j)
                });
            }
        }
        out
    }
}

impl BlockChord {
    /// Whether the span on row `y0 + j` of the block meets the pixels `xa..end`.
    #[inline(always)]
    fn meets(&self, j: usize, xa: i32, end: i32) -> bool {
        self.keep & (1 << j) != 0 && self.a[j] < end && self.b[j] > xa
    }

    /// The span on row `y0 + j` of the block.
    #[inline(always)]
    fn row_lane(&self, j: usize) -> FootLane {
        FootLane {
            al_c: self.al_c[j],
            pp_c: self.pp_c[j],
            a: self.a[j],
            b: self.b[j],
            ..self.lane
        }
    }
}

/// One span's segment constants on one row and the pixels `[a, b)` (absolute x) it
/// holds.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct FootLane {
    dx: f32,
    dy: f32,
    len: f32,
    s0: f32,
    p0: f32,
    dp: f32,
    inv_len: f32,
    al_c: f32,
    pp_c: f32,
    ax: f32,
    a: i32,
    b: i32,
}

impl PathFrame {
    /// Prepares the pixel row whose centres lie at `y = yc` for [`FootRow::nearest`],
    /// into `out`: each of `spans` (from [`PathFrame::row_spans`] for the same row), in
    /// order, with the pixels of `x0..x1` whose centre its range holds. Returns the
    /// pixels `[a, b)` from the first to the last that some span holds, or `None` if
    /// none does; every other pixel is farther than the spans' reach from the path.
    #[inline(always)]
    pub fn foot_row<S: Simd>(
        &self,
        s: S,
        yc: f32,
        spans: &[RowSpan],
        x0: i32,
        x1: i32,
        out: &mut FootRow,
    ) -> Option<(i32, i32)> {
        out.lanes.clear();
        let (mut lo, mut hi) = (x1, x0);
        for sp in spans {
            // Pixels whose centre `x + 0.5` lies in `[lo, hi]`; exact for the finite,
            // clamped coordinates of a path.
            let a = ((-s.floor(0.5 - sp.lo)).max(x0 as f32) as i32).max(x0);
            let b = ((s.floor(sp.hi - 0.5) + 1.0).min(x1 as f32) as i32).min(x1);
            if a >= b {
                continue;
            }
            (lo, hi) = (lo.min(a), hi.max(b));
            let seg = &self.segs[sp.seg];
            let ry = yc - seg.a.y;
            out.lanes.push(FootLane {
                al_c: ry * seg.dir.y,
                pp_c: seg.dir.x * ry,
                a,
                b,
                ..FootLane::of(seg)
            });
        }
        (lo < hi).then_some((lo, hi))
    }

    /// The spans of the [`ROW_BLOCK`] pixel rows `y0, y0 + 1, …` (centres at `y + 0.5`)
    /// within `reach` of the path, into `out`, for [`FootBlock::row`]: row `j`'s
    /// [`FootRow`] is, bit for bit, the one [`PathFrame::foot_row`] makes from
    /// [`PathFrame::row_spans`] of that row, for columns below 2²⁴. The lanes run over
    /// the rows, one segment at a time (the capsule chord of `row_spans`, its rounding
    /// pad and `foot_row`'s pixel range, lane for lane), and segments whose capsule
    /// misses every row of the block are skipped.
    #[inline(always)]
    pub fn foot_block<S: Simd>(&self, s: S, y0: i32, reach: f32, out: &mut FootBlock) {
        out.y0 = y0;
        out.n = 0;
        (out.lo, out.hi) = ([i32::MAX; ROW_BLOCK], [i32::MIN; ROW_BLOCK]);
        if !(reach >= 0.0) {
            return;
        }
        if out.chords.len() < self.segs.len() {
            out.chords.resize(self.segs.len(), BlockChord::default());
        }
        let yc = (s.splat_i(y0) + s.iota()).to_f32() + s.splat(0.5);
        let first = y0 as f32 + 0.5;
        let last = (y0 + ROW_BLOCK as i32 - 1) as f32 + 0.5;
        let (sign, half, one) = (s.splat(-0.0), s.splat(0.5), s.splat(1.0));
        // The rows' hulls, as whole numbers below 2³¹ in magnitude.
        let (mut hull_lo, mut hull_hi) = (s.splat(1.0e9), s.splat(-1.0e9));
        for g in &self.segs {
            // The capsule's own row test, for the block's first and last rows: where
            // this skips a segment, every lane would have missed it.
            if last < g.b.y.min(g.a.y) - reach || first > g.b.y.max(g.a.y) + reach {
                continue;
            }
            let (lo, hi, meets) = clip_rows(s, g, yc, reach);
            let keep = meets.movemask();
            if keep == 0 {
                continue;
            }
            // `RowSpan::padded`: `1e-3 + 1e-6 · (max(|lo|, |hi|) + reach)`.
            let (l, h) = (sign.and_not(lo), sign.and_not(hi));
            let pad = s.splat(1e-3) + s.splat(1e-6) * (h.gt(l).select(h, l) + s.splat(reach));
            let (lo, hi) = (lo - pad, hi + pad);
            // `foot_row`'s pixels: `-floor(0.5 - lo)` to `floor(hi - 0.5) + 1`.
            let a = floor(s, half - lo) ^ sign;
            let b = floor(s, hi - half) + one;
            let holds = meets & a.lt(b);
            hull_lo = holds.select(a.min(hull_lo), hull_lo);
            hull_hi = holds.select(b.max(hull_hi), hull_hi);
            let ry = yc - s.splat(g.a.y);
            // Written in place: a chord is too large to build and then copy in.
            let c = &mut out.chords[out.n];
            out.n += 1;
            c.lane = FootLane::of(g);
            (ry * s.splat(g.dir.y)).store(&mut c.al_c);
            (s.splat(g.dir.x) * ry).store(&mut c.pp_c);
            c.a = a.trunc().to_array();
            c.b = b.trunc().to_array();
            c.keep = keep;
        }
        (out.lo, out.hi) = (hull_lo.trunc().to_array(), hull_hi.trunc().to_array());
    }

    /// The foot pass over a whole row, stored: for pixels `x0..x1` of the row whose
    /// centres lie at `y = yc`, [`FootRow::nearest`] among `spans`, into `out`. Pixels
    /// no span holds get an infinite distance, and 0 arc length and pressure.
    #[inline(always)]
    pub fn nearest_row_foot<S: Simd>(
        &self,
        s: S,
        yc: f32,
        spans: &[RowSpan],
        x0: i32,
        x1: i32,
        out: &mut RowFoot,
    ) {
        let n = (x1 - x0).max(0) as usize;
        let whole = n.next_multiple_of(ROW_CHUNK);
        out.x0 = x0;
        out.len = n;
        let RowFoot {
            d2,
            s: arc,
            pressure,
            row,
            ..
        } = out;
        // Every lane up to `whole` is stored below.
        for v in [&mut *d2, &mut *arc, &mut *pressure] {
            v.resize(whole, 0.0);
        }
        self.foot_row(s, yc, spans, x0, x1, row);
        for c in (0..whole).step_by(ROW_CHUNK) {
            let [near] = row.nearest::<S, 1>(s, x0 + c as i32);
            near.d2.store(&mut d2[c..]);
            near.s.store(&mut arc[c..]);
            near.pressure.store(&mut pressure[c..]);
        }
    }
}

/// `v.floor()` per lane, for `|v| < 2³¹` (other lanes get a value of no use): the
/// truncation, less one where that rounded up.
#[inline(always)]
fn floor<S: Simd>(s: S, v: S::F) -> S::F {
    let t = v.trunc().to_f32();
    t - (v.lt(t) & s.splat(1.0))
}

impl FootBlock {
    /// The first row of the block last prepared.
    pub fn y0(&self) -> i32 {
        self.y0
    }

    /// The chords of the block last prepared.
    #[inline(always)]
    fn chords(&self) -> &[BlockChord] {
        &self.chords[..self.n]
    }

    /// The pixels `[a, b)` of `x0..x1` within the hull of the pixels that the spans of
    /// row `y0 + j` (`j < ROW_BLOCK`) hold, or `None` if that is empty: every other
    /// pixel of the row is farther than the reach from the path. It is the first to
    /// the last pixel that the spans hold within `x0..x1` when the columns hold every
    /// span of the row (as [`PathFrame::foot_row`] gives them), and may be wider
    /// otherwise: a span wholly outside the columns still widens the hull. The pixels it
    /// adds are beyond the reach, where a coverage cut at the reach gives exactly 0.
    #[inline(always)]
    pub fn row(&self, j: usize, x0: i32, x1: i32) -> Option<(i32, i32)> {
        let (lo, hi) = (self.lo[j].max(x0), self.hi[j].min(x1));
        (lo < hi).then_some((lo, hi))
    }

    /// For the `N` groups of eight pixels from `xa` of row `y0 + j` (`j < ROW_BLOCK`),
    /// straight from the block: the nearest of the row's segments whose span meets
    /// the pixels, and its foot, as [`FootRow::nearest`] gives them, without the test
    /// that a span holds each pixel. A pixel no span holds is farther than the reach
    /// from every segment, so this changes nothing for any pixel whose nearest segment
    /// lies within the reach (less the rounding of the distance, a few ulps of the
    /// stroke's own size): there the answer is bit for bit [`FootRow::nearest`]'s for
    /// the row's spans. Elsewhere it is a distance beyond the reach (or infinite) and
    /// that segment's foot. A consumer that cuts at the reach, as a coverage does,
    /// cannot tell the two apart, and saves the masks, a third of the pass.
    #[inline(always)]
    pub fn nearest<S: Simd, const N: usize>(&self, s: S, j: usize, xa: i32) -> [Near<S::F>; N] {
        let end = xa + (ROW_CHUNK * N) as i32;
        let mut near = [Near::none(s); N];
        if let [c] = self.chords() {
            // A path of one segment (most strokes of a preview): its foot as it is, with
            // no loop and no blend.
            if c.meets(j, xa, end) {
                near = c.row_lane(j).foot(s, xa);
            }
            return near;
        }
        let mut first = true;
        for c in self.chords() {
            if !c.meets(j, xa, end) {
                continue;
            }
            let foot = c.row_lane(j).foot::<S, N>(s, xa);
            if first {
                (near, first) = (foot, false);
                continue;
            }
            for (n, f) in near.iter_mut().zip(&foot) {
                *n = f.select_over(f.d2.lt(n.d2), n);
            }
        }
        near
    }
}

/// Eight pixels' nearest segment so far: the squared distance to it and, at its foot
/// point, the arc length and the pressure.
#[derive(Clone, Copy, Debug)]
pub struct Near<F> {
    /// Squared distance (infinite where no span holds the pixel).
    pub d2: F,
    /// Arc length of the foot point (0 where the distance is infinite).
    pub s: F,
    /// Pressure at the foot point (0 where the distance is infinite).
    pub pressure: F,
}

impl<F: F32x8> Near<F> {
    /// No segment yet: an infinite distance and 0s.
    #[inline(always)]
    fn none<S: Simd<F = F>>(s: S) -> Near<F> {
        Near {
            d2: s.splat(f32::INFINITY),
            s: s.splat(0.0),
            pressure: s.splat(0.0),
        }
    }

    /// These lanes where `mask` is set, `other`'s elsewhere.
    #[inline(always)]
    fn select_over(&self, mask: F, other: &Near<F>) -> Near<F> {
        Near {
            d2: mask.select(self.d2, other.d2),
            s: mask.select(self.s, other.s),
            pressure: mask.select(self.pressure, other.pressure),
        }
    }
}

impl FootRow {
    /// For the `N` groups of eight pixels `xa, xa + 1, …` of the row: the squared
    /// distance to the nearest segment among the spans that hold the pixel and, at that
    /// segment's foot point, the arc length (as in [`super::RowNearest::s`]) and the
    /// pressure interpolated along the segment; an infinite distance and 0s where no
    /// span holds it. Ties go to the first span, as in [`PathFrame::locate_among`].
    /// Branch-free per span, in registers: the nearest is kept in them, not loaded,
    /// blended and stored back per span, which compiles to a masked store that some
    /// processors run far slower than a plain one.
    #[inline(always)]
    pub fn nearest<S: Simd, const N: usize>(&self, s: S, xa: i32) -> [Near<S::F>; N] {
        let mut near = [Near::none(s); N];
        let end = xa + (ROW_CHUNK * N) as i32;
        for lane in &self.lanes {
            if lane.a < end && lane.b > xa {
                lane.keep_nearer(s, xa, &mut near);
            }
        }
        near
    }
}

impl FootLane {
    /// Segment `g`'s constants, its row terms and pixels zero.
    #[inline(always)]
    fn of(g: &Segment) -> FootLane {
        FootLane {
            dx: g.dir.x,
            dy: g.dir.y,
            len: g.len,
            s0: g.s0,
            p0: g.p0,
            dp: g.p1 - g.p0,
            inv_len: g.inv_len,
            al_c: 0.0,
            pp_c: 0.0,
            ax: g.a.x - 0.5,
            a: 0,
            b: 0,
        }
    }

    /// This segment's foot for the `N` groups of eight pixels from `xa`: each pixel's
    /// squared distance to it, and the arc length and pressure at its foot point.
    #[inline(always)]
    fn foot<S: Simd, const N: usize>(&self, s: S, xa: i32) -> [Near<S::F>; N] {
        let mut out = [Near::none(s); N];
        for (g, o) in out.iter_mut().enumerate() {
            let x = s.splat_i(xa + (ROW_CHUNK * g) as i32) + s.iota();
            let rx = x.to_f32() - s.splat(self.ax);
            let along = rx * s.splat(self.dx) + s.splat(self.al_c);
            let perp = s.splat(self.pp_c) - s.splat(self.dy) * rx;
            // `clamp_foot`: `along > 0 ? along : 0`, then `u < len ? u : len`.
            let u = along.max(s.splat(0.0)).min(s.splat(self.len));
            let e = along - u;
            *o = Near {
                d2: e * e + perp * perp,
                s: s.splat(self.s0) + u,
                pressure: s.splat(self.p0) + s.splat(self.dp) * (u * s.splat(self.inv_len)),
            };
        }
        out
    }

    /// The `N` groups of eight pixels from `xa`: where the span holds a pixel and this
    /// segment is nearer than `near`'s, the pixel's squared distance, and its foot
    /// point's arc length and pressure, replace `near`'s. Branch-free, in registers.
    #[inline(always)]
    fn keep_nearer<S: Simd, const N: usize>(&self, s: S, xa: i32, near: &mut [Near<S::F>; N]) {
        let foot = self.foot::<S, N>(s, xa);
        for (g, (n, f)) in near.iter_mut().zip(&foot).enumerate() {
            let x = s.splat_i(xa + (ROW_CHUNK * g) as i32) + s.iota();
            let held = s.splat_i(self.b).gt(x) & x.gt(s.splat_i(self.a - 1));
            *n = f.select_over(held & f.d2.lt(n.d2), n);
        }
    }
}

/// Per-pixel results of one row from [`PathFrame::nearest_row_foot`].
#[derive(Clone, Debug, Default)]
pub struct RowFoot {
    /// Absolute x of the first pixel.
    pub x0: i32,
    /// Pixels in the row. The lane arrays are padded past it to whole chunks of eight;
    /// there the distance is infinite.
    pub len: usize,
    /// Squared distance to the nearest segment (infinite where no span holds the pixel).
    pub d2: Vec<f32>,
    /// Arc length of the foot point on the nearest segment (0 where the distance is
    /// infinite).
    pub s: Vec<f32>,
    /// Interpolated pressure at the foot point (0 where the distance is infinite).
    pub pressure: Vec<f32>,
    /// Scratch: the row's spans, prepared.
    row: FootRow,
}
