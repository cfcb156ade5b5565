//! The footprint engine's row passes: which pixels of a row a stroke's path can reach,
//! and, for each of them, where it lies in stroke space.
//!
//! The hot path of every brush is [`PathFrame::nearest_row`] (or the foot pass of
//! `super::foot`): for one pixel row it clips each segment's capsule to an x range
//! ([`PathFrame::row_spans`], eight segments at a time) and finds, for every pixel of
//! the row at once, the nearest segment among those whose range holds the pixel. Every pixel's answer is computed from its own centre `x + 0.5` (never
//! accumulated along the row), so it does not depend on where the row or a tile starts.
//! The passes are written once on [`crate::simd`] lanes; they must not look at a canvas.

use super::path::PathFrame;
use super::segments::OCTET;
use crate::simd::{F32x8, I32x8, Simd};

impl PathFrame {
    /// For the pixel row whose centres lie at `y = yc`, the x range `[lo, hi]` where the
    /// row crosses each segment's `reach`-capsule (the points within `reach` of the
    /// segment), as `(lo, hi, segment)` in segment order, leaving out segments whose
    /// capsule the row misses. A pixel whose centre x is in no range is farther than
    /// `reach` from the whole path. A capsule is convex, so its chord is one interval:
    /// the hull of the chords of its two end disks and of its body (the points whose foot
    /// lies on the segment and whose lateral distance is at most `reach`). The ranges are
    /// exact up to a small margin for rounding, so they may be a hair wide, never short.
    ///
    /// Eight segments are clipped at once, branch-free, on `s`'s lanes.
    #[inline(always)]
    pub fn row_spans<S: Simd>(&self, s: S, yc: f32, reach: f32, out: &mut Vec<RowSpan>) {
        out.clear();
        if !(reach >= 0.0) {
            return;
        }
        assert_eq!(
            self.octets.len(),
            self.segs.len().div_ceil(OCTET),
            "row_spans on a frame rebuilt without its packs"
        );
        let mut base = 0;
        for oc in &self.octets {
            let (lo, hi, keep) = oc.clip(s, yc, reach);
            let (lo, hi, keep) = (lo.to_array(), hi.to_array(), keep.movemask());
            // Lanes past the path's last segment are dropped here.
            for l in 0..(self.segs.len() - base).min(OCTET) {
                if keep & (1 << l) != 0 {
                    out.push(RowSpan::padded(lo[l], hi[l], reach, base + l));
                }
            }
            base += OCTET;
        }
    }

    /// A range `[lo, hi]` of y holding every point within `reach` of the path whose x
    /// lies in `[x0, x1]`, or `None` if there is none: the rows a tile spanning those
    /// columns can skip without asking [`PathFrame::row_spans`]. Conservative: the
    /// segments whose x extent comes within `reach` (plus a margin for rounding) of the
    /// columns, each taken whole, widened by `reach` and the margin.
    #[inline(always)]
    pub fn rows_near_columns(&self, x0: f32, x1: f32, reach: f32) -> Option<(f32, f32)> {
        if !(reach >= 0.0) {
            return None;
        }
        let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
        for g in &self.segs {
            let (ylo, yhi, near) = g.rows_near(x0, x1, reach);
            if near {
                lo = lo.min(ylo);
                hi = hi.max(yhi);
            }
        }
        (lo <= hi).then_some((lo, hi))
    }

