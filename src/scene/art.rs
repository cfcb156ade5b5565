//! Art-direction keys: strokes that follow the form, light panels, backgrounds.
//!
//! These are the scene-file tables of issue 17 that change how strokes are laid and
//! coloured without changing what is painted: `follow_surface` (an object's strokes
//! traced over its surface instead of along a straight chord), `emission` / `unlit`
//! (faces that paint their colour without shading) and `[background]` (a plate image
//! or gradient under the paint, and strokes on a camera-facing plane at infinity).
//! Each setting is a struct of its own so that other tables (paint layers) can embed
//! it. Like the rest of the scene, this module only describes: it parses and checks
//! values, and never loads a mesh or an image.

use serde::{Deserialize, Deserializer, Serialize};

use super::check::check_rgb;
use super::{Distribution, RgbDistribution};

/// `follow_surface`: strokes traced over the surface.
///
/// Written `follow_surface = true` (the defaults below) or as a table,
/// `follow_surface = { points = 12, max_turn = 60 }`. The stroke starts at its particle
/// (its face and barycentric coordinates on the current frame's mesh), walks along the
/// goal orientation projected into each triangle it crosses, steps over triangle edges
/// into the neighbouring face, and is projected to the screen as a polyline of `points`
/// points. Between steering points the walk goes straight on the surface (unfolded over
/// each edge, a geodesic); at each of them it turns towards the goal direction by at
/// most `max_turn / (points − 1)` degrees. The path is traced again every frame from the
/// same surface point, so it stays on the surface as it moves and deforms. A walk that
/// reaches a boundary edge, a non-manifold edge (one shared by more than two faces) or a
/// degenerate face stops there: the rest of its points coincide with the last one.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FollowSurface {
    /// Whether strokes are traced (`false` is the same as leaving the key out). Default true.
    #[serde(default = "yes")]
    pub enabled: bool,
    /// Points per traced path, 2–64 (replaces `render.stroke_points` for this object).
    /// Default 8.
    #[serde(default = "default_points")]
    pub points: u32,
    /// Curvature limit: the most a path may turn, over its whole length, away from a
    /// straight line on the surface towards its goal direction, in degrees per stroke
    /// length, 0–3600 (so `max_turn / (points − 1)` degrees per step). 0 walks straight
    /// on (a geodesic: a great circle on a sphere); large values follow the projected
    /// goal at every step. Default 90.
    #[serde(default = "default_max_turn")]
    pub max_turn: f32,
}

fn yes() -> bool {
    true
}
fn default_points() -> u32 {
    8
}
fn default_max_turn() -> f32 {
    90.0
}

impl Default for FollowSurface {
    fn default() -> Self {
        FollowSurface {
            enabled: true,
            points: default_points(),
            max_turn: default_max_turn(),
        }
    }
}

impl FollowSurface {
    /// Reports out-of-range values under `key` (e.g. `objects[0] (spot).follow_surface`).
    pub(crate) fn validate(&self, key: &str, errs: &mut Vec<String>) {
        if !(2..=64).contains(&self.points) {
            errs.push(format!("{key}.points: {} is outside 2–64", self.points));
        }
        if !(0.0..=3600.0).contains(&self.max_turn) {
            errs.push(format!(
                "{key}.max_turn: {} is outside 0–3600 degrees",
                self.max_turn
            ));
        }
    }
}

/// The two spellings of `follow_surface`, for the generated reference only (parsing
/// goes through [`follow_surface_key`], whose errors name the table's bad key).
#[derive(schemars::JsonSchema)]
#[serde(untagged)]
#[allow(dead_code)]
pub(crate) enum FollowSurfaceKey {
    /// `true` (the defaults) or `false` (off).
    Switch(bool),
    /// The settings.
    Settings(FollowSurface),
}

/// Parses `follow_surface = true | false | { … }` into the settings (`None` when off).
/// Embed with `#[serde(default, deserialize_with = "follow_surface_key")]` and
/// `#[schemars(with = "Option<FollowSurfaceKey>")]`.
pub(crate) fn follow_surface_key<'de, D: Deserializer<'de>>(
    d: D,
) -> Result<Option<FollowSurface>, D::Error> {
    struct V;
    impl<'de> serde::de::Visitor<'de> for V {
        type Value = Option<FollowSurface>;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("true, false or a table { points, max_turn }")
        }
        fn visit_bool<E: serde::de::Error>(self, b: bool) -> Result<Self::Value, E> {
            Ok(b.then(FollowSurface::default))
        }
        fn visit_map<A: serde::de::MapAccess<'de>>(self, map: A) -> Result<Self::Value, A::Error> {
            let s = FollowSurface::deserialize(serde::de::value::MapAccessDeserializer::new(map))?;
            Ok(s.enabled.then_some(s))
        }
    }
    d.deserialize_any(V)
}

