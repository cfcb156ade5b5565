//! The `[impasto]` table: settings of the impasto lighting pass.
//!
//! This file only describes and validates the settings; it computes nothing. Every
//! field is public, has a default, and names its unit. The scene file embeds
//! [`ShadeConfig`] as its `[impasto]` table, so unknown keys are errors.

use serde::{Deserialize, Serialize};

/// How the height field is differentiated into normals.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "lowercase")]
pub enum NormalKernel {
    /// Central differences over the 4-neighbourhood (one-sided at the canvas edge).
    #[default]
    Central,
    /// The 3×3 Sobel operator, scaled so its result is also a slope per pixel.
    Sobel,
}

/// Impasto lighting settings (the scene's `[impasto]` table).
///
/// The shading model, per pixel, with `N` the surface normal, `L` the unit direction
/// towards the light, `V = (0, 0, 1)` the view direction and `H = normalize(L + V)`:
///
/// ```text
/// colour = albedo × light_color × (ambient + diffuse × max(N·L, 0) / f)
///        + light_color × specular × coverage × max(N·H, 0)^gloss
/// ```
///
/// where `f = sin(elevation)` when [`normalize_flat`](Self::normalize_flat) is on and
/// `f = 1` otherwise. With the defaults a flat, unpainted patch keeps its colour
/// (`ambient + diffuse = 1`) and relief brightens towards the light and darkens away
/// from it. The specular term is weighted by paint coverage, so bare ground stays matte.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct ShadeConfig {
    /// Whether the lighting is applied. When `false` the shaded colour equals the
    /// unshaded canvas colour exactly (normals are still computed for the `N` passes).
    /// Default: `true`.
    pub enabled: bool,
    /// Relief strength: paint height units per pixel of surface rise. Slopes are
    /// multiplied by this before normals are formed; 0 gives a flat surface.
    /// Default: `2.0`.
    pub strength: f32,
    /// Height units added per unit of canvas grain (grain is in `[0, 1]`), so thin paint
    /// shows the weave. Default: `0.15`.
    pub grain_strength: f32,
    /// Differentiation kernel, `"central"` or `"sobel"`. Default: `"central"`.
    pub kernel: NormalKernel,
    /// Direction the light comes from, in the image plane: degrees counter-clockwise
    /// from image right, so 90 is from the top and 135 from the upper left.
    /// Default: `135.0`.
    pub azimuth_deg: f32,
    /// Light height above the canvas plane in degrees, in `(0, 90]`; 90 shines straight
    /// on, small values rake across the paint. Default: `40.0`.
    pub elevation_deg: f32,
    /// Light colour as linear RGB, each component ≥ 0. Default: `[1.0, 1.0, 1.0]`.
    pub light_color: [f32; 3],
    /// Ambient (unshadowed) light factor, ≥ 0. Default: `0.3`.
    pub ambient: f32,
    /// Lambertian diffuse factor, ≥ 0. Default: `0.7`.
    pub diffuse: f32,
    /// Blinn–Phong specular factor, ≥ 0, weighted by paint coverage. Default: `0.06`.
    pub specular: f32,
    /// Blinn–Phong exponent (shininess), ≥ 1; higher is a tighter highlight.
    /// Default: `24.0`.
    pub gloss: f32,
    /// Divide the diffuse term by `sin(elevation)`, its value on a flat surface, so the
    /// light's elevation changes the relief contrast but not the overall brightness.
    /// Default: `true`.
    pub normalize_flat: bool,
    /// Passes of a `[1, 2, 1]` binomial blur over the paint height before normals are
    /// taken, 0–8. Bristle grooves narrower than a pixel alias into flicker as strokes
    /// move from frame to frame; one pass removes that while keeping ridges and the
    /// canvas grain (which is not blurred). 0 uses the raw height. Default: `1`.
    pub relief_smoothing: u32,
}

impl Default for ShadeConfig {
    fn default() -> Self {
        ShadeConfig {
            enabled: true,
            strength: 2.0,
            grain_strength: 0.15,
            kernel: NormalKernel::Central,
            azimuth_deg: 135.0,
            elevation_deg: 40.0,
            light_color: [1.0, 1.0, 1.0],
            ambient: 0.3,
            diffuse: 0.7,
            specular: 0.06,
            gloss: 24.0,
            normalize_flat: true,
            relief_smoothing: 1,
        }
    }
}

