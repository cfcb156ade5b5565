//! `impasto demo` and `impasto render`: the batch renderer a render farm drives.
//!
//! `render` takes the frames a farm manager passes (`--frames 1-240`, `1-3,5,7-20:2`,
//! `12`) and an output pattern (`####`, `{frame:04}`). It first checks every input and
//! every mesh of the range (`preflight`; exit 2 listing every problem, nothing
//! written), then renders frame by frame. Each frame depends only on the scene, its seed
//! and its number, so a farm may shard frames in any way. Files are written atomically;
//! `--resume` skips frames whose files all exist, so a killed task can simply be rerun.
//! A failure while rendering exits 1 and names the frame. `--stats` writes per-frame
//! counts and stage timings (`record`); progress goes to stderr (`progress`).
//!
//! This file sequences the work; it must not carry any state from one frame to the next.

pub(crate) use crate::budget;
mod preflight;
mod progress;
mod record;

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::anyhow;
use clap::Args;

use super::{CmdResult, Failure};
use crate::frames::expand_pattern;
use crate::output::{targets, write_passes, FileKind, FramePasses};

pub use progress::{Progress, Step};
pub use record::{memory_kb, FrameRecord};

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
    /// The scene file (TOML), or a glTF 2.0 file (`.gltf`, `.glb`) rendered with the
    /// default look of `impasto scene` (its camera, else an automatic framing; its lights,
    /// else a key light; its base colours; the frames of its first animation at 24 fps).
    pub scene: PathBuf,
    /// Frames to render: `1-48`, `12`, or a list with steps such as `1-3,5,7-20:2`.
    /// Default: the scene's `[frames]` range.
    #[arg(long)]
    pub frames: Option<String>,
    /// Output path pattern; `####` or `{frame:04}` is the zero-padded frame number.
    /// Default: the scene's `output`, relative to the scene file; for a glTF file,
    /// `out/<file stem>.####.png` in the working directory.
    #[arg(long, short)]
    pub out: Option<String>,
    /// The glTF camera to look through, by node name (or `nodes[i]`) or camera name (or
    /// `cameras[i]`). Default: the file's first camera. With a TOML scene,
    /// picks the camera of its `[camera] gltf = …` file (replacing `node`).
    #[arg(long, value_name = "NAME")]
    pub camera: Option<String>,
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
    /// Write RGBA PNGs with straight (unassociated) alpha, as PNG expects: the fourth
    /// sample is paint coverage, the colour the paint's own, neither multiplied by alpha
    /// nor tinted by the ground under thin paint (see docs/output.md). Default: RGB.
    #[arg(long)]
    pub alpha: bool,
    /// Extra EXR passes, comma-separated: `id` (`id.object`, `id.stroke`: uint ids of
    /// each pixel's stroke, 0 where unpainted, with the object names in the header) and
    /// `mattes` (`matte.<object>`: each object's share of the alpha). Default: none.
    #[arg(long, value_enum, value_delimiter = ',')]
    pub passes: Vec<crate::output::Pass>,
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
    /// Refuse scenes that would scatter more particles than this, all objects together
    /// (estimated from mesh area × density before anything is allocated).
    /// Default: 100000000.
    #[arg(long)]
    pub max_particles: Option<u64>,
    /// Refuse scenes whose frames would need more memory than this, e.g. `8G`, `512M`.
    /// Default: the smallest of 16 GiB, the address-space limit (`ulimit -v`), the
    /// cgroup memory limit and the available RAM.
    #[arg(long, value_parser = budget::parse_bytes)]
    pub max_memory: Option<u64>,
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
        camera: None,
        threads: a.threads,
        brush_model: None,
        tile_size: 64,
        format: None,
        png_depth: crate::output::PngDepth::Eight,
        alpha: false,
        passes: Vec::new(),
        stats: None,
        resume: false,
        baseline: crate::render::Baseline::None,
        max_particles: None,
        max_memory: None,
        quiet: a.quiet,
    })
}

/// Runs `render`.
pub fn run_render(a: RenderArgs) -> CmdResult {
    // The pool first: preflight already evaluates meshes in parallel (glTF skinning,
    // scattering). `--threads 0` is reported with the other problems.
    if a.threads != Some(0) {
        configure_threads_quiet(a.threads, a.quiet)?;
    }
    let job = preflight::check(&a)?;
    let mut stats = match &a.stats {
        Some(p) => Some(
            create_parent(p)
                .and_then(|_| Ok(record::StatsWriter::create(p)?))
                .map_err(|e| {
                    Failure::input(anyhow!("--stats {}: cannot write: {e}", p.display()))
                })?,
        ),
        None => None,
    };
    let progress = Progress::new(job.frames.len(), a.quiet);
    let mut result = Ok(());
    // A finished frame's pass buffers, reused by the next frame.
    let mut spare = None;
    for &frame in &job.frames {
        let path = PathBuf::from(expand_pattern(&job.pattern, frame));
        let files = match targets(&path, job.out_opts.format) {
            Ok(f) => f,
            Err(e) => {
                result = Err(Failure::input(anyhow!("frame {frame}: {e}")));
                break;
            }
        };
        if a.resume && files.iter().all(|(f, _)| f.exists()) {
            progress.skipped(frame, &path);
            continue;
        }
        match render_frame(&job, frame, &path, &files, &mut spare) {
            Ok(r) => {
                progress.done(&r);
                if let Some(w) = stats.as_mut() {
                    if let Err(e) = w.push(&r) {
                        result = Err(stats_failure(&a, e));
                        break;
                    }
                }
            }
            Err(e) => {
                // As context, so the library's error (a field that did not fit, say)
                // is still in the chain for the exit code.
                result = Err(Failure::runtime(e.context(format!("frame {frame} failed"))));
                break;
            }
        }
    }
    progress.finish();
    if let Some(w) = stats {
        if let Err(e) = w.finish() {
            result = result.and(Err(stats_failure(&a, e)));
        }
    }
    result
}

