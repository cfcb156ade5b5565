//! Per-particle lighting: the colour a stroke is painted with.
//!
//! Each stroke takes one colour, its particle's base colour lit at the particle's
//! surface point by the scene's lights: ambient plus Lambert diffuse plus Blinn–Phong
//! specular, with the object's `diffuse`, `specular` and `shininess`. The colour is then
//! rounded to 8-bit sRGB ([`quantize`]), which is what a Painter script can store, so
//! the raster compositor and a replayed script paint exactly the same colour. The paint
//! relief is lit later, on the canvas, by [`crate::shade`]; this is the 3D scene's light.

use glam::Vec3;

use crate::color::srgb8_to_linear;
use crate::scene::{LightKind, LightSpec, ObjectSpec};

/// One scene light, ready to evaluate.
struct Light {
    kind: LightKind,
    /// Towards the light (directional).
    dir: Vec3,
    pos: Vec3,
    /// Linear RGB colour times intensity.
    color: [f32; 3],
}

/// A frame's lights and ambient term.
pub(crate) struct Lighting {
    lights: Vec<Light>,
    ambient: f32,
}

impl Lighting {
    /// The scene's `lights` with the `render.ambient` term `ambient`.
    pub(crate) fn new(lights: &[LightSpec], ambient: f32) -> Lighting {
        let lights = lights
            .iter()
            .map(|l| Light {
                // Resolved lights all have a kind (preflight requires one without
                // `gltf`; a glTF light's comes from the file).
                kind: l.kind.unwrap_or(LightKind::Directional),
                dir: -Vec3::from(l.direction).normalize_or(Vec3::NEG_Y),
                pos: Vec3::from(l.position),
                color: srgb8_to_linear(l.color).map(|c| c * l.intensity),
            })
            .collect();
        Lighting { lights, ambient }
    }

    /// Ambient + Lambert + Blinn–Phong on the particle's base colour `base`, at surface
    /// point `pos` with normal `n`, seen along `to_eye`, with `surface`'s factors.
    pub(crate) fn shade(
        &self,
        surface: &ObjectSpec,
        base: [f32; 3],
        pos: Vec3,
        n: Vec3,
        to_eye: Vec3,
    ) -> [f32; 3] {
        let mut diffuse = [self.ambient; 3];
        let mut spec = [0.0f32; 3];
        for l in &self.lights {
            let (to_light, atten) = match l.kind {
                LightKind::Directional => (l.dir, 1.0),
                LightKind::Point => {
                    let d = l.pos - pos;
                    (d.normalize_or_zero(), 1.0 / d.length_squared().max(1e-6))
                }
            };
            let ndl = n.dot(to_light).max(0.0);
            let h = (to_light + to_eye).normalize_or_zero();
            let s = if ndl > 0.0 {
                n.dot(h).max(0.0).powf(surface.shininess)
            } else {
                0.0
            };
            for c in 0..3 {
                diffuse[c] += surface.diffuse * ndl * l.color[c] * atten;
                spec[c] += surface.specular * s * l.color[c] * atten;
            }
        }
        std::array::from_fn(|c| (base[c] * diffuse[c] + spec[c]).clamp(0.0, 1.0))
    }
}

impl Lighting {
    /// The diffuse light reaching surface point `pos` with normal `n` (the value a
    /// layer's `light_min` and `light_max` threshold): the ambient term plus, for every
    /// light, `max(0, N·L)` times its intensity times its colour's luminance (Rec. 709
    /// weights, linear), with the point lights' inverse-square fall-off.
    pub(crate) fn irradiance(&self, pos: Vec3, n: Vec3) -> f32 {
        let mut e = self.ambient;
        for l in &self.lights {
            let (to_light, atten) = match l.kind {
                LightKind::Directional => (l.dir, 1.0),
                LightKind::Point => {
                    let d = l.pos - pos;
                    (d.normalize_or_zero(), 1.0 / d.length_squared().max(1e-6))
                }
            };
            let lum = 0.2126 * l.color[0] + 0.7152 * l.color[1] + 0.0722 * l.color[2];
            e += n.dot(to_light).max(0.0) * lum * atten;
        }
        e
    }
}

/// Rounds a linear colour to the nearest 8-bit sRGB value, as a Painter script stores it,
/// so the raster path and the script path see exactly the same colour.
/// (Through [`crate::color::Srgb8`]: the same values as
/// `srgb8_to_linear(c.map(|v| linear_to_srgb8(v) as f32))`, without `powf`.)
pub fn quantize(c: [f32; 3]) -> [f32; 3] {
    let lut = crate::color::Srgb8::get();
    c.map(|v| lut.decode(lut.encode(v)))
}
