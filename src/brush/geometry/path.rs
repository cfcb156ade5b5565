//! Stroke-local coordinates: the path a brush follows.
//!
//! Brush models describe their footprint in stroke space: `s`, the arc length along the
//! path from its start, and `t`, the signed distance to the left (negative) or right
//! (positive) of the path. [`PathFrame`] maps a point (a pixel centre) to `(s, t)` by the
//! nearest point on the polyline. It is computed from the stroke's geometry alone, so
//! every pixel is evaluated independently of its neighbours and of any tile boundary.
//! The row-at-a-time versions of these queries, which the paint loops use, are in
//! [`super::rows`].

use glam::Vec2;

use super::segments::{inv_or_zero, Octet, Segment, OCTET};
use crate::strokes::StrokePoint;

/// A stroke path prepared for `(s, t)` queries.
#[derive(Clone, Debug)]
pub struct PathFrame {
    pub(super) segs: Vec<Segment>,
    /// The segments' row-clipping constants, eight to an [`Octet`], for
    /// `PathFrame::row_spans`.
    pub(super) octets: Vec<Octet>,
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
    /// The heap bytes of the frame of a path of `points` points (at most).
    pub fn heap_bytes(points: usize) -> usize {
        points * std::mem::size_of::<super::segments::Segment>()
            + points.div_ceil(super::segments::OCTET)
                * std::mem::size_of::<super::segments::Octet>()
    }

    /// Builds the frame of a stroke path. Zero-length segments are dropped; a path whose
    /// points all coincide becomes a single point with direction +x.
    pub fn new(points: &[StrokePoint]) -> PathFrame {
        let mut frame = PathFrame {
            segs: Vec::with_capacity(points.len()),
            octets: Vec::new(),
            length: 0.0,
        };
        frame.rebuild(points);
        frame
    }

    /// Makes this the frame of another path, as [`PathFrame::new`] would, keeping the
    /// memory it holds: a caller that prepares many strokes one after another (a
    /// preview frame after frame) allocates nothing once its frames are large enough.
    pub fn rebuild(&mut self, points: &[StrokePoint]) {
        self.rebuild_segments(points);
        self.octets.extend(self.segs.chunks(OCTET).map(Octet::new));
    }

    /// [`PathFrame::rebuild`] without the eight-segment packs that
    /// [`PathFrame::row_spans`] clips: the frame of a consumer that cuts its rows with
    /// [`PathFrame::foot_block`] (and [`PathFrame::rows_near_columns`]) only, as the
    /// preview ribbon does, spared the packing of every stroke. `row_spans` on such a
    /// frame panics.
    pub fn rebuild_segments(&mut self, points: &[StrokePoint]) {
        let segs = &mut self.segs;
        segs.clear();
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
        self.octets.clear();
        self.length = s;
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