fn stats_failure(a: &RenderArgs, e: std::io::Error) -> Failure {
    let p = a.stats.as_deref().unwrap_or(Path::new(""));
    Failure::runtime(anyhow!("--stats {}: cannot write: {e}", p.display()))
}

/// Renders, shades and writes one frame; returns its record.
fn render_frame(
    job: &preflight::Job,
    frame: i64,
    path: &Path,
    files: &[(PathBuf, FileKind)],
    spare: &mut Option<FramePasses>,
) -> anyhow::Result<FrameRecord> {
    let t = Instant::now();
    let (canvas, _stream, stats) = job.renderer.render(frame, &job.opts)?;
    for (f, _) in files {
        create_parent(f)?;
        remove_stale_temps(f);
    }
    let t_shade = Instant::now();
    let mut passes = spare.take().unwrap_or_default();
    passes.refill(&canvas, &job.shade)?;
    if files.iter().any(|(_, k)| *k == FileKind::Exr) {
        job.renderer
            .object_passes(&canvas, &job.out_opts, &mut passes.objects)?;
    }
    if job.out_opts.png_alpha && files.iter().any(|(_, k)| *k == FileKind::Png) {
        let ground = job.renderer.canvas_config().ground;
        passes.set_straight(&canvas, &job.shade, ground)?;
    }
    let t_shade = t_shade.elapsed().as_secs_f64();
    let t_motion = Instant::now();
    if files.iter().any(|(_, k)| *k == FileKind::Exr) {
        passes.motion = Some(job.renderer.motion(frame)?);
    }
    let t_motion = t_motion.elapsed().as_secs_f64();
    let t_write = Instant::now();
    let written = write_passes(&passes, path, &job.out_opts)?;
    let t_write = t_write.elapsed().as_secs_f64();
    // The next frame shades into these buffers.
    *spare = Some(passes);
    job.renderer.recycle(canvas);
    let (rss_kb, peak_rss_kb) = memory_kb();
    Ok(FrameRecord {
        culled_visibility: stats.culled_backface + stats.culled_hidden,
        stats,
        t_shade,
        t_motion,
        t_write,
        seconds: t.elapsed().as_secs_f64(),
        output: written.iter().map(|p| p.display().to_string()).collect(),
        rss_kb,
        peak_rss_kb,
    })
}

/// Sets the global rayon pool size (once per process).
pub fn configure_threads(threads: Option<usize>) -> CmdResult {
    configure_threads_quiet(threads, false)
}

/// Most worker threads `--threads` may ask for, per core: more only costs start-up time
/// and memory (output does not depend on the thread count).
pub const MAX_THREADS_PER_CORE: usize = 4;

/// [`configure_threads`], with the warning about a capped count left out when `quiet`.
/// A count above [`MAX_THREADS_PER_CORE`] × the cores is lowered to that with a warning.
pub fn configure_threads_quiet(threads: Option<usize>, quiet: bool) -> CmdResult {
    if let Some(mut n) = threads {
        if n == 0 {
            return Err(Failure::input(anyhow!("--threads must be at least 1")));
        }
        let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
        let cap = MAX_THREADS_PER_CORE * cores;
        if n > cap {
            if !quiet {
                eprintln!(
                    "warning: --threads {n} is more than {MAX_THREADS_PER_CORE} per core; using {cap} ({cores} cores)"
                );
            }
            n = cap;
        }
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .map_err(Failure::runtime)?;
    }
    Ok(())
}

/// Creates `path`'s parent folder.
pub fn create_parent(path: &Path) -> anyhow::Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .map_err(|e| anyhow!("{}: cannot create folder: {e}", dir.display()))?;
    }
    Ok(())
}

/// Removes temporary siblings (`.<name>.tmp-…`) of `target` left by a process that was
/// killed while writing it. Only called right before `target` is written again, so the
/// only writer it can disturb is another render of the same frame into the same folder,
/// which a farm never schedules.
fn remove_stale_temps(target: &Path) {
    let (Some(dir), Some(name)) = (target.parent(), target.file_name()) else {
        return;
    };
    let dir = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    let prefix = format!(".{}.tmp-", name.to_string_lossy());
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        if e.file_name().to_string_lossy().starts_with(&prefix) {
            let _ = std::fs::remove_file(e.path());
        }
    }
}
