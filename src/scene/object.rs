//! `[[objects]]`: what is painted and with which strokes.

use serde::{Deserialize, Serialize};

use super::animation::{Interpolation, Keyed};
use super::check::{check_rgb, check_vec};
use super::maps::MapSpec;

/// A clamped Gaussian: samples are `mean + std · N(0, 1)`, clamped to `[min, max]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Distribution {
    /// Mean.
    pub mean: f32,
    /// Standard deviation, ≥ 0. Default 0.
    #[serde(default)]
    pub std: f32,
    /// Lower clamp. Default: unbounded below (but see each attribute's own limits).
    #[serde(default = "neg_inf")]
    pub min: f32,
    /// Upper clamp. Default: unbounded above.
    #[serde(default = "pos_inf")]
    pub max: f32,
}

fn neg_inf() -> f32 {
    f32::NEG_INFINITY
}
fn pos_inf() -> f32 {
    f32::INFINITY
}

impl Distribution {
    /// A fixed value.
    pub fn constant(v: f32) -> Distribution {
        Distribution {
            mean: v,
            std: 0.0,
            min: f32::NEG_INFINITY,
            max: f32::INFINITY,
        }
    }

    /// `mean ± std`, clamped to `[min, max]`.
    pub fn new(mean: f32, std: f32, min: f32, max: f32) -> Distribution {
        Distribution {
            mean,
            std,
            min,
            max,
        }
    }

    /// Clamps `v` to the range.
    pub fn clamp(&self, v: f32) -> f32 {
        v.max(self.min).min(self.max)
    }

    pub(crate) fn validate(&self, key: &str, errs: &mut Vec<String>) {
        if !self.mean.is_finite() {
            errs.push(format!("{key}.mean: {} must be finite", self.mean));
        }
        if !(self.std >= 0.0 && self.std.is_finite()) {
            errs.push(format!(
                "{key}.std: {} must be a finite number ≥ 0",
                self.std
            ));
        }
        if self.min.is_nan() || self.max.is_nan() {
            errs.push(format!("{key}: min/max must not be NaN"));
        } else if self.min > self.max {
            errs.push(format!("{key}: min {} > max {}", self.min, self.max));
        }
    }
}

/// A clamped Gaussian over an sRGB 0–255 colour, per channel.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RgbDistribution {
    /// Mean colour, sRGB 0–255. With `color_source = "texture"` this is ignored and the
    /// texture colour is the mean.
    #[serde(default = "grey")]
    pub mean: [f32; 3],
    /// Standard deviation per channel, 0–255 units. Default 0.
    #[serde(default)]
    pub std: [f32; 3],
    /// Lower clamp per channel. Default `[0, 0, 0]`.
    #[serde(default)]
    pub min: [f32; 3],
    /// Upper clamp per channel. Default `[255, 255, 255]`.
    #[serde(default = "white")]
    pub max: [f32; 3],
}

fn grey() -> [f32; 3] {
    [128.0; 3]
}
fn white() -> [f32; 3] {
    [255.0; 3]
}

impl Default for RgbDistribution {
    fn default() -> Self {
        RgbDistribution {
            mean: grey(),
            std: [0.0; 3],
            min: [0.0; 3],
            max: white(),
        }
    }
}

impl RgbDistribution {
    pub(crate) fn validate(&self, key: &str, errs: &mut Vec<String>) {
        check_rgb(&format!("{key}.mean"), self.mean, errs);
        check_rgb(&format!("{key}.min"), self.min, errs);
        check_rgb(&format!("{key}.max"), self.max, errs);
        if self.std.iter().any(|s| !(*s >= 0.0 && s.is_finite())) {
            errs.push(format!(
                "{key}.std: {:?} must be finite numbers ≥ 0",
                self.std
            ));
        }
        for c in 0..3 {
            if self.min[c] > self.max[c] {
                errs.push(format!(
                    "{key}: min {:?} > max {:?} in channel {c}",
                    self.min, self.max
                ));
                break;
            }
        }
    }
}

