//! `impasto coherence`: the warping error and popping of a rendered EXR sequence, as a
//! table per frame pair plus the mean, or JSON.
//!
//! Exit codes follow [`crate::cli`]: 0 on success, 2 for bad input (malformed frame
//! spec, pattern without a frame placeholder, missing frame files or channels, frames
//! of different sizes, no consecutive pair), checked before anything is printed.
//! `--pop-map` writes, per pair, a PNG of where frame t pops (see
//! [`crate::coherence::popmap`]), atomically, named by frame t.

use clap::Args;

use super::{CmdResult, Failure};
use crate::coherence::{
    evaluate_sequence, evaluate_sequence_with_maps, pop_map_image, CoherenceError, WarpConfig,
};
use crate::frames::{expand_pattern, pattern_has_frame, FrameSpec};

/// Arguments of `impasto coherence`.
#[derive(Debug, Args)]
pub struct CoherenceArgs {
    /// EXR path pattern with `####` or `{frame:04}`, e.g. 'out/shot.####.exr'.
    pub pattern: String,
    /// Frames to measure, e.g. `1-48`; pairs are (f, f+1) with both in the list.
    #[arg(long, value_name = "SPEC")]
    pub frames: String,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Coverage at or above which a pixel counts as painted.
    #[arg(long, default_value_t = WarpConfig::default().painted_alpha, value_name = "A")]
    pub painted_alpha: f32,
    /// Relative depth tolerance of the occlusion test when `motion.z` is present.
    #[arg(long, default_value_t = WarpConfig::default().depth_tolerance, value_name = "FRACTION")]
    pub depth_tolerance: f32,
    /// Relative depth tolerance of the occlusion test without `motion.z`.
    #[arg(long, default_value_t = WarpConfig::default().depth_tolerance_without_motion_z, value_name = "FRACTION")]
    pub depth_tolerance_without_motion_z: f32,
    /// Compensated change (max linear-RGB channel difference) above which a pixel pops.
    #[arg(long, default_value_t = WarpConfig::default().pop_threshold, value_name = "DELTA")]
    pub pop_threshold: f32,
    /// Also write a PNG per pair showing where frame t pops (red), holds (grey), is
    /// occluded (blue) or bare (black); a pattern with `####` or `{frame:04}` ending in
    /// `.png`, named by frame t, e.g. 'out/pop.####.png'.
    #[arg(long, value_name = "PATTERN")]
    pub pop_map: Option<String>,
}

/// Writes one pop map PNG atomically.
fn write_pop_map(path: &std::path::Path, img: &image::RgbImage) -> Result<(), CoherenceError> {
    let fail = |message: String| CoherenceError::Write {
        path: path.to_path_buf(),
        message,
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| fail(e.to_string()))?;
    }
    let staged = crate::output::atomic::stage(path, None, |sink| {
        img.write_to(sink, image::ImageFormat::Png)
            .map_err(|e| crate::output::OutputError::invalid(path, e.to_string()))
    })
    .map_err(|e| fail(e.to_string()))?;
    staged.commit().map_err(|e| fail(e.to_string()))?;
    Ok(())
}

fn opt(v: Option<f64>, digits: usize, scale: f64) -> String {
    v.map_or_else(|| "-".to_string(), |v| format!("{:.digits$}", v * scale))
}

/// Runs `coherence`.
pub fn run(a: CoherenceArgs) -> CmdResult {
    let frames = FrameSpec::parse(&a.frames)
        .map_err(|e| Failure::input(anyhow::anyhow!("--frames: {e}")))?;
    for (name, v) in [
        ("--painted-alpha", a.painted_alpha),
        ("--depth-tolerance", a.depth_tolerance),
        (
            "--depth-tolerance-without-motion-z",
            a.depth_tolerance_without_motion_z,
        ),
        ("--pop-threshold", a.pop_threshold),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(Failure::input(anyhow::anyhow!(
                "{name}: expected a finite number >= 0, got {v}"
            )));
        }
    }
    let cfg = WarpConfig {
        painted_alpha: a.painted_alpha,
        depth_tolerance: a.depth_tolerance,
        depth_tolerance_without_motion_z: a.depth_tolerance_without_motion_z,
        pop_threshold: a.pop_threshold,
    };
    let report = match &a.pop_map {
        None => evaluate_sequence(&a.pattern, &frames, &cfg).map_err(Failure::input)?,
        Some(map) => {
            let png = std::path::Path::new(map)
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("png"));
            if !pattern_has_frame(map) || !png {
                return Err(Failure::input(anyhow::anyhow!(
                    "--pop-map `{map}`: expected a PNG path pattern with `####` or `{{frame:04}}`, e.g. 'out/pop.####.png'"
                )));
            }
            let mut sink = |f: i64, frame: &crate::coherence::MotionFrame, classes: &[_]| {
                let path = std::path::PathBuf::from(expand_pattern(map, f));
                write_pop_map(&path, &pop_map_image(frame, classes))
            };
            evaluate_sequence_with_maps(&a.pattern, &frames, &cfg, &mut sink).map_err(|e| {
                if matches!(e, CoherenceError::Write { .. }) {
                    Failure::runtime(e)
                } else {
                    Failure::input(e)
                }
            })?
        }
    };
    if a.json {
        let text = serde_json::to_string_pretty(&report).map_err(Failure::runtime)?;
        println!("{text}");
        return Ok(());
    }
    println!(
        "{:>7} {:>7} {:>10} {:>10} {:>14} {:>10}",
        "from", "to", "painted", "compared", "warp error", "popping %"
    );
    for p in &report.pairs {
        let s = &p.stats;
        println!(
            "{:>7} {:>7} {:>10} {:>10} {:>14} {:>10}",
            p.from,
            p.to,
            s.painted,
            s.compared,
            opt(s.warping_error, 8, 1.0),
            opt(s.popping_fraction, 4, 100.0)
        );
    }
    println!(
        "{:>7} {:>7} {:>10} {:>10} {:>14} {:>10}",
        "mean",
        "",
        "",
        "",
        opt(report.mean_warping_error, 8, 1.0),
        opt(report.mean_popping_fraction, 4, 100.0)
    );
    println!(
        "max popping {}% of compared pixels",
        opt(report.max_popping_fraction, 4, 100.0)
    );
    Ok(())
}
