//! Stroke-local coordinates.
//!
//! Brush models describe their footprint in stroke space: `s`, the arc length along the
//! path from its start, and `t`, the signed distance to the left (negative) or right
//! (positive) of the path. [`PathFrame`] maps a pixel centre to `(s, t)` by the nearest
//! point on the polyline. It is computed from the stroke's geometry alone, so every pixel
//! is evaluated independently of its neighbours and of any tile boundary.
//!
//! The hot path is [`PathFrame::nearest_row`]: for one pixel row it clips each segment's
//! capsule to an x range ([`PathFrame::row_spans_by`]) and finds, for every pixel of the
//! row at once, the nearest segment among those whose range holds the pixel. Every
//! pixel's answer is computed from its own centre `x + 0.5` (never accumulated along the
//! row), so it does not depend on where the row or a tile starts.

use glam::Vec2;

use crate::strokes::Stroke;

/// One path segment, with precomputed direction and arc length.
#[derive(Clone, Copy, Debug)]
struct Segment {
    a: Vec2,
    dir: Vec2,
    len: f32,
    s0: f32,
    p0: f32,
    p1: f32,
    tilt0: f32,
    tilt1: f32,
    /// `1 / len`, or 0 for a zero-length segment.
    inv_len: f32,
}

/// A stroke path prepared for `(s, t)` queries.
#[derive(Clone, Debug)]
pub struct PathFrame {
    segs: Vec<Segment>,
    /// Total arc length in pixels.
    pub length: f32,
}

/// The stroke-space position of a pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathPoint {
    /// Arc length from the stroke's start, in pixels, clamped to `[0, length]`.
    pub s: f32,
    /// Signed lateral offset in pixels (positive to the right of the direction of travel,
    /// in canvas coordinates with y down).
    pub t: f32,
    /// Distance to the path beyond its ends (0 along the body of the stroke). In the
    /// outer wedge of a bend, `t` is the signed radial distance from the joint and
    /// `beyond` is 0, so `sqrt(t² + beyond²)` is always the distance to the path.
    pub beyond: f32,
    /// Interpolated pressure at `s`.
    pub pressure: f32,
    /// Interpolated tilt at `s`.
    pub tilt: f32,
    /// Unit direction of travel at `s`.
    pub dir: Vec2,
}

impl PathFrame {
    /// Builds the frame. Zero-length segments are dropped; a stroke whose points all
    /// coincide becomes a single point with direction +x.
    pub fn new(stroke: &Stroke) -> PathFrame {
        let mut segs = Vec::with_capacity(stroke.points.len());
        let mut s = 0.0;
        for w in stroke.points.windows(2) {
            let d = w[1].pos - w[0].pos;
            let len = d.length();
            if len.is_nan() || len <= 1e-4 || !len.is_finite() {
                continue;
            }
            segs.push(Segment {
                a: w[0].pos,
                dir: d / len,
                len,
                s0: s,
                p0: w[0].pressure,
                p1: w[1].pressure,
                tilt0: w[0].tilt,
                tilt1: w[1].tilt,
                inv_len: 1.0 / len,
            });
            s += len;
        }
        if segs.is_empty() {
            let p = stroke.points.first();
            segs.push(Segment {
                a: p.map_or(Vec2::ZERO, |p| p.pos),
                dir: Vec2::X,
                len: 0.0,
                s0: 0.0,
                p0: p.map_or(1.0, |p| p.pressure),
                p1: p.map_or(1.0, |p| p.pressure),
                tilt0: p.map_or(0.0, |p| p.tilt),
                tilt1: p.map_or(0.0, |p| p.tilt),
                inv_len: 0.0,
            });
        }
        PathFrame { segs, length: s }
    }

    /// Stroke-space position of point `q` (a pixel centre), from the nearest segment.
    pub fn locate(&self, q: Vec2) -> PathPoint {
        self.locate_among(q, 0..self.segs.len())
            .expect("a path frame has at least one segment")
    }

    /// Number of segments (at least one).
    pub fn segment_count(&self) -> usize {
        self.segs.len()
    }

