//! `KHR_lights_punctual` lights: directional, point and spot, placed by their nodes.
//!
//! A punctual light shines down its node's local −Z from the node's origin. Colours are
//! linear RGB; intensities are the file's photometric units (candela for point and spot
//! lights, lux for directional ones), which the scene's unitless intensities do not
//! share, so a caller that turns these into scene lights has to choose a scale.
//!
//! This file reads and places lights; it must not decide how impasto shades with them.

use glam::{Mat4, Vec3};

/// The kind of a punctual light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightKind {
    /// Parallel light along the node's −Z.
    Directional,
    /// Light from the node's origin in every direction.
    Point,
    /// A cone of light along −Z, with its inner and outer half-angles in radians.
    Spot {
        /// Inner cone half-angle.
        inner: f32,
        /// Outer cone half-angle.
        outer: f32,
    },
}

/// A light as the file gives it.
#[derive(Clone, Debug, PartialEq)]
pub struct Light {
    /// Its name, or `lights[i]`.
    pub name: String,
    /// Its kind.
    pub kind: LightKind,
    /// Linear RGB colour.
    pub color: [f32; 3],
    /// Intensity in the file's units.
    pub intensity: f32,
    /// Range, if limited.
    pub range: Option<f32>,
}

/// Every light of the document's `KHR_lights_punctual` extension.
pub fn read_all(doc: &gltf::Document) -> Vec<Light> {
    use gltf::khr_lights_punctual::Kind;
    doc.lights()
        .into_iter()
        .flatten()
        .map(|l| Light {
            name: l
                .name()
                .map_or_else(|| format!("lights[{}]", l.index()), String::from),
            kind: match l.kind() {
                Kind::Directional => LightKind::Directional,
                Kind::Point => LightKind::Point,
                Kind::Spot {
                    inner_cone_angle,
                    outer_cone_angle,
                } => LightKind::Spot {
                    inner: inner_cone_angle,
                    outer: outer_cone_angle,
                },
            },
            color: l.color(),
            intensity: l.intensity(),
            range: l.range(),
        })
        .collect()
}

/// The position and unit direction of a light whose node has world matrix `world`.
pub fn place(world: &Mat4) -> (Vec3, Vec3) {
    (
        world.w_axis.truncate(),
        (-world.z_axis.truncate()).normalize_or(Vec3::NEG_Z),
    )
}
