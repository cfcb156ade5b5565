//! `impasto demo` and `impasto render`.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::anyhow;
use clap::Args;

use super::{CmdResult, Failure};
use crate::frames::{expand_pattern, FrameSpec};
use crate::output::{write_passes, FramePasses, OutputOptions};
use crate::render::{FrameStats, RenderOptions, Renderer};
use crate::scene::Scene;

/// Arguments of `impasto demo`.
#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Folder to write the demo scene, its generated meshes and its frames into.
    #[arg(long, default_value = "demo")]
    pub out: PathBuf,
    /// Frames to render (e.g. `1-12`, `1-3,5`). Default: all 12 frames of the demo.
    #[arg(long)]
    pub frames: Option<String>,
    /// Canvas width in pixels.
    #[arg(long, default_value_t = 960)]
    pub width: u32,
    /// Canvas height in pixels.
    #[arg(long, default_value_t = 540)]
    pub height: u32,
    /// Only write the scene, do not render it.
    #[arg(long)]
    pub no_render: bool,
    /// Worker threads (default: all cores). Output does not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Arguments of `impasto render`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// The scene file (TOML).
    pub scene: PathBuf,
    /// Frames to render: `1-48`, `12`, or a list with steps such as `1-3,5,7-20:2`.
    /// Default: the scene's `[frames]` range.
    #[arg(long)]
    pub frames: Option<String>,
    /// Output path pattern; `####` or `{frame:04}` is the zero-padded frame number.
    /// Default: the scene's `output`, relative to the scene file.
    #[arg(long, short)]
    pub out: Option<String>,
    /// Worker threads (default: all cores). Output does not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Paint every stroke with this brush model instead of its preset's (e.g. `stamp`).
    #[arg(long)]
    pub brush_model: Option<String>,
    /// Output format; default from the output pattern's extension (`.png`, `.exr`).
    #[arg(long, value_enum)]
    pub format: Option<crate::output::OutputFormat>,
    /// PNG bit depth: 8 or 16 (sRGB either way).
    #[arg(long, default_value = "8")]
    pub png_depth: crate::output::PngDepth,
    /// Compositor tile side in pixels. Output does not depend on it.
    #[arg(long, default_value_t = 64)]
    pub tile_size: u32,
    /// Write per-frame statistics (stroke counts, seconds per stage) to this JSON file.
    #[arg(long)]
    pub stats: Option<PathBuf>,
    /// Render a deliberately incoherent baseline (for `impasto coherence`).
    #[arg(long, value_enum, default_value_t = crate::render::Baseline::None)]
    pub baseline: crate::render::Baseline,
    /// Skip frames whose output file already exists (writes are atomic, so an existing
    /// frame is always complete).
    #[arg(long)]
    pub resume: bool,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Runs `demo`.
pub fn run_demo(a: DemoArgs) -> CmdResult {
    let opts = crate::demo::DemoOptions {
        width: a.width,
        height: a.height,
        ..Default::default()
    };
    let scene = crate::demo::write_demo(&a.out, &opts).map_err(Failure::runtime)?;
    if !a.quiet {
        eprintln!("wrote demo scene {}", scene.display());
    }
    if a.no_render {
        return Ok(());
    }
    run_render(RenderArgs {
        scene,
        frames: a.frames,
        out: None,
        threads: a.threads,
        brush_model: None,
        tile_size: 64,
        format: None,
        png_depth: crate::output::PngDepth::Eight,
        stats: None,
        resume: false,
        baseline: crate::render::Baseline::None,
        quiet: a.quiet,
    })
}