/// `emission`: faces that paint their own colour, unlit (light panels, signs).
///
/// An emissive face's strokes take no scene lighting at all (no ambient, diffuse or
/// specular term): they are painted in their colour as it is. Which faces emit is
/// decided by material: by default every material with a non-zero emission colour
/// (MTL `Ke`, glTF `emissiveFactor`); `materials` names them instead (for files that
/// mark their lights otherwise, such as the Cornell box's `light` with `Ka 20 20 20`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EmissionSpec {
    /// Names of the materials that emit. Default: every material whose emission colour
    /// (`Ke`, `emissiveFactor`) is not black.
    #[serde(default)]
    pub materials: Option<Vec<String>>,
    /// The colour emissive faces paint, sRGB 0–255 (plus the object's `color.std`
    /// jitter). Default: the material's emission colour scaled so that its brightest
    /// channel is at most 1 (HDR values such as `Ke 17 12 4` keep their hue), or, for a
    /// material that emits black, its base colour (as `color_source` gives it).
    #[serde(default)]
    pub color: Option<[f32; 3]>,
}

impl EmissionSpec {
    /// Reports bad values under `key`.
    pub(crate) fn validate(&self, key: &str, errs: &mut Vec<String>) {
        if let Some(c) = self.color {
            check_rgb(&format!("{key}.color"), c, errs);
        }
        if let Some(m) = &self.materials {
            if m.iter().any(|n| n.trim().is_empty()) {
                errs.push(format!("{key}.materials: material names must not be empty"));
            }
        }
    }
}

/// How a background plate image is laid on the canvas.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "lowercase")]
pub enum PlateFit {
    /// Scaled, keeping its aspect, to cover the whole canvas; what overhangs is cropped
    /// (centred).
    #[default]
    Fill,
    /// Scaled, keeping its aspect, to fit inside the canvas (centred); the bands it
    /// leaves show the gradient (`top`/`bottom`) or else `canvas.ground`.
    Fit,
    /// Stretched to the canvas, aspect ignored.
    Stretch,
}

/// `[background]`: what lies behind every object.
///
/// Without this table the canvas ground (`canvas.ground`) is the background, as before.
/// With it, a plate lies under all the paint: the image `plate` (sRGB-decoded, laid by
/// `fit`), or else the vertical gradient from `top` to `bottom` (mixed in linear light).
/// `[background.paint]` adds painted background strokes on a camera-facing plane at
/// infinity: they sample the plate image, or else the gradient, at their centre, take no
/// lighting, and are painted before every object's strokes. Their sizes are fractions of
/// the canvas height, so the background looks the same at any resolution.
///
/// ```toml
/// [background]
/// top = [96, 128, 170]
/// bottom = [222, 200, 160]
///
/// [background.paint]
/// brush = "flat-oil"
/// density = 300
/// width = { mean = 0.03, std = 0.006 }
/// length = { mean = 0.09, std = 0.02 }
/// ```
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BackgroundSpec {
    /// A plate image (PNG, JPEG, …), relative to the scene file. Default none.
    #[serde(default)]
    pub plate: Option<String>,
    /// How the plate image is laid on the canvas: `fill`, `fit` or `stretch`. Default `fill`.
    #[serde(default)]
    pub fit: PlateFit,
    /// Gradient colour at the top of the canvas, sRGB 0–255. Default: `bottom` (or none).
    #[serde(default)]
    pub top: Option<[f32; 3]>,
    /// Gradient colour at the bottom of the canvas, sRGB 0–255. Default: `top` (or none).
    #[serde(default)]
    pub bottom: Option<[f32; 3]>,
    /// Painted background strokes. Default: none (the plate shows bare).
    #[serde(default)]
    pub paint: Option<BackgroundPaint>,
}

impl BackgroundSpec {
    /// The gradient's `(top, bottom)` sRGB colours, if either is given.
    pub fn gradient(&self) -> Option<([f32; 3], [f32; 3])> {
        match (self.top, self.bottom) {
            (None, None) => None,
            (t, b) => {
                let t = t.or(b).unwrap_or_default();
                Some((t, b.unwrap_or(t)))
            }
        }
    }

