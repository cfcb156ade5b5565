//! Pixel-wise error metrics: PSNR and per-channel mean / max absolute error.
//!
//! All are computed on sRGB-encoded values scaled to the 8-bit range `[0, 255]` (for a
//! 16-bit or float input the scaled values are fractional, not rounded). PSNR is
//! `10·log10(255² / MSE)` with the MSE over every channel of every pixel, as
//! scikit-image's `peak_signal_noise_ratio(data_range=255)`; identical images have
//! MSE 0 and an infinite PSNR, returned as `None`.

use super::load::SrgbImage;
use crate::anatomy::lab::{delta_e2000, Lab};

/// Colour differences in CIELAB: mean and 95th percentile CIEDE2000, and the share of
/// pixels with a false hue (ΔE > 15 with a hue-angle change over 40° where both
/// colours are chromatic, C* > 10).
pub fn colour_errors(a: &SrgbImage, b: &SrgbImage) -> (f64, f64, f64) {
    let mut d: Vec<f64> = Vec::with_capacity(a.pixels.len());
    let mut false_hue = 0usize;
    for (p, q) in a.pixels.iter().zip(&b.pixels) {
        let (x, y) = (Lab::from_srgb(*p), Lab::from_srgb(*q));
        let de = delta_e2000(x, y);
        let turn = (x.hue() - y.hue()).abs();
        let turn = turn.min(360.0 - turn);
        if de > 15.0 && turn > 40.0 && x.chroma() > 10.0 && y.chroma() > 10.0 {
            false_hue += 1;
        }
        d.push(de);
    }
    let n = d.len().max(1);
    let mean = d.iter().sum::<f64>() / n as f64;
    d.sort_by(f64::total_cmp);
    let p95 = d
        .get(((n as f64 * 0.95) as usize).min(n - 1))
        .copied()
        .unwrap_or(0.0);
    (mean, p95, false_hue as f64 / n as f64)
}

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
