//! Impasto lighting from the paint height field.
//!
//! Thick oil paint catches the light: ridges facing the lamp brighten, those facing
//! away darken, wet crests glint. This module derives a surface from the canvas's paint
//! height plus its grain, differentiates it into normals ([`normals`]) and lights it with
//! one configurable gallery light ([`light`]). Thin paint has little height and so little
//! relief; thick impasto strokes have strong relief. Nothing here is artistic fakery
//! beyond that: the relief comes only from the height field.
//!
//! The pass runs on rayon over rows. Each pixel is a pure function of its 3×3
//! neighbourhood, so the result is bit-identical for any thread count. It reads the
//! canvas and never modifies it, and it does not encode or write files (see
//! [`crate::output`]).

pub mod config;
pub mod light;
pub mod normals;
pub mod straight;

use ndarray::{Array2, Array3};
use rayon::prelude::*;

use crate::canvas::Canvas;
use crate::pigment::{rgb_of_ks_row, BANDS};

pub use config::{NormalKernel, ShadeConfig, ShadeError};
pub use light::Light;
pub use normals::normals_from_height;
pub use straight::straight_rgb;

/// The result of the shade pass, in the canvas rectangle's local `[row, col]` layout.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Shaded {
    /// Shaded linear RGB, shape `[h, w, 3]`; equals the canvas colour when shading is off.
    pub rgb: Array3<f32>,
    /// Unit surface normals `(N.x, N.y, N.z)`, shape `[h, w, 3]`, x right, y up, z to viewer.
    pub normal: Array3<f32>,
}

/// The lit surface: `height + grain_strength × grain`, in height units.
pub fn surface(canvas: &Canvas, cfg: &ShadeConfig) -> Array2<f32> {
    let gs = cfg.grain_strength;
    let mut s = canvas.height.as_standard_layout().into_owned();
    if gs != 0.0 {
        s.zip_mut_with(&canvas.grain, |s, g| *s += gs * g);
    }
    s
}

/// Row `r` of the surface into `dst`.
#[inline]
fn surface_row(height: &[f32], grain: &[f32], gs: f32, w: usize, r: usize, dst: &mut [f32]) {
    let (h, g) = (&height[r * w..(r + 1) * w], &grain[r * w..(r + 1) * w]);
    if gs == 0.0 {
        dst.copy_from_slice(h);
    } else {
        for ((d, h), g) in dst.iter_mut().zip(h).zip(g) {
            *d = h + gs * g;
        }
    }
}

/// `passes` of a separable `[1, 2, 1] / 4` blur of a row-major `w × h` field, with edges
/// clamped. Rows are independent in each pass, so the result does not depend on threads.
pub fn smooth_height(src: &[f32], w: usize, h: usize, passes: u32) -> Vec<f32> {
    let mut a = src.to_vec();
    let mut b = vec![0.0f32; a.len()];
    for _ in 0..passes {
        // Horizontal, a -> b.
        b.par_chunks_mut(w)
            .zip(a.par_chunks(w))
            .for_each(|(dst, row)| {
                for x in 0..w {
                    let l = row[x.saturating_sub(1)];
                    let r = row[(x + 1).min(w - 1)];
                    dst[x] = 0.25 * l + 0.5 * row[x] + 0.25 * r;
                }
            });
        // Vertical, b -> a.
        a.par_chunks_mut(w).enumerate().for_each(|(y, dst)| {
            let (u, d) = (y.saturating_sub(1), (y + 1).min(h - 1));
            let (ru, rc, rd) = (
                &b[u * w..(u + 1) * w],
                &b[y * w..(y + 1) * w],
                &b[d * w..(d + 1) * w],
            );
            for x in 0..w {
                dst[x] = 0.25 * ru[x] + 0.5 * rc[x] + 0.25 * rd[x];
            }
        });
    }
    a
}

