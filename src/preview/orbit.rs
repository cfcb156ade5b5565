//! The interactive camera: orbit, pan and zoom about a target point, and the `[camera]`
//! snippet that puts the view back into a scene file.
//!
//! Mouse motion is given in pixels of the preview raster. Orbiting turns the eye about the
//! target (yaw about the camera's up vector, pitch about its right vector, kept short of
//! the poles so the view never flips); panning slides eye and target together so the
//! point under the cursor follows it at the target's depth; zooming scales the
//! eye–target distance. Nothing here renders or reads the scene.

use glam::{Quat, Vec3};

use crate::camera::{Camera, Projection};

/// Degrees of orbit per pixel of mouse motion.
const ORBIT_DEG_PER_PX: f32 = 0.4;
/// Distance factor per wheel step (towards the target).
const ZOOM_PER_STEP: f32 = 0.9;
/// Closest angle, degrees, between the view direction and the up vector.
const POLE_MARGIN_DEG: f32 = 3.0;

/// A camera that the mouse moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewControl {
    /// Eye position, scene units.
    pub eye: Vec3,
    /// Point orbited about and looked at, scene units.
    pub target: Vec3,
    /// Up vector (unit).
    pub up: Vec3,
    /// Vertical field of view, degrees.
    pub fov_deg: f32,
    /// Near clipping distance, scene units.
    pub near: f32,
    /// View height of an orthographic camera, scene units; `None` for perspective.
    pub ortho_height: Option<f32>,
}

impl ViewControl {
    /// Starts from a camera.
    pub fn from_camera(cam: &Camera) -> ViewControl {
        ViewControl {
            eye: cam.eye,
            target: cam.target,
            up: cam.up.normalize_or(Vec3::Y),
            fov_deg: cam.fov_y.to_degrees(),
            near: cam.near,
            ortho_height: match cam.projection {
                Projection::Orthographic { height } => Some(height),
                Projection::Perspective => None,
            },
        }
    }

    /// The camera for a `width × height` canvas.
    pub fn camera(&self, width: u32, height: u32) -> Camera {
        let cam = Camera::look_at(
            self.eye,
            self.target,
            self.up,
            self.fov_deg,
            self.near,
            width,
            height,
        );
        match self.ortho_height {
            Some(h) => cam.orthographic(h),
            None => cam,
        }
    }

    /// Orbits by a mouse motion of `(dx, dy)` pixels: right turns the eye to the left
    /// around the target (the scene appears to turn right), down raises the eye.
    pub fn orbit(&mut self, dx: f32, dy: f32) {
        let offset = self.eye - self.target;
        let dist = offset.length();
        if dist.is_nan() || dist <= 0.0 {
            return;
        }
        let yaw = Quat::from_axis_angle(self.up, (-dx * ORBIT_DEG_PER_PX).to_radians());
        let mut off = yaw * offset;
        let right = (-off).cross(self.up).normalize_or_zero();
        if right != Vec3::ZERO {
            let angle = off.angle_between(self.up).to_degrees();
            let lo = POLE_MARGIN_DEG;
            let hi = 180.0 - POLE_MARGIN_DEG;
            let want = (angle - dy * ORBIT_DEG_PER_PX).clamp(lo, hi);
            off = Quat::from_axis_angle(right, (want - angle).to_radians()) * off;
        }
        self.eye = self.target + off.normalize_or_zero() * dist;
    }

    /// Pans by a mouse motion of `(dx, dy)` pixels on a raster `height` pixels tall.
    pub fn pan(&mut self, dx: f32, dy: f32, height: u32) {
        let fwd = (self.target - self.eye).normalize_or(Vec3::NEG_Z);
        let right = fwd.cross(self.up).normalize_or_zero();
        let up = right.cross(fwd);
        let dist = (self.target - self.eye).length();
        // Scene units per pixel at the target's depth.
        let view = match self.ortho_height {
            Some(h) => h,
            None => 2.0 * dist * (self.fov_deg.to_radians() * 0.5).tan(),
        };
        let per_px = view / height.max(1) as f32;
        let shift = (-right * dx + up * dy) * per_px;
        self.eye += shift;
        self.target += shift;
    }