    pub(crate) fn validate(&self, errs: &mut Vec<String>) {
        for (k, c) in [("top", self.top), ("bottom", self.bottom)] {
            if let Some(c) = c {
                check_rgb(&format!("background.{k}"), c, errs);
            }
        }
        if let Some(p) = &self.plate {
            if p.trim().is_empty() {
                errs.push("background.plate: must not be empty".into());
            }
        }
        if self.plate.is_none() && self.gradient().is_none() {
            errs.push(
                "background: give a `plate` image or gradient colours (`top`, `bottom`)".into(),
            );
        }
        if let Some(p) = &self.paint {
            p.validate("background.paint", errs);
        }
    }
}

/// `[background.paint]`: strokes on a camera-facing plane at infinity.
///
/// Strokes sit on a jittered grid over the canvas, one per cell, every attribute drawn
/// from a generator keyed by the scene seed and the cell, so they are the same on every
/// frame and whatever the thread count. Lengths, widths and densities are measured with
/// the canvas height as 1.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BackgroundPaint {
    /// Brush preset name. Default `round-oil`.
    #[serde(default = "default_brush")]
    pub brush: String,
    /// Strokes per unit area, the canvas height being 1 (a 16:9 canvas has area 1.78),
    /// > 0 and at most 100000. Default 400.
    #[serde(default = "default_density")]
    pub density: f32,
    /// Stroke width, fraction of the canvas height. Clamped to > 0. Default 0.03 ± 0.005.
    #[serde(default = "default_width")]
    pub width: Distribution,
    /// Stroke length, fraction of the canvas height. Clamped to ≥ 0. Default 0.08 ± 0.015.
    #[serde(default = "default_length")]
    pub length: Distribution,
    /// Colour jitter around the sampled colour: only `std`, `min` and `max` are used
    /// (sRGB 0–255 units). Default no jitter.
    #[serde(default)]
    pub color: RgbDistribution,
    /// Stroke direction on the screen, degrees counter-clockwise from the canvas's
    /// horizontal. Default 0.
    #[serde(default)]
    pub angle: f32,
    /// Standard deviation of the direction, degrees ≥ 0. Default 12.
    #[serde(default = "default_jitter")]
    pub jitter: f32,
    /// Brush pressure, 0–1. Default mean 0.8, std 0.1, clamped to [0.05, 1].
    #[serde(default = "default_pressure")]
    pub pressure: Distribution,
    /// Stroke bend: total turning along the stroke, degrees. Default 0 ± 10.
    #[serde(default = "default_bend")]
    pub bend: Distribution,
}

fn default_brush() -> String {
    "round-oil".into()
}
fn default_density() -> f32 {
    400.0
}
fn default_width() -> Distribution {
    Distribution::new(0.03, 0.005, 0.002, 0.2)
}
fn default_length() -> Distribution {
    Distribution::new(0.08, 0.015, 0.0, 0.5)
}
fn default_jitter() -> f32 {
    12.0
}
fn default_pressure() -> Distribution {
    Distribution::new(0.8, 0.1, 0.05, 1.0)
}
fn default_bend() -> Distribution {
    Distribution::new(0.0, 10.0, -90.0, 90.0)
}

impl Default for BackgroundPaint {
    fn default() -> Self {
        BackgroundPaint {
            brush: default_brush(),
            density: default_density(),
            width: default_width(),
            length: default_length(),
            color: RgbDistribution::default(),
            angle: 0.0,
            jitter: default_jitter(),
            pressure: default_pressure(),
            bend: default_bend(),
        }
    }
}

impl BackgroundPaint {
    pub(crate) fn validate(&self, key: &str, errs: &mut Vec<String>) {
        if !(self.density > 0.0 && self.density <= 100_000.0) {
            errs.push(format!(
                "{key}.density: {} must be > 0 and at most 100000",
                self.density
            ));
        }
        self.width.validate(&format!("{key}.width"), errs);
        self.length.validate(&format!("{key}.length"), errs);
        self.pressure.validate(&format!("{key}.pressure"), errs);
        self.bend.validate(&format!("{key}.bend"), errs);
        self.color.validate(&format!("{key}.color"), errs);
        if !self.angle.is_finite() {
            errs.push(format!("{key}.angle: must be finite"));
        }
        if !(self.jitter >= 0.0 && self.jitter.is_finite()) {
            errs.push(format!(
                "{key}.jitter: {} must be a finite number ≥ 0",
                self.jitter
            ));
        }
    }
}
