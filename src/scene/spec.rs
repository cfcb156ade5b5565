//! The scene file's top-level tables, as serde structs.
//!
//! Every struct denies unknown fields and documents each key's unit and default; the
//! scene reference in `docs/scene.md` is generated from these doc comments' source
//! (see `scene::reference`).

use serde::{Deserialize, Serialize};

use super::animation::{Interpolation, Keyed};
use super::check::{check_rgb, check_vec};
use super::object::ObjectSpec;

/// Largest accepted canvas side, in pixels.
pub const MAX_CANVAS_SIDE: u32 = 16384;
/// Largest accepted canvas area, in pixels (a 16K × 8K canvas, about 2 GiB of paint state).
pub const MAX_CANVAS_PIXELS: u64 = 1 << 27;

/// The whole scene file.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// Global random seed. Default 1.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Output path pattern, relative to the scene file; `####` or `{frame:04}` is the
    /// zero-padded frame number. Default `out/frame.####.png`.
    #[serde(default = "default_output")]
    pub output: String,
    /// Extra folders of brush preset files, relative to the scene file. Default none.
    #[serde(default)]
    pub brush_dirs: Vec<String>,
    /// The canvas.
    pub canvas: CanvasSpec,
    /// The frame range and rate.
    pub frames: FramesSpec,
    /// The camera.
    pub camera: CameraSpec,
    /// Scene lights, applied per particle. Default: none (ambient only).
    #[serde(default)]
    pub lights: Vec<LightSpec>,
    /// Per-particle lighting and culling settings.
    #[serde(default)]
    pub render: RenderSpec,
    /// Impasto lighting of the paint height field.
    #[serde(default)]
    pub impasto: crate::shade::ShadeConfig,
    /// The objects to paint.
    #[serde(default)]
    pub objects: Vec<ObjectSpec>,
    /// What lies behind the objects: a plate image or gradient, and painted background
    /// strokes. Default: none (the bare `canvas.ground`).
    #[serde(default)]
    pub background: Option<super::BackgroundSpec>,
}

fn default_seed() -> u64 {
    1
}

fn default_output() -> String {
    "out/frame.####.png".into()
}

/// `[canvas]`: the painting surface.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CanvasSpec {
    /// Width in pixels, 1 to 16384. Required.
    pub width: u32,
    /// Height in pixels, 1 to 16384. Required. Width × height is at most 2^27.
    pub height: u32,
    /// Ground (primer) colour, sRGB 0–255. Default `[204, 194, 173]`, a warm off-white.
    #[serde(default = "default_ground")]
    pub ground: [f32; 3],
    /// The canvas weave or paper tooth (`[canvas.grain]`). Default: a fine weave.
    #[serde(default)]
    pub grain: crate::canvas::GrainConfig,
    /// `[width, height]` in pixels of the resolution the look is authored at. Every size
    /// the look gives in pixels (the grain's `scale`, bristle spacing, paint depletion
    /// per pixel, relief slopes and smoothing) is scaled by `k = √(w·h / (rw·rh))` when
    /// the canvas is `w × h`, so a 1920×1080 look-dev render and the 3840×2160 final
    /// show the same painting at their sizes. Each side 1 to 16384. Default: none, the
    /// canvas's own size (`k = 1`).
    #[serde(default)]
    pub reference_resolution: Option<[u32; 2]>,
}

fn default_ground() -> [f32; 3] {
    [204.0, 194.0, 173.0]
}

impl CanvasSpec {
    pub(crate) fn validate(&self, errs: &mut Vec<String>) {
        for (k, v) in [("width", self.width), ("height", self.height)] {
            if v == 0 || v > MAX_CANVAS_SIDE {
                errs.push(format!(
                    "canvas.{k}: {v} px is outside 1..={MAX_CANVAS_SIDE}"
                ));
            }
        }
        let px = self.width as u64 * self.height as u64;
        if px > MAX_CANVAS_PIXELS {
            errs.push(format!(
                "canvas: {}×{} = {px} pixels exceeds the limit of {MAX_CANVAS_PIXELS}",
                self.width, self.height
            ));
        }
        check_rgb("canvas.ground", self.ground, errs);
        if let Some([rw, rh]) = self.reference_resolution {
            if !(1..=MAX_CANVAS_SIDE).contains(&rw) || !(1..=MAX_CANVAS_SIDE).contains(&rh) {
                errs.push(format!(
                    "canvas.reference_resolution: [{rw}, {rh}] px is outside 1..={MAX_CANVAS_SIDE} per side"
                ));
            }
        }
    }

