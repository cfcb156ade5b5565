//! The camera: an animated perspective pinhole or orthographic view.
//!
//! [`Camera::for_frame`] evaluates the scene's camera (static, keyframed or orbiting) at a
//! frame, and [`Camera::project`] maps scene points to canvas pixels (origin top-left, y
//! down) plus their view depth. It holds no state between frames.
//!
//! Everything that depends on the kind of projection is answered here, so callers never
//! branch on it: where a point lands ([`Camera::project_view`]), how many pixels a length
//! spans at a depth ([`Camera::pixels_at`]; constant for an orthographic view), the
//! direction from a point towards the viewer ([`Camera::to_eye`]; constant for an
//! orthographic view) and whether depth is linear in screen space
//! ([`Camera::is_orthographic`], for the depth raster's interpolation).

use glam::{Mat4, Vec2, Vec3, Vec4Swizzles};

use crate::scene::CameraSpec;

/// How a camera maps view space to the canvas.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Projection {
    /// A pinhole with the vertical field of view [`Camera::fov_y`].
    #[default]
    Perspective,
    /// Parallel rays: the canvas height spans `height` scene units at every depth (a
    /// glTF camera's `2 × ymag`).
    Orthographic {
        /// Height of the view, scene units, > 0.
        height: f32,
    },
}

/// A camera at one frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Eye position, scene space.
    pub eye: Vec3,
    /// Point looked at.
    pub target: Vec3,
    /// Up vector.
    pub up: Vec3,
    /// Vertical field of view, radians (perspective only).
    pub fov_y: f32,
    /// Perspective (the default of [`Camera::look_at`]) or orthographic.
    pub projection: Projection,
    /// Near clipping distance.
    pub near: f32,
    /// Canvas width, pixels.
    pub width: u32,
    /// Canvas height, pixels.
    pub height: u32,
    view: Mat4,
    /// [`Camera::focal_px`] as computed at construction, with the `(fov_y bits, height)`
    /// it was computed for (the fields are public; a changed one is recomputed).
    focal: (u32, u32, f32),
}

/// A point projected to the canvas.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projected {
    /// Canvas position, pixels (origin top-left, y down).
    pub pixel: Vec2,
    /// View-space depth (distance along the viewing axis), scene units.
    pub depth: f32,
}

impl Camera {
    /// A camera looking from `eye` at `target`.
    pub fn look_at(
        eye: Vec3,
        target: Vec3,
        up: Vec3,
        fov_y_deg: f32,
        near: f32,
        width: u32,
        height: u32,
    ) -> Camera {
        let fwd = (target - eye).normalize_or(Vec3::NEG_Z);
        // An up vector parallel to the view direction would make the basis degenerate.
        let up = if up.normalize_or_zero().cross(fwd).length_squared() < 1e-8 {
            if fwd.y.abs() < 0.9 {
                Vec3::Y
            } else {
                Vec3::Z
            }
        } else {
            up
        };
        let fov_y = fov_y_deg.to_radians();
        Camera {
            eye,
            target,
            up,
            fov_y,
            projection: Projection::Perspective,
            near,
            width,
            height,
            view: view_matrix(eye, fwd, up),
            focal: (fov_y.to_bits(), height, focal_of(fov_y, height)),
        }
    }

    /// This camera made orthographic, its view `height` scene units tall.
    pub fn orthographic(self, height: f32) -> Camera {
        Camera {
            projection: Projection::Orthographic { height },
            ..self
        }
    }

    /// Whether the projection is orthographic (view depth is then linear in canvas
    /// position, where a perspective view's reciprocal depth is).
    pub fn is_orthographic(&self) -> bool {
        matches!(self.projection, Projection::Orthographic { .. })
    }

    /// The scene camera at `frame` (`start` is the scene's first frame, for orbits).
    pub fn for_frame(spec: &CameraSpec, frame: f32, start: f32, width: u32, height: u32) -> Camera {
        let (pos, at, up, fov) = spec.tracks();
        let (mut eye, mut target) = (Vec3::from(pos.at(frame)), Vec3::from(at.at(frame)));
        if let Some(o) = &spec.orbit {
            let a = (o.start_angle + o.degrees_per_frame * (frame - start)).to_radians();
            let c = Vec3::from(o.center);
            eye = c + Vec3::new(o.radius * a.sin(), o.height, o.radius * a.cos());
            target = c;
        }
        let cam = Camera::look_at(
            eye,
            target,
            Vec3::from(up.at(frame)),
            fov.at(frame),
            spec.near,
            width,
            height,
        );
        match (spec.projection, spec.view_height) {
            (crate::scene::ProjectionKind::Orthographic, Some(h)) => cam.orthographic(h),
            _ => cam,
        }
    }

    /// Scene-to-view matrix (right-handed, looking down -Z).
    pub fn view(&self) -> Mat4 {
        self.view
    }

    /// Focal length in pixels: a unit at depth 1 spans this many pixels (for an
    /// orthographic camera, a unit at any depth).
    pub fn focal_px(&self) -> f32 {
        if let Projection::Orthographic { height } = self.projection {
            return self.height as f32 / height;
        }
        let (fov, height, f) = self.focal;
        if fov == self.fov_y.to_bits() && height == self.height {
            f
        } else {
            focal_of(self.fov_y, self.height)
        }
    }

    /// View-space position of a scene point.
    pub fn to_view(&self, p: Vec3) -> Vec3 {
        (self.view * p.extend(1.0)).xyz()
    }

