//! Coherence over a frame range: the warping error of every consecutive pair.
//!
//! Pairs are (f, f+1) for each frame f of the list whose successor f+1 is also in the
//! list, because the motion vectors of frame f point to frame f+1 (so `1-48` gives 47
//! pairs and `1-9:2` gives none). Every needed file is checked to exist before any is
//! read. Each frame is read once. The means are unweighted means over the pairs that
//! compared at least one pixel.

use std::path::PathBuf;

use serde::Serialize;

use super::{
    warping_error, warping_error_with_map, CoherenceError, MotionFrame, PairStats, PixelClass,
    WarpConfig,
};
use crate::frames::{expand_pattern, pattern_has_frame};

/// One frame pair's result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PairReport {
    /// Frame t.
    pub from: i64,
    /// Frame t+1.
    pub to: i64,
    /// The numbers.
    #[serde(flatten)]
    pub stats: PairStats,
}

/// The result over a sequence.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SequenceReport {
    /// Every pair, in frame order.
    pub pairs: Vec<PairReport>,
    /// Mean warping error over pairs (`None` when no pair compared a pixel).
    pub mean_warping_error: Option<f64>,
    /// Mean popping fraction over pairs (`None` when no pair compared a pixel).
    pub mean_popping_fraction: Option<f64>,
    /// Largest popping fraction of any pair.
    pub max_popping_fraction: Option<f64>,
}

/// The consecutive pairs (f, f+1) of a frame list.
pub fn consecutive_pairs(frames: &[i64]) -> Vec<(i64, i64)> {
    let set: std::collections::BTreeSet<i64> = frames.iter().copied().collect();
    set.iter()
        .filter_map(|&f| f.checked_add(1).filter(|n| set.contains(n)).map(|n| (f, n)))
        .collect()
}

/// Measures the frames named by `pattern` (e.g. `out/shot.####.exr`).
pub fn evaluate_sequence(
    pattern: &str,
    frames: &[i64],
    cfg: &WarpConfig,
) -> Result<SequenceReport, CoherenceError> {
    run_pairs(pattern, frames, cfg, None)
}

/// What [`evaluate_sequence_with_maps`] hands over for each pair: frame t's number, the
/// frame, and its per-pixel classes.
pub type MapSink<'a> =
    dyn FnMut(i64, &MotionFrame, &[PixelClass]) -> Result<(), CoherenceError> + 'a;

/// [`evaluate_sequence`], also handing every pair's pixel classes to `on_map` (called
/// in frame order, once per pair, with frame t).
pub fn evaluate_sequence_with_maps(
    pattern: &str,
    frames: &[i64],
    cfg: &WarpConfig,
    on_map: &mut MapSink,
) -> Result<SequenceReport, CoherenceError> {
    run_pairs(pattern, frames, cfg, Some(on_map))
}

fn run_pairs(
    pattern: &str,
    frames: &[i64],
    cfg: &WarpConfig,
    mut on_map: Option<&mut MapSink>,
) -> Result<SequenceReport, CoherenceError> {
    if !pattern_has_frame(pattern) {
        return Err(CoherenceError::NoPlaceholder(pattern.to_string()));
    }
    let pairs = consecutive_pairs(frames);
    if pairs.is_empty() {
        let list: Vec<String> = frames.iter().map(i64::to_string).collect();
        return Err(CoherenceError::NoPairs {
            frames: list.join(","),
        });
    }
    let path = |f: i64| PathBuf::from(expand_pattern(pattern, f));
    let mut needed: Vec<i64> = pairs.iter().flat_map(|&(a, b)| [a, b]).collect();
    needed.dedup();
    let missing: Vec<String> = needed
        .iter()
        .map(|&f| path(f))
        .filter(|p| !p.is_file())
        .map(|p| p.display().to_string())
        .collect();
    if !missing.is_empty() {
        return Err(CoherenceError::MissingFrames(missing));
    }
    let mut cache: Option<(i64, MotionFrame)> = None;
    let mut out = Vec::with_capacity(pairs.len());
    for (a, b) in pairs {
        let first = match cache.take() {
            Some((f, frame)) if f == a => frame,
            _ => MotionFrame::read_exr(&path(a))?,
        };
        let second = MotionFrame::read_exr(&path(b))?;
        let measured = match on_map.as_deref_mut() {
            Some(sink) => warping_error_with_map(&first, &second, cfg).and_then(|(st, map)| {
                sink(a, &first, &map)?;
                Ok(st)
            }),
            None => warping_error(&first, &second, cfg),
        };
        let stats = measured.map_err(|e| match e {
            CoherenceError::SizeMismatch {
                first_size,
                second_size,
                ..
            } => CoherenceError::SizeMismatch {
                first: path(a).display().to_string(),
                first_size,
                second: path(b).display().to_string(),
                second_size,
            },
            other => other,
        })?;
        out.push(PairReport {
            from: a,
            to: b,
            stats,
        });
        cache = Some((b, second));
    }
    Ok(summarise(out))
}

/// Builds a report from pair results.
pub fn summarise(pairs: Vec<PairReport>) -> SequenceReport {
    let errs: Vec<f64> = pairs.iter().filter_map(|p| p.stats.warping_error).collect();
    let pops: Vec<f64> = pairs
        .iter()
        .filter_map(|p| p.stats.popping_fraction)
        .collect();
    let mean = |v: &[f64]| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
    SequenceReport {
        mean_warping_error: mean(&errs),
        mean_popping_fraction: mean(&pops),
        max_popping_fraction: pops.iter().copied().reduce(f64::max),
        pairs,
    }
}
