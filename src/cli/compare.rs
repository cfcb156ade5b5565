//! `impasto compare`: metrics of a candidate image against a reference, as a table or
//! JSON, with optional thresholds that become the exit code.
//!
//! Exit codes follow [`crate::cli`]: 0 when every given threshold holds, 1 when a
//! threshold fails (the message names each failed threshold; the report is still
//! printed and `--diff` still written), 2 for bad input (missing or unreadable file,
//! unknown format, size mismatch without `--resize`, bad arguments).

use std::path::PathBuf;

use clap::Args;
use serde::Serialize;

use super::{CmdResult, Failure};
use crate::compare::{compare_files, write_heat_map, CompareOptions, Report};

/// Arguments of `impasto compare`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// The reference image (PNG, JPEG, TIFF or OpenEXR).
    pub reference: PathBuf,
    /// The candidate image (PNG, JPEG, TIFF or OpenEXR).
    pub candidate: PathBuf,
    /// Write a heat map PNG of the per-pixel FLIP difference (magma colour map).
    #[arg(long, value_name = "PNG")]
    pub diff: Option<PathBuf>,
    /// Print the report as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Fail (exit 1) when the mean SSIM is below this value (in [-1, 1]).
    #[arg(long, value_name = "SSIM", value_parser = parse_ssim)]
    pub fail_below_ssim: Option<f64>,
    /// Fail (exit 1) when the mean FLIP error is above this value (in [0, 1]).
    #[arg(long, value_name = "FLIP", value_parser = parse_flip)]
    pub fail_above_flip: Option<f64>,
    /// Resample the candidate to the reference's size (linear light, Catmull-Rom)
    /// instead of failing on a size mismatch.
    #[arg(long)]
    pub resize: bool,
    /// Background that alpha is composited over, as 8-bit sRGB `R,G,B`.
    #[arg(long, value_name = "R,G,B", default_value = "255,255,255", value_parser = parse_background)]
    pub background: [u8; 3],
    /// FLIP viewing condition in pixels per degree of visual angle.
    #[arg(long, value_name = "PPD", default_value_t = crate::compare::flip::DEFAULT_PIXELS_PER_DEGREE, value_parser = parse_ppd)]
    pub pixels_per_degree: f32,
}

/// Parses `R,G,B` with each component an integer 0–255.
pub fn parse_background(s: &str) -> Result<[u8; 3], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let bad = || format!("`{s}`: expected three integers 0-255 as R,G,B, e.g. 255,255,255");
    if parts.len() != 3 {
        return Err(bad());
    }
    let mut out = [0u8; 3];
    for (o, p) in out.iter_mut().zip(parts) {
        *o = p.parse().map_err(|_| bad())?;
    }
    Ok(out)
}

fn parse_in(s: &str, lo: f64, hi: f64) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if (lo..=hi).contains(&v) => Ok(v),
        _ => Err(format!("`{s}`: expected a number in [{lo}, {hi}]")),
    }
}

fn parse_ssim(s: &str) -> Result<f64, String> {
    parse_in(s, -1.0, 1.0)
}

fn parse_flip(s: &str) -> Result<f64, String> {
    parse_in(s, 0.0, 1.0)
}

fn parse_ppd(s: &str) -> Result<f32, String> {
    match s.parse::<f32>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!(
            "`{s}`: expected a positive number of pixels per degree"
        )),
    }
}

/// The JSON document `--json` prints.
#[derive(Serialize)]
struct JsonOut<'a> {
    reference: String,
    candidate: String,
    #[serde(flatten)]
    report: &'a Report,
    fail_below_ssim: Option<f64>,
    fail_above_flip: Option<f64>,
    pass: bool,
    failures: &'a [String],
}

/// The threshold failures of a report, one message each.
pub fn threshold_failures(
    r: &Report,
    fail_below_ssim: Option<f64>,
    fail_above_flip: Option<f64>,
) -> Vec<String> {
    let mut out = Vec::new();
    if let Some(t) = fail_below_ssim {
        if r.ssim < t {
            out.push(format!("SSIM {:.6} is below --fail-below-ssim {t}", r.ssim));
        }
    }
    if let Some(t) = fail_above_flip {
        if r.flip_mean > t {
            out.push(format!(
                "mean FLIP {:.6} is above --fail-above-flip {t}",
                r.flip_mean
            ));
        }
    }
    out
}

fn fmt3(v: [f64; 3], digits: usize) -> String {
    format!("R {:.d$}  G {:.d$}  B {:.d$}", v[0], v[1], v[2], d = digits)
}

/// Runs `compare`.
pub fn run(a: CompareArgs) -> CmdResult {
    let opts = CompareOptions {
        background: a.background,
        resize: a.resize,
        pixels_per_degree: a.pixels_per_degree,
    };
    let c = compare_files(&a.reference, &a.candidate, &opts).map_err(Failure::input)?;
    if let Some(path) = &a.diff {
        // Exit 1 is reserved for threshold failures: a diff that cannot be written is
        // an input problem (exit 2). A missing folder is created, as `render` does.
        super::render::create_parent(path).map_err(Failure::input)?;
        write_heat_map(&c, path).map_err(Failure::input)?;
    }
    let r = &c.report;
    let failures = threshold_failures(r, a.fail_below_ssim, a.fail_above_flip);
    if a.json {
        let doc = JsonOut {
            reference: a.reference.display().to_string(),
            candidate: a.candidate.display().to_string(),
            report: r,
            fail_below_ssim: a.fail_below_ssim,
            fail_above_flip: a.fail_above_flip,
            pass: failures.is_empty(),
            failures: &failures,
        };
        let text = serde_json::to_string_pretty(&doc).map_err(Failure::runtime)?;
        println!("{text}");
    } else {
        println!("reference        {}", a.reference.display());
        println!("candidate        {}", a.candidate.display());
        println!(
            "size             {}x{}{}",
            r.width,
            r.height,
            if r.resized {
                " (candidate resized)"
            } else {
                ""
            }
        );
        match r.psnr {
            Some(p) => println!("PSNR             {p:.4} dB"),
            None => println!("PSNR             inf dB"),
        }
        println!(
            "SSIM             {:.6}  ({})",
            r.ssim,
            fmt3(r.ssim_channels, 6)
        );
        println!(
            "FLIP mean        {:.6}  (max {:.6})",
            r.flip_mean, r.flip_max
        );
        println!(
            "mean abs error   {}  (8-bit code values)",
            fmt3(r.mean_abs_error, 4)
        );
        println!("max abs error    {}", fmt3(r.max_abs_error, 4));
        println!(
            "CIEDE2000        mean {:.3}  p95 {:.3}  false hue {:.3} %",
            r.delta_e_mean,
            r.delta_e_p95,
            100.0 * r.false_hue
        );
        if let Some(path) = &a.diff {
            println!("diff             {}", path.display());
        }
        println!(
            "result           {}",
            if failures.is_empty() { "pass" } else { "FAIL" }
        );
    }
    if failures.is_empty() {
        Ok(())
    } else {
        Err(Failure::runtime(anyhow::anyhow!(
            "threshold failed: {}",
            failures.join("; ")
        )))
    }
}
