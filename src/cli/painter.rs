//! `impasto export-painter` and `impasto replay`: argument handling around
//! [`crate::painter`].

use std::io::Read as _;
use std::path::{Path, PathBuf};

use anyhow::{anyhow, Context};
use clap::{Args, ValueEnum};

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
}

/// Image format for `replay`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ImageFormat {
    /// 8-bit PNG.
    Png,
    /// OpenEXR (arrives with the EXR output work).
    Exr,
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
    pub format: Option<ImageFormat>,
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
    let frames = parse_frames(&a.frames).map_err(Failure::input)?;
    if !a.out.contains('#') && frames.len() > 1 {
        return Err(Failure::input(anyhow!(
            "--out {:?} has no `#` run for the frame number, but {} frames were asked for",
            a.out,
            frames.len()
        )));
    }
    let scene = crate::scene::Scene::load(&a.scene).map_err(Failure::input)?;
    let opts = ExportOptions {
        artist: a.artist.clone(),
        carry_seeds: !a.no_seeds,
        ..ExportOptions::default()
    };
    for f in frames {
        let stream = crate::render::stroke_stream(&scene, f)
            .map_err(|e| Failure::runtime(anyhow!("frame {f}: {e}")))?;
        let text = painter::export::script_text(&stream, &opts)
            .map_err(|e| Failure::runtime(anyhow!("frame {f}: {e}")))?;
        let path = PathBuf::from(frame_path(&a.out, f));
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
    }
    let format = a
        .format
        .unwrap_or_else(|| match a.out.extension().and_then(|e| e.to_str()) {
            Some(e) if e.eq_ignore_ascii_case("exr") => ImageFormat::Exr,
            _ => ImageFormat::Png,
        });
    // Lead: pass `format` into OutputOptions once EXR output lands.
    if format == ImageFormat::Exr {
        return Err(Failure::input(anyhow!(
            "--format exr: EXR output is not available in this build yet; write a .png"
        )));
    }
    let canvas = crate::composite::paint_reference(&stream).map_err(Failure::runtime)?;
    crate::output::write_frame(
        &canvas,
        &crate::shade::ShadeConfig::default(),
        &a.out,
        &crate::output::OutputOptions::default(),
    )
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
        eprintln!("{name}: variant {v} → preset `{p}` ({rule})");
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

// Lead: the two helpers below stand in for `crate::frames` (frame specs and `####`
// patterns) until it lands; swap them then.

/// Parses `N`, `A-B` and comma-separated lists of them, in order, without duplicates.
pub fn parse_frames(spec: &str) -> anyhow::Result<Vec<i64>> {
    const MAX_FRAMES: i64 = 1_000_000;
    let mut out: Vec<i64> = Vec::new();
    for part in spec.split(',') {
        let part = part.trim();
        let bad = || anyhow!("--frames {spec:?}: `{part}` is not a frame `N` or range `A-B`");
        let (a, b) = match part.get(1..).and_then(|rest| rest.find('-')).map(|i| i + 1) {
            Some(i) => (&part[..i], &part[i + 1..]),
            None => (part, part),
        };
        let a: i64 = a.trim().parse().map_err(|_| bad())?;
        let b: i64 = b.trim().parse().map_err(|_| bad())?;
        if b < a {
            return Err(anyhow!(
                "--frames {spec:?}: range `{part}` ends before it starts"
            ));
        }
        if b - a >= MAX_FRAMES || out.len() as i64 + (b - a) >= MAX_FRAMES {
            return Err(anyhow!("--frames {spec:?}: more than {MAX_FRAMES} frames"));
        }
        for f in a..=b {
            if !out.contains(&f) {
                out.push(f);
            }
        }
    }
    Ok(out)
}

/// `pattern` with each run of `#` replaced by `frame`, zero-padded to the run's length.
pub fn frame_path(pattern: &str, frame: i64) -> String {
    let mut out = String::new();
    let mut chars = pattern.chars().peekable();
    while let Some(c) = chars.next() {
        if c != '#' {
            out.push(c);
            continue;
        }
        let mut n: usize = 1;
        while chars.peek() == Some(&'#') {
            chars.next();
            n += 1;
        }
        if frame < 0 {
            out.push_str(&format!("-{:0n$}", -frame, n = n.saturating_sub(1).max(1)));
        } else {
            out.push_str(&format!("{frame:0n$}"));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_and_patterns() {
        assert_eq!(parse_frames("1-3,5,2").unwrap(), vec![1, 2, 3, 5]);
        assert_eq!(parse_frames("-2--1").unwrap(), vec![-2, -1]);
        assert!(parse_frames("3-1").is_err());
        assert!(parse_frames("a").is_err());
        assert!(parse_frames("0-99999999999").is_err());
        assert_eq!(frame_path("s/shot.####.txt", 7), "s/shot.0007.txt");
        assert_eq!(frame_path("x#", 12), "x12");
    }
}
