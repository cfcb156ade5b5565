//! A picture of where a frame pair pops, for finding the source of flicker by eye.
//!
//! Each pixel of frame t is drawn by its [`PixelClass`]: popping pixels in red, steady
//! compared pixels as a dimmed grey copy of the frame (so the strokes stay recognisable),
//! occluded pixels in dark blue and bare ones in black. It only draws what the warping
//! error decided; it must not classify anything itself.

use super::{MotionFrame, PixelClass};
use crate::color::linear_to_srgb8;

/// Colour of popping pixels (sRGB).
pub const POP: [u8; 3] = [255, 40, 24];
/// Colour of occluded pixels (sRGB).
pub const OCCLUDED: [u8; 3] = [24, 40, 110];

/// The pop map of frame `t` as an 8-bit sRGB image; `classes` is what
/// [`super::warp::warping_error_with_map`] returned for it.
pub fn pop_map_image(t: &MotionFrame, classes: &[PixelClass]) -> image::RgbImage {
    let mut img = image::RgbImage::new(t.width as u32, t.height as u32);
    for (i, (px, class)) in img.pixels_mut().zip(classes).enumerate() {
        px.0 = match class {
            PixelClass::Bare => [0, 0, 0],
            PixelClass::Occluded => OCCLUDED,
            PixelClass::Pops => POP,
            PixelClass::Steady => {
                let [r, g, b] = t.rgb[i];
                let luma = (0.2126 * r + 0.7152 * g + 0.0722 * b).clamp(0.0, 1.0);
                let v = 40 + (linear_to_srgb8(luma) as u32 * 45 / 100) as u8;
                [v, v, v]
            }
        };
    }
    img
}