    /// Like [`PathFrame::locate`] but searching only the segments `candidates` (in
    /// increasing index order); `None` if there are none. When the candidates include
    /// every segment within some distance of `q` and the nearest point of the whole path
    /// lies within that distance, the answer equals [`PathFrame::locate`]'s exactly
    /// (ties go to the lowest index in both).
    #[inline]
    pub fn locate_among(
        &self,
        q: Vec2,
        candidates: impl IntoIterator<Item = usize>,
    ) -> Option<PathPoint> {
        let mut best = (f32::INFINITY, usize::MAX, 0.0f32);
        for i in candidates {
            let seg = &self.segs[i];
            let u = (q - seg.a).dot(seg.dir).clamp(0.0, seg.len);
            let d2 = (seg.a + seg.dir * u).distance_squared(q);
            if d2 < best.0 || best.1 == usize::MAX {
                best = (d2, i, u);
            }
        }
        let (_, i, u) = best;
        let seg = self.segs.get(i)?;
        let rel = q - seg.a;
        let along = rel.dot(seg.dir);
        let mut t = seg.dir.perp_dot(rel);
        let last = i + 1 == self.segs.len();
        let beyond = if (i == 0 && along < 0.0) || (last && along > seg.len) {
            if along < 0.0 {
                -along
            } else {
                along - seg.len
            }
        } else {
            if along < 0.0 || along > seg.len {
                // The outer wedge of a bend: the path turns about the joint, so the
                // lateral offset is the radial distance from it (a round join).
                let r = (seg.a + seg.dir * u).distance(q);
                t = if t < 0.0 { -r } else { r };
            }
            0.0
        };
        let f = if seg.len > 0.0 { u / seg.len } else { 0.0 };
        Some(PathPoint {
            s: seg.s0 + u,
            t,
            beyond,
            pressure: seg.p0 + (seg.p1 - seg.p0) * f,
            tilt: seg.tilt0 + (seg.tilt1 - seg.tilt0) * f,
            dir: seg.dir,
        })
    }

    /// For the pixel row whose centres lie at `y = yc`, the x ranges `[lo, hi]` outside
    /// which no point of each segment's `reach`-capsule lies, as `(lo, hi, segment)` in
    /// segment order. A pixel whose centre x is in no range is farther than `reach` from
    /// the whole path. The ranges are conservative (they may be a little wide).
    #[inline]
    pub fn row_spans(&self, yc: f32, reach: f32, out: &mut Vec<RowSpan>) {
        self.row_spans_by(yc, |_| reach, out)
    }

    /// [`PathFrame::row_spans`] with a reach per segment: `reach(i)` for segment `i`.
    #[inline]
    pub fn row_spans_by(&self, yc: f32, reach: impl Fn(usize) -> f32, out: &mut Vec<RowSpan>) {
        out.clear();
        for (i, seg) in self.segs.iter().enumerate() {
            let reach = reach(i);
            let (ylo, yhi) = (yc - reach, yc + reach);
            let (mut u0, mut u1) = (0.0f32, seg.len);
            if seg.dir.y.abs() < 1e-6 {
                if seg.a.y < ylo || seg.a.y > yhi {
                    continue;
                }
            } else {
                let ua = (ylo - seg.a.y) / seg.dir.y;
                let ub = (yhi - seg.a.y) / seg.dir.y;
                u0 = u0.max(ua.min(ub));
                u1 = u1.min(ua.max(ub));
                if u0 > u1 {
                    continue;
                }
            }
            let xa = seg.a.x + seg.dir.x * u0;
            let xb = seg.a.x + seg.dir.x * u1;
            out.push(RowSpan {
                lo: xa.min(xb) - reach,
                hi: xa.max(xb) + reach,
                seg: i,
            });
        }
    }

    /// Arc-length range `(s0, s1)` of segment `i`.
    pub fn segment_range(&self, i: usize) -> (f32, f32) {
        let g = &self.segs[i];
        (g.s0, g.s0 + g.len)
    }

    /// Direction of travel at arc length `s` (of the segment holding it).
    pub fn dir_at(&self, s: f32) -> Vec2 {
        let i = self.segs.partition_point(|g| g.s0 + g.len < s);
        self.segs[i.min(self.segs.len() - 1)].dir
    }

