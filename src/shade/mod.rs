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

use ndarray::{Array2, Array3};
use rayon::prelude::*;

use crate::canvas::Canvas;

pub use config::{NormalKernel, ShadeConfig, ShadeError};
pub use light::Light;
pub use normals::normals_from_height;

/// The result of the shade pass, in the canvas rectangle's local `[row, col]` layout.
#[derive(Clone, Debug, PartialEq)]
pub struct Shaded {
    /// Shaded linear RGB, shape `[h, w, 3]`; equals the canvas colour when shading is off.
    pub rgb: Array3<f32>,
    /// Unit surface normals `(N.x, N.y, N.z)`, shape `[h, w, 3]`, x right, y up, z to viewer.
    pub normal: Array3<f32>,
}

/// The lit surface: `height + grain_strength × grain`, in height units.
pub fn surface(canvas: &Canvas, cfg: &ShadeConfig) -> Array2<f32> {
    let gs = cfg.grain_strength;
    if gs == 0.0 {
        return canvas.height.as_standard_layout().into_owned();
    }
    let mut s = canvas.height.as_standard_layout().into_owned();
    let grain = canvas.grain.as_standard_layout();
    if let (Some(dst), Some(g)) = (s.as_slice_mut(), grain.as_slice()) {
        let w = canvas.width().max(1);
        dst.par_chunks_mut(w)
            .zip(g.par_chunks(w))
            .for_each(|(d, g)| d.iter_mut().zip(g).for_each(|(d, g)| *d += gs * g));
    }
    s
}

/// Shades `canvas` with `cfg`: normals always, lighting when `cfg.enabled`.
///
/// The canvas colour comes from [`Canvas::pigment_at`] (bare pixels hold the ground).
pub fn shade(canvas: &Canvas, cfg: &ShadeConfig) -> Result<Shaded, ShadeError> {
    cfg.validate()?;
    let (h, w) = (canvas.height_px(), canvas.width());
    let surf = surface(canvas, cfg);
    let surf = surf.as_slice().unwrap_or(&[]);
    let cov = canvas.coverage.as_standard_layout();
    let cov = cov.as_slice().unwrap_or(&[]);
    let light = Light::new(cfg);
    let mut rgb = Array3::<f32>::zeros((h, w, 3));
    let mut normal = Array3::<f32>::zeros((h, w, 3));
    if w == 0 || h == 0 {
        return Ok(Shaded { rgb, normal });
    }
    // Freshly allocated arrays are contiguous, so both slices exist.
    if let (Some(rgb_buf), Some(n_buf)) = (rgb.as_slice_mut(), normal.as_slice_mut()) {
        rgb_buf
            .par_chunks_mut(3 * w)
            .zip(n_buf.par_chunks_mut(3 * w))
            .enumerate()
            .for_each(|(r, (rgb_row, n_row))| {
                normals::normal_row(surf, w, h, r, cfg.strength, cfg.kernel, n_row);
                let cov_row = &cov[r * w..(r + 1) * w];
                for (c, (out, n)) in rgb_row
                    .chunks_exact_mut(3)
                    .zip(n_row.chunks_exact(3))
                    .enumerate()
                {
                    let albedo = canvas.pigment_at(r, c).to_linear_rgb();
                    let v = if cfg.enabled {
                        light.shade([n[0], n[1], n[2]], albedo, cov_row[c])
                    } else {
                        albedo
                    };
                    out.copy_from_slice(&v);
                }
            });
    }
    Ok(Shaded { rgb, normal })
}
