//! Stroke-local coordinates.
//!
//! Brush models describe their footprint in stroke space: `s`, the arc length along the
//! path from its start, and `t`, the signed distance to the left (negative) or right
//! (positive) of the path. [`PathFrame`] maps a pixel centre to `(s, t)` by the nearest
//! point on the polyline. It is computed from the stroke's geometry alone, so every pixel
//! is evaluated independently of its neighbours and of any tile boundary.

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
    /// Distance to the path beyond its ends (0 along the body of the stroke).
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
            if !(len > 1e-4) || !len.is_finite() {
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
            });
        }
        PathFrame { segs, length: s }
    }

    /// Stroke-space position of point `q` (a pixel centre), from the nearest segment.
    pub fn locate(&self, q: Vec2) -> PathPoint {
        let mut best = (f32::INFINITY, 0usize, 0.0f32);
        for (i, seg) in self.segs.iter().enumerate() {
            let u = (q - seg.a).dot(seg.dir).clamp(0.0, seg.len);
            let d2 = (seg.a + seg.dir * u).distance_squared(q);
            if d2 < best.0 {
                best = (d2, i, u);
            }
        }
        let (_, i, u) = best;
        let seg = &self.segs[i];
        let rel = q - seg.a;
        let along = rel.dot(seg.dir);
        let side = seg.dir.perp_dot(rel);
        let beyond = if i == 0 && along < 0.0 {
            -along
        } else if i + 1 == self.segs.len() && along > seg.len {
            along - seg.len
        } else {
            0.0
        };
        // Outside a corner between two segments the nearest path point is the vertex:
        // the lateral offset is the distance to it, not to the segment's extended line
        // (which would paint spikes along the extension past sharp turns).
        let t = if beyond == 0.0 && (along < 0.0 || along > seg.len) {
            let d = q.distance(seg.a + seg.dir * u);
            if side < 0.0 {
                -d
            } else {
                d
            }
        } else {
            side
        };
        let f = if seg.len > 0.0 { u / seg.len } else { 0.0 };
        PathPoint {
            s: seg.s0 + u,
            t,
            beyond,
            pressure: seg.p0 + (seg.p1 - seg.p0) * f,
            tilt: seg.tilt0 + (seg.tilt1 - seg.tilt0) * f,
            dir: seg.dir,
        }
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
