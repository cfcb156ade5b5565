//! `impasto bench`: the standard workloads for benchmarking brush models.
//!
//! A workload is a synthetic stroke stream (random positions and directions, gently
//! curving 8-point paths of mean length 40 px, a pressure swell, random colours) of a
//! given stroke count, canvas size and mean stroke width, painted with one brush model on
//! a given number of threads through the production tiled compositor. Every registered
//! model in [`crate::brush::MODELS`] is measured, so a new model shows up here without
//! other changes.
//!
//! The figures are wall time per frame (best of the runs), strokes per second, covered
//! megapixels per second and peak resident memory. Covered pixels are each stroke's
//! analytic footprint (length × width plus its round caps), summed: the work a brush
//! has to do, independent of how the model spends it. This module measures; it never
//! decides what is fast enough.

pub(crate) mod chart;

pub use chart::write_chart;

use std::time::Instant;

use glam::Vec2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::brush::{BrushModel, BrushPreset, PresetLibrary};
use crate::canvas::CanvasConfig;
use crate::composite::{paint, CompositeOptions};
use crate::error::{Error, Result};
use crate::stream::StrokeStream;
use crate::strokes::{Stroke, StrokePoint};

/// One benchmark configuration.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Workload {
    /// Number of strokes.
    pub strokes: usize,
    /// Canvas width, pixels.
    pub width: u32,
    /// Canvas height, pixels.
    pub height: u32,
    /// Mean stroke width, pixels.
    pub stroke_width: f32,
    /// Worker threads.
    pub threads: usize,
}

/// The standard matrix: 2,000 / 20,000 / 80,000 strokes × 1280×720 / 1920×1080 /
/// 3840×2160 × 4 / 12 / 40 px × 1 thread and all threads. `quick` keeps 2,000 and
/// 20,000 strokes at 1280×720 and 12 px (for CI).
pub fn standard_workloads(quick: bool, all_threads: usize) -> Vec<Workload> {
    let threads: Vec<usize> = if all_threads > 1 {
        vec![1, all_threads]
    } else {
        vec![1]
    };
    let (counts, canvases, widths): (&[usize], &[(u32, u32)], &[f32]) = if quick {
        (&[2_000, 20_000], &[(1280, 720)], &[12.0])
    } else {
        (
            &[2_000, 20_000, 80_000],
            &[(1280, 720), (1920, 1080), (3840, 2160)],
            &[4.0, 12.0, 40.0],
        )
    };
    let mut out = Vec::new();
    for &(width, height) in canvases {
        for &strokes in counts {
            for &stroke_width in widths {
                for &t in &threads {
                    out.push(Workload {
                        strokes,
                        width,
                        height,
                        stroke_width,
                        threads: t,
                    });
                }
            }
        }
    }
    out
}

/// The workload's stroke stream painted with `preset` (seeded, so every model sees the
/// same strokes).
pub fn stream(w: &Workload, preset: &BrushPreset) -> StrokeStream {
    let mut rng = ChaCha8Rng::seed_from_u64(0x1a5_7051 ^ w.strokes as u64);
    let strokes = (0..w.strokes)
        .map(|i| {
            let mut p = Vec2::new(
                rng.random_range(0.0..w.width as f32),
                rng.random_range(0.0..w.height as f32),
            );
            let len = rng.random_range(20.0f32..60.0);
            let a0 = rng.random_range(0.0..std::f32::consts::TAU);
            let bend = rng.random_range(-0.8f32..0.8);
            let points = (0..8)
                .map(|k| {
                    let f = k as f32 / 7.0;
                    if k > 0 {
                        p += Vec2::from_angle(a0 + bend * f) * (len / 7.0);
                    }
                    StrokePoint {
                        pos: p,
                        pressure: 0.5 + 0.5 * (f * 3.1).sin(),
                        tilt: 0.0,
                    }
                })
                .collect();
            Stroke {
                id: i as u64,
                points,
                width: w.stroke_width * rng.random_range(0.5f32..1.5),
                color: [rng.random(), rng.random(), rng.random()],
                opacity: 1.0,
                depth: 1000.0 - i as f32 * 1e-3,
                brush: 0,
                seed: rng.random(),
            }
        })
        .collect();
    StrokeStream {
        frame: 0,
        width: w.width,
        height: w.height,
        seed: 0,
        canvas: CanvasConfig::default(),
        brushes: vec![preset.clone()],
        strokes,
    }
}

