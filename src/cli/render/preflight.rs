//! Everything `impasto render` checks before it renders a single frame.
//!
//! A farm task that fails on frame 37 of 40 because of a typo wastes a node-hour, so
//! every input is checked up front and every problem found is reported at once (exit
//! code 2): the options (`--threads`, `--tile-size`, `--brush-model`, `--frames`, the
//! output pattern and format, `--camera`, and `--alpha` and `--passes` against the
//! output), the scene file (or the scene built from a glTF file), every object's init
//! mesh, every
//! sequence mesh and glTF object of the requested frames (loaded or evaluated, and
//! topology-checked), and a glTF camera. Only when the
//! list is empty does rendering start.
//!
//! This file decides nothing about rendering itself; it must not write any file.

use std::collections::HashMap;
use std::path::PathBuf;

use anyhow::anyhow;

use super::RenderArgs;
use crate::cli::Failure;
use crate::frames::{expand_pattern, pattern_has_frame, FrameSpec};
use crate::output::{targets, FileKind, OutputOptions};
use crate::render::{mesh_path, RenderOptions, Renderer};
use crate::scene::Scene;
use crate::shade::ShadeConfig;
use crate::sources::{object_mesh, Sources};

/// A checked render job, ready to run.
pub struct Job {
    /// The scene, prepared.
    pub renderer: Renderer,
    /// The frames to render, ascending.
    pub frames: Vec<i64>,
    /// The output pattern.
    pub pattern: String,
    /// Lighting of the painted canvas.
    pub shade: ShadeConfig,
    /// Rendering choices.
    pub opts: RenderOptions,
    /// File output choices.
    pub out_opts: OutputOptions,
}

/// Checks everything; returns the job or a [`Failure::input`] listing every problem.
pub fn check(a: &RenderArgs) -> Result<Job, Failure> {
    let mut problems: Vec<String> = Vec::new();
    if a.threads == Some(0) {
        problems.push("--threads: must be at least 1".into());
    }
    if !(1..=4096).contains(&a.tile_size) {
        problems.push(format!(
            "--tile-size: {} is out of range, expected 1 to 4096 pixels",
            a.tile_size
        ));
    }
    if let Some(m) = &a.brush_model {
        if crate::brush::model_by_name(m).is_none() {
            problems.push(format!(
                "--brush-model: unknown brush model `{m}`; expected one of: {}",
                crate::brush::model_names().join(", ")
            ));
        }
    }
    let spec = a
        .frames
        .as_deref()
        .map(FrameSpec::parse)
        .transpose()
        .unwrap_or_else(|e| {
            problems.push(format!("--frames: {e}"));
            None
        });
    // The scene reader reports every problem it finds, one per line.
    let scene = crate::shot::load_scene(&a.scene, a.camera.as_deref())
        .map_err(|e| problems.extend(e.to_string().lines().map(String::from)))
        .ok();
    let Some(scene) = scene else {
        return Err(report(problems));
    };
    let frames = spec.unwrap_or_else(|| scene.frame_range().collect());
    // One rule with `preview`: only frames of the scene's `[frames]` range are rendered.
    let outside: Vec<i64> = frames
        .iter()
        .copied()
        .filter(|f| !scene.frame_range().contains(f))
        .collect();
    if let Some(&first) = outside.first() {
        problems.push(format!(
            "--frames: frame {first}{} outside the scene's frames {}-{} (set [frames] start and end to render them)",
            if outside.len() > 1 {
                format!(" and {} more are", outside.len() - 1)
            } else {
                " is".to_string()
            },
            scene.file.frames.start,
            scene.file.frames.end
        ));
    }
    let pattern = match &a.out {
        Some(p) => p.clone(),
        None => scene.resolve(&scene.file.output).display().to_string(),
    };
    if frames.len() > 1 && !pattern_has_frame(&pattern) {
        problems.push(format!(
            "output `{pattern}` has no frame field (`####` or `{{frame:04}}`) but {} frames are requested",
            frames.len()
        ));
    }
    if let Some(&f) = frames.first() {
        match targets(&PathBuf::from(expand_pattern(&pattern, f)), a.format) {
            Ok(files) => problems.extend(output_problems(a, &files)),
            Err(e) => problems.push(format!("output: {e}")),
        }
    }
    problems.extend(camera_problems(&scene, &frames));
    let shade = scene.shade_config();
    // The budget comes before Renderer::new, which scatters the particles.
    let step = super::progress::Step::start("estimating particles and memory", a.quiet);
    let over_budget = super::budget::check(
        &scene,
        &super::budget::Budget::new(a.max_particles, a.max_memory),
        &super::budget::Work::Render(render_work(a, &frames, &pattern)),
    );
    if !over_budget.is_empty() {
        problems.extend(over_budget);
        problems.extend(mesh_problems(&scene, &frames));
        return Err(report(problems));
    }
    let tell = |m: String| step.set(m);
    let renderer = match Renderer::new_reporting(scene.clone(), &tell) {
        Ok(r) => {
            problems.extend(r.validate_frames_reporting(&frames, &tell));
            Some(r)
        }
        Err(e) => {
            // Renderer::new stops at the first bad object; look at every mesh so the
            // report is complete.
            problems.push(e.to_string());
            for p in mesh_problems(&scene, &frames) {
                if !problems.contains(&p) {
                    problems.push(p);
                }
            }
            None
        }
    };
    drop(step);
    match renderer {
        Some(renderer) if problems.is_empty() => Ok(Job {
            renderer,
            frames,
            pattern,
            shade,
            opts: RenderOptions {
                baseline: a.baseline,
                brush_model: a.brush_model.clone(),
                composite: crate::composite::CompositeOptions {
                    tile_size: a.tile_size,
                },
                mattes: a.passes.contains(&crate::output::Pass::Mattes),
                ids: a.passes.contains(&crate::output::Pass::Id),
            },
            out_opts: OutputOptions {
                format: a.format,
                png_depth: a.png_depth,
                png_alpha: a.alpha,
                ids: a.passes.contains(&crate::output::Pass::Id),
                mattes: a.passes.contains(&crate::output::Pass::Mattes),
                ..Default::default()
            },
        }),
        _ => Err(report(problems)),
    }
}

