//! Stroke-local coordinates.
//!
//! Brush models describe their footprint in stroke space: `s`, the arc length along the
//! path from its start, and `t`, the signed distance to the left (negative) or right
//! (positive) of the path. [`PathFrame`] maps a pixel centre to `(s, t)` by the nearest
//! point on the polyline. It is computed from the stroke's geometry alone, so every pixel
//! is evaluated independently of its neighbours and of any tile boundary.
//!
//! The hot path is [`PathFrame::nearest_row`]: for one pixel row it clips each segment's
//! capsule to an x range ([`PathFrame::row_spans`]) and finds, for every pixel of the
//! row at once, the nearest segment among those whose range holds the pixel. Every
//! pixel's answer is computed from its own centre `x + 0.5` (never accumulated along the
//! row), so it does not depend on where the row or a tile starts.

use glam::Vec2;

use crate::math::smoothstep;

use crate::strokes::StrokePoint;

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
    /// The end point `a + dir · len`.
    b: Vec2,
    /// `1 / dir.x` and `1 / dir.y`, or 0 where that component is (nearly) 0.
    inv_dir: Vec2,
}

/// `1 / v` per component, 0 where `|v| < 1e-12` (so callers test the component, not this).
fn inv_or_zero(v: Vec2) -> Vec2 {
    let f = |c: f32| if c.abs() < 1e-12 { 0.0 } else { 1.0 / c };
    Vec2::new(f(v.x), f(v.y))
}

/// Segments [`PathFrame::row_spans`] clips together, one per vector lane.
const OCTET: usize = 8;

/// The row-clipping constants of up to [`OCTET`] segments, one field per array. Lanes
/// past the path's end hold a segment at `y = 10³⁰`, whose values are computed and never
/// used.
#[derive(Clone, Debug)]
struct Octet {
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
    fn new(segs: &[Segment]) -> Octet {
        let far =
            |f: fn(&Segment) -> f32, pad: f32| std::array::from_fn(|l| segs.get(l).map_or(pad, f));
        Octet {
            ax: far(|g| g.a.x, 0.0),
            ay: far(|g| g.a.y, 1.0e30),
            bx: far(|g| g.b.x, 0.0),
            by: far(|g| g.b.y, 1.0e30),
            dx: far(|g| g.dir.x, 1.0),
            dy: far(|g| g.dir.y, 0.0),
            inv_dx: far(|g| g.inv_dir.x, 1.0),
            inv_dy: far(|g| g.inv_dir.y, 0.0),
            len: far(|g| g.len, 0.0),
        }
    }

    /// Lane `l`'s part of [`PathFrame::rows_near_columns`]: the y range `(lo, hi, near)`
    /// of its segment widened by `reach` and the margin, and whether its x extent comes
    /// that near the columns `[x0, x1]`.
    #[inline(always)]
    fn rows_near(&self, l: usize, x0: f32, x1: f32, reach: f32) -> (f32, f32, bool) {
        let (ax, bx) = (self.ax[l].min(self.bx[l]), self.ax[l].max(self.bx[l]));
        let (ay, by) = (self.ay[l].min(self.by[l]), self.ay[l].max(self.by[l]));
        // Row spans are exact up to a pad of `1e-3 + 1e-6 · |coordinate|`; this margin is
        // ten times that, at least.
        let m = 1.0e-2 + 1.0e-5 * (ax.abs().max(bx.abs()).max(ay.abs()).max(by.abs()) + reach);
        let r = reach + m;
        (ay - r, by + r, bx + r >= x0 && ax - r <= x1)
    }

    /// Lane `l`'s [`capsule_chord`].
    #[inline(always)]
    fn clip(&self, l: usize, yc: f32, reach: f32) -> (f32, f32, bool) {
        capsule_chord::<true>(
            Vec2::new(self.ax[l], self.ay[l]),
            Vec2::new(self.bx[l], self.by[l]),
            Vec2::new(self.dx[l], self.dy[l]),
            Vec2::new(self.inv_dx[l], self.inv_dy[l]),
            self.len[l],
            yc,
            reach,
        )
    }
}

