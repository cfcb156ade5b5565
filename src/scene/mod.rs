//! The scene file.
//!
//! A scene is a TOML file that says what to paint: the canvas and frame range, the camera,
//! the lights, and the objects with their brushes and stroke attributes. This module
//! parses it with serde (`deny_unknown_fields` everywhere, so a typo is an error naming the
//! key), resolves every path relative to the scene file, and validates values that serde
//! cannot (ranges, clamps, standard deviations, brush names).
//!
//! It does not load meshes or create particles; it only describes them. The reference of
//! every key is generated from the same definitions (see `docs/scene.md`).

mod animation;
mod art;
mod check;
mod layer;
mod maps;
mod object;
pub mod reference;
mod spec;

pub use animation::{Interpolation, Key, Keyed};
pub(crate) use art::{follow_surface_key, FollowSurfaceKey};
pub use art::{BackgroundPaint, BackgroundSpec, EmissionSpec, FollowSurface, PlateFit};
pub use layer::{layer_tag, PaintLayer};
pub use maps::{MapSpec, Maps};
pub use object::{
    ColorSource, Distribution, LayerSpec, ObjectSpec, OrientationSpec, RgbDistribution, SizeUnits,
    TransformKey, TransformSpec,
};
pub use spec::{
    CameraKey, CameraSpec, CanvasSpec, LightKind, LightSpec, OrbitSpec, ProjectionKind, RenderSpec,
    SceneFile, MAX_CANVAS_PIXELS, MAX_CANVAS_SIDE,
};

use std::path::{Path, PathBuf};

use crate::brush::PresetLibrary;
use crate::error::{Error, Result};

/// A parsed and validated scene, with paths resolved.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The scene file's path.
    pub path: PathBuf,
    /// The folder paths are relative to.
    pub dir: PathBuf,
    /// The parsed contents.
    pub file: SceneFile,
    /// Brush presets: the built-ins plus any from the scene's `brush_dirs`.
    pub presets: PresetLibrary,
}

impl Scene {
    /// The `[impasto]` lighting for this scene's canvas, scaled to its resolution
    /// ([`ShadeConfig::at_resolution`](crate::shade::ShadeConfig::at_resolution) with
    /// [`CanvasSpec::resolution_scale`]).
    pub fn shade_config(&self) -> crate::shade::ShadeConfig {
        self.file
            .impasto
            .at_resolution(self.file.canvas.resolution_scale())
    }

    /// Reads, parses and validates a scene file.
    pub fn load(path: &Path) -> Result<Scene> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
            path: path.display().to_string(),
            source,
        })?;
        Scene::from_toml(&text, path)
    }

    /// Parses and validates scene text; `path` names the file in errors and anchors
    /// relative paths.
    pub fn from_toml(text: &str, path: &Path) -> Result<Scene> {
        let file: SceneFile = toml::from_str(text).map_err(|e| {
            Error::Invalid(format!("{}: {}", path.display(), e.to_string().trim_end()))
        })?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let mut presets = PresetLibrary::builtin();
        for d in &file.brush_dirs {
            presets.load_dir(&dir.join(d))?;
        }
        let scene = Scene {
            path: path.to_path_buf(),
            dir,
            file,
            presets,
        };
        let errors = scene.validate();
        if !errors.is_empty() {
            return Err(Error::Invalid(
                errors
                    .iter()
                    .map(|e| format!("{}: {e}", path.display()))
                    .collect::<Vec<_>>()
                    .join("\n"),
            ));
        }
        Ok(scene)
    }

    /// Every problem serde could not catch, as `key: problem` lines.
    pub fn validate(&self) -> Vec<String> {
        let f = &self.file;
        let mut errs = Vec::new();
        f.canvas.validate(&mut errs);
        errs.extend(f.canvas.grain.problems("canvas.grain"));
        errs.extend(f.impasto.problems().iter().map(|e| e.to_string()));
        if f.frames.end < f.frames.start {
            errs.push(format!(
                "frames: end {} is before start {}",
                f.frames.end, f.frames.start
            ));
        }
        if !(f.frames.fps > 0.0 && f.frames.fps.is_finite()) {
            errs.push(format!(
                "frames.fps: {} must be a positive number",
                f.frames.fps
            ));
        }
        f.camera.validate("camera", &mut errs);
        f.render.validate(&mut errs);
        if let Some(b) = &f.background {
            b.validate(&mut errs);
            if let Some(p) = &b.paint {
                if let Err(e) = self.presets.get(&p.brush) {
                    errs.push(format!("background.paint.brush: {e}"));
                }
            }
        }
        for (i, l) in f.lights.iter().enumerate() {
            l.validate(&format!("lights[{i}]"), &mut errs);
        }
        if f.objects.is_empty() {
            errs.push("objects: the scene has no objects ([[objects]] tables)".into());
        }
        let mut names = std::collections::BTreeSet::new();
        for (i, o) in f.objects.iter().enumerate() {
            let key = format!("objects[{i}] ({})", o.name);
            if !names.insert(o.name.clone()) {
                errs.push(format!("{key}.name: duplicate object name `{}`", o.name));
            }
            o.validate(&key, &mut errs);
            if let Err(e) = self.presets.get(&o.brush) {
                errs.push(format!("{key}.brush: {e}"));
            }
            for (j, l) in o.layers.iter().enumerate() {
                if let Some(b) = &l.brush {
                    if let Err(e) = self.presets.get(b) {
                        errs.push(format!("{key}.layers[{j}] ({}).brush: {e}", l.name));
                    }
                }
            }
        }
        errs
    }

    /// Resolves a path from the scene file against the scene's folder.
    pub fn resolve(&self, p: &str) -> PathBuf {
        self.dir.join(p)
    }

    /// The frames the scene file asks for, inclusive.
    pub fn frame_range(&self) -> std::ops::RangeInclusive<i64> {
        self.file.frames.start..=self.file.frames.end
    }
}
