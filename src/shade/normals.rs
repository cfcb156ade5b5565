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

/// The row above and below `r` in `0..h` and the reciprocal of their distance (rows
/// clamp at the border, giving one-sided differences).
#[inline]
pub(crate) fn row_span(r: usize, h: usize) -> (usize, usize, f32) {
    span(r, h)
}

/// Writes the unit normals of one row into `out` (`3 × w` values: N.x, N.y, N.z per
/// pixel), given that row of the surface, the rows above and below it (`up`, `down`,
/// possibly the row itself at the border) and `inv_dy`, the reciprocal of the row
/// distance between `up` and `down` (0 for a one-row field).
pub(crate) fn normal_row(
    up: &[f32],
    row: &[f32],
    down: &[f32],
    inv_dy: f32,
    strength: f32,
    kernel: NormalKernel,
    out: &mut [f32],
) {
    let w = row.len();
    if w == 0 {
        return;
    }
    let k = strength;
    let ky = strength * inv_dy;
    let at = |c: usize, out: &mut [f32], gx: f32, gy: f32| {
        write_normal(&mut out[3 * c..3 * c + 3], -k * gx, ky * gy)
    };
    match kernel {
        NormalKernel::Central => {
            let edge = |c: usize, out: &mut [f32]| {
                let (cl, cr, inv_dx) = span(c, w);
                at(c, out, (row[cr] - row[cl]) * inv_dx, down[c] - up[c]);
            };
            edge(0, out);
            if w > 2 {
                let kx = 0.5 * k;
                let inner = out[3..3 * (w - 1)].chunks_exact_mut(3);
                for (((n, x), u), d) in inner
                    .zip(row.windows(3))
                    .zip(&up[1..w - 1])
                    .zip(&down[1..w - 1])
                {
                    write_normal(n, -kx * (x[2] - x[0]), ky * (d - u));
                }
            }
            if w > 1 {
                edge(w - 1, out);
            }
        }
        NormalKernel::Sobel => {
            // Weights 1-2-1 across, each sum divided by 4: a slope per pixel.
            for c in 0..w {
                let (cl, cr, inv_dx) = span(c, w);
                let right = up[cr] + 2.0 * row[cr] + down[cr];
                let left = up[cl] + 2.0 * row[cl] + down[cl];
                let below = down[cl] + 2.0 * down[c] + down[cr];
                let above = up[cl] + 2.0 * up[c] + up[cr];
                let (gx, gy) = ((right - left) * 0.25 * inv_dx, (below - above) * 0.25);
                at(c, out, gx, gy);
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
        for (r, n) in buf.chunks_exact_mut(3 * w.max(1)).enumerate().take(h) {
            let (ru, rd, inv_dy) = row_span(r, h);
            let row = |i: usize| &surface[i * w..(i + 1) * w];
            normal_row(row(ru), row(r), row(rd), inv_dy, strength, kernel, n);
        }
    }
    out
}