/// The chord of the row `y = yc` through the `reach`-capsule of the segment from `a` to
/// `b` (direction `dir`, its per-component inverse `inv_dir` as [`Segment`] keeps it,
/// length `len`): `(lo, hi, meets)`, before the rounding pad. A capsule is convex, so its
/// chord is one interval: the hull of the chords of its two end disks and of its body
/// (the points whose foot lies on the segment and whose lateral distance is at most
/// `reach`). With `LANES` it is branch-free, so that a loop over an [`Octet`]'s lanes
/// vectorises; without, it takes the cheaper branch for an axis-parallel body and
/// leaves the test that the row is within the segment's reach to the caller, which is
/// faster one segment at a time. Both give the same values.
#[inline(always)]
fn capsule_chord<const LANES: bool>(
    a: Vec2,
    b: Vec2,
    dir: Vec2,
    inv_dir: Vec2,
    len: f32,
    yc: f32,
    reach: f32,
) -> (f32, f32, bool) {
    // Every value below is finite or infinite, never NaN, for a real segment: the path's
    // points are finite, `reach` is not NaN, and no `∞ - ∞` or `0 · ∞` arises (an
    // axis-parallel direction takes the `k ≈ 0` side of `clip`). So plain comparisons
    // stand in for `f32::min`/`max`, without their NaN handling, for the same values.
    let min = |a: f32, b: f32| if b < a { b } else { a };
    let max = |a: f32, b: f32| if b > a { b } else { a };
    let in_rows = !LANES || !(yc < min(a.y, b.y) - reach || yc > max(a.y, b.y) + reach);
    let r2 = reach * reach;
    let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
    for end in [a, b] {
        let dy = yc - end.y;
        let q = r2 - dy * dy;
        // `q` is `+0` or more where the row meets the disk.
        let w = max(q, 0.0).sqrt();
        let meets = q >= 0.0;
        lo = if meets { min(lo, end.x - w) } else { lo };
        hi = if meets { max(hi, end.x + w) } else { hi };
    }
    // The body, in X = x - a.x: 0 <= X·dx + ry·dy <= len and |dx·ry - dy·X| <= reach.
    let (dx, dy) = (dir.x, dir.y);
    let ry = yc - a.y;
    let (mut x0, mut x1) = (f32::NEG_INFINITY, f32::INFINITY);
    let mut empty = false;
    let mut clip = |k: f32, inv_k: f32, c: f32, lo_v: f32, hi_v: f32| {
        // lo_v <= k·X + c <= hi_v
        let flat = k.abs() < 1e-12;
        if LANES {
            let (p, q) = ((lo_v - c) * inv_k, (hi_v - c) * inv_k);
            empty |= flat & (c < lo_v || c > hi_v);
            x0 = if flat { x0 } else { max(x0, min(p, q)) };
            x1 = if flat { x1 } else { min(x1, max(p, q)) };
        } else if flat {
            empty |= c < lo_v || c > hi_v;
        } else {
            let (p, q) = ((lo_v - c) * inv_k, (hi_v - c) * inv_k);
            x0 = max(x0, min(p, q));
            x1 = min(x1, max(p, q));
        }
    };
    clip(dx, inv_dir.x, ry * dy, 0.0, len);
    clip(-dy, -inv_dir.y, dx * ry, -reach, reach);
    let body = !empty & (x0 <= x1) & x0.is_finite() & x1.is_finite();
    lo = if body { min(lo, a.x + x0) } else { lo };
    hi = if body { max(hi, a.x + x1) } else { hi };
    let meets = in_rows & !(lo > hi || lo.is_nan() || hi.is_nan());
    (lo, hi, meets)
}