/// Where a particle's base colour comes from.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "lowercase")]
pub enum ColorSource {
    /// `color.mean` for every particle (plus `color.std` jitter).
    #[default]
    Constant,
    /// The MTL `map_Kd` texture at the particle's UV (plus `color.std` jitter).
    Texture,
    /// The colour of the particle's face's material (plus `color.std` jitter): its
    /// texture at the particle's UV where it has one and the mesh has UVs, else its
    /// diffuse colour (MTL `Kd`, glTF `baseColorFactor`; both linear). The mesh must
    /// have materials.
    Material,
}

/// The units of an object's stroke `width` and `length`.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "lowercase")]
pub enum SizeUnits {
    /// Scene units: the stroke is that wide on the surface, whatever the camera.
    #[default]
    Scene,
    /// Screen pixels at the reference resolution (`[canvas] reference_resolution`, else
    /// the canvas size), on the init frame, at the visible surface's mean distance;
    /// converted to scene units once, so strokes still grow and shrink with perspective
    /// over the shot.
    Pixels,
}

/// The goal stroke direction.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OrientationSpec {
    /// Goal direction O in object space; strokes follow its projection onto the surface.
    /// Default `[0, 1, 0]`.
    #[serde(default = "y_up")]
    pub goal: [f32; 3],
    /// Standard deviation of the angular jitter within the tangent plane, degrees ≥ 0. Default 15.
    #[serde(default = "default_jitter")]
    pub jitter: f32,
    /// Largest jitter, degrees (a clamp on `|jitter sample|`), 0–180. Default 45.
    #[serde(default = "default_max_jitter")]
    pub max_jitter: f32,
}

fn y_up() -> [f32; 3] {
    [0.0, 1.0, 0.0]
}
fn default_jitter() -> f32 {
    15.0
}
fn default_max_jitter() -> f32 {
    45.0
}

impl OrientationSpec {
    pub(crate) fn validate(&self, key: &str, errs: &mut Vec<String>) {
        check_vec(&format!("{key}.goal"), self.goal, errs);
        if !(self.jitter >= 0.0 && self.jitter.is_finite()) {
            errs.push(format!(
                "{key}.jitter: {} must be a finite number ≥ 0",
                self.jitter
            ));
        }
        if !(0.0..=180.0).contains(&self.max_jitter) {
            errs.push(format!(
                "{key}.max_jitter: {} must be in 0–180",
                self.max_jitter
            ));
        }
    }
}

impl Default for OrientationSpec {
    fn default() -> Self {
        OrientationSpec {
            goal: y_up(),
            jitter: default_jitter(),
            max_jitter: default_max_jitter(),
        }
    }
}

/// One key of a rigid transform.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TransformKey {
    /// Frame of the key.
    pub frame: f32,
    /// Translation, scene units. Default zero.
    #[serde(default)]
    pub translate: [f32; 3],
    /// Rotation as XYZ Euler angles, degrees (applied X, then Y, then Z). Default zero.
    #[serde(default)]
    pub rotate: [f32; 3],
    /// Uniform scale, > 0. Default 1.
    #[serde(default = "one")]
    pub scale: f32,
}

fn one() -> f32 {
    1.0
}

/// `[objects.transform]`: an animated rigid transform (plus uniform scale), applied to the
/// mesh after loading.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TransformSpec {
    /// Keys; without keys the transform is the identity (plus any spin).
    #[serde(default)]
    pub keys: Vec<TransformKey>,
    /// Interpolation between keys. Default `linear`.
    #[serde(default = "linear")]
    pub interpolation: Interpolation,
    /// Turntable spin about +Y through the object's origin, degrees per frame, applied
    /// before the keyed transform. Default 0.
    #[serde(default)]
    pub spin: f32,
}

