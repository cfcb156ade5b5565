//! A path's segments, and eight of them at a time as the row clipping takes them: the
//! records [`super::PathFrame`] is built from, and the branch-free capsule chord of a
//! pixel row on [`crate::simd`] lanes (eight segments on one row, or one segment on
//! eight rows). Geometry only.

use glam::Vec2;

use crate::simd::{F32x8, Simd};

/// One path segment, with precomputed direction and arc length.
#[derive(Clone, Copy, Debug)]
pub(super) struct Segment {
    pub(super) a: Vec2,
    pub(super) dir: Vec2,
    pub(super) len: f32,
    pub(super) s0: f32,
    pub(super) p0: f32,
    pub(super) p1: f32,
    pub(super) tilt0: f32,
    pub(super) tilt1: f32,
    /// `1 / len`, or 0 for a zero-length segment.
    pub(super) inv_len: f32,
    /// The end point `a + dir · len`.
    pub(super) b: Vec2,
    /// `1 / dir.x` and `1 / dir.y`, or 0 where that component is (nearly) 0.
    pub(super) inv_dir: Vec2,
}

/// `1 / v` per component, 0 where `|v| < 1e-12` (so callers test the component, not this).
pub(super) fn inv_or_zero(v: Vec2) -> Vec2 {
    let f = |c: f32| if c.abs() < 1e-12 { 0.0 } else { 1.0 / c };
    Vec2::new(f(v.x), f(v.y))
}

/// Segments [`super::PathFrame::row_spans`] clips together, one per vector lane.
pub(super) const OCTET: usize = 8;

/// The row-clipping constants of up to [`OCTET`] segments, one field per array. Lanes
/// past the path's end hold a segment at `y = 10³⁰`, whose values are computed and never
/// used.
#[derive(Clone, Debug)]
pub(super) struct Octet {
    ax: [f32; OCTET],
    ay: [f32; OCTET],
    bx: [f32; OCTET],
    by: [f32; OCTET],
    dx: [f32; OCTET],
    dy: [f32; OCTET],
    inv_dx: [f32; OCTET],
    inv_dy: [f32; OCTET],
    len: [f32; OCTET],
}

impl Octet {
    pub(super) fn new(segs: &[Segment]) -> Octet {
        // A plain loop over the segments (not a closure per field): this runs once per
        // eight segments of every stroke a brush prepares.
        let mut o = Octet {
            ax: [0.0; OCTET],
            ay: [1.0e30; OCTET],
            bx: [0.0; OCTET],
            by: [1.0e30; OCTET],
            dx: [1.0; OCTET],
            dy: [0.0; OCTET],
            inv_dx: [1.0; OCTET],
            inv_dy: [0.0; OCTET],
            len: [0.0; OCTET],
        };
        for (l, g) in segs.iter().take(OCTET).enumerate() {
            (o.ax[l], o.ay[l], o.bx[l], o.by[l]) = (g.a.x, g.a.y, g.b.x, g.b.y);
            (o.dx[l], o.dy[l], o.inv_dx[l], o.inv_dy[l]) =
                (g.dir.x, g.dir.y, g.inv_dir.x, g.inv_dir.y);
            o.len[l] = g.len;
        }
        o
    }

    /// The eight lanes' [`capsule_chord`]s at row `yc`: `(lo, hi, meets)`, `meets` as a
    /// mask.
    #[inline(always)]
    pub(super) fn clip<S: Simd>(&self, s: S, yc: f32, reach: f32) -> (S::F, S::F, S::F) {
        capsule_chord(
            s,
            [s.load(&self.ax), s.load(&self.ay)],
            [s.load(&self.bx), s.load(&self.by)],
            [s.load(&self.dx), s.load(&self.dy)],
            [s.load(&self.inv_dx), s.load(&self.inv_dy)],
            s.load(&self.len),
            s.splat(yc),
            reach,
        )
    }
}

impl Segment {
    /// This segment's part of [`super::PathFrame::rows_near_columns`]: its y range
    /// `(lo, hi, near)` widened by `reach` and the margin, and whether its x extent
    /// comes that near the columns `[x0, x1]`.
    #[inline(always)]
    pub(super) fn rows_near(&self, x0: f32, x1: f32, reach: f32) -> (f32, f32, bool) {
        let (ax, bx) = (self.a.x.min(self.b.x), self.a.x.max(self.b.x));
        let (ay, by) = (self.a.y.min(self.b.y), self.a.y.max(self.b.y));
        // Row spans are exact up to a pad of `1e-3 + 1e-6 · |coordinate|`; this margin is
        // ten times that, at least.
        let m = 1.0e-2 + 1.0e-5 * (ax.abs().max(bx.abs()).max(ay.abs()).max(by.abs()) + reach);
        let r = reach + m;
        (ay - r, by + r, bx + r >= x0 && ax - r <= x1)
    }
}