    /// The factor pixel sizes of the look are scaled by at this canvas size (see
    /// [`CanvasSpec::reference_resolution`]): 1 without a reference.
    pub fn resolution_scale(&self) -> f32 {
        match self.reference_resolution {
            Some([rw, rh]) if rw > 0 && rh > 0 => {
                ((self.width as f64 * self.height as f64) / (rw as f64 * rh as f64)).sqrt() as f32
            }
            _ => 1.0,
        }
    }
}

/// `[frames]`: which frames the scene has.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FramesSpec {
    /// First frame, inclusive. Required.
    pub start: i64,
    /// Last frame, inclusive. Required.
    pub end: i64,
    /// Frames per second (for Painter-script timing and motion). Default 24.
    #[serde(default = "default_fps")]
    pub fps: f32,
}

fn default_fps() -> f32 {
    24.0
}

/// `[camera]`: a perspective pinhole or orthographic camera, static, keyframed or orbiting.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CameraSpec {
    /// Eye position, scene units. Default `[0, 0, 5]`.
    #[serde(default = "default_eye")]
    pub position: [f32; 3],
    /// Point looked at, scene units. Default the origin.
    #[serde(default)]
    pub look_at: [f32; 3],
    /// Up vector. Default `[0, 1, 0]`.
    #[serde(default = "default_up")]
    pub up: [f32; 3],
    /// Vertical field of view, degrees, in (0, 179). Default 40.
    #[serde(default = "default_fov")]
    pub fov: f32,
    /// Near clipping distance, scene units, > 0. Default 0.01.
    #[serde(default = "default_near")]
    pub near: f32,
    /// `perspective` (a pinhole with `fov`) or `orthographic` (parallel rays: the canvas
    /// height spans `view_height` scene units at every depth, `fov` is not used). Default
    /// `perspective`. Not with `gltf` (the file's camera decides).
    #[serde(default)]
    pub projection: ProjectionKind,
    /// With `projection = "orthographic"` (and required by it): the height of the view,
    /// scene units, > 0; the width follows the canvas's aspect ratio. No default.
    #[serde(default)]
    pub view_height: Option<f32>,
    /// Keyframes; when present they override `position`/`look_at`/`up`/`fov` per frame.
    #[serde(default)]
    pub keys: Vec<CameraKey>,
    /// Interpolation between keys: `linear`, `smooth` (Catmull–Rom) or `step`. Default `smooth`.
    #[serde(default)]
    pub interpolation: Interpolation,
    /// Turntable shorthand: the camera circles `center`. Overrides `position` and `look_at`.
    #[serde(default)]
    pub orbit: Option<OrbitSpec>,
    /// A glTF 2.0 file, relative to the scene, whose camera (its animated node, its
    /// `znear`, and a perspective camera's `yfov` or an orthographic camera's view height
    /// `2 × ymag`) replaces `position`, `look_at`, `up`, `fov`, `near`, `projection` and
    /// `view_height`. The canvas sets the aspect ratio.
    #[serde(default)]
    pub gltf: Option<String>,
    /// With `gltf`: the camera node, by name (or `nodes[i]`), or by its camera's name (or
    /// `cameras[i]`). Default: the file's only camera node.
    #[serde(default)]
    pub node: Option<String>,
    /// With `gltf`: the animation to play, by name or index. Default: the first, if any.
    #[serde(default)]
    pub animation: Option<String>,
    /// With `gltf`: seconds added to the animation time (the same clock as objects'). Default 0.
    #[serde(default)]
    pub time_offset: f32,
}

/// `camera.projection`: how the camera maps the scene to the canvas.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "lowercase")]
pub enum ProjectionKind {
    /// A pinhole: farther things look smaller (`fov`).
    #[default]
    Perspective,
    /// Parallel rays: sizes do not change with depth (`view_height`).
    Orthographic,
}

fn default_eye() -> [f32; 3] {
    [0.0, 0.0, 5.0]
}
fn default_up() -> [f32; 3] {
    [0.0, 1.0, 0.0]
}
fn default_fov() -> f32 {
    40.0
}
fn default_near() -> f32 {
    0.01
}

