//! A stroke's points made safe to paint, and the pixel box its footprint can reach.
//! Every brush model starts from these, so a NaN or a point at 10³⁰ means the same to
//! all of them.

use glam::Vec2;

use crate::strokes::{Stroke, StrokePoint};

/// Largest coordinate magnitude kept (pixels); farther points are clamped.
const MAX_COORD: f32 = 1.0e6;

/// `v`, or `d` when `v` is NaN or infinite.
pub fn finite_or(v: f32, d: f32) -> f32 {
    if v.is_finite() {
        v
    } else {
        d
    }
}

/// A copy of `stroke`'s points with every value made finite and in range.
pub fn sanitized_points(stroke: &Stroke) -> Vec<StrokePoint> {
    stroke.points.iter().filter_map(sanitized_point).collect()
}

/// `p` with every value made finite and in range, or `None` if its position is not
/// finite (such points are dropped): what [`sanitized_points`] keeps of each point.
pub fn sanitized_point(p: &StrokePoint) -> Option<StrokePoint> {
    p.pos.is_finite().then(|| StrokePoint {
        pos: p.pos.clamp(Vec2::splat(-MAX_COORD), Vec2::splat(MAX_COORD)),
        pressure: finite_or(p.pressure, 0.0).clamp(0.0, 1.0),
        tilt: finite_or(p.tilt, 0.0).clamp(-1.0, 1.0),
    })
}

/// Pixel bounds of the box around `points` (the origin if there are none), widened by
/// `reach`, in a safe i32 range.
pub fn point_bounds(points: &[StrokePoint], reach: f32) -> (i32, i32, i32, i32) {
    let (lo, hi) = if points.is_empty() {
        (Vec2::ZERO, Vec2::ZERO)
    } else {
        points.iter().fold(
            (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(p.pos), hi.max(p.pos)),
        )
    };
    safe_bounds(lo, hi, reach)
}

/// Pixel bounds of a box around `[lo, hi]`, widened by `reach`, in a safe i32 range.
fn safe_bounds(lo: Vec2, hi: Vec2, reach: f32) -> (i32, i32, i32, i32) {
    let lim = 1.0e9_f32;
    let f = |v: f32| v.clamp(-lim, lim) as i32;
    (
        f((lo.x - reach).floor()),
        f((lo.y - reach).floor()),
        f((hi.x + reach).ceil()) + 1,
        f((hi.y + reach).ceil()) + 1,
    )
}