/// What `a` does with each frame, for the memory estimate: the files of the first
/// frame decide the formats.
fn render_work(a: &RenderArgs, frames: &[i64], pattern: &str) -> super::budget::RenderWork {
    let files = frames
        .first()
        .and_then(|&f| targets(&PathBuf::from(expand_pattern(pattern, f)), a.format).ok())
        .unwrap_or_default();
    let has = |k: FileKind| files.iter().any(|(_, f)| *f == k);
    super::budget::RenderWork {
        tile_size: a.tile_size,
        png: has(FileKind::Png),
        alpha: a.alpha,
        exr: has(FileKind::Exr),
        ids: a.passes.contains(&crate::output::Pass::Id),
        mattes: a.passes.contains(&crate::output::Pass::Mattes),
        brush_model: a.brush_model.clone(),
        ..Default::default()
    }
}

/// `--alpha` without a PNG and `--passes` without an EXR among `files`: either would
/// be silently dropped.
fn output_problems(a: &RenderArgs, files: &[(PathBuf, FileKind)]) -> Vec<String> {
    let has = |k: FileKind| files.iter().any(|(_, f)| *f == k);
    let mut out = Vec::new();
    if a.alpha && !has(FileKind::Png) {
        out.push(
            "--alpha: PNG alpha needs a PNG output, but the output is EXR only (EXR always has `A`); expected a .png pattern or --format png|both".into(),
        );
    }
    if !a.passes.is_empty() && !has(FileKind::Exr) {
        out.push(
            "--passes: id and matte passes are EXR channels, but the output is PNG only; expected a .exr pattern or --format exr|both".into(),
        );
    }
    out
}

/// Every object's init mesh and every sequence mesh of `frames` that fails to load,
/// in the renderer's message format (used when the renderer could not be built, so
/// topology against the init mesh cannot be checked).
fn mesh_problems(scene: &Scene, frames: &[i64]) -> Vec<String> {
    let mut out = Vec::new();
    let mut cache = HashMap::new();
    let mut sources = Sources::default();
    for spec in &scene.file.objects {
        let init = spec.init_frame(scene.file.frames.start);
        if let Err(e) = object_mesh(scene, spec, init, true, &mut cache, &mut sources) {
            out.push(e);
        }
        if spec.sequence.is_some() {
            for &f in frames.iter().filter(|&&f| f != init) {
                let path = mesh_path(scene, spec, f);
                if let Err(e) = crate::mesh::load_obj(&path, false, &mut cache) {
                    out.push(format!("object `{}`, frame {f}: {e}", spec.name));
                }
            }
        }
    }
    out
}

/// The first requested frame at which a keyed or orbiting camera has no view basis
/// (the static camera and every key are checked when the scene is read).
fn camera_problems(scene: &Scene, frames: &[i64]) -> Vec<String> {
    let cam = &scene.file.camera;
    if cam.keys.is_empty() && cam.orbit.is_none() {
        return Vec::new();
    }
    let start = scene.file.frames.start as f32;
    frames
        .iter()
        .map(|&f| cam.pose_problems("camera", f as f32, start, &format!(" at frame {f}")))
        .find(|p| !p.is_empty())
        .unwrap_or_default()
}

fn report(problems: Vec<String>) -> Failure {
    let n = problems.len();
    let head = if n == 1 {
        "1 problem found before rendering; no frame was written".to_string()
    } else {
        format!("{n} problems found before rendering; no frame was written")
    };
    Failure::input(anyhow!("{head}\n  {}", problems.join("\n  ")))
}