    /// Projects a view-space point with depth > 0 (for an orthographic camera, ≥ 0).
    pub fn project_view(&self, v: Vec3) -> Projected {
        let depth = -v.z;
        let f = self.focal_px();
        if self.is_orthographic() {
            return Projected {
                pixel: Vec2::new(
                    self.width as f32 * 0.5 + f * v.x,
                    self.height as f32 * 0.5 - f * v.y,
                ),
                depth,
            };
        }
        Projected {
            pixel: Vec2::new(
                self.width as f32 * 0.5 + f * v.x / depth,
                self.height as f32 * 0.5 - f * v.y / depth,
            ),
            depth,
        }
    }

    /// Projects a scene point; `None` if it is not beyond the near plane.
    pub fn project(&self, p: Vec3) -> Option<Projected> {
        let v = self.to_view(p);
        (-v.z >= self.near).then(|| self.project_view(v))
    }

    /// Size in pixels of a scene-space length `len` seen face-on at `depth` (for an
    /// orthographic camera, the same at every depth).
    pub fn pixels_at(&self, len: f32, depth: f32) -> f32 {
        if self.is_orthographic() {
            return len * self.focal_px();
        }
        len * self.focal_px() / depth
    }

    /// Scene units that one pixel spans seen face-on at `depth` (the inverse of
    /// [`Camera::pixels_at`]).
    pub fn units_per_pixel(&self, depth: f32) -> f32 {
        if self.is_orthographic() {
            return 1.0 / self.focal_px();
        }
        depth / self.focal_px()
    }

    /// The unit direction from scene point `p` towards the viewer: towards the eye for a
    /// perspective camera, against the viewing direction for an orthographic one (zero
    /// when `p` is the eye of a perspective camera).
    pub fn to_eye(&self, p: Vec3) -> Vec3 {
        if self.is_orthographic() {
            // The view matrix's third row is the negated viewing direction.
            let v = self.view;
            return Vec3::new(v.x_axis.z, v.y_axis.z, v.z_axis.z);
        }
        (self.eye - p).normalize_or_zero()
    }
}

/// Focal length in pixels of a vertical field of view `fov_y` (radians) over `height` rows.
fn focal_of(fov_y: f32, height: u32) -> f32 {
    height as f32 * 0.5 / (fov_y * 0.5).tan()
}

/// Right-handed view matrix: the camera at `eye` looks down its -Z along `fwd`.
fn view_matrix(eye: Vec3, fwd: Vec3, up: Vec3) -> Mat4 {
    let s = fwd.cross(up).normalize();
    let u = s.cross(fwd);
    Mat4::from_cols(
        glam::Vec4::new(s.x, u.x, -fwd.x, 0.0),
        glam::Vec4::new(s.y, u.y, -fwd.y, 0.0),
        glam::Vec4::new(s.z, u.z, -fwd.z, 0.0),
        glam::Vec4::new(-eye.dot(s), -eye.dot(u), eye.dot(fwd), 1.0),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_computed_projection() {
        // 90° vertical fov on a 200×100 canvas: focal length = 50 px.
        let cam = Camera::look_at(
            Vec3::new(0.0, 0.0, 10.0),
            Vec3::ZERO,
            Vec3::Y,
            90.0,
            0.1,
            200,
            100,
        );
        assert!((cam.focal_px() - 50.0).abs() < 1e-4);
        let p = cam.project(Vec3::new(1.0, 2.0, 0.0)).unwrap();
        // depth 10: x = 100 + 50·1/10 = 105, y = 50 − 50·2/10 = 40.
        assert!((p.pixel - Vec2::new(105.0, 40.0)).length() < 1e-4, "{p:?}");
        assert!((p.depth - 10.0).abs() < 1e-5);
        assert!(
            cam.project(Vec3::new(0.0, 0.0, 10.0)).is_none(),
            "the eye itself is culled"
        );
        assert!((cam.pixels_at(0.5, 10.0) - 2.5).abs() < 1e-5);
    }

    #[test]
    fn hand_computed_orthographic_projection() {
        // A view 4 units tall on a 200×100 canvas: 25 px a unit at every depth.
        let cam = Camera::look_at(
            Vec3::new(0.0, 0.0, 10.0),
            Vec3::ZERO,
            Vec3::Y,
            90.0,
            0.1,
            200,
            100,
        )
        .orthographic(4.0);
        assert!((cam.focal_px() - 25.0).abs() < 1e-5);
        for z in [0.0, -7.0] {
            let p = cam.project(Vec3::new(1.0, 2.0, z)).unwrap();
            assert!((p.pixel - Vec2::new(125.0, 0.0)).length() < 1e-4, "{p:?}");
            assert!((p.depth - (10.0 - z)).abs() < 1e-5);
        }
        assert!((cam.pixels_at(0.5, 3.0) - cam.pixels_at(0.5, 300.0)).abs() < 1e-6);
        assert!((cam.pixels_at(0.5, 3.0) - 12.5).abs() < 1e-5);
        assert!((cam.units_per_pixel(9.0) - 0.04).abs() < 1e-6);
        // The view direction does not depend on the point.
        for p in [Vec3::ZERO, Vec3::new(5.0, -3.0, 2.0)] {
            assert!((cam.to_eye(p) - Vec3::Z).length() < 1e-6);
        }
        assert!(
            cam.project(Vec3::new(0.0, 0.0, 10.5)).is_none(),
            "behind the near plane"
        );
    }
}