/// Runs `render`.
pub fn run_render(a: RenderArgs) -> CmdResult {
    configure_threads(a.threads)?;
    let scene = Scene::load(&a.scene).map_err(Failure::input)?;
    let frames: Vec<i64> = match &a.frames {
        Some(s) => FrameSpec::parse(s).map_err(Failure::input)?,
        None => scene.frame_range().collect(),
    };
    let pattern = match &a.out {
        Some(p) => p.clone(),
        None => scene.resolve(&scene.file.output).display().to_string(),
    };
    if frames.len() > 1 && !crate::frames::pattern_has_frame(&pattern) {
        return Err(Failure::input(anyhow!(
            "output `{pattern}` has no frame field (`####` or `{{frame:04}}`) but {} frames are requested",
            frames.len()
        )));
    }
    let shade = scene.file.impasto.clone();
    let renderer = Renderer::new(scene).map_err(Failure::input)?;
    let problems = renderer.validate_frames(&frames);
    if !problems.is_empty() {
        return Err(Failure::input(anyhow!("{}", problems.join("\n"))));
    }
    let opts = RenderOptions {
        baseline: a.baseline,
        brush_model: a.brush_model.clone(),
        composite: crate::composite::CompositeOptions {
            tile_size: a.tile_size,
        },
    };
    let out_opts = OutputOptions {
        format: a.format,
        png_depth: a.png_depth,
        ..Default::default()
    };
    let mut all_stats: Vec<FrameStats> = Vec::new();
    let progress = Progress::new(frames.len(), a.quiet);
    for &frame in &frames {
        let t = Instant::now();
        let path = PathBuf::from(expand_pattern(&pattern, frame));
        if a.resume && path.exists() {
            progress.skipped(frame, &path);
            continue;
        }
        let (canvas, _stream, stats) = renderer
            .render(frame, &opts)
            .map_err(|e| Failure::runtime(anyhow!("frame {frame} failed: {e}")))?;
        ensure_parent(&path)?;
        let fail = |e: crate::Error| Failure::runtime(anyhow!("frame {frame} failed: {e}"));
        let mut passes = FramePasses::from_canvas(&canvas, &shade).map_err(|e| fail(e.into()))?;
        let wants_exr = crate::output::targets(&path, out_opts.format)
            .map_err(|e| Failure::input(anyhow!("{e}")))?
            .iter()
            .any(|(_, k)| *k == crate::output::FileKind::Exr);
        if wants_exr {
            passes.motion = Some(renderer.motion(frame).map_err(fail)?);
        }
        write_passes(&passes, &path, &out_opts).map_err(|e| fail(e.into()))?;
        progress.done(&stats, t.elapsed().as_secs_f64(), &path);
        all_stats.push(stats);
    }
    progress.finish();
    if let Some(p) = &a.stats {
        let json = serde_json::to_string_pretty(&all_stats).map_err(Failure::runtime)?;
        std::fs::write(p, json).map_err(|e| Failure::runtime(anyhow!("{}: {e}", p.display())))?;
    }
    Ok(())
}

/// Sets the global rayon pool size (once per process).
pub fn configure_threads(threads: Option<usize>) -> CmdResult {
    if let Some(n) = threads {
        if n == 0 {
            return Err(Failure::input(anyhow!("--threads must be at least 1")));
        }
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .map_err(Failure::runtime)?;
    }
    Ok(())
}

/// Creates `path`'s parent folder.
pub fn ensure_parent(path: &Path) -> CmdResult {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| {
            Failure::runtime(anyhow!("{}: cannot create folder: {e}", dir.display()))
        })?;
    }
    Ok(())
}

/// Per-frame reporting: a progress bar with ETA on a terminal, one plain line per frame
/// otherwise (what render-farm logs show), nothing with `--quiet`.
pub struct Progress {
    bar: Option<indicatif::ProgressBar>,
    quiet: bool,
}

impl Progress {
    /// Reporting for `n` frames.
    pub fn new(n: usize, quiet: bool) -> Progress {
        use std::io::IsTerminal;
        let bar = (!quiet && std::io::stderr().is_terminal()).then(|| {
            let b = indicatif::ProgressBar::new(n as u64);
            b.set_style(
                indicatif::ProgressStyle::with_template(
                    "{bar:40} {pos}/{len} frames  {elapsed} elapsed, ETA {eta}  {msg}",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            b
        });
        Progress { bar, quiet }
    }

    fn line(&self, msg: String) {
        match &self.bar {
            Some(b) => {
                b.set_message(msg);
                b.inc(1);
            }
            None if !self.quiet => eprintln!("{msg}"),
            None => {}
        }
    }

    /// A frame was skipped by `--resume`.
    pub fn skipped(&self, frame: i64, path: &Path) {
        self.line(format!(
            "frame {frame}: exists, skipped -> {}",
            path.display()
        ));
    }

    /// A frame was written.
    pub fn done(&self, s: &FrameStats, seconds: f64, path: &Path) {
        self.line(format!(
            "frame {}: {} strokes ({} culled: {} view, {} back-facing, {} hidden) in {seconds:.2} s -> {}",
            s.frame,
            s.painted,
            s.generated - s.painted,
            s.culled_view,
            s.culled_backface,
            s.culled_hidden,
            path.display()
        ));
    }

    /// All frames are done.
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish();
        }
    }
}
