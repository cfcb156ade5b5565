//! `impasto export-painter` and `impasto replay`: argument handling around
//! [`crate::painter`].

use std::io::Read as _;
use std::path::{Path, PathBuf};

use anyhow::{anyhow, Context};
use clap::Args;

use super::{CmdResult, Failure};
use crate::brush::PresetLibrary;
use crate::painter::{self, BrushMap, ExportOptions, ParseOptions, ReplayOptions};

/// Arguments of `impasto export-painter`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// The scene file.
    pub scene: PathBuf,
    /// Frames to export: `N`, `A-B` or a comma-separated list of those (e.g. `1-48`).
    #[arg(long)]
    pub frames: String,
    /// Output path pattern; a run of `#` is replaced by the zero-padded frame number
    /// (e.g. `scripts/shot.####.txt`).
    #[arg(long)]
    pub out: String,
    /// `artist_name` written in the header.
    #[arg(long, default_value = "")]
    pub artist: String,
    /// Do not write per-stroke `start_random` lines (replay then derives seeds from the
    /// header seed and the stroke index).
    #[arg(long)]
    pub no_seeds: bool,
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

/// Arguments of `impasto replay`.
#[derive(Debug, Args)]
pub struct ReplayArgs {
    /// The recording.
    pub script: PathBuf,
    /// Output image.
    #[arg(short = 'o', long = "out")]
    pub out: PathBuf,
    /// TOML file mapping Painter variants to impasto presets (see docs/painter.md).
    #[arg(long)]
    pub brush_map: Option<PathBuf>,
    /// Extra preset folder: every `*.toml` in it is added to the built-in presets.
    #[arg(long)]
    pub presets: Option<PathBuf>,
    /// Output format (default: from the output file's extension, else PNG).
    #[arg(long, value_enum)]
    pub format: Option<crate::output::OutputFormat>,
    /// Brush diameter in pixels for strokes before any `max_size_slider`.
    #[arg(long, default_value_t = 20.0)]
    pub default_size: f32,
    /// Step over malformed commands (listing them) instead of failing.
    #[arg(long)]
    pub lenient: bool,
    /// Report skipped commands, warnings and the variant → preset choices.
    #[arg(short, long)]
    pub verbose: bool,
}

/// Runs `export-painter`.
pub fn run_export(a: ExportArgs) -> CmdResult {
    let frames = crate::frames::FrameSpec::parse(&a.frames).map_err(Failure::input)?;
    if !crate::frames::pattern_has_frame(&a.out) && frames.len() > 1 {
        return Err(Failure::input(anyhow!(
            "--out {:?} has no frame field (`####` or `{{frame:04}}`), but {} frames were asked for",
            a.out,
            frames.len()
        )));
    }
    let scene = crate::scene::Scene::load(&a.scene).map_err(Failure::input)?;
    super::check_budget(
        &scene,
        a.max_particles,
        a.max_memory,
        &crate::budget::Work::Export,
    )?;
    let step = super::render::Step::start("reading the scene", false);
    let tell = |m: String| step.set(m);
    let renderer = crate::render::Renderer::new_reporting(scene, &tell).map_err(Failure::input)?;
    let problems = renderer.validate_frames_reporting(&frames, &tell);
    drop(step);
    if !problems.is_empty() {
        return Err(Failure::input(anyhow!("{}", problems.join("\n"))));
    }
    let opts = ExportOptions {
        artist: a.artist.clone(),
        carry_seeds: !a.no_seeds,
        ..ExportOptions::default()
    };
    for f in frames {
        let stream = crate::render::stroke_stream(&renderer, f)
            .map_err(|e| Failure::runtime(anyhow!("frame {f}: {e}")))?;
        let text = painter::export::script_text(&stream, &opts)
            .map_err(|e| Failure::runtime(anyhow!("frame {f}: {e}")))?;
        let path = PathBuf::from(crate::frames::expand_pattern(&a.out, f));
        write_atomic(&path, text.as_bytes()).map_err(Failure::runtime)?;
    }
    Ok(())
}