/// The analytic footprint of all strokes, in pixels.
pub fn covered_pixels(s: &StrokeStream) -> f64 {
    s.strokes
        .iter()
        .map(|t| {
            let w = t.width as f64;
            t.length() as f64 * w + std::f64::consts::PI * w * w / 4.0
        })
        .sum()
}

/// One measurement.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct BenchResult {
    /// Brush model.
    pub model: String,
    /// Preset used for it.
    pub preset: String,
    /// The workload.
    pub workload: Workload,
    /// Best wall time per frame over the runs, milliseconds.
    pub ms_per_frame: f64,
    /// Strokes painted per second.
    pub strokes_per_s: f64,
    /// Covered megapixels painted per second.
    pub covered_mpx_per_s: f64,
    /// Peak resident memory of the process during the runs, MiB (Linux; 0 elsewhere).
    pub peak_rss_mib: f64,
}

/// A representative preset for `model`: the built-in preset `round-oil` for `bristle`,
/// otherwise the first built-in preset using the model, otherwise `round-oil` with its
/// model swapped.
pub fn preset_for(model: &dyn BrushModel, lib: &PresetLibrary) -> Result<BrushPreset> {
    let by_model = |name: &str| {
        lib.get(name)
            .ok()
            .filter(|p| p.model == model.name())
            .cloned()
    };
    if let Some(p) =
        by_model("round-oil").or_else(|| lib.iter().find(|p| p.model == model.name()).cloned())
    {
        return Ok(p);
    }
    let mut p = lib.get("round-oil")?.clone();
    p.model = model.name().to_string();
    Ok(p)
}

/// Paints `w` with `model` `runs` times and reports the best.
pub fn run(
    model: &dyn BrushModel,
    preset: &BrushPreset,
    w: &Workload,
    runs: usize,
) -> Result<BenchResult> {
    let s = stream(w, preset);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(w.threads)
        .build()
        .map_err(|e| Error::Invalid(format!("cannot start {} threads: {e}", w.threads)))?;
    reset_peak_rss();
    let mut best = f64::INFINITY;
    for _ in 0..runs.max(1) {
        let t = Instant::now();
        let canvas = pool.install(|| paint(&s, &CompositeOptions::default()))?;
        best = best.min(t.elapsed().as_secs_f64());
        drop(std::hint::black_box(canvas));
    }
    Ok(BenchResult {
        model: model.name().to_string(),
        preset: preset.name.clone(),
        workload: *w,
        ms_per_frame: best * 1e3,
        strokes_per_s: w.strokes as f64 / best,
        covered_mpx_per_s: covered_pixels(&s) / best / 1e6,
        peak_rss_mib: peak_rss_kib() as f64 / 1024.0,
    })
}

/// Resets the kernel's peak-RSS counter for this process (Linux `clear_refs` 5).
fn reset_peak_rss() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

/// Peak resident set size since the last reset, KiB (`VmHWM`), or 0 if unknown.
pub fn peak_rss_kib() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse().ok())
        })
        .unwrap_or(0)
}

/// The results as CSV.
pub fn csv(results: &[BenchResult]) -> String {
    let mut s = String::from("model,preset,strokes,width,height,stroke_width_px,threads,ms_per_frame,strokes_per_s,covered_mpx_per_s,peak_rss_mib\n");
    for r in results {
        let w = &r.workload;
        s += &format!(
            "{},{},{},{},{},{},{},{:.3},{:.1},{:.3},{:.1}\n",
            r.model,
            r.preset,
            w.strokes,
            w.width,
            w.height,
            w.stroke_width,
            w.threads,
            r.ms_per_frame,
            r.strokes_per_s,
            r.covered_mpx_per_s,
            r.peak_rss_mib
        );
    }
    s
}

/// The results as an aligned text table.
pub fn table(results: &[BenchResult]) -> String {
    let mut s = format!(
        "{:<8} {:>7} {:>10} {:>6} {:>4} {:>10} {:>12} {:>10} {:>9}\n",
        "model", "strokes", "canvas", "width", "thr", "ms/frame", "strokes/s", "Mpx/s", "peak MiB"
    );
    for r in results {
        let w = &r.workload;
        s += &format!(
            "{:<8} {:>7} {:>10} {:>6} {:>4} {:>10.1} {:>12.0} {:>10.1} {:>9.0}\n",
            r.model,
            w.strokes,
            format!("{}x{}", w.width, w.height),
            w.stroke_width,
            w.threads,
            r.ms_per_frame,
            r.strokes_per_s,
            r.covered_mpx_per_s,
            r.peak_rss_mib
        );
    }
    s
}