/// One `[[camera.keys]]` entry. Omitted values hold the camera's static value.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CameraKey {
    /// Frame number of the key.
    pub frame: f32,
    /// Eye position at this key.
    pub position: Option<[f32; 3]>,
    /// Look-at point at this key.
    pub look_at: Option<[f32; 3]>,
    /// Up vector at this key.
    pub up: Option<[f32; 3]>,
    /// Vertical field of view at this key, degrees.
    pub fov: Option<f32>,
}

/// `[camera.orbit]`: the camera circles a centre about the +Y axis.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OrbitSpec {
    /// Centre of the orbit, also the look-at point. Default the origin.
    #[serde(default)]
    pub center: [f32; 3],
    /// Horizontal distance from the centre, scene units, > 0. Required.
    pub radius: f32,
    /// Eye height above the centre, scene units. Default 0.
    #[serde(default)]
    pub height: f32,
    /// Angle at frame `frames.start`, degrees; 0 puts the eye on +Z. Default 0.
    #[serde(default)]
    pub start_angle: f32,
    /// Degrees turned per frame (positive is counter-clockwise seen from above). Default 7.5.
    #[serde(default = "default_orbit_speed")]
    pub degrees_per_frame: f32,
}

fn default_orbit_speed() -> f32 {
    7.5
}

impl CameraSpec {
    pub(crate) fn validate(&self, key: &str, errs: &mut Vec<String>) {
        if self.gltf.is_some() {
            if !self.keys.is_empty() || self.orbit.is_some() {
                errs.push(format!(
                    "{key}.gltf: a glTF camera cannot also have `keys` or `orbit`"
                ));
            }
            if self.projection != ProjectionKind::Perspective || self.view_height.is_some() {
                errs.push(format!(
                    "{key}.gltf: a glTF camera's projection comes from the file; remove `projection` and `view_height`"
                ));
            }
        } else {
            for (k, set) in [
                ("node", self.node.is_some()),
                ("animation", self.animation.is_some()),
                ("time_offset", self.time_offset != 0.0),
            ] {
                if set {
                    errs.push(format!("{key}.{k}: only applies with `{key}.gltf`"));
                }
            }
        }
        if !self.time_offset.is_finite() {
            errs.push(format!(
                "{key}.time_offset: must be a finite number of seconds"
            ));
        }
        match (self.projection, self.view_height) {
            (ProjectionKind::Orthographic, None) if self.gltf.is_none() => errs.push(format!(
                "{key}.view_height: projection = \"orthographic\" needs the view's height in scene units (e.g. view_height = 4.0)"
            )),
            (ProjectionKind::Orthographic, Some(h)) if !(h > 0.0 && h.is_finite()) => {
                errs.push(format!(
                    "{key}.view_height: {h} must be a positive number of scene units"
                ))
            }
            (ProjectionKind::Perspective, Some(_)) if self.gltf.is_none() => {
                errs.push(format!(
                    "{key}.view_height: only applies with projection = \"orthographic\""
                ))
            }
            _ => {}
        }
        let fov_ok = |f: f32| f > 0.0 && f < 179.0;
        if !fov_ok(self.fov) {
            errs.push(format!(
                "{key}.fov: {} degrees is outside (0, 179)",
                self.fov
            ));
        }
        if !(self.near > 0.0 && self.near.is_finite()) {
            errs.push(format!(
                "{key}.near: {} must be a positive number",
                self.near
            ));
        }
        check_vec(&format!("{key}.position"), self.position, errs);
        check_vec(&format!("{key}.look_at"), self.look_at, errs);
        check_vec(&format!("{key}.up"), self.up, errs);
        for (i, k) in self.keys.iter().enumerate() {
            let kk = format!("{key}.keys[{i}]");
            if !k.frame.is_finite() {
                errs.push(format!("{kk}.frame: must be a finite number"));
            }
            if let Some(f) = k.fov {
                if self.projection == ProjectionKind::Orthographic {
                    errs.push(format!(
                        "{kk}.fov: an orthographic camera has no field of view (its size is `{key}.view_height`)"
                    ));
                }
                if !fov_ok(f) {
                    errs.push(format!("{kk}.fov: {f} degrees is outside (0, 179)"));
                }
            }
            for (n, v) in [
                ("position", k.position),
                ("look_at", k.look_at),
                ("up", k.up),
            ] {
                if let Some(v) = v {
                    check_vec(&format!("{kk}.{n}"), v, errs);
                }
            }
        }
        if self.keys.windows(2).any(|w| w[1].frame <= w[0].frame) {
            errs.push(format!("{key}.keys: key frames must strictly increase"));
        }
        if self.orbit.is_none() {
            if self.keys.is_empty() {
                errs.extend(pose_problems(
                    key,
                    self.position,
                    self.look_at,
                    self.up,
                    false,
                    "",
                ));
            }
            for (i, k) in self.keys.iter().enumerate() {
                errs.extend(pose_problems(
                    key,
                    k.position.unwrap_or(self.position),
                    k.look_at.unwrap_or(self.look_at),
                    k.up.unwrap_or(self.up),
                    false,
                    &format!(".keys[{i}]"),
                ));
            }
        }
        if let Some(o) = &self.orbit {
            if !(o.radius > 0.0 && o.radius.is_finite()) {
                errs.push(format!(
                    "{key}.orbit.radius: {} must be a positive number",
                    o.radius
                ));
            }
            check_vec(&format!("{key}.orbit.center"), o.center, errs);
            if !(o.height.is_finite()
                && o.start_angle.is_finite()
                && o.degrees_per_frame.is_finite())
            {
                errs.push(format!(
                    "{key}.orbit: height, start_angle and degrees_per_frame must be finite"
                ));
            }
        }
    }

