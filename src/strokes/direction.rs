//! The goal direction laid into a surface's tangent plane.
//!
//! One construction shared by straight strokes (`build`) and traced ones (`trace`): the
//! thesis's projection of the object's orientation goal onto the plane of a normal. It
//! knows nothing of meshes, cameras or particles.

use glam::Vec3;

/// The thesis's construction: O' = N × (O × N), the goal projected onto the tangent
/// plane on O's side; a stable tangent when O is (nearly) parallel to N.
pub fn surface_direction(goal: Vec3, n: Vec3) -> Vec3 {
    let v = goal.cross(n);
    if v.length_squared() > 1e-8 * goal.length_squared().max(1e-12) {
        return n.cross(v).normalize();
    }
    let axis = if n.x.abs() < 0.9 { Vec3::X } else { Vec3::Z };
    (axis - n * axis.dot(n)).normalize()
}