    /// Interpolated `(pressure, tilt)` at arc length `s`.
    pub fn pressure_tilt_at(&self, s: f32) -> (f32, f32) {
        let i = self.segs.partition_point(|g| g.s0 + g.len < s);
        let seg = &self.segs[i.min(self.segs.len() - 1)];
        let f = if seg.len > 0.0 {
            ((s - seg.s0) / seg.len).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (
            seg.p0 + (seg.p1 - seg.p0) * f,
            seg.tilt0 + (seg.tilt1 - seg.tilt0) * f,
        )
    }
}

impl PathFrame {
    /// For pixels `x0..x1` of the row whose centres lie at `y = yc`, the nearest segment
    /// among those of `spans` (from [`PathFrame::row_spans_by`] for the same row) whose
    /// range holds the pixel centre, into `out`. Ties go to the lowest segment index, as
    /// in [`PathFrame::locate_among`]; pixels no span holds get [`RowNearest::NONE`].
    pub fn nearest_row(&self, yc: f32, spans: &[RowSpan], x0: i32, x1: i32, out: &mut RowNearest) {
        let n = (x1 - x0).max(0) as usize;
        out.x0 = x0;
        out.d2.clear();
        out.d2.resize(n, f32::INFINITY);
        out.seg.clear();
        out.seg.resize(n, RowNearest::NONE);
        out.yc = yc;
        for sp in spans {
            // Pixels whose centre `x + 0.5` lies in `[lo, hi]`.
            let a = ((sp.lo - 0.5).ceil().max(x0 as f32) as i32).max(x0);
            let b = (((sp.hi - 0.5).floor() + 1.0).min(x1 as f32) as i32).min(x1);
            if a >= b {
                continue;
            }
            let seg = &self.segs[sp.seg];
            let (dx, dy, len) = (seg.dir.x, seg.dir.y, seg.len);
            let ry = yc - seg.a.y;
            let (al_c, pp_c) = (ry * dy, dx * ry);
            let ax = seg.a.x - 0.5;
            let (ia, ib) = ((a - x0) as usize, (b - x0) as usize);
            let id = sp.seg as u32;
            // Branch-free so that it vectorises.
            let cells = out.d2[ia..ib].iter_mut().zip(out.seg[ia..ib].iter_mut());
            for (xi, (d2o, so)) in (a..).zip(cells) {
                let rx = xi as f32 - ax;
                let along = rx * dx + al_c;
                let perp = pp_c - dy * rx;
                let e = along - along.max(0.0).min(len);
                let d2 = e * e + perp * perp;
                let better = d2 < *d2o;
                *so = if better { id } else { *so };
                *d2o = if better { d2 } else { *d2o };
            }
        }
    }