    /// The eye, look-at point and up vector at `frame` (`start` is the scene's first
    /// frame, for orbits), as the camera uses them.
    pub fn pose_at(&self, frame: f32, start: f32) -> ([f32; 3], [f32; 3], [f32; 3]) {
        let (pos, at, up, _) = self.tracks();
        let (mut eye, mut target) = (pos.at(frame), at.at(frame));
        if let Some(o) = &self.orbit {
            let a = (o.start_angle + o.degrees_per_frame * (frame - start)).to_radians();
            let c = glam::Vec3::from(o.center);
            eye = (c + glam::Vec3::new(o.radius * a.sin(), o.height, o.radius * a.cos())).into();
            target = o.center;
        }
        (eye, target, up.at(frame))
    }

    /// Why the camera cannot form a view at `frame`, if it cannot: the eye at its own
    /// look-at point, or an up vector that is zero or parallel to the view direction.
    /// `key` is the camera's key path, `at` names where in the file the pose comes from
    /// (`""` for the static camera, `.keys[2]`, ` at frame 7`).
    pub fn pose_problems(&self, key: &str, frame: f32, start: f32, at: &str) -> Vec<String> {
        let (eye, target, up) = self.pose_at(frame, start);
        pose_problems(key, eye, target, up, self.orbit.is_some(), at)
    }

    /// Keyed tracks (position, look-at, up, fov) built from `keys`, each falling back to
    /// the static value.
    #[allow(clippy::type_complexity)]
    pub fn tracks(
        &self,
    ) -> (
        Keyed<[f32; 3]>,
        Keyed<[f32; 3]>,
        Keyed<[f32; 3]>,
        Keyed<f32>,
    ) {
        let track = |f: &dyn Fn(&CameraKey) -> Option<[f32; 3]>, dflt: [f32; 3]| {
            Keyed::new(
                self.keys
                    .iter()
                    .map(|k| (k.frame, f(k).unwrap_or(dflt)))
                    .collect(),
                dflt,
                self.interpolation,
            )
        };
        (
            track(&|k| k.position, self.position),
            track(&|k| k.look_at, self.look_at),
            track(&|k| k.up, self.up),
            Keyed::new(
                self.keys
                    .iter()
                    .map(|k| (k.frame, k.fov.unwrap_or(self.fov)))
                    .collect(),
                self.fov,
                self.interpolation,
            ),
        )
    }
}

