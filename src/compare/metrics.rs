//! Pixel-wise error metrics: PSNR and per-channel mean / max absolute error.
//!
//! All are computed on sRGB-encoded values scaled to the 8-bit range `[0, 255]` (for a
//! 16-bit or float input the scaled values are fractional, not rounded). PSNR is
//! `10·log10(255² / MSE)` with the MSE over every channel of every pixel, as
//! scikit-image's `peak_signal_noise_ratio(data_range=255)`; identical images have
//! MSE 0 and an infinite PSNR, returned as `None`.

use super::load::SrgbImage;

/// PSNR in dB, or `None` for identical images (infinite PSNR).
pub fn psnr(a: &SrgbImage, b: &SrgbImage) -> Option<f64> {
    let mut sse = 0.0f64;
    for (p, q) in a.pixels.iter().zip(&b.pixels) {
        for c in 0..3 {
            let d = (p[c] as f64 - q[c] as f64) * 255.0;
            sse += d * d;
        }
    }
    let mse = sse / (3 * a.pixels.len()) as f64;
    if mse == 0.0 {
        None
    } else {
        Some(10.0 * (255.0f64 * 255.0 / mse).log10())
    }
}

/// `(mean, max)` absolute error per channel (R, G, B), in 8-bit code values.
pub fn channel_errors(a: &SrgbImage, b: &SrgbImage) -> ([f64; 3], [f64; 3]) {
    let mut sum = [0.0f64; 3];
    let mut max = [0.0f64; 3];
    for (p, q) in a.pixels.iter().zip(&b.pixels) {
        for c in 0..3 {
            let d = ((p[c] as f64 - q[c] as f64) * 255.0).abs();
            sum[c] += d;
            max[c] = max[c].max(d);
        }
    }
    let n = a.pixels.len().max(1) as f64;
    (sum.map(|s| s / n), max)
}