    /// [`PathFrame::nearest_row`] for brushes that need only the distance, the arc length
    /// and the pressure (the stamp): per pixel, the squared distance to the nearest
    /// segment and, at that segment's foot point, [`RowPoint::s`] and the pressure
    /// [`PathFrame::pressure_on`] gives for [`RowPoint::frac`] (the same expressions, so
    /// the same values). Doing it in the segment pass saves a per-pixel segment lookup.
    /// Pixels no span holds get an infinite distance.
    #[inline(always)]
    pub fn nearest_row_foot(
        &self,
        yc: f32,
        spans: &[RowSpan],
        x0: i32,
        x1: i32,
        out: &mut RowFoot,
    ) {
        let n = (x1 - x0).max(0) as usize;
        out.x0 = x0;
        out.d2.clear();
        out.d2.resize(n, f32::INFINITY);
        out.s.clear();
        out.s.resize(n, 0.0);
        out.pressure.clear();
        out.pressure.resize(n, 0.0);
        for sp in spans {
            // `ceil`/`floor` without a libm call (SSE2 has no rounding instruction); exact
            // for the finite, clamped coordinates of a path.
            let a = ((-fast_floor(0.5 - sp.lo)).max(x0 as f32) as i32).max(x0);
            let b = ((fast_floor(sp.hi - 0.5) + 1.0).min(x1 as f32) as i32).min(x1);
            if a >= b {
                continue;
            }
            let seg = &self.segs[sp.seg];
            let (dx, dy, len) = (seg.dir.x, seg.dir.y, seg.len);
            let ry = yc - seg.a.y;
            let (al_c, pp_c) = (ry * dy, dx * ry);
            let ax = seg.a.x - 0.5;
            let (s0, p0, dp, inv_len) = (seg.s0, seg.p0, seg.p1 - seg.p0, seg.inv_len);
            let (ia, ib) = ((a - x0) as usize, (b - x0) as usize);
            // Lane `xi` of the segment: its squared distance, and the foot point's arc
            // length and pressure.
            let lane = |xi: i32| {
                let rx = xi as f32 - ax;
                let along = rx * dx + al_c;
                let perp = pp_c - dy * rx;
                let u = along.max(0.0).min(len);
                let e = along - u;
                (e * e + perp * perp, s0 + u, p0 + dp * (u * inv_len))
            };
            let (d2s, ss, ps) = (
                &mut out.d2[ia..ib],
                &mut out.s[ia..ib],
                &mut out.pressure[ia..ib],
            );
            // Fixed-size chunks on local arrays, so that the selects become blends and
            // the chunk vectorises; every lane computes what the scalar tail does.
            const L: usize = 8;
            let full = d2s.len() / L * L;
            for c in (0..full).step_by(L) {
                let mut d: [f32; L] = d2s[c..c + L].try_into().expect("chunk");
                let mut sv: [f32; L] = ss[c..c + L].try_into().expect("chunk");
                let mut pv: [f32; L] = ps[c..c + L].try_into().expect("chunk");
                for l in 0..L {
                    let (d2, s, p) = lane(a + (c + l) as i32);
                    let better = d2 < d[l];
                    sv[l] = if better { s } else { sv[l] };
                    pv[l] = if better { p } else { pv[l] };
                    d[l] = if better { d2 } else { d[l] };
                }
                d2s[c..c + L].copy_from_slice(&d);
                ss[c..c + L].copy_from_slice(&sv);
                ps[c..c + L].copy_from_slice(&pv);
            }
            for j in full..d2s.len() {
                let (d2, s, p) = lane(a + j as i32);
                if d2 < d2s[j] {
                    (d2s[j], ss[j], ps[j]) = (d2, s, p);
                }
            }
        }
    }

    /// The stroke-space position of row pixel `k` of `row` (which must have a segment).
    #[inline]
    pub fn row_point(&self, row: &RowNearest, k: usize) -> RowPoint {
        let i = row.seg[k] as usize;
        let seg = &self.segs[i];
        // Exactly the expressions of `nearest_row`.
        let ry = row.yc - seg.a.y;
        let rx = (row.x0 + k as i32) as f32 - (seg.a.x - 0.5);
        let along = rx * seg.dir.x + ry * seg.dir.y;
        let mut t = seg.dir.x * ry - seg.dir.y * rx;
        let u = along.max(0.0).min(seg.len);
        let last = i + 1 == self.segs.len();
        let beyond = if i == 0 && along < 0.0 {
            -along
        } else if last && along > seg.len {
            along - seg.len
        } else {
            if along < 0.0 || along > seg.len {
                // The outer wedge of a bend: a round join about the joint.
                let r = row.d2[k].sqrt();
                t = if t < 0.0 { -r } else { r };
            }
            0.0
        };
        RowPoint {
            s: seg.s0 + u,
            t,
            beyond,
            seg: i,
            frac: u * seg.inv_len,
        }
    }

