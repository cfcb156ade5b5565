//! NVIDIA's FLIP perceptual difference (Andersson et al. 2020), LDR variant, through the
//! `nv-flip` crate (bindings that build NVIDIA's reference C++ with `cc`).
//!
//! FLIP takes 8-bit sRGB images, so the working values are rounded to 8 bits here.
//! The per-pixel error lies in `[0, 1]`; the heat map colours it with FLIP's magma
//! colour map. Viewing conditions are given in pixels per degree of visual angle
//! (FLIP's default 67, a 0.7 m viewing distance from a 24" 4K monitor).
//!
//! This module must not load files or decide pass/fail.

use super::load::SrgbImage;

/// FLIP's default pixels per degree.
pub const DEFAULT_PIXELS_PER_DEGREE: f32 = nv_flip::DEFAULT_PIXELS_PER_DEGREE;

fn to_flip(img: &SrgbImage) -> nv_flip::FlipImageRgb8 {
    let bytes: Vec<u8> = img
        .pixels
        .iter()
        .flat_map(|px| px.map(|v| (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8))
        .collect();
    nv_flip::FlipImageRgb8::with_data(img.width, img.height, &bytes)
}

/// The per-pixel FLIP error map (row-major, values in `[0, 1]`). The images must have
/// equal sizes (the caller checks).
pub fn flip_map(reference: &SrgbImage, candidate: &SrgbImage, pixels_per_degree: f32) -> Vec<f32> {
    debug_assert_eq!(
        (reference.width, reference.height),
        (candidate.width, candidate.height)
    );
    nv_flip::flip(to_flip(reference), to_flip(candidate), pixels_per_degree).to_vec()
}

/// Colours an error map in `[0, 1]` with the magma colour map into an RGB8 image.
pub fn heat_map(map: &[f32], width: u32, height: u32) -> image::RgbImage {
    let lut = nv_flip::magma_lut().to_vec();
    let mut img = image::RgbImage::new(width, height);
    for (px, &v) in img.pixels_mut().zip(map) {
        let v = if v.is_nan() { 1.0 } else { v.clamp(0.0, 1.0) };
        let i = (v * 255.0).round() as usize * 3;
        *px = image::Rgb([lut[i], lut[i + 1], lut[i + 2]]);
    }
    img
}
