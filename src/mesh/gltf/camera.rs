//! glTF cameras: perspective and orthographic projections placed by their (animated)
//! nodes.
//!
//! A glTF camera looks down its node's local −Z with +Y up. A perspective camera gives a
//! vertical field of view and a near plane, an orthographic one the half-height `ymag` of
//! its view (and the half-width `xmag`) and a near plane. The canvas sets the aspect
//! ratio, so a file's `aspectRatio` (or `xmag / ymag`) is reported but not imposed, and
//! `zfar` is not used: nothing is clipped far away.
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

/// An orthographic camera as the file gives it.
#[derive(Clone, Debug, PartialEq)]
pub struct Orthographic {
    /// Half the view's width, scene units.
    pub xmag: f32,
    /// Half the view's height, scene units.
    pub ymag: f32,
    /// Near plane distance (may be 0).
    pub znear: f32,
    /// Far plane distance.
    pub zfar: f32,
}

/// A glTF camera's projection.
#[derive(Clone, Debug, PartialEq)]
pub enum Projection {
    /// `cameras[i].perspective`.
    Perspective(Perspective),
    /// `cameras[i].orthographic`.
    Orthographic(Orthographic),
}

impl Projection {
    /// Width over height, if the file implies one (`aspectRatio`, or `xmag / ymag`).
    pub fn aspect(&self) -> Option<f32> {
        match self {
            Projection::Perspective(p) => p.aspect,
            Projection::Orthographic(o) => Some(o.xmag / o.ymag),
        }
    }

    /// The near plane distance.
    pub fn znear(&self) -> f32 {
        match self {
            Projection::Perspective(p) => p.znear,
            Projection::Orthographic(o) => o.znear,
        }
    }

    /// `perspective` or `orthographic`.
    pub fn kind(&self) -> &'static str {
        match self {
            Projection::Perspective(_) => "perspective",
            Projection::Orthographic(_) => "orthographic",
        }
    }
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
pub fn read(file: &str, doc: &gltf::Document, index: usize) -> Result<Projection, GltfError> {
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
            Ok(Projection::Perspective(c))
        }
        gltf::camera::Projection::Orthographic(o) => {
            let c = Orthographic {
                xmag: o.xmag().abs(),
                ymag: o.ymag().abs(),
                znear: o.znear(),
                zfar: o.zfar(),
            };
            let mag_ok = |m: f32| m > 0.0 && m.is_finite();
            if !(mag_ok(c.xmag) && mag_ok(c.ymag) && c.znear >= 0.0 && c.znear.is_finite()) {
                return Err(GltfError::Invalid(format!(
                    "{file}: cameras[{index}].orthographic: xmag {} and ymag {} must be non-zero and finite, znear {} at least 0",
                    o.xmag(),
                    o.ymag(),
                    c.znear
                )));
            }
            Ok(Projection::Orthographic(c))
        }
    }
}

/// The pose of a camera whose node has world matrix `world`.
pub fn pose(world: &Mat4) -> CameraPose {
    let eye = world.w_axis.truncate();
    let forward = (-world.z_axis.truncate()).normalize_or(Vec3::NEG_Z);
    let up = world.y_axis.truncate().normalize_or(Vec3::Y);
    CameraPose { eye, forward, up }
}