    /// Interpolated pressure of segment `seg` at fraction `frac` of its length.
    #[inline]
    pub fn pressure_on(&self, seg: usize, frac: f32) -> f32 {
        let g = &self.segs[seg];
        g.p0 + (g.p1 - g.p0) * frac
    }
}

/// Per-pixel nearest-segment results of one row; see [`PathFrame::nearest_row`].
#[derive(Clone, Debug, Default)]
pub struct RowNearest {
    /// Absolute x of the first pixel.
    pub x0: i32,
    /// Squared distance to the nearest segment.
    pub d2: Vec<f32>,
    /// Nearest segment index, or [`RowNearest::NONE`].
    pub seg: Vec<u32>,
    /// Centre y of the row.
    pub yc: f32,
}

impl RowNearest {
    /// Marks a pixel that no segment's range holds.
    pub const NONE: u32 = u32::MAX;
}

/// Per-pixel results of one row from [`PathFrame::nearest_row_foot`].
#[derive(Clone, Debug, Default)]
pub struct RowFoot {
    /// Absolute x of the first pixel.
    pub x0: i32,
    /// Squared distance to the nearest segment (infinite where no span holds the pixel).
    pub d2: Vec<f32>,
    /// Arc length of the foot point on the nearest segment.
    pub s: Vec<f32>,
    /// Interpolated pressure at the foot point.
    pub pressure: Vec<f32>,
}

/// What [`PathFrame::row_point`] returns: the fields of [`PathPoint`] a brush needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RowPoint {
    /// Arc length, clamped to the path.
    pub s: f32,
    /// Signed lateral offset (see [`PathPoint::t`]).
    pub t: f32,
    /// Distance beyond the path's ends (see [`PathPoint::beyond`]).
    pub beyond: f32,
    /// Segment index.
    pub seg: usize,
    /// Fraction of the segment's length at the foot point.
    pub frac: f32,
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

/// `x.floor()` for finite `x` well inside the i32 range, without a libm call.
#[inline]
pub fn fast_floor(x: f32) -> f32 {
    let i = x as i32 as f32;
    if i > x {
        i - 1.0
    } else {
        i
    }
}

/// Hermite smoothstep of `x` between `e0` and `e1`.
#[inline]
pub fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// The pressure taper at arc length `s` of a stroke of length `len`: 0 at the tips,
/// 1 on the body, over `taper × len` at each end.
#[inline]
pub fn taper(s: f32, len: f32, taper: f32) -> f32 {
    if taper <= 0.0 || len <= 0.0 {
        return 1.0;
    }
    let span = taper * len;
    let a = (s / span).min(1.0);
    let b = ((len - s) / span).min(1.0);
    // Never fully zero so that short strokes still leave a mark.
    (0.25 + 0.75 * smoothstep(0.0, 1.0, a.min(b))).min(1.0)
}

/// [`taper`] for one stroke, with its divisions done once.
#[derive(Clone, Copy, Debug)]
pub struct Taper {
    len: f32,
    inv_span: f32,
    on: bool,
}

impl Taper {
    /// The taper of a stroke of length `len` with taper share `taper`.
    pub fn new(len: f32, taper: f32) -> Taper {
        let on = taper > 0.0 && len > 0.0;
        Taper {
            len,
            inv_span: if on { 1.0 / (taper * len) } else { 0.0 },
            on,
        }
    }

    /// The taper at arc length `s` (see [`taper`]).
    #[inline]
    pub fn at(&self, s: f32) -> f32 {
        if !self.on {
            return 1.0;
        }
        let a = (s * self.inv_span).min(1.0);
        let b = ((self.len - s) * self.inv_span).min(1.0);
        let x = a.min(b).clamp(0.0, 1.0);
        (0.25 + 0.75 * x * x * (3.0 - 2.0 * x)).min(1.0)
    }
}

/// The pixel columns `[x0, x1)` of a row that the union of `spans` can reach, clipped to
/// the paint bounds `[bx0, bx1)`; `None` when nothing is left.
#[inline]
pub fn span_columns(spans: &[RowSpan], bx0: i32, bx1: i32) -> Option<(i32, i32)> {
    let lo = spans.iter().map(|s| s.lo).fold(f32::INFINITY, f32::min);
    let hi = spans.iter().map(|s| s.hi).fold(f32::NEG_INFINITY, f32::max);
    let x0 = ((lo - 0.5).floor().max(bx0 as f32) as i32).max(bx0);
    let x1 = ((hi + 0.5).ceil().min(bx1 as f32) as i32).min(bx1);
    (x0 < x1).then_some((x0, x1))
}