    /// For pixels `x0..x1` of the row whose centres lie at `y = yc`, the nearest segment
    /// among those of `spans` (from [`PathFrame::row_spans`] for the same row) whose
    /// range holds the pixel centre, into `out`, with the pixel's stroke-space position
    /// on it (`s`, `t`, `beyond`, as [`PathFrame::locate`] defines them). Ties go to the
    /// lowest segment index, as in [`PathFrame::locate_among`]; pixels no span holds get
    /// [`RowNearest::NONE`]. Every lane is computed branch-free from its own centre, so
    /// the pass runs on `s`'s lanes and no value depends on where the row starts.
    #[inline(always)]
    pub fn nearest_row<S: Simd>(
        &self,
        s: S,
        yc: f32,
        spans: &[RowSpan],
        x0: i32,
        x1: i32,
        out: &mut RowNearest,
    ) {
        let n = (x1 - x0).max(0) as usize;
        // Every lane array is padded by a chunk, so a chunk that starts inside the row
        // always fits; lanes past the row are never read.
        let padded = n + ROW_CHUNK;
        out.x0 = x0;
        out.len = n;
        out.d2.clear();
        out.d2.resize(padded, f32::INFINITY);
        out.seg.clear();
        out.seg.resize(padded, RowNearest::NONE);
        // `s`, `t` and `beyond` are read only where `seg` names a segment, which writes
        // them first: they are grown, never cleared, so stale lanes cost nothing.
        for v in [&mut out.s, &mut out.t, &mut out.beyond] {
            if v.len() < padded {
                v.resize(padded, 0.0);
            }
        }
        out.yc = yc;
        let last_seg = self.segs.len() - 1;
        for sp in spans {
            // Pixels whose centre `x + 0.5` lies in `[lo, hi]`.
            // Clamped near the row first, which changes no result and keeps the
            // portable rounding in range.
            let (fx0, fx1) = (x0 as f32 - 1.0, x1 as f32 + 1.0);
            let a = (s.ceil((sp.lo - 0.5).max(fx0).min(fx1)).max(x0 as f32) as i32).max(x0);
            let b =
                ((s.floor((sp.hi - 0.5).max(fx0).min(fx1)) + 1.0).min(x1 as f32) as i32).min(x1);
            if a >= b {
                continue;
            }
            let seg = &self.segs[sp.seg];
            let lane = SegLane {
                dx: seg.dir.x,
                dy: seg.dir.y,
                len: seg.len,
                s0: seg.s0,
                al_c: (yc - seg.a.y) * seg.dir.y,
                pp_c: seg.dir.x * (yc - seg.a.y),
                ax: seg.a.x - 0.5,
                id: sp.seg as u32,
                first: sp.seg == 0,
                last: sp.seg == last_seg,
            };
            let (ia, ib) = ((a - x0) as usize, (b - x0) as usize);
            // Whole chunks from `ia`, masked to `[ia, ib)`: short spans (the usual case)
            // then run as one or two vector passes instead of a scalar tail.
            for c in (ia..ib).step_by(ROW_CHUNK) {
                lane.chunk(s, a + (c - ia) as i32, ib - c, c, out);
            }
        }
    }
}

/// Per-pixel nearest-segment results of one row; see [`PathFrame::nearest_row`].
#[derive(Clone, Debug, Default)]
pub struct RowNearest {
    /// Absolute x of the first pixel.
    pub x0: i32,
    /// Pixels in the row. The lane arrays are longer (padded by a chunk); entries past
    /// `len` mean nothing.
    pub len: usize,
    /// Squared distance to the nearest segment.
    pub d2: Vec<f32>,
    /// Nearest segment index, or [`RowNearest::NONE`].
    pub seg: Vec<u32>,
    /// Arc length of the foot point on the nearest segment (see [`super::PathPoint::s`]).
    pub s: Vec<f32>,
    /// Signed lateral offset (see [`super::PathPoint::t`]).
    pub t: Vec<f32>,
    /// Distance beyond the path's ends (see [`super::PathPoint::beyond`]).
    pub beyond: Vec<f32>,
    /// Centre y of the row.
    pub yc: f32,
}

impl RowNearest {
    /// Marks a pixel that no segment's range holds.
    pub const NONE: u32 = u32::MAX;
}

/// Pixels [`PathFrame::nearest_row`] and [`PathFrame::nearest_row_foot`] evaluate
/// together.
pub(super) const ROW_CHUNK: usize = 8;

/// One segment's constants on one row, for [`PathFrame::nearest_row`].
struct SegLane {
    dx: f32,
    dy: f32,
    len: f32,
    s0: f32,
    al_c: f32,
    pp_c: f32,
    ax: f32,
    id: u32,
    first: bool,
    last: bool,
}