/// Shades `canvas` with `cfg`: normals always, lighting when `cfg.enabled`.
///
/// The canvas colour comes from [`Canvas::pigment_at`] (bare pixels hold the ground).
pub fn shade(canvas: &Canvas, cfg: &ShadeConfig) -> Result<Shaded, ShadeError> {
    let mut out = Shaded::default();
    shade_into(canvas, cfg, &mut out)?;
    Ok(out)
}

/// [`shade`] into `out`, reusing its buffers when they already have the canvas's shape
/// (saves the allocation and page faults of two full-frame arrays per frame).
pub fn shade_into(canvas: &Canvas, cfg: &ShadeConfig, out: &mut Shaded) -> Result<(), ShadeError> {
    cfg.validate()?;
    let (h, w) = (canvas.height_px(), canvas.width());
    for a in [&mut out.rgb, &mut out.normal] {
        if a.dim() != (h, w, 3) || !a.is_standard_layout() {
            *a = Array3::zeros((0, 0, 3));
            crate::memory::reserve::<f32>("shading pass", h * w * 3)?;
            *a = Array3::zeros((h, w, 3));
        }
    }
    for (field, a) in [
        ("height", &canvas.height),
        ("grain", &canvas.grain),
        ("coverage", &canvas.coverage),
    ] {
        if a.dim() != (h, w) {
            return Err(ShadeError::Shape {
                field,
                expected: (h, w),
                found: a.dim(),
            });
        }
    }
    if canvas.pigment.dim() != (h, w, BANDS) {
        let (ph, pw, _) = canvas.pigment.dim();
        return Err(ShadeError::Shape {
            field: "pigment",
            expected: (h, w),
            found: (ph, pw),
        });
    }
    if w == 0 || h == 0 {
        return Ok(());
    }
    let height = canvas.height.as_standard_layout();
    let grain = canvas.grain.as_standard_layout();
    let cov = canvas.coverage.as_standard_layout();
    let pigment = canvas.pigment.as_standard_layout();
    let (Some(height), Some(grain), Some(cov), Some(pigment)) = (
        height.as_slice(),
        grain.as_slice(),
        cov.as_slice(),
        pigment.as_slice(),
    ) else {
        return Ok(());
    };
    let smoothed;
    let height = if cfg.relief_smoothing > 0 {
        smoothed = smooth_height(height, w, h, cfg.relief_smoothing);
        &smoothed[..]
    } else {
        height
    };
    let gs = cfg.grain_strength;
    let light = Light::new(cfg);
    let (Some(rgb_buf), Some(n_buf)) = (out.rgb.as_slice_mut(), out.normal.as_slice_mut()) else {
        return Ok(());
    };
    rgb_buf
        .par_chunks_mut(3 * w)
        .zip(n_buf.par_chunks_mut(3 * w))
        .enumerate()
        .for_each_init(
            || vec![0.0f32; 9 * w],
            |scratch, (r, (rgb_row, n_row))| {
                // Every scratch value is rewritten for this row before it is read.
                let (ru, rd, inv_dy) = normals::row_span(r, h);
                let (up, rest) = scratch.split_at_mut(w);
                let (row, rest) = rest.split_at_mut(w);
                let (down, rest) = rest.split_at_mut(w);
                let (albedo, rest) = rest.split_at_mut(3 * w);
                let (k, rest) = rest.split_at_mut(w);
                let (s, acc) = rest.split_at_mut(w);
                surface_row(height, grain, gs, w, ru, up);
                surface_row(height, grain, gs, w, r, row);
                surface_row(height, grain, gs, w, rd, down);
                normals::normal_row(up, row, down, inv_dy, cfg.strength, cfg.kernel, n_row);
                // What `Canvas::pigment_at` returns, read from the row without index checks.
                rgb_of_ks_row(&pigment[BANDS * r * w..BANDS * (r + 1) * w], albedo);
                if cfg.enabled {
                    let cov_row = &cov[r * w..(r + 1) * w];
                    light.shade_row(n_row, albedo, cov_row, rgb_row, k, s, acc);
                } else {
                    rgb_row.copy_from_slice(albedo);
                }
            },
        );
    Ok(())
}
