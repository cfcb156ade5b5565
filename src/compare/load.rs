//! Loading images for comparison into one working form: opaque sRGB-encoded RGB.
//!
//! Every metric in [`crate::compare`] works on sRGB-encoded values in `[0, 1]`, the
//! form a viewer shows. PNG, JPEG and TIFF (8 or 16 bits, grey or colour, with or
//! without alpha) are taken as sRGB-encoded with straight alpha; OpenEXR is taken as
//! scene-linear with premultiplied alpha (the OpenEXR convention), clamped to `[0, 1]`
//! and encoded with [`crate::color::linear_to_srgb`] (no tone mapping).
//!
//! Alpha is composited over a background colour in linear light. Fully opaque images
//! are not touched, so an 8-bit PNG keeps its exact code values. This module must not
//! compute metrics; it only decodes.

use std::path::{Path, PathBuf};

use crate::color::{linear_to_srgb, srgb_to_linear};

use super::exr::{is_exr, ExrChannels};
use super::text::printable;
use super::CompareError;

/// An opaque image of sRGB-encoded values in `[0, 1]`, row-major from the top left.
#[derive(Debug, Clone, PartialEq)]
pub struct SrgbImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height` pixels.
    pub pixels: Vec<[f32; 3]>,
}

/// How an image file encodes its colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Encoding {
    /// sRGB-encoded, straight alpha (PNG, JPEG, TIFF).
    Srgb,
    /// Scene-linear, premultiplied alpha (OpenEXR).
    Linear,
}

/// Loads `path` and composites it over `background` (8-bit sRGB code values).
pub fn load_image(path: &Path, background: [u8; 3]) -> Result<SrgbImage, CompareError> {
    let p = || PathBuf::from(path);
    let exr = is_exr(path).map_err(|cause| CompareError::Io { path: p(), cause })?;
    let (width, height, rgba, enc) = if exr {
        let ch = ExrChannels::read(path)
            .map_err(|message| CompareError::Decode { path: p(), message })?;
        let get = |n: &str| {
            ch.get(n).ok_or_else(|| CompareError::Decode {
                path: p(),
                message: format!(
                    "OpenEXR has no `{n}` channel (expected R,G,B and optional A; found {})",
                    ch.names()
                ),
            })
        };
        let (r, g, b) = (get("R")?, get("G")?, get("B")?);
        let a = ch.get("A");
        let rgba: Vec<[f32; 4]> = (0..ch.width * ch.height)
            .map(|i| [r[i], g[i], b[i], a.map_or(1.0, |a| a[i])])
            .collect();
        (ch.width as u32, ch.height as u32, rgba, Encoding::Linear)
    } else {
        let reader = image::ImageReader::open(path)
            .map_err(|cause| CompareError::Io { path: p(), cause })?
            .with_guessed_format()
            .map_err(|cause| CompareError::Io { path: p(), cause })?;
        if reader.format().is_none() {
            return Err(CompareError::UnknownFormat { path: p() });
        }
        let img = reader.decode().map_err(|e| match e {
            image::ImageError::Unsupported(_) => CompareError::UnknownFormat { path: p() },
            other => CompareError::Decode {
                path: p(),
                message: format!("cannot decode image: {}", printable(&other.to_string())),
            },
        })?;
        let (w, h) = (img.width(), img.height());
        let rgba: Vec<[f32; 4]> = img.to_rgba32f().pixels().map(|px| px.0).collect();
        (w, h, rgba, Encoding::Srgb)
    };
    if width == 0 || height == 0 {
        return Err(CompareError::Decode {
            path: p(),
            message: "image is empty (0 pixels)".into(),
        });
    }
    let bg_srgb = background.map(|c| c as f32 / 255.0);
    let bg = bg_srgb.map(srgb_to_linear);
    let pixels = rgba
        .into_iter()
        .map(|[r, g, b, a]| {
            let a = if a.is_nan() { 0.0 } else { a.clamp(0.0, 1.0) };
            match enc {
                Encoding::Srgb if a >= 1.0 => [r, g, b],
                // Exact background where nothing covers it (no transfer round trip).
                Encoding::Srgb if a <= 0.0 => bg_srgb,
                Encoding::Linear if a <= 0.0 && [r, g, b] == [0.0; 3] => bg_srgb,
                Encoding::Srgb => {
                    let mut out = [0.0; 3];
                    for (o, (c, k)) in out.iter_mut().zip([r, g, b].into_iter().zip(bg)) {
                        *o = linear_to_srgb(srgb_to_linear(c) * a + k * (1.0 - a));
                    }
                    out
                }
                Encoding::Linear => {
                    let mut out = [0.0; 3];
                    for (o, (c, k)) in out.iter_mut().zip([r, g, b].into_iter().zip(bg)) {
                        *o = linear_to_srgb(c + k * (1.0 - a));
                    }
                    out
                }
            }
        })
        .collect();
    Ok(SrgbImage {
        width,
        height,
        pixels,
    })
}

/// Resizes `img` to `width × height` in linear light with a Catmull-Rom filter
/// (image crate `FilterType::CatmullRom`), then re-encodes to sRGB (clamping overshoot).
pub fn resize(img: &SrgbImage, width: u32, height: u32) -> SrgbImage {
    if img.width == width && img.height == height {
        return img.clone();
    }
    let linear: Vec<f32> = img
        .pixels
        .iter()
        .flat_map(|px| px.map(srgb_to_linear))
        .collect();
    let buf = image::Rgb32FImage::from_raw(img.width, img.height, linear)
        .expect("buffer length matches dimensions");
    let out = image::imageops::resize(&buf, width, height, image::imageops::FilterType::CatmullRom);
    SrgbImage {
        width,
        height,
        pixels: out.pixels().map(|px| px.0.map(linear_to_srgb)).collect(),
    }
}