fn linear() -> Interpolation {
    Interpolation::Linear
}

impl TransformSpec {
    /// The object-to-scene matrix at `frame`.
    pub fn matrix(&self, frame: f32) -> glam::Mat4 {
        let it = self.interpolation;
        let k = |f: &dyn Fn(&TransformKey) -> [f32; 3]| {
            Keyed::new(
                self.keys.iter().map(|x| (x.frame, f(x))).collect(),
                [0.0; 3],
                it,
            )
        };
        let t = k(&|x| x.translate).at(frame);
        let r = k(&|x| x.rotate).at(frame);
        let s = Keyed::new(
            self.keys.iter().map(|x| (x.frame, x.scale)).collect(),
            1.0,
            it,
        )
        .at(frame);
        let rot = glam::Quat::from_euler(
            glam::EulerRot::ZYX,
            r[2].to_radians(),
            r[1].to_radians(),
            r[0].to_radians(),
        );
        let spin = glam::Quat::from_rotation_y((self.spin * frame).to_radians());
        glam::Mat4::from_scale_rotation_translation(glam::Vec3::splat(s), rot, t.into())
            * glam::Mat4::from_quat(spin)
    }
}

/// One `[[objects]]` entry.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ObjectSpec {
    /// Unique object name; seeds the object's particles, so renaming reseeds them. Required.
    pub name: String,
    /// A static OBJ file, relative to the scene. Exactly one of `mesh`, `sequence` or
    /// `gltf` is required.
    #[serde(default)]
    pub mesh: Option<String>,
    /// A per-frame OBJ pattern such as `walk/cesium_man_{frame:03}.obj` (or `####`).
    #[serde(default)]
    pub sequence: Option<String>,
    /// Added to the scene frame to get the sequence's file number. Default 0.
    #[serde(default)]
    pub frame_offset: i64,
    /// A glTF 2.0 file (`.gltf` or `.glb`), relative to the scene: the object is one of
    /// its mesh nodes in world space, with its node animation, skinning and morph
    /// targets. Scene frame N shows the animation `(N − frames.start) / frames.fps +
    /// time_offset` seconds after its first key (see docs/gltf.md).
    #[serde(default)]
    pub gltf: Option<String>,
    /// With `gltf`: the mesh node, by name (or `nodes[i]`). Default: the file's only mesh
    /// node (an error if it has several).
    #[serde(default)]
    pub node: Option<String>,
    /// With `gltf`: the animation to play, by name or index. Default: the first, if any.
    #[serde(default)]
    pub animation: Option<String>,
    /// With `gltf`: seconds added to the animation time. Default 0.
    #[serde(default)]
    pub time_offset: f32,
    /// Frame whose mesh the particles are scattered on. Default: `frames.start`.
    #[serde(default)]
    pub init_frame: Option<i64>,
    /// Brush preset name. Default `round-oil`.
    #[serde(default = "default_brush")]
    pub brush: String,
    /// Strokes per unit of surface area (scene units², at the init frame), ≥ 0. Exactly
    /// one of `density`, `strokes` and `coverage` is required.
    #[serde(default)]
    pub density: Option<f32>,
    /// About this many strokes over the whole object (its init-frame surface; back faces
    /// and hidden parts included, so fewer are painted on any frame), > 0: a density
    /// that does not depend on the model's units. Resolved once, on the init frame.
    #[serde(default)]
    pub strokes: Option<f32>,
    /// Each pixel the object covers on its init frame lies under about this many
    /// strokes, > 0: a density set by the picture, not by the model's units. A stroke
    /// counts its nominal `width × width_scale × (length + width × width_scale)` pixels;
    /// tapers, bristles and broken edges cover less, so a closed surface needs about 10–16
    /// with the bristle presets (4–6 with `stamp`). Resolved once, on the init frame, so
    /// the particle count stays fixed over the shot.
    #[serde(default)]
    pub coverage: Option<f32>,
    /// Units of `width` and `length`: `scene` or `pixels` (screen pixels at the
    /// reference resolution on the init frame; see [`SizeUnits`]). Default `scene`.
    #[serde(default)]
    pub size_units: SizeUnits,
    /// Multiplier on `density`, ≥ 0. Default 1.
    #[serde(default = "one")]
    pub density_scale: f32,
    /// Stroke width, in `size_units` (scene units by default). Clamped to > 0.
    pub width: Distribution,
    /// Stroke length, in `size_units` (scene units by default). Clamped to ≥ 0.
    pub length: Distribution,
    /// Stroke base colour.
    #[serde(default)]
    pub color: RgbDistribution,
    /// Where the base colour comes from: `constant`, `texture` or `material`. Default
    /// `constant`.
    #[serde(default)]
    pub color_source: ColorSource,
    /// Goal orientation and jitter.
    #[serde(default)]
    pub orientation: OrientationSpec,
    /// Brush pressure, 0–1. Default mean 0.8, std 0.1, clamped to [0.05, 1].
    #[serde(default = "default_pressure")]
    pub pressure: Distribution,
    /// Stroke bend: total turning of the stroke in the tangent plane, degrees. Default 0 ± 10.
    #[serde(default = "default_bend")]
    pub bend: Distribution,
    /// Diffuse reflectance multiplier of per-particle lighting, 0–4. Default 1.
    #[serde(default = "one")]
    pub diffuse: f32,
    /// Specular strength of per-particle lighting (Blinn–Phong), 0–4. Default 0.15.
    #[serde(default = "default_specular")]
    pub specular: f32,
    /// Blinn–Phong exponent, 1–10000. Default 24.
    #[serde(default = "default_shininess")]
    pub shininess: f32,
    /// Animated rigid transform. Default identity.
    #[serde(default)]
    pub transform: Option<TransformSpec>,
    /// Orientation map (a flow map): the stroke direction in the surface's UV frame.
    /// Red and green, read linearly (byte / 255, no sRGB decoding), give the direction
    /// `(2R − 1, 2G − 1)` in (U, V): +red is +U, +green is +V (OBJ `v`, up in the image).
    /// On the surface the stroke runs along `(2R − 1)·∂P/∂u + (2G − 1)·∂P/∂v`, projected
    /// onto the tangent plane, so it follows the mesh as it deforms; `orientation.jitter`
    /// and `bend` still apply. A texel within 1/16 of (0.5, 0.5), and a face whose UVs are
    /// degenerate, fall back to `orientation.goal`. Needs UVs. Default: none.
    #[serde(default)]
    pub orientation_map: Option<MapSpec>,
    /// Width map: the red channel (linear) scales each stroke's width by `range` (default
    /// `[0, 2]`: red 0.5 leaves it unchanged). Needs UVs. Default: none.
    #[serde(default)]
    pub width_map: Option<MapSpec>,
    /// Length map: the red channel (linear) scales each stroke's length by `range`
    /// (default `[0, 2]`). Needs UVs. Default: none.
    #[serde(default)]
    pub length_map: Option<MapSpec>,
    /// Density map: the red channel (linear, 0–1) is the probability of keeping each
    /// particle the scatterer places; the draw is keyed by the particle, so the kept
    /// particles' attributes do not change with the map. Needs UVs. Default: none.
    #[serde(default)]
    pub density_map: Option<MapSpec>,
    /// Mask map: the red channel (linear, 0–1); on the object, particles where it is below
    /// 0.5 are removed. In a layer, strokes fade out over the layer's `fade` around 0.5
    /// instead. Needs UVs. Default: none.
    #[serde(default)]
    pub mask_map: Option<MapSpec>,
    /// Paint layers (`[[objects.layers]]`); each paints its own particles in a global
    /// pass. Without layers the object is one layer of order 0. Default: none.
    #[serde(default)]
    pub layers: Vec<LayerSpec>,
    /// Trace strokes over the surface instead of along a straight chord: `true` or a
    /// table (see [`FollowSurface`](super::FollowSurface)). Default: off.
    #[serde(default, deserialize_with = "super::follow_surface_key")]
    #[schemars(with = "Option<super::FollowSurfaceKey>")]
    pub follow_surface: Option<super::FollowSurface>,
    /// Emissive faces, painted unlit in their own colour (light panels, signs): a table
    /// (see [`EmissionSpec`](super::EmissionSpec)); `emission = {}` makes every material
    /// with a non-black MTL `Ke` or glTF `emissiveFactor` emit. Default: none.
    #[serde(default)]
    pub emission: Option<super::EmissionSpec>,
    /// Paint every stroke of the object in its base colour, without scene lighting
    /// (no ambient, diffuse or specular term). Default false.
    #[serde(default)]
    pub unlit: bool,
}