/// A stroke path prepared for `(s, t)` queries.
#[derive(Clone, Debug)]
pub struct PathFrame {
    segs: Vec<Segment>,
    /// The segments' row-clipping constants, eight to an [`Octet`], for
    /// [`PathFrame::row_spans`].
    octets: Vec<Octet>,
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
    /// Builds the frame of a stroke path. Zero-length segments are dropped; a path whose
    /// points all coincide becomes a single point with direction +x.
    pub fn new(points: &[StrokePoint]) -> PathFrame {
        let mut segs = Vec::with_capacity(points.len());
        let mut s = 0.0;
        for w in points.windows(2) {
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
                b: w[1].pos,
                inv_dir: inv_or_zero(d / len),
            });
            s += len;
        }
        if segs.is_empty() {
            let p = points.first();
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
                b: p.map_or(Vec2::ZERO, |p| p.pos),
                inv_dir: Vec2::new(1.0, 0.0),
            });
        }
        let octets = segs.chunks(OCTET).map(Octet::new).collect();
        PathFrame {
            segs,
            octets,
            length: s,
        }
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

    /// For the pixel row whose centres lie at `y = yc`, the x range `[lo, hi]` where the
    /// row crosses each segment's `reach`-capsule (the points within `reach` of the
    /// segment), as `(lo, hi, segment)` in segment order, leaving out segments whose
    /// capsule the row misses. A pixel whose centre x is in no range is farther than
    /// `reach` from the whole path. A capsule is convex, so its chord is one interval:
    /// the hull of the chords of its two end disks and of its body (the points whose foot
    /// lies on the segment and whose lateral distance is at most `reach`). The ranges are
    /// exact up to a small margin for rounding, so they may be a hair wide, never short.
    ///
    /// With `AVX2` (code compiled for it; see [`crate::simd`]) eight segments are clipped
    /// at once, branch-free; otherwise one at a time, skipping those whose rows are out
    /// of reach, which is faster without wide vectors. Both give the same bits.
    #[inline(always)]
    pub fn row_spans<const AVX2: bool>(&self, yc: f32, reach: f32, out: &mut Vec<RowSpan>) {
        out.clear();
        if !(reach >= 0.0) {
            return;
        }
        if AVX2 {
            self.row_spans_octets(yc, reach, out)
        } else {
            self.row_spans_each(yc, reach, out)
        }
    }

    /// [`PathFrame::row_spans`] one segment at a time.
    #[inline(always)]
    fn row_spans_each(&self, yc: f32, reach: f32, out: &mut Vec<RowSpan>) {
        for (i, seg) in self.segs.iter().enumerate() {
            let (ylo, yhi) = if seg.b.y < seg.a.y {
                (seg.b.y, seg.a.y)
            } else {
                (seg.a.y, seg.b.y)
            };
            // Rows out of the segment's reach; `capsule_chord::<false>` leaves this to us.
            if yc < ylo - reach || yc > yhi + reach {
                continue;
            }
            let (lo, hi, meets) =
                capsule_chord::<false>(seg.a, seg.b, seg.dir, seg.inv_dir, seg.len, yc, reach);
            if meets {
                out.push(RowSpan::padded(lo, hi, reach, i));
            }
        }
    }

    /// [`PathFrame::row_spans`] eight segments at a time.
    #[inline(always)]
    fn row_spans_octets(&self, yc: f32, reach: f32, out: &mut Vec<RowSpan>) {
        let mut base = 0;
        for oc in &self.octets {
            // Each lane runs the same operations as every other, without a branch, so
            // the eight segments are clipped in one vector pass; lanes past the path's
            // last segment are masked off here.
            let (mut lo, mut hi) = ([0.0f32; OCTET], [0.0f32; OCTET]);
            let mut keep = [false; OCTET];
            for l in 0..OCTET {
                (lo[l], hi[l], keep[l]) = oc.clip(l, yc, reach);
            }
            let real = (self.segs.len() - base).min(OCTET);
            for l in 0..real {
                if keep[l] {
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
        for (k, oc) in self.octets.iter().enumerate() {
            let (mut lo8, mut hi8) = ([0.0f32; OCTET], [0.0f32; OCTET]);
            let mut near = [false; OCTET];
            for l in 0..OCTET {
                (lo8[l], hi8[l], near[l]) = oc.rows_near(l, x0, x1, reach);
            }
            for l in 0..(self.segs.len() - k * OCTET).min(OCTET) {
                if near[l] {
                    lo = lo.min(lo8[l]);
                    hi = hi.max(hi8[l]);
                }
            }
        }
        (lo <= hi).then_some((lo, hi))
    }

    /// Arc-length range `(s0, s1)` of segment `i`.
    pub fn segment_range(&self, i: usize) -> (f32, f32) {
        let g = &self.segs[i];
        (g.s0, g.s0 + g.len)
    }

    /// The segment holding arc length `s`: the first whose end `s0 + len` is not before
    /// `s` (one past the last if there is none), searched forward from `*from`, which must
    /// not be past it (as when `s` only grows between calls); `*from` moves to it. The
    /// segment ends grow with the index, so this is the index a binary search finds.
    #[inline]
    pub fn seek(&self, s: f32, from: &mut usize) -> usize {
        let mut i = *from;
        while i < self.segs.len() && self.segs[i].s0 + self.segs[i].len < s {
            i += 1;
        }
        *from = i;
        i
    }

    /// Direction of travel of segment `i`, as [`PathFrame::seek`] returns it (one past
    /// the last segment means the last).
    #[inline]
    pub fn dir_of(&self, i: usize) -> Vec2 {
        self.segs[i.min(self.segs.len() - 1)].dir
    }

    /// Interpolated `(pressure, tilt)` at arc length `s`, on segment `i`, which
    /// [`PathFrame::seek`] returned for `s`.
    #[inline]
    pub fn pressure_tilt_in(&self, i: usize, s: f32) -> (f32, f32) {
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
    /// among those of `spans` (from [`PathFrame::row_spans`] for the same row) whose
    /// range holds the pixel centre, into `out`, with the pixel's stroke-space position
    /// on it (`s`, `t`, `beyond`, as [`PathFrame::locate`] defines them). Ties go to the
    /// lowest segment index, as in [`PathFrame::locate_among`]; pixels no span holds get
    /// [`RowNearest::NONE`]. Every lane is computed branch-free from its own centre, so
    /// the pass vectorises and no value depends on where the row starts. With `AVX2`
    /// (for code compiled with it; see [`crate::simd`]) the spans are rounded with the
    /// rounding instruction and, where the CPU has AVX2, the lanes run in the hand-written
    /// `SegLane::chunk_avx2`; both give the same bits as the portable pass.
    #[inline(always)]
    pub fn nearest_row<const AVX2: bool>(
        &self,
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
        // The check is a cached load; it keeps this safe function sound on any CPU.
        #[cfg(target_arch = "x86_64")]
        let avx2 = AVX2 && std::arch::is_x86_feature_detected!("avx2");
        for sp in spans {
            // Pixels whose centre `x + 0.5` lies in `[lo, hi]`.
            // Clamped near the row first, which changes no result and keeps the
            // libm-free rounding in range.
            let (fx0, fx1) = (x0 as f32 - 1.0, x1 as f32 + 1.0);
            let a =
                (ceil_with::<AVX2>((sp.lo - 0.5).max(fx0).min(fx1)).max(x0 as f32) as i32).max(x0);
            let b = ((floor_with::<AVX2>((sp.hi - 0.5).max(fx0).min(fx1)) + 1.0).min(x1 as f32)
                as i32)
                .min(x1);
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
                #[cfg(target_arch = "x86_64")]
                if avx2 {
                    // SAFETY: the CPU has AVX2 (checked above).
                    unsafe { lane.chunk_avx2(a + (c - ia) as i32, ib - c, c, out) };
                    continue;
                }
                lane.chunk(a + (c - ia) as i32, ib - c, c, out);
            }
        }
    }

    /// [`PathFrame::nearest_row`] for brushes that need only the distance, the arc length
    /// and the pressure (the stamp): per pixel, the squared distance to the nearest
    /// segment and, at that segment's foot point, the arc length (as in
    /// [`RowNearest::s`]) and the pressure interpolated along the segment. Doing it in the
    /// segment pass saves a per-pixel segment lookup. Pixels no span holds get an infinite
    /// distance.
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
        // Padded by a chunk, as in `nearest_row`; lanes past the row are never read.
        let padded = n + ROW_CHUNK;
        out.x0 = x0;
        out.len = n;
        out.d2.clear();
        out.d2.resize(padded, f32::INFINITY);
        out.s.clear();
        out.s.resize(padded, 0.0);
        out.pressure.clear();
        out.pressure.resize(padded, 0.0);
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
                let u = clamp_foot(along, len);
                let e = along - u;
                (e * e + perp * perp, s0 + u, p0 + dp * (u * inv_len))
            };
            // Whole chunks from `ia` on local arrays, masked to `[ia, ib)`, so that the
            // selects become blends and a short span is one or two vector passes.
            const L: usize = ROW_CHUNK;
            for c in (ia..ib).step_by(L) {
                let r = c..c + L;
                let mut d: [f32; L] = out.d2[r.clone()].try_into().expect("chunk");
                let mut sv: [f32; L] = out.s[r.clone()].try_into().expect("chunk");
                let mut pv: [f32; L] = out.pressure[r.clone()].try_into().expect("chunk");
                let valid = ib - c;
                let xa = a + (c - ia) as i32;
                for l in 0..L {
                    let (d2, s, p) = lane(xa + l as i32);
                    let better = (l < valid) & (d2 < d[l]);
                    sv[l] = if better { s } else { sv[l] };
                    pv[l] = if better { p } else { pv[l] };
                    d[l] = if better { d2 } else { d[l] };
                }
                out.d2[r.clone()].copy_from_slice(&d);
                out.s[r.clone()].copy_from_slice(&sv);
                out.pressure[r].copy_from_slice(&pv);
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
    /// Arc length of the foot point on the nearest segment (see [`PathPoint::s`]).
    pub s: Vec<f32>,
    /// Signed lateral offset (see [`PathPoint::t`]).
    pub t: Vec<f32>,
    /// Distance beyond the path's ends (see [`PathPoint::beyond`]).
    pub beyond: Vec<f32>,
    /// Centre y of the row.
    pub yc: f32,
}

impl RowNearest {
    /// Marks a pixel that no segment's range holds.
    pub const NONE: u32 = u32::MAX;
}

/// Pixels [`PathFrame::nearest_row`] evaluates together.
const ROW_CHUNK: usize = 8;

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
    /// segment, kept where it is nearer than what the lane holds. Branch-free on local
    /// arrays, so it compiles to blends.
    #[inline(always)]
    fn chunk(&self, xa: i32, valid: usize, c: usize, out: &mut RowNearest) {
        const L: usize = ROW_CHUNK;
        let r = c..c + L;
        let mut d2o: [f32; L] = out.d2[r.clone()].try_into().expect("chunk");
        let mut so: [u32; L] = out.seg[r.clone()].try_into().expect("chunk");
        let mut s_o: [f32; L] = out.s[r.clone()].try_into().expect("chunk");
        let mut t_o: [f32; L] = out.t[r.clone()].try_into().expect("chunk");
        let mut b_o: [f32; L] = out.beyond[r.clone()].try_into().expect("chunk");
        for l in 0..L {
            let rx = (xa + l as i32) as f32 - self.ax;
            let along = rx * self.dx + self.al_c;
            let perp = self.pp_c - self.dy * rx;
            let u = clamp_foot(along, self.len);
            let e = along - u;
            let d2 = e * e + perp * perp;
            // Past the path's ends, `beyond` is the distance along it; in the outer
            // wedge of a bend, `t` is the signed radial distance from the joint (a
            // round join) and `beyond` is 0.
            let before = self.first & (along < 0.0);
            let after = self.last & (along > self.len);
            let wedge = !before & !after & ((along < 0.0) | (along > self.len));
            let r = d2.sqrt();
            let signed = if perp < 0.0 { -r } else { r };
            let t = if wedge { signed } else { perp };
            let beyond = if before {
                -along
            } else if after {
                along - self.len
            } else {
                0.0
            };
            let better = (l < valid) & (d2 < d2o[l]);
            so[l] = if better { self.id } else { so[l] };
            d2o[l] = if better { d2 } else { d2o[l] };
            s_o[l] = if better { self.s0 + u } else { s_o[l] };
            t_o[l] = if better { t } else { t_o[l] };
            b_o[l] = if better { beyond } else { b_o[l] };
        }
        out.d2[r.clone()].copy_from_slice(&d2o);
        out.seg[r.clone()].copy_from_slice(&so);
        out.s[r.clone()].copy_from_slice(&s_o);
        out.t[r.clone()].copy_from_slice(&t_o);
        out.beyond[r].copy_from_slice(&b_o);
    }
}

impl SegLane {
    /// [`SegLane::chunk`] in AVX2 registers: the same IEEE operations per lane, in the
    /// same order (`max`/`min` against `0` and `len` are `clamp_foot`'s comparisons; the
    /// selects are blends), so the same bits. Written out because the compiler turns
    /// the portable chunk's selects into masked stores to the stack, which the loads
    /// after them cannot forward from.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    #[inline]
    fn chunk_avx2(&self, xa: i32, valid: usize, c: usize, out: &mut RowNearest) {
        use std::arch::x86_64::*;
        const L: usize = ROW_CHUNK;
        const _: () = assert!(L == 8);
        assert!(c + L <= out.d2.len().min(out.seg.len()).min(out.s.len()));
        assert!(c + L <= out.t.len().min(out.beyond.len()));
        let lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
        let x = _mm256_cvtepi32_ps(_mm256_add_epi32(_mm256_set1_epi32(xa), lanes));
        let rx = _mm256_sub_ps(x, _mm256_set1_ps(self.ax));
        let along = _mm256_add_ps(
            _mm256_mul_ps(rx, _mm256_set1_ps(self.dx)),
            _mm256_set1_ps(self.al_c),
        );
        let perp = _mm256_sub_ps(
            _mm256_set1_ps(self.pp_c),
            _mm256_mul_ps(_mm256_set1_ps(self.dy), rx),
        );
        let (zero, len) = (_mm256_setzero_ps(), _mm256_set1_ps(self.len));
        // `clamp_foot`: `along > 0 ? along : 0`, then `u < len ? u : len`.
        let u = _mm256_min_ps(_mm256_max_ps(along, zero), len);
        let e = _mm256_sub_ps(along, u);
        let d2 = _mm256_add_ps(_mm256_mul_ps(e, e), _mm256_mul_ps(perp, perp));
        let mask = |b: bool| _mm256_castsi256_ps(_mm256_set1_epi32(-(b as i32)));
        let below = _mm256_cmp_ps::<_CMP_LT_OQ>(along, zero);
        let above = _mm256_cmp_ps::<_CMP_GT_OQ>(along, len);
        let before = _mm256_and_ps(mask(self.first), below);
        let after = _mm256_and_ps(mask(self.last), above);
        let ends = _mm256_or_ps(before, after);
        let wedge = _mm256_andnot_ps(ends, _mm256_or_ps(below, above));
        let r = _mm256_sqrt_ps(d2);
        let sign = _mm256_set1_ps(-0.0);
        let signed = _mm256_blendv_ps(
            r,
            _mm256_xor_ps(r, sign),
            _mm256_cmp_ps::<_CMP_LT_OQ>(perp, zero),
        );
        let t = _mm256_blendv_ps(perp, signed, wedge);
        let beyond = _mm256_blendv_ps(
            _mm256_and_ps(after, _mm256_sub_ps(along, len)),
            _mm256_xor_ps(along, sign),
            before,
        );
        let s = _mm256_add_ps(_mm256_set1_ps(self.s0), u);
        let in_span = _mm256_cmpgt_epi32(_mm256_set1_epi32(valid.min(L) as i32), lanes);
        // SAFETY: `c + L` is within every lane array (checked above).
        unsafe {
            let d2p = out.d2.as_mut_ptr().add(c);
            let d2o = _mm256_loadu_ps(d2p);
            let better = _mm256_and_ps(
                _mm256_castsi256_ps(in_span),
                _mm256_cmp_ps::<_CMP_LT_OQ>(d2, d2o),
            );
            let keep = |p: *mut f32, v: __m256| {
                _mm256_storeu_ps(p, _mm256_blendv_ps(_mm256_loadu_ps(p), v, better));
            };
            keep(d2p, d2);
            keep(out.s.as_mut_ptr().add(c), s);
            keep(out.t.as_mut_ptr().add(c), t);
            keep(out.beyond.as_mut_ptr().add(c), beyond);
            let segp = out.seg.as_mut_ptr().add(c).cast::<f32>();
            keep(segp, _mm256_castsi256_ps(_mm256_set1_epi32(self.id as i32)));
        }
    }
}

/// Per-pixel results of one row from [`PathFrame::nearest_row_foot`].
#[derive(Clone, Debug, Default)]
pub struct RowFoot {
    /// Absolute x of the first pixel.
    pub x0: i32,
    /// Pixels in the row. The lane arrays are padded past it (see [`RowNearest::len`]).
    pub len: usize,
    /// Squared distance to the nearest segment (infinite where no span holds the pixel).
    pub d2: Vec<f32>,
    /// Arc length of the foot point on the nearest segment.
    pub s: Vec<f32>,
    /// Interpolated pressure at the foot point.
    pub pressure: Vec<f32>,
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
    fn padded(lo: f32, hi: f32, reach: f32, seg: usize) -> RowSpan {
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

/// [`fast_floor`], or with `ROUND` the rounding instruction: `x.floor()`, plus `0.0` so
/// that it never returns `-0`, as `fast_floor` never does; the same value for the same
/// finite, in-range `x`. Pass `ROUND = true` only in code compiled with SSE4.1 (the AVX2
/// builds, see [`crate::simd`]), where `floor` is one instruction and shorter than the
/// two conversions of `fast_floor`; elsewhere it is a libm call.
#[inline(always)]
pub fn floor_with<const ROUND: bool>(x: f32) -> f32 {
    if ROUND {
        x.floor() + 0.0
    } else {
        fast_floor(x)
    }
}

/// `x.ceil()` for finite `x` well inside the i32 range: `-floor(-x)` by
/// [`floor_with`], so without a libm call unless `ROUND`.
#[inline(always)]
pub fn ceil_with<const ROUND: bool>(x: f32) -> f32 {
    -floor_with::<ROUND>(-x)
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
#[inline(always)]
pub fn span_columns<const ROUND: bool>(
    spans: &[RowSpan],
    bx0: i32,
    bx1: i32,
) -> Option<(i32, i32)> {
    let lo = spans.iter().map(|s| s.lo).fold(f32::INFINITY, f32::min);
    let hi = spans.iter().map(|s| s.hi).fold(f32::NEG_INFINITY, f32::max);
    let (f0, f1) = (bx0 as f32 - 1.0, bx1 as f32 + 1.0);
    let x0 = (floor_with::<ROUND>((lo - 0.5).max(f0).min(f1)).max(bx0 as f32) as i32).max(bx0);
    let x1 = (ceil_with::<ROUND>((hi + 0.5).max(f0).min(f1)).min(bx1 as f32) as i32).min(bx1);
    (x0 < x1).then_some((x0, x1))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn frame(pts: &[(f32, f32)]) -> PathFrame {
        let points: Vec<StrokePoint> = pts
            .iter()
            .map(|&(x, y)| StrokePoint {
                pos: Vec2::new(x, y),
                pressure: 1.0,
                tilt: 0.0,
            })
            .collect();
        PathFrame::new(&points)
    }

    #[test]
    fn fast_rounding_matches_libm() {
        for i in -40_000..40_000 {
            let x = i as f32 * 0.0137;
            assert_eq!(fast_floor(x), x.floor(), "{x}");
            assert_eq!(ceil_with::<false>(x), x.ceil(), "{x}");
        }
        for x in [0.0, -0.0, 0.5, -0.5, 1.0, -1.0, 1.0e6, -1.0e6, 123456.5] {
            assert_eq!(fast_floor(x), x.floor(), "{x}");
            assert_eq!(ceil_with::<false>(x), x.ceil(), "{x}");
        }
    }

    /// Both roundings of `floor_with`/`ceil_with` give the same bits, zeros included.
    #[test]
    fn both_roundings_give_the_same_bits() {
        let mut xs = vec![
            0.0f32, -0.0, 0.5, -0.5, 1.0, -1.0, 1.0e6, -1.0e6, 123456.5, -7.25,
        ];
        xs.extend((0..2000).map(|i| (i as f32 - 1000.0) * 0.37));
        for x in xs {
            assert_eq!(
                floor_with::<true>(x).to_bits(),
                floor_with::<false>(x).to_bits(),
                "{x}"
            );
            assert_eq!(
                ceil_with::<true>(x).to_bits(),
                ceil_with::<false>(x).to_bits(),
                "{x}"
            );
        }
    }

    proptest! {
        /// The row pass gives every pixel the stroke-space position on a nearest segment
        /// that `locate` defines (up to rounding), wherever the row and its pixel range
        /// start.
        #[test]
        fn row_pass_agrees_with_locate(
            pts in proptest::collection::vec((-30.0f32..30.0, -30.0f32..30.0), 2..6),
            yc in -35.0f32..35.0, start in -40i32..-30, reach in 1.0f32..12.0,
        ) {
            let f = frame(&pts);
            let mut spans = Vec::new();
            f.row_spans::<false>(yc, reach, &mut spans);
            let mut row = RowNearest::default();
            f.nearest_row::<false>(yc, &spans, start, 40, &mut row);
            let mut rounded = RowNearest::default();
            f.nearest_row::<true>(yc, &spans, start, 40, &mut rounded);
            let bits = |r: &RowNearest, k: usize| {
                [r.d2[k], r.s[k], r.t[k], r.beyond[k]].map(f32::to_bits)
            };
            prop_assert!(
                row.seg[..row.len] == rounded.seg[..row.len]
                    && (0..row.len).all(|k| {
                        row.seg[k] == RowNearest::NONE || bits(&row, k) == bits(&rounded, k)
                    }),
                "the portable and the AVX2 pass chose differently"
            );
            for k in 0..row.len {
                if row.seg[k] == RowNearest::NONE || row.d2[k] > reach * reach {
                    continue;
                }
                let q = Vec2::new((start + k as i32) as f32 + 0.5, yc);
                let tol = 2e-3;
                // The position on the segment the row pass chose is that segment's own.
                let on = f
                    .locate_among(q, [row.seg[k] as usize])
                    .expect("the row names a segment");
                prop_assert!((on.s - row.s[k]).abs() < tol, "s {} vs {} at {q}", on.s, row.s[k]);
                prop_assert!((on.beyond - row.beyond[k]).abs() < tol, "beyond at {q}");
                prop_assert!((on.t - row.t[k]).abs() < tol, "t at {q}");
                // And that segment is a nearest one: its distance is the path's. (Where two
                // segments are within rounding of a tie, either may be chosen; their `s`
                // can then differ, as `s` jumps there.)
                let p = f.locate(q);
                let (d_row, d_loc) = (row.t[k].hypot(row.beyond[k]), p.t.hypot(p.beyond));
                prop_assert!((d_row - d_loc).abs() < tol, "distance {d_row} vs {d_loc} at {q}");
            }
        }

        /// `rows_near_columns` is conservative: every row whose spans meet the columns
        /// `[x0, x1]` lies in its range, on paths with many segments, far coordinates
        /// and repeated points.
        #[test]
        fn rows_near_columns_hold_every_meeting_row(
            pts in proptest::collection::vec((-60.0f32..60.0, -60.0f32..60.0), 1..9),
            far in prop_oneof![Just(0.0f32), Just(3000.0f32)],
            x0 in -70.0f32..70.0, w in 0.0f32..40.0, reach in 0.0f32..20.0,
        ) {
            let pts: Vec<(f32, f32)> = pts.iter().map(|&(x, y)| (x + far, y + far)).collect();
            let f = frame(&pts);
            let (x0, x1) = (x0 + far, x0 + far + w);
            let range = f.rows_near_columns(x0, x1, reach);
            let mut spans = Vec::new();
            for i in 0..=640 {
                let yc = far - 90.0 + i as f32 * 0.28125;
                f.row_spans::<false>(yc, reach, &mut spans);
                if spans.iter().any(|s| s.lo <= x1 && s.hi >= x0) {
                    let (lo, hi) = range.expect("a row meets the columns, so a range");
                    prop_assert!(lo <= yc && yc <= hi, "row {yc} outside {lo}..{hi}");
                }
            }
        }

        /// The segments clipped eight at a time (the AVX2 build's path) give the spans,
        /// bit for bit, that they give one at a time, on paths of up to three octets,
        /// axis-parallel segments and a zero or infinite reach included.
        #[test]
        fn octets_clip_as_single_segments(
            pts in proptest::collection::vec(
                (-60i32..60, -60i32..60, 0u8..4)
                    .prop_map(|(x, y, k)| (x as f32 * 0.5, y as f32 * if k == 0 { 0.0 } else { 0.37 })),
                2..26,
            ),
            yc in -30.0f32..30.0,
            reach in prop_oneof![Just(0.0f32), Just(f32::INFINITY), 0.0f32..25.0],
        ) {
            let f = frame(&pts);
            let (mut spans, mut want) = (Vec::new(), Vec::new());
            f.row_spans::<true>(yc, reach, &mut spans);
            f.row_spans::<false>(yc, reach, &mut want);
            let bits = |v: &[RowSpan]| {
                v.iter().map(|s| (s.lo.to_bits(), s.hi.to_bits(), s.seg)).collect::<Vec<_>>()
            };
            prop_assert_eq!(bits(&spans), bits(&want));
        }

        /// Every point of a row within `reach` of a segment lies in that segment's span,
        /// and every span end is within `reach` (plus the rounding margin) of it: the
        /// spans are the capsules' chords, neither short nor loose.
        #[test]
        fn row_spans_are_the_capsule_chords(
            ax in -40.0f32..40.0, ay in -40.0f32..40.0,
            bx in -40.0f32..40.0, by in -40.0f32..40.0,
            yc in -60.0f32..60.0, reach in 0.0f32..20.0,
        ) {
            let f = frame(&[(ax, ay), (bx, by)]);
            let mut spans = Vec::new();
            f.row_spans::<false>(yc, reach, &mut spans);
            let (a, b) = (Vec2::new(ax, ay), Vec2::new(bx, by));
            let dist = |x: f32| {
                let q = Vec2::new(x, yc);
                let d = b - a;
                let l2 = d.length_squared();
                let u = if l2 > 0.0 { ((q - a).dot(d) / l2).clamp(0.0, 1.0) } else { 0.0 };
                (a + d * u).distance(q)
            };
            let inside: Vec<f32> = (0..=800)
                .map(|i| -100.0 + i as f32 * 0.25)
                .filter(|&x| dist(x) < reach - 1e-3)
                .collect();
            if inside.is_empty() {
                return Ok(());
            }
            prop_assert_eq!(spans.len(), 1, "row crosses the capsule: {:?}", inside.first());
            let sp = spans[0];
            for &x in &inside {
                prop_assert!(sp.lo <= x && x <= sp.hi, "{x} outside {sp:?}");
            }
            prop_assert!(dist(sp.lo) <= reach + 0.02, "lo {} at {}", sp.lo, dist(sp.lo));
            prop_assert!(dist(sp.hi) <= reach + 0.02, "hi {} at {}", sp.hi, dist(sp.hi));
        }
    }
}
