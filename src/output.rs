//! Frame output (under construction: 8-bit PNG of the unshaded canvas).

use std::path::Path;

use crate::canvas::Canvas;
use crate::color::linear_to_srgb8;
use crate::error::{Error, Result};
use crate::shade::ShadeConfig;

/// Output settings (placeholder).
#[derive(Clone, Debug, Default)]
pub struct OutputOptions {}

/// Writes `canvas` to `path`, shaded by `shade`.
pub fn write_frame(
    canvas: &Canvas,
    _shade: &ShadeConfig,
    path: &Path,
    _opts: &OutputOptions,
) -> Result<()> {
    let (w, h) = (canvas.width(), canvas.height_px());
    let mut img = image::RgbImage::new(w as u32, h as u32);
    for (x, y, px) in img.enumerate_pixels_mut() {
        let rgb = canvas.pigment_at(y as usize, x as usize).to_linear_rgb();
        *px = image::Rgb(rgb.map(linear_to_srgb8));
    }
    img.save(path)
        .map_err(|e| Error::Invalid(format!("{}: cannot write PNG: {e}", path.display())))
}
