//! `impasto coherence`: the warping error and popping of a rendered EXR sequence, as a
//! table per frame pair plus the mean, or JSON.
//!
//! Exit codes follow [`crate::cli`]: 0 on success, 2 for bad input (malformed frame
//! spec, pattern without a frame placeholder, missing frame files or channels, frames
//! of different sizes, no consecutive pair), checked before anything is printed.

use clap::Args;

use super::{CmdResult, Failure};
use crate::coherence::{evaluate_sequence, WarpConfig};
use crate::frames::FrameSpec;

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
    let report = evaluate_sequence(&a.pattern, &frames, &cfg).map_err(Failure::input)?;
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