/// The [`capsule_chord`]s of segment `g` at eight rows, lane `l` at the row `y = yc[l]`:
/// `(lo, hi, meets)`, `meets` as a mask. Lane for lane the same arithmetic as
/// [`Octet::clip`] of a lane holding `g`, so the same bits.
#[inline(always)]
pub(super) fn clip_rows<S: Simd>(s: S, g: &Segment, yc: S::F, reach: f32) -> (S::F, S::F, S::F) {
    capsule_chord(
        s,
        [s.splat(g.a.x), s.splat(g.a.y)],
        [s.splat(g.b.x), s.splat(g.b.y)],
        [s.splat(g.dir.x), s.splat(g.dir.y)],
        [s.splat(g.inv_dir.x), s.splat(g.inv_dir.y)],
        s.splat(g.len),
        yc,
        reach,
    )
}

/// The chord of the row `y = yc` through the `reach`-capsule of the segment from `a` to
/// `b` (direction `dir`, its per-component inverse `inv_dir` as [`Segment`] keeps it,
/// length `len`), for eight segments or rows at once (each lane its own segment and
/// row), branch-free: `(lo, hi, meets)`, before the rounding pad. A capsule is convex,
/// so its chord is one interval: the hull of the chords of its two end disks and of its body (the points whose foot lies on the
/// segment and whose lateral distance is at most `reach`).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn capsule_chord<S: Simd>(
    s: S,
    a: [S::F; 2],
    b: [S::F; 2],
    dir: [S::F; 2],
    inv_dir: [S::F; 2],
    len: S::F,
    ycv: S::F,
    reach: f32,
) -> (S::F, S::F, S::F) {
    // Every value below is finite or infinite, never NaN, for a real segment: the path's
    // points are finite, `reach` is not NaN, and no `∞ - ∞` or `0 · ∞` arises (an
    // axis-parallel direction takes the flat side of `clip`). `min(a, b)` is written
    // `b.min(a)`, that is `b < a ? b : a`, and `max` likewise.
    let (zero, reachv) = (s.splat(0.0), s.splat(reach));
    let out_rows = ycv.lt(b[1].min(a[1]) - reachv) | ycv.gt(b[1].max(a[1]) + reachv);
    let r2 = s.splat(reach * reach);
    let (mut lo, mut hi) = (s.splat(f32::INFINITY), s.splat(f32::NEG_INFINITY));
    for end in [a, b] {
        let dy = ycv - end[1];
        let q = r2 - dy * dy;
        // `q` is `+0` or more where the row meets the disk.
        let w = zero.max(q).sqrt();
        let meets = q.ge(zero);
        lo = meets.select((end[0] - w).min(lo), lo);
        hi = meets.select((end[0] + w).max(hi), hi);
    }
    // The body, in X = x - a.x: 0 <= X·dx + ry·dy <= len and |dx·ry - dy·X| <= reach.
    let (dx, dy) = (dir[0], dir[1]);
    let ry = ycv - a[1];
    let mut b = Body {
        x0: s.splat(f32::NEG_INFINITY),
        x1: s.splat(f32::INFINITY),
        empty: s.mask(false),
    };
    let sign = s.splat(-0.0);
    b.clip(s, dx, inv_dir[0], ry * dy, zero, len);
    b.clip(
        s,
        dy ^ sign,
        inv_dir[1] ^ sign,
        dx * ry,
        reachv ^ sign,
        reachv,
    );
    let Body { x0, x1, empty } = b;
    let inf = s.splat(f32::INFINITY);
    let finite = sign.and_not(x0).lt(inf) & sign.and_not(x1).lt(inf);
    let body = empty.and_not(x0.le(x1) & finite);
    lo = body.select((a[0] + x0).min(lo), lo);
    hi = body.select((a[0] + x1).max(hi), hi);
    let meets = out_rows.and_not(lo.le(hi));
    (lo, hi, meets)
}

/// The interval `[x0, x1]` of a capsule body's chord as [`capsule_chord`] narrows it,
/// and whether it is already empty (lanes).
struct Body<F> {
    x0: F,
    x1: F,
    empty: F,
}

impl<F: F32x8> Body<F> {
    /// Narrows the interval to the `X` with `lo_v <= k·X + c <= hi_v` (`inv_k` is
    /// `1 / k`, or 0 where `k` is flat).
    #[inline(always)]
    fn clip<S: Simd<F = F>>(&mut self, s: S, k: F, inv_k: F, c: F, lo_v: F, hi_v: F) {
        let flat = s.splat(-0.0).and_not(k).lt(s.splat(1e-12));
        let (p, q) = ((lo_v - c) * inv_k, (hi_v - c) * inv_k);
        self.empty = self.empty | (flat & (c.lt(lo_v) | c.gt(hi_v)));
        self.x0 = flat.select(self.x0, q.min(p).max(self.x0));
        self.x1 = flat.select(self.x1, q.max(p).min(self.x1));
    }
}