impl SegLane {
    /// The [`ROW_CHUNK`] pixels from `out` index `c` (absolute x `xa`), of which the
    /// first `valid` belong to the span: each lane's stroke-space position on this
    /// segment, kept where it is nearer than what the lane holds. Branch-free, in
    /// registers: loads, blends and whole-vector stores on the row's arrays.
    #[inline(always)]
    fn chunk<S: Simd>(&self, s: S, xa: i32, valid: usize, c: usize, out: &mut RowNearest) {
        let x = (s.splat_i(xa) + s.iota()).to_f32();
        let rx = x - s.splat(self.ax);
        let along = rx * s.splat(self.dx) + s.splat(self.al_c);
        let perp = s.splat(self.pp_c) - s.splat(self.dy) * rx;
        let (zero, len) = (s.splat(0.0), s.splat(self.len));
        // `clamp_foot`: `along > 0 ? along : 0`, then `u < len ? u : len`.
        let u = along.max(zero).min(len);
        let e = along - u;
        let d2 = e * e + perp * perp;
        // Past the path's ends, `beyond` is the distance along it; in the outer wedge of
        // a bend, `t` is the signed radial distance from the joint (a round join) and
        // `beyond` is 0.
        let (below, above) = (along.lt(zero), along.gt(len));
        let before = s.mask(self.first) & below;
        let after = s.mask(self.last) & above;
        let wedge = (before | after).and_not(below | above);
        let r = d2.sqrt();
        let sign = s.splat(-0.0);
        let signed = perp.lt(zero).select(r ^ sign, r);
        let t = wedge.select(signed, perp);
        let beyond = before.select(along ^ sign, after & (along - len));
        let sv = s.splat(self.s0) + u;
        let in_span = s.splat_i(valid.min(ROW_CHUNK) as i32).gt(s.iota());
        let better = in_span & d2.lt(s.load(&out.d2[c..]));
        let keep = |dst: &mut [f32], v: S::F| {
            better.select(v, s.load(&dst[c..])).store(&mut dst[c..]);
        };
        keep(&mut out.d2, d2);
        keep(&mut out.s, sv);
        keep(&mut out.t, t);
        keep(&mut out.beyond, beyond);
        let seg = s.splat_i(self.id as i32).to_f32_bits();
        let old = s.load_u32(&out.seg[c..]).to_f32_bits();
        better
            .select(seg, old)
            .to_bits()
            .store_u32(&mut out.seg[c..]);
    }
}

/// A conservative x range of one segment's capsule on one pixel row; see
/// [`PathFrame::row_spans`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RowSpan {
    /// Smallest x that may lie within reach.
    pub lo: f32,
    /// Largest x that may lie within reach.
    pub hi: f32,
    /// Segment index.
    pub seg: usize,
}

impl RowSpan {
    /// The span of segment `seg` from its exact chord `[lo, hi]` at `reach`, widened by
    /// the rounding margin `1e-3 + 1e-6 · (max(|lo|, |hi|) + reach)`.
    #[inline(always)]
    pub(super) fn padded(lo: f32, hi: f32, reach: f32, seg: usize) -> RowSpan {
        // `lo` and `hi` of a kept chord are not NaN, so a plain comparison is the max.
        let (l, h) = (lo.abs(), hi.abs());
        let pad = 1e-3 + 1e-6 * (if h > l { h } else { l } + reach);
        RowSpan {
            lo: lo - pad,
            hi: hi + pad,
            seg,
        }
    }
}
/// `along` clamped to `[0, len]` by plain comparisons, which compile to one `max` and one
/// `min` instruction (and vectorise to `maxps`/`minps`); equal to
/// `along.max(0.0).min(len)` for every non-NaN `along`.
#[inline(always)]
pub fn clamp_foot(along: f32, len: f32) -> f32 {
    let u = if along > 0.0 { along } else { 0.0 };
    if u < len {
        u
    } else {
        len
    }
}
/// The pixel columns `[x0, x1)` of a row that the union of `spans` can reach, clipped to
/// the paint bounds `[bx0, bx1)`; `None` when nothing is left.
#[inline(always)]
pub fn span_columns<S: Simd>(s: S, spans: &[RowSpan], bx0: i32, bx1: i32) -> Option<(i32, i32)> {
    let lo = spans.iter().map(|s| s.lo).fold(f32::INFINITY, f32::min);
    let hi = spans.iter().map(|s| s.hi).fold(f32::NEG_INFINITY, f32::max);
    let (f0, f1) = (bx0 as f32 - 1.0, bx1 as f32 + 1.0);
    let x0 = (s.floor((lo - 0.5).max(f0).min(f1)).max(bx0 as f32) as i32).max(bx0);
    let x1 = (s.ceil((hi + 0.5).max(f0).min(f1)).min(bx1 as f32) as i32).min(bx1);
    (x0 < x1).then_some((x0, x1))
}