/// A bad `[impasto]` setting.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShadeError {
    /// A shading pass could not be allocated.
    #[error("{0}")]
    Memory(#[from] crate::memory::MemoryError),
    /// A field holds a value outside its range.
    #[error("impasto.{key} = {value}: expected {expected}")]
    Invalid {
        /// The key in the `[impasto]` table.
        key: &'static str,
        /// The offending value, as written.
        value: String,
        /// What the key accepts.
        expected: &'static str,
    },
    /// A canvas field does not have the canvas's shape.
    #[error("canvas.{field} is {found:?}: expected {expected:?} like canvas.volume")]
    Shape {
        /// The canvas field.
        field: &'static str,
        /// The canvas shape `(rows, cols)`.
        expected: (usize, usize),
        /// The field's shape.
        found: (usize, usize),
    },
}

fn check(
    errs: &mut Vec<ShadeError>,
    ok: bool,
    key: &'static str,
    value: f32,
    expected: &'static str,
) {
    if !ok {
        errs.push(ShadeError::Invalid {
            key,
            value: value.to_string(),
            expected,
        });
    }
}

impl ShadeConfig {
    /// These settings for a canvas whose pixels are `k` times finer than the look's
    /// reference resolution (see `[canvas] reference_resolution`): slopes are taken per
    /// pixel, so `strength` is multiplied by `k`, and the height blur's variance grows
    /// with `k²` (`relief_smoothing` passes, rounded). The same relief then lights the
    /// same at any resolution. `k = 1` returns the settings unchanged.
    pub fn at_resolution(&self, k: f32) -> ShadeConfig {
        let mut c = self.clone();
        if k != 1.0 && k.is_finite() && k > 0.0 {
            c.strength *= k;
            c.relief_smoothing = (c.relief_smoothing as f32 * k * k).round() as u32;
        }
        c
    }

    /// Checks every field's range; the error names the key and what it accepts (the
    /// first of [`problems`](Self::problems)).
    pub fn validate(&self) -> Result<(), ShadeError> {
        match self.problems().into_iter().next() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// Every field outside its range, in field order (empty when all are valid), so a
    /// scene check can report them all at once.
    pub fn problems(&self) -> Vec<ShadeError> {
        let mut errs = Vec::new();
        let nonneg = "a finite number >= 0";
        check(
            &mut errs,
            self.relief_smoothing <= 8,
            "relief_smoothing",
            self.relief_smoothing as f32,
            "0 to 8 passes",
        );
        check(
            &mut errs,
            self.strength.is_finite() && self.strength >= 0.0,
            "strength",
            self.strength,
            nonneg,
        );
        check(
            &mut errs,
            self.grain_strength.is_finite() && self.grain_strength >= 0.0,
            "grain_strength",
            self.grain_strength,
            nonneg,
        );
        check(
            &mut errs,
            self.azimuth_deg.is_finite(),
            "azimuth_deg",
            self.azimuth_deg,
            "a finite angle in degrees",
        );
        check(
            &mut errs,
            self.elevation_deg > 0.0 && self.elevation_deg <= 90.0,
            "elevation_deg",
            self.elevation_deg,
            "degrees in (0, 90]",
        );
        if let Some(&c) = self
            .light_color
            .iter()
            .find(|c| !(c.is_finite() && **c >= 0.0))
        {
            check(
                &mut errs,
                false,
                "light_color",
                c,
                "three finite numbers >= 0",
            );
        }
        check(
            &mut errs,
            self.ambient.is_finite() && self.ambient >= 0.0,
            "ambient",
            self.ambient,
            nonneg,
        );
        check(
            &mut errs,
            self.diffuse.is_finite() && self.diffuse >= 0.0,
            "diffuse",
            self.diffuse,
            nonneg,
        );
        check(
            &mut errs,
            self.specular.is_finite() && self.specular >= 0.0,
            "specular",
            self.specular,
            nonneg,
        );
        check(
            &mut errs,
            self.gloss.is_finite() && self.gloss >= 1.0,
            "gloss",
            self.gloss,
            "a finite exponent >= 1",
        );
        errs
    }
}