/// Whether `eye`, `target` and `up` form a view basis (see [`CameraSpec::pose_problems`]).
fn pose_problems(
    key: &str,
    eye: [f32; 3],
    target: [f32; 3],
    up: [f32; 3],
    orbit: bool,
    at: &str,
) -> Vec<String> {
    use glam::Vec3;
    let (e, t, u) = (Vec3::from(eye), Vec3::from(target), Vec3::from(up));
    if !(e.is_finite() && t.is_finite() && u.is_finite()) {
        return Vec::new(); // reported by the finiteness checks
    }
    let d = t - e;
    let mut errs = Vec::new();
    let (pos_key, at_key) = if orbit {
        (format!("{key}.orbit"), format!("{key}.orbit.center"))
    } else {
        (
            format!(
                "{key}{}.position",
                if at.starts_with('.') { at } else { "" }
            ),
            format!("{key}{}.look_at", if at.starts_with('.') { at } else { "" }),
        )
    };
    let when = if at.starts_with('.') { "" } else { at };
    if d.length() <= 1e-6 * e.length().max(1.0) {
        errs.push(format!(
            "{at_key}: {target:?} is the camera position ({pos_key}){when}; the camera must look at a point away from itself"
        ));
    } else if u.normalize_or_zero().cross(d.normalize()).length_squared() < 1e-8 {
        let up_key = format!("{key}{}.up", if at.starts_with('.') { at } else { "" });
        errs.push(format!(
            "{up_key}: {up:?} is zero or parallel to the view direction {:?}{when}; choose an up vector across the view",
            d.normalize().to_array()
        ));
    }
    errs
}

/// The kind of a light.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum LightKind {
    /// Parallel light travelling along `direction`.
    Directional,
    /// Light from `position`, falling off with the square of distance.
    Point,
}

/// One `[[lights]]` entry.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LightSpec {
    /// `directional` or `point`. Required, except with `gltf` (the file's light decides;
    /// a spot light is lit as a point light).
    #[serde(default)]
    pub kind: Option<LightKind>,
    /// Direction the light travels (directional lights), scene space. Default `[-1, -1, -1]`.
    #[serde(default = "default_light_dir")]
    pub direction: [f32; 3],
    /// Position (point lights), scene units. Default `[0, 5, 5]`.
    #[serde(default = "default_light_pos")]
    pub position: [f32; 3],
    /// Colour, sRGB 0–255. Default white.
    #[serde(default = "default_white")]
    pub color: [f32; 3],
    /// Intensity multiplier, ≥ 0 (point lights: at distance 1). Default 1. With `gltf`
    /// too: the file's photometric intensity is not used.
    #[serde(default = "default_one")]
    pub intensity: f32,
    /// A glTF 2.0 file, relative to the scene, whose `KHR_lights_punctual` light (on the
    /// node `node`) replaces `kind`, `position`, `direction` and `color`: its kind, its
    /// colour, and where its (animated) node puts it on each frame.
    #[serde(default)]
    pub gltf: Option<String>,
    /// With `gltf`: the light node, by name (or `nodes[i]`). Default: the file's only
    /// light node.
    #[serde(default)]
    pub node: Option<String>,
    /// With `gltf`: the animation to play, by name or index. Default: the first, if any.
    #[serde(default)]
    pub animation: Option<String>,
    /// With `gltf`: seconds added to the animation time (the same clock as objects'). Default 0.
    #[serde(default)]
    pub time_offset: f32,
}

fn default_light_dir() -> [f32; 3] {
    [-1.0, -1.0, -1.0]
}
fn default_light_pos() -> [f32; 3] {
    [0.0, 5.0, 5.0]
}
fn default_white() -> [f32; 3] {
    [255.0, 255.0, 255.0]
}
fn default_one() -> f32 {
    1.0
}

impl LightSpec {
    pub(crate) fn validate(&self, key: &str, errs: &mut Vec<String>) {
        if self.gltf.is_none() {
            if self.kind.is_none() {
                errs.push(format!(
                    "{key}.kind: required (\"directional\" or \"point\") unless the light comes from a glTF file (`gltf = …`)"
                ));
            }
            for (k, set) in [
                ("node", self.node.is_some()),
                ("animation", self.animation.is_some()),
                ("time_offset", self.time_offset != 0.0),
            ] {
                if set {
                    errs.push(format!("{key}.{k}: only applies with `{key}.gltf`"));
                }
            }
        } else if self.kind.is_some() {
            errs.push(format!(
                "{key}.kind: a glTF light's kind comes from the file; remove `kind`"
            ));
        }
        if !self.time_offset.is_finite() {
            errs.push(format!(
                "{key}.time_offset: must be a finite number of seconds"
            ));
        }
        check_rgb(&format!("{key}.color"), self.color, errs);
        if !(self.intensity >= 0.0 && self.intensity.is_finite()) {
            errs.push(format!(
                "{key}.intensity: {} must be a finite number ≥ 0",
                self.intensity
            ));
        }
        check_vec(&format!("{key}.position"), self.position, errs);
        check_vec(&format!("{key}.direction"), self.direction, errs);
        if self.kind == Some(LightKind::Directional)
            && glam::Vec3::from(self.direction).length() < 1e-6
        {
            errs.push(format!("{key}.direction: must not be the zero vector"));
        }
    }
}

