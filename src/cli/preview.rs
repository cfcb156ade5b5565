//! `impasto preview`: a fast look at a frame, a file watcher, or an interactive window.

use std::path::PathBuf;
use std::time::Duration;

use clap::Args;

use super::{CmdResult, Failure};
use crate::preview::{load_scene, watch, window, Preview, PreviewError, PreviewOptions};

/// Arguments of `impasto preview`.
#[derive(Debug, Args)]
pub struct PreviewArgs {
    /// The scene file (TOML), or a glTF file (`.gltf`, `.glb`) previewed with the default
    /// look `impasto render` gives it.
    pub scene: PathBuf,
    /// Frame to preview. Default: the scene's first frame.
    #[arg(long)]
    pub frame: Option<i64>,
    /// Output image (`.png`, or `.exr`). Default `preview.png`. Not used with `--window`.
    #[arg(long, short)]
    pub out: Option<PathBuf>,
    /// Raster size relative to the scene canvas, in (0, 4]. The strokes do not change.
    #[arg(long, default_value_t = 1.0)]
    pub scale: f32,
    /// Brush model for every stroke.
    #[arg(long, default_value = "stamp")]
    pub brush_model: String,
    /// Re-render whenever the scene file, a mesh or a brush preset changes.
    #[arg(long)]
    pub watch: bool,
    /// Open an interactive window instead of writing a file.
    #[arg(long)]
    pub window: bool,
    /// With `--window`: the file the C key writes the current `[camera]` table to.
    #[arg(long)]
    pub camera_out: Option<PathBuf>,
    /// The glTF camera to look through, by node name (or `nodes[i]`) or camera name (or
    /// `cameras[i]`), as for `impasto render --camera`. Default: the file's first camera;
    /// with a TOML scene, its `[camera] node`.
    #[arg(long, value_name = "NAME")]
    pub camera: Option<String>,
    /// Worker threads (default: all cores). The picture does not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Refuse scenes that would scatter more particles than this, all objects together
    /// (estimated from mesh area × density before anything is allocated).
    /// Default: 100000000.
    #[arg(long)]
    pub max_particles: Option<u64>,
    /// Refuse jobs that would need more memory than this, e.g. `8G`, `512M`.
    /// Default: the smallest of 16 GiB, the address-space limit (`ulimit -v`), the
    /// cgroup memory limit and the available RAM.
    #[arg(long, value_parser = crate::budget::parse_bytes)]
    pub max_memory: Option<u64>,
}

fn fail(e: PreviewError) -> Failure {
    match e {
        PreviewError::Window(_) | PreviewError::Watch(_) => Failure::runtime(e),
        PreviewError::Render(crate::Error::Output(_)) => Failure::runtime(e),
        _ => Failure::input(e),
    }
}

/// Runs `preview`.
pub fn run(a: PreviewArgs) -> CmdResult {
    super::render::configure_threads(a.threads)?;
    let opts = PreviewOptions {
        scale: a.scale,
        brush_model: a.brush_model.clone(),
        camera: a.camera.clone(),
        ..Default::default()
    };
    let budget = |scene: &crate::scene::Scene| {
        super::check_budget(
            scene,
            a.max_particles,
            a.max_memory,
            &crate::budget::Work::Preview { scale: a.scale },
        )
    };
    if a.window {
        let scene = load_scene(&a.scene, &opts).map_err(Failure::input)?;
        budget(&scene)?;
        let preview = Preview::new(scene, opts).map_err(fail)?;
        let cfg = window::WindowConfig {
            frame: a.frame,
            camera_out: a.camera_out.clone(),
            watch: a.watch,
        };
        return window::run(preview, &cfg).map_err(fail);
    }
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("preview.png"));
    super::render::create_parent(&out).map_err(Failure::runtime)?;
    if a.watch {
        // Options are checked once up front; later errors are edits and keep the loop alive.
        let frame = match a.frame {
            Some(f) => f,
            None => load_scene(&a.scene, &opts)
                .map(|s| s.file.frames.start)
                .unwrap_or(1),
        };
        let w = watch::WatchOptions {
            scene: a.scene.clone(),
            frame,
            out,
            preview: opts,
            debounce: Duration::from_millis(150),
        };
        if !(w.preview.scale > 0.0 && w.preview.scale <= 4.0) {
            return Err(fail(PreviewError::Scale(w.preview.scale)));
        }
        // The scene as it is now; later edits are reserved as they are painted.
        if let Ok(scene) = load_scene(&a.scene, &w.preview) {
            budget(&scene)?;
        }
        return watch::run(&w, |m| eprintln!("{m}")).map_err(fail);
    }
    let scene = load_scene(&a.scene, &opts).map_err(Failure::input)?;
    budget(&scene)?;
    let frame = a.frame.unwrap_or(scene.file.frames.start);
    let (_, msg) = watch::render_to_file(&a.scene, frame, &out, &opts).map_err(fail)?;
    eprintln!("{msg}");
    Ok(())
}