    /// Zooms by `steps` wheel steps (positive moves closer; an orthographic view
    /// narrows instead, since moving closer would not change it).
    pub fn zoom(&mut self, steps: f32) {
        if let Some(h) = self.ortho_height {
            let nh = h * ZOOM_PER_STEP.powf(steps);
            if nh.is_finite() && nh > 0.0 {
                self.ortho_height = Some(nh.clamp(1e-6, 1e6));
            }
            return;
        }
        let off = self.eye - self.target;
        let d = off.length();
        let nd = (d * ZOOM_PER_STEP.powf(steps)).clamp(self.near * 4.0, 1e6);
        if d > 0.0 && nd.is_finite() {
            self.eye = self.target + off * (nd / d);
        }
    }

    /// A static `[camera]` table for a scene file (replacing its keys or orbit).
    pub fn to_toml(&self) -> String {
        let v = |p: Vec3| format!("[{:.4}, {:.4}, {:.4}]", p.x, p.y, p.z);
        let lens = match self.ortho_height {
            Some(h) => format!("projection = \"orthographic\"\nview_height = {h:.4}"),
            None => format!("fov = {:.3}", self.fov_deg),
        };
        format!(
            "[camera]\nposition = {}\nlook_at = {}\nup = {}\n{lens}\nnear = {}\n",
            v(self.eye),
            v(self.target),
            v(self.up),
            self.near
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ctl() -> ViewControl {
        ViewControl {
            eye: Vec3::new(0.0, 0.0, 5.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_deg: 40.0,
            near: 0.01,
            ortho_height: None,
        }
    }

    #[test]
    fn orbit_keeps_distance_and_turns_by_the_expected_angle() {
        let mut c = ctl();
        c.orbit(225.0, 0.0); // 90 degrees
        assert!((c.eye.length() - 5.0).abs() < 1e-4, "{:?}", c.eye);
        assert!(
            (c.eye - Vec3::new(-5.0, 0.0, 0.0)).length() < 1e-3,
            "{:?}",
            c.eye
        );
        c.orbit(0.0, 50.0); // mouse down 50 px raises the eye by 20 degrees
        let polar = (c.eye - c.target).angle_between(Vec3::Y).to_degrees();
        assert!((polar - 70.0).abs() < 1e-2, "{polar}");
        assert!(c.eye.y > 0.0);
        c.orbit(0.0, 10_000.0);
        let polar = (c.eye - c.target).angle_between(Vec3::Y).to_degrees();
        assert!(
            (polar - POLE_MARGIN_DEG).abs() < 1e-2,
            "clamped at the pole, {polar}"
        );
    }

    #[test]
    fn pan_moves_the_target_with_the_cursor_and_zoom_scales_distance() {
        let mut c = ctl();
        // 100 px on a 200 px tall raster at distance 5, fov 40: 100 · 2·5·tan 20° / 200.
        c.pan(100.0, 0.0, 200);
        let expect = 100.0 * 2.0 * 5.0 * 20f32.to_radians().tan() / 200.0;
        assert!((c.target.x + expect).abs() < 1e-4, "{:?}", c.target);
        assert!((c.eye - c.target - Vec3::new(0.0, 0.0, 5.0)).length() < 1e-4);
        c.zoom(2.0);
        assert!(((c.eye - c.target).length() - 5.0 * 0.81).abs() < 1e-4);
    }

    #[test]
    fn snippet_parses_as_a_scene_camera() {
        #[derive(serde::Deserialize)]
        struct Wrap {
            camera: crate::scene::CameraSpec,
        }
        let mut c = ctl();
        c.orbit(30.0, 12.0);
        let w: Wrap = toml::from_str(&c.to_toml()).expect("valid TOML");
        let back = Vec3::from(w.camera.position);
        assert!((back - c.eye).length() < 1e-3);
        assert_eq!(w.camera.fov, 40.0);
    }
}
