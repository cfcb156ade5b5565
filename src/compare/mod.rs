//! Image comparison for regression checks: a candidate render against a reference.
//!
//! [`compare_files`] loads both images into opaque sRGB ([`load`]), checks or fixes
//! their sizes, and reports PSNR and per-channel errors ([`metrics`]), SSIM ([`ssim`])
//! and NVIDIA FLIP with its per-pixel map ([`flip`]). The numbers are meant to gate CI
//! jobs: `impasto compare` turns thresholds on them into an exit code.
//!
//! This module must not print or decide exit codes (the CLI does) and must not modify
//! its inputs. All metrics see the same sRGB values, so a linear EXR candidate is
//! compared as a viewer would show it next to a PNG reference.

pub mod exr;
pub mod flip;
pub mod load;
pub mod metrics;
pub mod ssim;
mod text;

use std::path::{Path, PathBuf};

use serde::Serialize;

pub use load::SrgbImage;

/// Everything that can go wrong while comparing.
#[derive(Debug, thiserror::Error)]
pub enum CompareError {
    /// A file could not be opened or read.
    #[error("{}: cannot read: {cause}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        cause: std::io::Error,
    },
    /// The file is not an image format impasto reads.
    #[error("{}: unknown image format (expected PNG, JPEG, TIFF or OpenEXR)", path.display())]
    UnknownFormat {
        /// The file.
        path: PathBuf,
    },
    /// The file claims a known format but does not decode.
    #[error("{}: {message}", path.display())]
    Decode {
        /// The file.
        path: PathBuf,
        /// What failed.
        message: String,
    },
    /// The two images differ in size and `resize` is off.
    #[error("size mismatch: reference {} is {}×{}, candidate {} is {}×{} (expected equal sizes; pass --resize to resample the candidate)",
        reference.display(), reference_size.0, reference_size.1, candidate.display(), candidate_size.0, candidate_size.1)]
    SizeMismatch {
        /// Reference file.
        reference: PathBuf,
        /// Reference width, height.
        reference_size: (u32, u32),
        /// Candidate file.
        candidate: PathBuf,
        /// Candidate width, height.
        candidate_size: (u32, u32),
    },
    /// The images are smaller than one SSIM window.
    #[error("images are {width}×{height}; SSIM needs at least {min}×{min} pixels")]
    TooSmall {
        /// Width.
        width: u32,
        /// Height.
        height: u32,
        /// [`ssim::MIN_SIDE`].
        min: u32,
    },
    /// The diff image could not be written.
    #[error("{}: cannot write diff image: {message}", path.display())]
    WriteDiff {
        /// The output file.
        path: PathBuf,
        /// What failed.
        message: String,
    },
}

/// Comparison settings.
#[derive(Debug, Clone, PartialEq)]
pub struct CompareOptions {
    /// Colour that alpha is composited over, as 8-bit sRGB code values. Default white
    /// `[255, 255, 255]`, the colour of bare canvas.
    pub background: [u8; 3],
    /// Resample the candidate to the reference's size (linear light, Catmull-Rom)
    /// instead of failing on a size mismatch. Default `false`.
    pub resize: bool,
    /// FLIP viewing condition in pixels per degree of visual angle. Default 67.
    pub pixels_per_degree: f32,
}

impl Default for CompareOptions {
    fn default() -> Self {
        CompareOptions {
            background: [255, 255, 255],
            resize: false,
            pixels_per_degree: flip::DEFAULT_PIXELS_PER_DEGREE,
        }
    }
}