fn default_brush() -> String {
    "round-oil".into()
}
fn default_pressure() -> Distribution {
    Distribution::new(0.8, 0.1, 0.05, 1.0)
}
fn default_bend() -> Distribution {
    Distribution::new(0.0, 10.0, -90.0, 90.0)
}
fn default_specular() -> f32 {
    0.15
}
fn default_shininess() -> f32 {
    24.0
}

impl ObjectSpec {
    /// The init frame, given the scene's first frame.
    pub fn init_frame(&self, scene_start: i64) -> i64 {
        self.init_frame.unwrap_or(scene_start)
    }

    /// The object-to-scene matrix at `frame`.
    pub fn matrix(&self, frame: i64) -> glam::Mat4 {
        self.transform
            .as_ref()
            .map_or(glam::Mat4::IDENTITY, |t| t.matrix(frame as f32))
    }

    pub(crate) fn validate(&self, key: &str, errs: &mut Vec<String>) {
        if self.name.trim().is_empty() {
            errs.push(format!("{key}.name: must not be empty"));
        }
        let given: Vec<&str> = [
            ("mesh", self.mesh.is_some()),
            ("sequence", self.sequence.is_some()),
            ("gltf", self.gltf.is_some()),
        ]
        .into_iter()
        .filter_map(|(k, set)| set.then_some(k))
        .collect();
        match given.as_slice() {
            [] => errs.push(format!(
                "{key}: needs `mesh` (a static OBJ), `sequence` (a per-frame OBJ pattern) or `gltf` (a glTF file)"
            )),
            [_] => {}
            _ => errs.push(format!(
                "{key}: give one of `mesh`, `sequence` or `gltf`, not {}",
                given.iter().map(|k| format!("`{k}`")).collect::<Vec<_>>().join(" and ")
            )),
        }
        if let (None, Some(p)) = (&self.mesh, &self.sequence) {
            if !crate::frames::pattern_has_frame(p) {
                errs.push(format!(
                    "{key}.sequence: `{p}` has no frame field (`####` or `{{frame:03}}`)"
                ));
            }
        }
        if self.gltf.is_none() {
            for (k, set) in [
                ("node", self.node.is_some()),
                ("animation", self.animation.is_some()),
                ("time_offset", self.time_offset != 0.0),
            ] {
                if set {
                    errs.push(format!("{key}.{k}: only applies to a `gltf` object"));
                }
            }
        }
        if !self.time_offset.is_finite() {
            errs.push(format!(
                "{key}.time_offset: {} must be a finite number of seconds",
                self.time_offset
            ));
        }
        let targets = [
            ("density", self.density),
            ("strokes", self.strokes),
            ("coverage", self.coverage),
        ];
        let given: Vec<&str> = targets
            .iter()
            .filter(|(_, v)| v.is_some())
            .map(|(k, _)| *k)
            .collect();
        let layers_give_all = !self.layers.is_empty()
            && self
                .layers
                .iter()
                .all(|l| l.density.is_some() || l.strokes.is_some() || l.coverage.is_some());
        match given.len() {
            0 if layers_give_all => {}
            0 => errs.push(format!(
                "{key}: give the stroke density as one of `density`, `strokes` or `coverage`{}",
                if self.layers.is_empty() {
                    ""
                } else {
                    " (on the object, or on every layer)"
                }
            )),
            1 => {}
            _ => errs.push(format!(
                "{key}: `{}` are alternatives; give only one",
                given.join("` and `")
            )),
        }
        for (k, v) in targets {
            match v {
                Some(v) if k == "density" && !(v >= 0.0 && v.is_finite()) => {
                    errs.push(format!("{key}.density: {v} must be a finite number ≥ 0"))
                }
                Some(v) if k != "density" && !(v > 0.0 && v.is_finite()) => {
                    errs.push(format!("{key}.{k}: {v} must be a finite number > 0"))
                }
                _ => {}
            }
        }
        if !(self.density_scale >= 0.0 && self.density_scale.is_finite()) {
            errs.push(format!(
                "{key}.density_scale: {} must be a finite number ≥ 0",
                self.density_scale
            ));
        }
        self.width.validate(&format!("{key}.width"), errs);
        self.length.validate(&format!("{key}.length"), errs);
        self.pressure.validate(&format!("{key}.pressure"), errs);
        self.bend.validate(&format!("{key}.bend"), errs);
        self.color.validate(&format!("{key}.color"), errs);
        self.orientation
            .validate(&format!("{key}.orientation"), errs);
        self.validate_layers(key, errs);
        for (n, v, lo, hi) in [
            ("diffuse", self.diffuse, 0.0, 4.0),
            ("specular", self.specular, 0.0, 4.0),
            ("shininess", self.shininess, 1.0, 10000.0),
        ] {
            if !(lo..=hi).contains(&v) {
                errs.push(format!("{key}.{n}: {v} is outside {lo}–{hi}"));
            }
        }
        if let Some(f) = &self.follow_surface {
            f.validate(&format!("{key}.follow_surface"), errs);
        }
        if let Some(e) = &self.emission {
            e.validate(&format!("{key}.emission"), errs);
        }
        if let Some(t) = &self.transform {
            if t.keys.windows(2).any(|w| w[1].frame <= w[0].frame) {
                errs.push(format!(
                    "{key}.transform.keys: key frames must strictly increase"
                ));
            }
            for (i, k) in t.keys.iter().enumerate() {
                check_vec(
                    &format!("{key}.transform.keys[{i}].translate"),
                    k.translate,
                    errs,
                );
                check_vec(&format!("{key}.transform.keys[{i}].rotate"), k.rotate, errs);
                if !(k.scale > 0.0 && k.scale.is_finite()) {
                    errs.push(format!(
                        "{key}.transform.keys[{i}].scale: {} must be > 0",
                        k.scale
                    ));
                }
            }
            if !t.spin.is_finite() {
                errs.push(format!("{key}.transform.spin: must be finite"));
            }
        }
    }
}