/// Runs `replay`.
pub fn run_replay(a: ReplayArgs) -> CmdResult {
    let name = a.script.display().to_string();
    let src = read_script(&a.script).map_err(Failure::input)?;
    let script = painter::parse(&src, &ParseOptions { lenient: a.lenient })
        .map_err(|e| Failure::input(anyhow!("{name}: {e}")))?;
    let map = match &a.brush_map {
        Some(p) => BrushMap::from_file(p).map_err(Failure::input)?,
        None => BrushMap::default(),
    };
    let mut lib = PresetLibrary::builtin();
    if let Some(dir) = &a.presets {
        lib.load_dir(dir).map_err(Failure::input)?;
    }
    let opts = ReplayOptions {
        default_size: a.default_size,
    };
    let (stream, report) = painter::to_stream(&script, &lib, &map, &opts)
        .map_err(|e| Failure::input(anyhow!("{name}: {e}")))?;
    if a.verbose {
        print_report(&name, &script, &report);
    } else {
        print_skipped(&name, &script);
    }
    // The documented canvas limits are only true within the memory the machine has:
    // the same budget as `impasto render` (canvas fields and output passes).
    let (limit, source) = crate::budget::default_memory();
    let need = crate::budget::canvas_bytes(stream.width, stream.height);
    if need > limit as f64 {
        return Err(Failure::input(anyhow!(
            "{name}: budget: the new_3 canvas {}×{} needs about {}, over the memory limit of {} ({source}); record a smaller canvas",
            stream.width,
            stream.height,
            crate::budget::bytes_text(need),
            crate::budget::bytes_text(limit as f64)
        )));
    }
    let canvas = crate::composite::paint(&stream, &Default::default()).map_err(Failure::runtime)?;
    let out = crate::output::OutputOptions {
        format: a.format,
        ..Default::default()
    };
    super::render::create_parent(&a.out).map_err(Failure::runtime)?;
    crate::output::write_frame(&canvas, &crate::shade::ShadeConfig::default(), &a.out, &out)
        .map_err(Failure::runtime)?;
    Ok(())
}

fn read_script(path: &Path) -> anyhow::Result<String> {
    let f = std::fs::File::open(path)
        .with_context(|| format!("{}: cannot open recording", path.display()))?;
    let mut bytes = Vec::new();
    f.take(painter::MAX_SCRIPT_BYTES + 1)
        .read_to_end(&mut bytes)
        .with_context(|| format!("{}: cannot read recording", path.display()))?;
    if bytes.len() as u64 > painter::MAX_SCRIPT_BYTES {
        return Err(anyhow!(
            "{}: recording is larger than {} bytes",
            path.display(),
            painter::MAX_SCRIPT_BYTES
        ));
    }
    // Painter writes ASCII; anything else is kept (replaced) rather than refused.
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

fn print_report(name: &str, script: &painter::Script, report: &painter::ReplayReport) {
    eprintln!(
        "{name}: {} strokes, {} points painted",
        report.strokes, report.points
    );
    let summary = script.skipped_summary();
    if !summary.is_empty() {
        eprintln!(
            "{name}: skipped {} commands impasto does not simulate ({} kinds):",
            script.skipped.len(),
            summary.len()
        );
        for (op, count, lines) in summary {
            let documented = script.skipped.iter().any(|s| s.name == op && s.documented);
            let shown: Vec<String> = lines.iter().take(10).map(|l| l.to_string()).collect();
            let more = if lines.len() > 10 { ", …" } else { "" };
            eprintln!(
                "  {op} ×{count}{} at line {}{more}",
                if documented {
                    ""
                } else {
                    " (unknown to impasto)"
                },
                shown.join(", ")
            );
        }
    }
    for w in &script.warnings {
        eprintln!(
            "{name}: line {}, column {}: skipped: {}",
            w.line, w.col, w.message
        );
    }
    for l in &report.empty_strokes {
        eprintln!("{name}: line {l}: stroke with no points dropped");
    }
    for (v, p, rule) in &report.mappings {
        let v = v.to_string();
        let v = if v.trim().trim_matches('/').trim().is_empty() {
            "(none: the recording has no `variant` command)".to_string()
        } else {
            v
        };
        eprintln!("{name}: variant {v} → preset `{p}` ({rule})");
    }
}

/// Most `--lenient` skips listed one per line without `--verbose`.
const MAX_LISTED_SKIPS: usize = 10;

/// One warning line per command `--lenient` skipped (at most [`MAX_LISTED_SKIPS`], then
/// a count), so a lenient replay never drops commands silently.
fn print_skipped(name: &str, script: &painter::Script) {
    for w in script.warnings.iter().take(MAX_LISTED_SKIPS) {
        eprintln!(
            "warning: {name}: line {}, column {}: skipped: {}",
            w.line, w.col, w.message
        );
    }
    if script.warnings.len() > MAX_LISTED_SKIPS {
        eprintln!(
            "warning: {name}: {} more commands skipped (--verbose lists them all)",
            script.warnings.len() - MAX_LISTED_SKIPS
        );
    }
}

/// Writes `bytes` to `path` through a temporary file in the same folder, so a failure
/// never leaves a half-written script.
fn write_atomic(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty());
    if let Some(d) = dir {
        std::fs::create_dir_all(d)
            .with_context(|| format!("{}: cannot create folder", d.display()))?;
    }
    let file = path
        .file_name()
        .ok_or_else(|| anyhow!("{}: not a file path", path.display()))?;
    let tmp = path.with_file_name(format!(
        ".{}.tmp{}",
        file.to_string_lossy(),
        std::process::id()
    ));
    std::fs::write(&tmp, bytes).with_context(|| format!("{}: cannot write", tmp.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        anyhow!("{}: cannot write: {e}", path.display())
    })
}