/// The numbers of one comparison. Error values are on the 8-bit scale (0–255).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// Width of the compared images in pixels.
    pub width: u32,
    /// Height of the compared images in pixels.
    pub height: u32,
    /// Whether the candidate was resampled to the reference's size.
    pub resized: bool,
    /// PSNR in dB; `None` (JSON `null`) means infinite: the images are identical.
    pub psnr: Option<f64>,
    /// Mean SSIM over R, G, B (1 = identical).
    pub ssim: f64,
    /// SSIM of R, G and B.
    pub ssim_channels: [f64; 3],
    /// Mean of the FLIP error map (0 = identical, 1 = maximal).
    pub flip_mean: f64,
    /// Maximum of the FLIP error map.
    pub flip_max: f64,
    /// Mean absolute error of R, G, B in 8-bit code values.
    pub mean_abs_error: [f64; 3],
    /// Maximum absolute error of R, G, B in 8-bit code values.
    pub max_abs_error: [f64; 3],
    /// Mean CIEDE2000 colour difference.
    pub delta_e_mean: f64,
    /// 95th percentile CIEDE2000 colour difference.
    pub delta_e_p95: f64,
    /// Share of pixels with a false hue: ΔE > 15 and a hue turn over 40° between two
    /// chromatic (C* > 10) colours.
    pub false_hue: f64,
}

/// A report and the per-pixel FLIP map behind it.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// The numbers.
    pub report: Report,
    /// FLIP error per pixel, row-major, in `[0, 1]`.
    pub flip_map: Vec<f32>,
}

/// Compares two loaded images. Sizes must match unless `opts.resize` is set.
pub fn compare_images(
    reference: &SrgbImage,
    candidate: &SrgbImage,
    opts: &CompareOptions,
) -> Result<Comparison, CompareError> {
    compare_named(
        reference,
        candidate,
        opts,
        Path::new("reference"),
        Path::new("candidate"),
    )
}

/// Loads and compares two image files.
pub fn compare_files(
    reference: &Path,
    candidate: &Path,
    opts: &CompareOptions,
) -> Result<Comparison, CompareError> {
    let r = load::load_image(reference, opts.background)?;
    let c = load::load_image(candidate, opts.background)?;
    compare_named(&r, &c, opts, reference, candidate)
}

fn compare_named(
    reference: &SrgbImage,
    candidate: &SrgbImage,
    opts: &CompareOptions,
    rname: &Path,
    cname: &Path,
) -> Result<Comparison, CompareError> {
    let (w, h) = (reference.width, reference.height);
    let mut resized = false;
    let resampled;
    let candidate = if (candidate.width, candidate.height) != (w, h) {
        if !opts.resize {
            return Err(CompareError::SizeMismatch {
                reference: rname.into(),
                reference_size: (w, h),
                candidate: cname.into(),
                candidate_size: (candidate.width, candidate.height),
            });
        }
        resized = true;
        resampled = load::resize(candidate, w, h);
        &resampled
    } else {
        candidate
    };
    let s = ssim::ssim(reference, candidate).ok_or(CompareError::TooSmall {
        width: w,
        height: h,
        min: ssim::MIN_SIDE,
    })?;
    let flip_map = flip::flip_map(reference, candidate, opts.pixels_per_degree);
    let flip_mean = flip_map.iter().map(|&v| v as f64).sum::<f64>() / flip_map.len() as f64;
    let flip_max = flip_map.iter().fold(0.0f64, |m, &v| m.max(v as f64));
    let (mean_abs_error, max_abs_error) = metrics::channel_errors(reference, candidate);
    let (delta_e_mean, delta_e_p95, false_hue) = metrics::colour_errors(reference, candidate);
    Ok(Comparison {
        report: Report {
            width: w,
            height: h,
            resized,
            psnr: metrics::psnr(reference, candidate),
            ssim: s.mean,
            ssim_channels: s.channels,
            flip_mean,
            flip_max,
            mean_abs_error,
            max_abs_error,
            delta_e_mean,
            delta_e_p95,
            false_hue,
        },
        flip_map,
    })
}

/// Writes the FLIP map as a magma heat-map PNG, atomically (temporary file in the same
/// folder, then rename), so a failed write leaves no partial file.
pub fn write_heat_map(c: &Comparison, path: &Path) -> Result<(), CompareError> {
    let err = |message: String| CompareError::WriteDiff {
        path: path.into(),
        message,
    };
    let img = flip::heat_map(&c.flip_map, c.report.width, c.report.height);
    let name = path
        .file_name()
        .ok_or_else(|| err("not a file path".into()))?
        .to_string_lossy();
    let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
    img.save_with_format(&tmp, image::ImageFormat::Png)
        .map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            err(e.to_string())
        })?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        err(e.to_string())
    })
}