/// One `[[objects.layers]]` entry: a paint layer of its object. Every key but `name` and
/// `order` is optional; a key left out is the object's.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LayerSpec {
    /// Layer name, unique within the object; seeds the layer's particles (with the
    /// object's name), so adding, removing or editing another layer never changes this
    /// layer's strokes, and renaming it reseeds it. Required.
    pub name: String,
    /// Global painting pass, an integer: every layer of order 0 of every object paints
    /// first (far to near within the pass), then every layer of the next order, and so
    /// on. An object without layers paints in pass 0. Required.
    pub order: i64,
    /// Brush preset name. Default: the object's.
    #[serde(default)]
    pub brush: Option<String>,
    /// Strokes per unit of surface area, ≥ 0. A layer that gives one of `density`,
    /// `strokes` and `coverage` uses it; one that gives none takes the object's.
    #[serde(default)]
    pub density: Option<f32>,
    /// About this many strokes over the object, > 0 (see the object's key).
    #[serde(default)]
    pub strokes: Option<f32>,
    /// About this many strokes over each covered pixel, > 0 (see the object's key).
    #[serde(default)]
    pub coverage: Option<f32>,
    /// Multiplier on `density`, ≥ 0. Default: the object's.
    #[serde(default)]
    pub density_scale: Option<f32>,
    /// Units of the layer's `width` and `length` (its own or the object's): `scene` or
    /// `pixels`. Default: the object's.
    #[serde(default)]
    pub size_units: Option<SizeUnits>,
    /// Stroke width, in `size_units`. Default: the object's.
    #[serde(default)]
    pub width: Option<Distribution>,
    /// Stroke length, in `size_units`. Default: the object's.
    #[serde(default)]
    pub length: Option<Distribution>,
    /// Stroke base colour. Default: the object's.
    #[serde(default)]
    pub color: Option<RgbDistribution>,
    /// Where the base colour comes from. Default: the object's.
    #[serde(default)]
    pub color_source: Option<ColorSource>,
    /// Goal orientation and jitter (the whole table). Default: the object's.
    #[serde(default)]
    pub orientation: Option<OrientationSpec>,
    /// Brush pressure, 0–1. Default: the object's.
    #[serde(default)]
    pub pressure: Option<Distribution>,
    /// Stroke bend, degrees. Default: the object's.
    #[serde(default)]
    pub bend: Option<Distribution>,
    /// Diffuse multiplier of the per-particle lighting, 0–4. Default: the object's.
    #[serde(default)]
    pub diffuse: Option<f32>,
    /// Specular strength, 0–4. Default: the object's.
    #[serde(default)]
    pub specular: Option<f32>,
    /// Blinn–Phong exponent, 1–10000. Default: the object's.
    #[serde(default)]
    pub shininess: Option<f32>,
    /// Lower light threshold: the layer paints only where the particle's diffuse light
    /// is above it. The diffuse light is `render.ambient` plus, for every light,
    /// `max(0, N·L) × intensity × luminance(colour)` (with the point lights' fall-off),
    /// before the object's `diffuse` factor and base colour: 1 is a surface facing a
    /// white light of intensity 1 squarely with no ambient. It is evaluated on every
    /// frame. Default: none (no lower limit).
    #[serde(default)]
    pub light_min: Option<f32>,
    /// Upper light threshold (same units as `light_min`): the layer paints only where the
    /// diffuse light is below it, for shadow layers. Default: none (no upper limit).
    #[serde(default)]
    pub light_max: Option<f32>,
    /// Width of the band over which a stroke fades in or out at a light threshold and at
    /// the `mask_map`'s 0.5 level, centred on the threshold, in the threshold's units
    /// (light, or mask value 0–1), ≥ 0. The stroke's opacity is scaled by a smoothstep
    /// over the band, so strokes never switch on and off. Default 0.1.
    #[serde(default = "default_fade")]
    pub fade: f32,
    /// Orientation map for this layer (see the object's key). Default: the object's.
    #[serde(default)]
    pub orientation_map: Option<MapSpec>,
    /// Width map for this layer. Default: the object's.
    #[serde(default)]
    pub width_map: Option<MapSpec>,
    /// Length map for this layer. Default: the object's.
    #[serde(default)]
    pub length_map: Option<MapSpec>,
    /// Density map for this layer. Default: the object's.
    #[serde(default)]
    pub density_map: Option<MapSpec>,
    /// Mask map for this layer; in a layer the mask fades strokes over `fade` around
    /// mask value 0.5 instead of removing them. Default: the object's.
    #[serde(default)]
    pub mask_map: Option<MapSpec>,
}

fn default_fade() -> f32 {
    0.1
}
