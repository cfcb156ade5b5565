//! Window pixels for the preview painters: `0x00RRGGBB` words to an image.
//!
//! The words are encoded with [`crate::color::Srgb8`], which gives exactly the code
//! values of [`crate::color::linear_to_srgb8`] without its `powf`.

/// An 8-bit sRGB image from `0x00RRGGBB` words (row-major, `width × height`), as the
/// preview painters write them for the window.
pub fn image_of_words(width: u32, height: u32, words: &[u32]) -> image::RgbImage {
    let mut img = image::RgbImage::new(width, height);
    for (px, v) in img.pixels_mut().zip(words) {
        *px = image::Rgb([(v >> 16) as u8, (v >> 8) as u8, *v as u8]);
    }
    img
}
