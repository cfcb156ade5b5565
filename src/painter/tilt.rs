//! Pen tilt: Painter's `tlt`/`brg` against impasto's sideways tilt.
//!
//! Painter records tilt as a magnitude `tlt` in `[0, 1]` (0 upright) and a bearing `brg`,
//! the direction the pen leans, as a fraction of a full turn. impasto's
//! [`StrokePoint::tilt`](crate::strokes::StrokePoint::tilt) is the sideways lean relative
//! to the direction of travel, -1 (fully to the stroke's left) to 1 (right).
//!
//! The mapping (our reading; Painter does not document the bearing's zero or sense): the
//! bearing angle is `θ = 2π·brg` measured in canvas pixels (x right, y down) from +x
//! towards +y, the same sense as `atan2(dy, dx)` of the path. With `φ` the direction of
//! travel at the point, `tilt = tlt · sin(θ − φ)`: a pen leaning across the stroke gives
//! full sideways tilt, one leaning along it none. Exporting inverts this with
//! `tlt = |tilt|` and a bearing a quarter turn to the right (or left) of travel.
//!
//! The direction of travel at a point is the chord between the nearest earlier and later
//! points that lie elsewhere (repeated points are skipped), or +x where a stroke never
//! moves. Both directions use exactly this rule, so export → replay is consistent.

use glam::Vec2;

/// Unit direction of travel at each point (see the module notes); `+x` where undefined.
pub fn directions(points: &[Vec2]) -> Vec<Vec2> {
    let n = points.len();
    // prev[i]: last index < i with a different position; next[i]: first index > i.
    let mut prev = vec![None; n];
    for i in 1..n {
        prev[i] = if points[i - 1] != points[i] {
            Some(i - 1)
        } else {
            prev[i - 1]
        };
    }
    let mut next = vec![None; n];
    for i in (0..n.saturating_sub(1)).rev() {
        next[i] = if points[i + 1] != points[i] {
            Some(i + 1)
        } else {
            next[i + 1]
        };
    }
    (0..n)
        .map(|i| {
            let a = prev[i].map_or(points[i], |j| points[j]);
            let b = next[i].map_or(points[i], |j| points[j]);
            let d = b - a;
            let len = d.length();
            if len > 0.0 && len.is_finite() {
                d / len
            } else {
                Vec2::X
            }
        })
        .collect()
}

/// Sideways tilt in `[-1, 1]` from Painter's `tlt` and `brg` at travel direction `dir`.
pub fn from_painter(tlt: f32, brg: f32, dir: Vec2) -> f32 {
    let theta = std::f32::consts::TAU * brg;
    let b = Vec2::new(theta.cos(), theta.sin());
    (tlt.clamp(0.0, 1.0) * dir.perp_dot(b)).clamp(-1.0, 1.0)
}

/// Painter's `(tlt, brg)` for sideways tilt `tilt` at travel direction `dir`.
pub fn to_painter(tilt: f32, dir: Vec2) -> (f32, f32) {
    let t = if tilt.is_finite() {
        tilt.clamp(-1.0, 1.0)
    } else {
        0.0
    };
    if t == 0.0 {
        return (0.0, 0.0);
    }
    // A quarter turn towards +y (the right of travel on screen) for positive tilt.
    let b = if t > 0.0 { dir.perp() } else { -dir.perp() };
    let brg = (b.y.atan2(b.x) / std::f32::consts::TAU).rem_euclid(1.0);
    (t.abs(), if brg >= 1.0 { 0.0 } else { brg })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_sense() {
        let dir = Vec2::new(0.6, 0.8);
        for t in [-1.0, -0.3, 0.0, 0.25, 1.0] {
            let (tlt, brg) = to_painter(t, dir);
            assert!((from_painter(tlt, brg, dir) - t).abs() < 1e-5, "{t}");
        }
        // Travelling right (+x), leaning towards +y (down, the right of travel) is +1.
        assert!((from_painter(1.0, 0.25, Vec2::X) - 1.0).abs() < 1e-6);
        // Leaning along the stroke gives no sideways tilt.
        assert!(from_painter(1.0, 0.0, Vec2::X).abs() < 1e-6);
    }

    #[test]
    fn repeated_points() {
        let p = [
            Vec2::ZERO,
            Vec2::ZERO,
            Vec2::new(2.0, 0.0),
            Vec2::new(2.0, 0.0),
        ];
        assert!(directions(&p)
            .iter()
            .all(|d| (*d - Vec2::X).length() < 1e-6));
        assert_eq!(directions(&[Vec2::ONE; 3]), vec![Vec2::X; 3]);
        assert!(directions(&[]).is_empty());
    }
}
