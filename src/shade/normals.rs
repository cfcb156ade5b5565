//! Surface normals from a height field.
//!
//! Convention (also in `docs/output.md`): derivatives are taken in pixel units, and the
//! normal is expressed in a right-handed image frame with **x to the right, y up
//! (towards row 0) and z towards the viewer**. A surface rising to the right therefore
//! has a normal with negative `N.x`; one rising towards the top of the image has a
//! negative `N.y`; a flat surface has `N = (0, 0, 1)`.
//!
//! For a height field `h` and strength `k` the unnormalised normal is
//! `(-k ∂h/∂x, +k ∂h/∂row, 1)`, since `∂h/∂y_up = -∂h/∂row`. At the border the
//! differences become one-sided over the pixels that exist, so a linear ramp gets the
//! same normal everywhere. This file only differentiates; it knows nothing of light.

use ndarray::{Array3, ArrayView2};

use super::config::NormalKernel;

/// The two neighbours of `i` in `0..n` and the reciprocal of their distance
/// (0 when `n == 1`, so a one-pixel axis has no slope).
#[inline]
fn span(i: usize, n: usize) -> (usize, usize, f32) {
    let lo = i.saturating_sub(1);
    let hi = (i + 1).min(n - 1);
    let d = hi - lo;
    (lo, hi, if d == 0 { 0.0 } else { 1.0 / d as f32 })
}

/// Writes the unit normals of row `r` of the `w × h` row-major `surface` into `out`
/// (`3 × w` values: N.x, N.y, N.z per pixel).
pub(crate) fn normal_row(
    surface: &[f32],
    w: usize,
    h: usize,
    r: usize,
    strength: f32,
    kernel: NormalKernel,
    out: &mut [f32],
) {
    let (ru, rd, inv_dy) = span(r, h);
    let row = &surface[r * w..(r + 1) * w];
    let up = &surface[ru * w..(ru + 1) * w];
    let down = &surface[rd * w..(rd + 1) * w];
    let kx = strength;
    let ky = strength;
    let px = out.chunks_exact_mut(3).take(w);
    match kernel {
        NormalKernel::Central => {
            for (c, n) in px.enumerate() {
                let (cl, cr, inv_dx) = span(c, w);
                let gx = (row[cr] - row[cl]) * inv_dx;
                let gy = (down[c] - up[c]) * inv_dy;
                write_normal(n, -kx * gx, ky * gy);
            }
        }
        NormalKernel::Sobel => {
            for (c, n) in px.enumerate() {
                let (cl, cr, inv_dx) = span(c, w);
                // Weights 1-2-1 across, each sum divided by 4: a slope per pixel.
                let gx = ((up[cr] + 2.0 * row[cr] + down[cr])
                    - (up[cl] + 2.0 * row[cl] + down[cl]))
                    * 0.25
                    * inv_dx;
                let gy = ((down[cl] + 2.0 * down[c] + down[cr]) - (up[cl] + 2.0 * up[c] + up[cr]))
                    * 0.25
                    * inv_dy;
                write_normal(n, -kx * gx, ky * gy);
            }
        }
    }
}

#[inline]
fn write_normal(n: &mut [f32], nx: f32, ny: f32) {
    let inv = 1.0 / (nx * nx + ny * ny + 1.0).sqrt();
    n[0] = nx * inv;
    n[1] = ny * inv;
    n[2] = inv;
}

/// Unit normals of a height field, shape `[rows, cols, 3]` holding `(N.x, N.y, N.z)`.
///
/// `strength` multiplies the slopes (pixel units); see the module docs for the axes.
pub fn normals_from_height(
    height: ArrayView2<f32>,
    strength: f32,
    kernel: NormalKernel,
) -> Array3<f32> {
    let (h, w) = height.dim();
    let surface = height.as_standard_layout();
    let surface = surface.as_slice().unwrap_or(&[]);
    let mut out = Array3::zeros((h, w, 3));
    if let Some(buf) = out.as_slice_mut() {
        for (r, row) in buf.chunks_exact_mut(3 * w.max(1)).enumerate().take(h) {
            normal_row(surface, w, h, r, strength, kernel, row);
        }
    }
    out
}
