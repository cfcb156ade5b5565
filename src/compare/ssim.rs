//! Structural similarity (SSIM), Wang, Bovik, Sheikh and Simoncelli 2004.
//!
//! Local means, variances and covariance are taken with an 11×11 Gaussian window
//! (σ = 1.5 px, truncated at radius 5, weights normalised to sum 1), with constants
//! C1 = (0.01·L)² and C2 = (0.03·L)², L = 255, on values scaled to the 8-bit range and
//! population (not sample) covariance. The SSIM map is averaged over the pixels whose
//! whole window lies inside the image (a 5-pixel border is dropped), per channel, and
//! the three channel means are averaged. This is the setting of scikit-image's
//! `structural_similarity(gaussian_weights=True, sigma=1.5,
//! use_sample_covariance=False, data_range=255, channel_axis=-1)`, which the
//! cross-check test compares against.
//!
//! This module computes the number only; loading and reporting live elsewhere.

use rayon::prelude::*;

use super::load::SrgbImage;

/// Window radius in pixels (11×11 window).
pub const RADIUS: usize = 5;
/// Gaussian σ in pixels.
pub const SIGMA: f64 = 1.5;
/// K1 of Wang et al.
pub const K1: f64 = 0.01;
/// K2 of Wang et al.
pub const K2: f64 = 0.03;
/// The dynamic range L the values are scaled to.
pub const DATA_RANGE: f64 = 255.0;

/// The smallest image side SSIM accepts (one full window).
pub const MIN_SIDE: u32 = 2 * RADIUS as u32 + 1;

/// SSIM per channel (R, G, B) and their mean.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ssim {
    /// Mean of the three channel values.
    pub mean: f64,
    /// Mean SSIM of each channel.
    pub channels: [f64; 3],
}

/// The normalised 1-D Gaussian weights, `2 * RADIUS + 1` of them.
fn kernel() -> [f64; 2 * RADIUS + 1] {
    let mut k = [0.0; 2 * RADIUS + 1];
    for (i, w) in k.iter_mut().enumerate() {
        let x = i as f64 - RADIUS as f64;
        *w = (-0.5 * x * x / (SIGMA * SIGMA)).exp();
    }
    let sum: f64 = k.iter().sum();
    k.map(|w| w / sum)
}

/// Gaussian-filters `plane` (w×h) and returns only the interior outputs, whose window
/// lies inside the image: a `(w - 2R) × (h - 2R)` plane.
fn blur_interior(plane: &[f64], w: usize, h: usize, k: &[f64]) -> Vec<f64> {
    let iw = w - 2 * RADIUS;
    let ih = h - 2 * RADIUS;
    // Horizontal pass on every row, interior columns only.
    let mut horiz = vec![0.0; iw * h];
    for y in 0..h {
        let row = &plane[y * w..(y + 1) * w];
        for x in 0..iw {
            let win = &row[x..x + 2 * RADIUS + 1];
            horiz[y * iw + x] = win.iter().zip(k).map(|(v, k)| v * k).sum();
        }
    }
    let mut out = vec![0.0; iw * ih];
    for y in 0..ih {
        for (j, kj) in k.iter().enumerate() {
            let src = &horiz[(y + j) * iw..(y + j + 1) * iw];
            for (o, s) in out[y * iw..(y + 1) * iw].iter_mut().zip(src) {
                *o += kj * s;
            }
        }
    }
    out
}

/// The mean SSIM of one channel, both planes scaled to `[0, DATA_RANGE]`.
fn channel_ssim(x: &[f64], y: &[f64], w: usize, h: usize) -> f64 {
    let k = kernel();
    let xx: Vec<f64> = x.iter().map(|v| v * v).collect();
    let yy: Vec<f64> = y.iter().map(|v| v * v).collect();
    let xy: Vec<f64> = x.iter().zip(y).map(|(a, b)| a * b).collect();
    let ux = blur_interior(x, w, h, &k);
    let uy = blur_interior(y, w, h, &k);
    let uxx = blur_interior(&xx, w, h, &k);
    let uyy = blur_interior(&yy, w, h, &k);
    let uxy = blur_interior(&xy, w, h, &k);
    let c1 = (K1 * DATA_RANGE).powi(2);
    let c2 = (K2 * DATA_RANGE).powi(2);
    let mut sum = 0.0;
    for i in 0..ux.len() {
        let (mx, my) = (ux[i], uy[i]);
        let vx = uxx[i] - mx * mx;
        let vy = uyy[i] - my * my;
        let vxy = uxy[i] - mx * my;
        let num = (2.0 * mx * my + c1) * (2.0 * vxy + c2);
        let den = (mx * mx + my * my + c1) * (vx + vy + c2);
        sum += num / den;
    }
    sum / ux.len() as f64
}

/// SSIM of two images of equal size, each side at least [`MIN_SIDE`]. The caller checks
/// the sizes; smaller images return `None`.
pub fn ssim(a: &SrgbImage, b: &SrgbImage) -> Option<Ssim> {
    if a.width != b.width || a.height != b.height || a.width < MIN_SIDE || a.height < MIN_SIDE {
        return None;
    }
    let (w, h) = (a.width as usize, a.height as usize);
    let plane = |img: &SrgbImage, c: usize| -> Vec<f64> {
        img.pixels
            .iter()
            .map(|px| px[c] as f64 * DATA_RANGE)
            .collect()
    };
    let per: Vec<f64> = (0..3)
        .into_par_iter()
        .map(|c| channel_ssim(&plane(a, c), &plane(b, c), w, h))
        .collect();
    let channels = [per[0], per[1], per[2]];
    Some(Ssim {
        mean: channels.iter().sum::<f64>() / 3.0,
        channels,
    })
}
