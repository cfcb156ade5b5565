//! glTF cameras: perspective projections placed by their (animated) nodes.
//!
//! A glTF camera looks down its node's local −Z with +Y up. impasto's camera is a
//! perspective pinhole with a vertical field of view and a near plane; the canvas sets
//! the aspect ratio, so a file's `aspectRatio` is reported but not imposed (and `zfar`
//! is not used: nothing is clipped far away). impasto has no orthographic projection, so
//! an orthographic camera (`xmag`, `ymag`) is an `Unsupported` error rather than an
//! approximation.
//!
//! This file reads and places cameras; it must not build the renderer's camera.

use glam::{Mat4, Vec3};

use super::GltfError;

/// A perspective camera as the file gives it.
#[derive(Clone, Debug, PartialEq)]
pub struct Perspective {
    /// Vertical field of view, radians.
    pub yfov: f32,
    /// Width over height, if the file gives one.
    pub aspect: Option<f32>,
    /// Near plane distance.
    pub znear: f32,
    /// Far plane distance, if given.
    pub zfar: Option<f32>,
}

/// A camera's pose in the world: eye, viewing direction and up vector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraPose {
    /// Eye position.
    pub eye: Vec3,
    /// Unit viewing direction (the node's −Z).
    pub forward: Vec3,
    /// Unit up vector (the node's +Y).
    pub up: Vec3,
}

/// Camera `index` of `doc`.
pub fn read(file: &str, doc: &gltf::Document, index: usize) -> Result<Perspective, GltfError> {
    let Some(cam) = doc.cameras().nth(index) else {
        return Err(GltfError::Invalid(format!(
            "{file}: cameras[{index}] does not exist"
        )));
    };
    match cam.projection() {
        gltf::camera::Projection::Perspective(p) => {
            let c = Perspective {
                yfov: p.yfov(),
                aspect: p.aspect_ratio(),
                znear: p.znear(),
                zfar: p.zfar(),
            };
            let fov_ok = c.yfov > 0.0 && c.yfov.to_degrees() < 179.0;
            if !(fov_ok && c.znear > 0.0 && c.znear.is_finite()) {
                return Err(GltfError::Invalid(format!(
                    "{file}: cameras[{index}].perspective: yfov {} rad and znear {} must be in (0°, 179°) and > 0",
                    c.yfov, c.znear
                )));
            }
            Ok(c)
        }
        gltf::camera::Projection::Orthographic(o) => Err(GltfError::Unsupported(format!(
            "{file}: cameras[{index}] is orthographic (xmag {}, ymag {}); impasto's camera is a perspective pinhole and cannot render orthographic views",
            o.xmag(),
            o.ymag()
        ))),
    }
}

/// The pose of a camera whose node has world matrix `world`.
pub fn pose(world: &Mat4) -> CameraPose {
    let eye = world.w_axis.truncate();
    let forward = (-world.z_axis.truncate()).normalize_or(Vec3::NEG_Z);
    let up = world.y_axis.truncate().normalize_or(Vec3::Y);
    CameraPose { eye, forward, up }
}
