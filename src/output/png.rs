//! PNG encoding: the canvas as seen, sRGB-encoded.
//!
//! The PNG holds the shaded colour of the canvas (paint over ground), converted with
//! [`crate::color`]'s sRGB curve (values outside `[0, 1]` clip) and tagged with an
//! `sRGB` chunk. 8 bits per sample by default, 16 on request (stored big-endian as PNG
//! requires). With alpha on, a fourth sample holds paint coverage, linear and straight
//! (unassociated), `round(coverage × max)`, and the colour is the straight colour
//! [`FramePasses::png_rgb`] when the frame has it (the paint's own colour, without the
//! ground that shows through partly covered pixels), else the canvas as seen. This file encodes; it does not choose file
//! names or write files atomically.

use std::io::Write;
use std::path::Path;

use rayon::prelude::*;

use super::error::OutputError;
use super::options::{OutputOptions, PngDepth};
use super::passes::FramePasses;
use crate::color::{linear_to_srgb16, linear_to_srgb8};

fn alpha8(a: f32) -> u8 {
    let a = if a.is_nan() { 0.0 } else { a.clamp(0.0, 1.0) };
    (a * 255.0 + 0.5) as u8
}

fn alpha16(a: f32) -> u16 {
    let a = if a.is_nan() { 0.0 } else { a.clamp(0.0, 1.0) };
    (a * 65535.0 + 0.5) as u16
}

/// The PNG's raw sample bytes, row-major, as the PNG stores them (16-bit big-endian).
pub fn png_samples(passes: &FramePasses, opts: &OutputOptions) -> Vec<u8> {
    let (h, w) = passes.alpha.dim();
    let ch = if opts.png_alpha { 4 } else { 3 };
    let bps = match opts.png_depth {
        PngDepth::Eight => 1,
        PngDepth::Sixteen => 2,
    };
    let rgb = match (&passes.png_rgb, opts.png_alpha) {
        (Some(straight), true) => straight,
        _ => &passes.rgb,
    };
    let rgb = rgb.as_standard_layout();
    let rgb = rgb.as_slice().unwrap_or(&[]);
    let alpha = passes.alpha.as_standard_layout();
    let alpha = alpha.as_slice().unwrap_or(&[]);
    let mut out = vec![0u8; h * w * ch * bps];
    if w == 0 || rgb.len() != h * w * 3 || alpha.len() != h * w {
        return out;
    }
    out.par_chunks_mut(w * ch * bps)
        .enumerate()
        .for_each(|(r, row)| {
            for (c, px) in row.chunks_exact_mut(ch * bps).enumerate() {
                let i = r * w + c;
                let a = alpha[i];
                let v = &rgb[3 * i..3 * i + 3];
                match opts.png_depth {
                    PngDepth::Eight => {
                        for k in 0..3 {
                            px[k] = linear_to_srgb8(v[k]);
                        }
                        if ch == 4 {
                            px[3] = alpha8(a);
                        }
                    }
                    PngDepth::Sixteen => {
                        for k in 0..3 {
                            px[2 * k..2 * k + 2]
                                .copy_from_slice(&linear_to_srgb16(v[k]).to_be_bytes());
                        }
                        if ch == 4 {
                            px[6..8].copy_from_slice(&alpha16(a).to_be_bytes());
                        }
                    }
                }
            }
        });
    out
}

fn png_err(path: &Path, e: png::EncodingError) -> OutputError {
    match e {
        png::EncodingError::IoError(io) => OutputError::io(path, io),
        other => OutputError::invalid(path, format!("PNG encoding failed: {other}")),
    }
}

/// Encodes `passes` as a PNG into `sink`; `path` names the file in errors.
pub fn encode_png<W: Write>(
    passes: &FramePasses,
    opts: &OutputOptions,
    sink: W,
    path: &Path,
) -> Result<(), OutputError> {
    passes.check(path)?;
    let (h, w) = passes.alpha.dim();
    let (Ok(w32), Ok(h32)) = (u32::try_from(w), u32::try_from(h)) else {
        return Err(OutputError::unsupported(
            path,
            format!("{w}×{h} is too large for PNG"),
        ));
    };
    let mut enc = png::Encoder::new(sink, w32, h32);
    enc.set_color(if opts.png_alpha {
        png::ColorType::Rgba
    } else {
        png::ColorType::Rgb
    });
    enc.set_depth(match opts.png_depth {
        PngDepth::Eight => png::BitDepth::Eight,
        PngDepth::Sixteen => png::BitDepth::Sixteen,
    });
    enc.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
    enc.set_compression(png::Compression::Fast);
    // The samples, and the encoder's compressed copy of them (at most about as large
    // with fast compression), before either is allocated.
    let channels = if opts.png_alpha { 4 } else { 3 };
    let depth = match opts.png_depth {
        PngDepth::Eight => 1,
        PngDepth::Sixteen => 2,
    };
    crate::memory::reserve::<u8>("PNG encoder's buffers", 2 * w * h * channels * depth)?;
    let mut writer = enc.write_header().map_err(|e| png_err(path, e))?;
    writer
        .write_image_data(&png_samples(passes, opts))
        .map_err(|e| png_err(path, e))?;
    writer.finish().map_err(|e| png_err(path, e))
}