/// `[render]`: per-particle lighting, culling and stroke shape.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RenderSpec {
    /// Ambient light level applied to every particle, 0–1. Default 0.35.
    #[serde(default = "default_ambient")]
    pub ambient: f32,
    /// Depth-test slack as a fraction of the scene's bounding-box diagonal, 0–1. Default 0.004.
    #[serde(default = "default_depth_tolerance")]
    pub depth_tolerance: f32,
    /// Points per stroke path, 2–64. Default 8.
    #[serde(default = "default_points")]
    pub stroke_points: u32,
    /// Where the particle sits along its stroke, 0–1: 0 starts the stroke at the particle
    /// (P to P + O'·length, as in the thesis), 0.5 centres it. Default 0.
    #[serde(default)]
    pub stroke_anchor: f32,
    /// Facing ratio N·V below which strokes fade out towards silhouettes, 0–1 (0 cuts
    /// them hard at N·V = 0). Default 0.15.
    #[serde(default = "default_facing_fade")]
    pub facing_fade: f32,
    /// Depth-order bucket, as a fraction of the scene's bounding-box diagonal, 0–1.
    /// Strokes closer in depth than this keep a fixed per-particle order instead of
    /// swapping as the camera moves (0 sorts by exact depth). Default 0.02.
    #[serde(default = "default_order_tolerance")]
    pub order_tolerance: f32,
    /// Whether a stroke's width follows the surface's slant across it: the width is the
    /// projected length of the stroke's world-space width laid across the surface
    /// (perpendicular to the stroke), so strokes narrow where the surface turns away,
    /// instead of keeping the screen-space width that perspective alone gives (the
    /// painterly "flat" look). Trades flatness for temporal coherence: stroke edges then
    /// move with the surface (see docs/coherence.md). Default false.
    #[serde(default)]
    pub width_follows_surface: bool,
}

fn default_facing_fade() -> f32 {
    0.15
}
fn default_order_tolerance() -> f32 {
    0.02
}

fn default_ambient() -> f32 {
    0.35
}
fn default_depth_tolerance() -> f32 {
    0.004
}
fn default_points() -> u32 {
    8
}

impl Default for RenderSpec {
    fn default() -> Self {
        RenderSpec {
            ambient: default_ambient(),
            depth_tolerance: default_depth_tolerance(),
            stroke_points: default_points(),
            stroke_anchor: 0.0,
            facing_fade: default_facing_fade(),
            order_tolerance: default_order_tolerance(),
            width_follows_surface: false,
        }
    }
}

impl RenderSpec {
    pub(crate) fn validate(&self, errs: &mut Vec<String>) {
        if !(0.0..=4.0).contains(&self.ambient) {
            errs.push(format!("render.ambient: {} is outside 0–4", self.ambient));
        }
        if !(0.0..=1.0).contains(&self.depth_tolerance) {
            errs.push(format!(
                "render.depth_tolerance: {} is outside 0–1",
                self.depth_tolerance
            ));
        }
        if !(2..=64).contains(&self.stroke_points) {
            errs.push(format!(
                "render.stroke_points: {} is outside 2–64",
                self.stroke_points
            ));
        }
        if !(0.0..=1.0).contains(&self.facing_fade) {
            errs.push(format!(
                "render.facing_fade: {} is outside 0–1",
                self.facing_fade
            ));
        }
        if !(0.0..=1.0).contains(&self.order_tolerance) {
            errs.push(format!(
                "render.order_tolerance: {} is outside 0–1",
                self.order_tolerance
            ));
        }
        if !(0.0..=1.0).contains(&self.stroke_anchor) {
            errs.push(format!(
                "render.stroke_anchor: {} is outside 0–1",
                self.stroke_anchor
            ));
        }
    }
}
