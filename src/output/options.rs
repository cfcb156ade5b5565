//! What to write: file formats, bit depths, per-pass EXR precision.
//!
//! Plain settings with defaults; choosing file names from them lives in
//! [`super::target`], encoding in [`super::png`] and [`super::exr`].

use serde::{Deserialize, Serialize};

/// Which file(s) a frame becomes (`--format png|exr|both`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum OutputFormat {
    /// sRGB PNG of the canvas as seen.
    Png,
    /// Scene-linear multi-channel OpenEXR with every render pass.
    Exr,
    /// Both: `name.png` and `name.exr`.
    Both,
}

/// PNG sample depth.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum PngDepth {
    /// 8 bits per sample (default).
    #[default]
    #[value(name = "8")]
    #[serde(rename = "8")]
    Eight,
    /// 16 bits per sample.
    #[value(name = "16")]
    #[serde(rename = "16")]
    Sixteen,
}

/// An optional EXR pass group (`--passes id,mattes`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Pass {
    /// `id.object` and `id.stroke` (`uint`): the 1-based object index and a stable
    /// stroke hash of each pixel's stroke, 0 where no stroke painted.
    Id,
    /// `matte.<object>` per object: its share of the pixel's alpha.
    Mattes,
}

/// Storage of one EXR pass.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Precision {
    /// 16-bit IEEE half float (11 significant bits).
    Half,
    /// 32-bit IEEE float.
    Float,
}

/// Per-pass EXR precision.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ExrPrecision {
    /// `R`, `G`, `B`. Default: half.
    pub color: Precision,
    /// `A`. Default: half.
    pub alpha: Precision,
    /// `Z`. Default: float (depth needs more than 11 bits).
    pub depth: Precision,
    /// `height`. Default: float.
    pub height: Precision,
    /// `N.x`, `N.y`, `N.z`. Default: half (unit vectors, error ≤ 2⁻¹¹).
    pub normal: Precision,
    /// `motion.x`, `motion.y`. Default: float (half loses sub-pixel steps past 1024 px).
    pub motion: Precision,
}

impl Default for ExrPrecision {
    fn default() -> Self {
        ExrPrecision {
            color: Precision::Half,
            alpha: Precision::Half,
            depth: Precision::Float,
            height: Precision::Float,
            normal: Precision::Half,
            motion: Precision::Float,
        }
    }
}

/// What the EXR's `R,G,B` hold.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ExrColor {
    /// Shaded colour multiplied by `A` (associated alpha, the OpenEXR convention): bare
    /// pixels are `(0, 0, 0, 0)` and frames composite over plates with a plain "over".
    /// Default.
    #[default]
    Premultiplied,
    /// The canvas as seen, ground included, with `A` still the paint coverage.
    Canvas,
}

/// Lossless EXR compression.
///
/// RLE is the default: it writes a frame several times faster than ZIP, whose zlib the
/// `exr` crate runs at a fixed, fairly slow level, for files about a third larger.
/// Choose ZIP when disk space matters more than write time (`cargo bench --bench shade`,
/// group `encode`, compares them).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ExrCompression {
    /// No compression.
    None,
    /// Run-length encoding (default: fastest to write).
    #[default]
    Rle,
    /// zlib over 16 scan lines: smallest files, slowest to write.
    Zip,
    /// Wavelet, good for noisy float data.
    Piz,
}

/// Output settings for one frame.
#[derive(Clone, Debug, PartialEq)]
pub struct OutputOptions {
    /// File format; `None` infers it from the path's extension (`.png` or `.exr`).
    /// Default: `None`.
    pub format: Option<OutputFormat>,
    /// PNG sample depth. Default: 8 bits.
    pub png_depth: PngDepth,
    /// Write an RGBA PNG (straight alpha = paint coverage) instead of RGB (`--alpha`).
    /// Default: `false`.
    pub png_alpha: bool,
    /// Ask for the id passes (`--passes id`): the renderer fills
    /// [`FramePasses::objects`](super::FramePasses::objects)' ids for EXR files; the
    /// encoder writes whatever passes a frame holds. Default: `false`.
    pub ids: bool,
    /// Ask for the per-object mattes (`--passes mattes`), as `ids` does. Default: `false`.
    pub mattes: bool,
    /// Per-pass EXR precision. Default: see [`ExrPrecision`].
    pub exr_precision: ExrPrecision,
    /// What EXR `R,G,B` hold. Default: premultiplied.
    pub exr_color: ExrColor,
    /// EXR compression. Default: RLE (see [`ExrCompression`]).
    pub exr_compression: ExrCompression,
    /// EXR `Z` value written where the canvas is bare (no paint, depth = ∞ on the
    /// canvas), in camera depth units. Default: `f32::INFINITY`.
    pub bare_depth: f32,
    /// Testing hook: when `Some(n)`, every file write fails with an I/O error once `n`
    /// bytes have been written, as a crash would. Default: `None` (never set it in
    /// production).
    pub fail_after_bytes: Option<u64>,
}

impl Default for OutputOptions {
    fn default() -> Self {
        OutputOptions {
            format: None,
            png_depth: PngDepth::Eight,
            png_alpha: false,
            ids: false,
            mattes: false,
            exr_precision: ExrPrecision::default(),
            exr_color: ExrColor::Premultiplied,
            exr_compression: ExrCompression::Rle,
            bare_depth: f32::INFINITY,
            fail_after_bytes: None,
        }
    }
}
