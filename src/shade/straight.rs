//! The straight (un-associated) colour of a painted canvas, for RGBA PNGs.
//!
//! The shaded colour ([`super::shade_into`]) is the canvas as seen: where paint covers
//! a pixel only partly, the ground shows through it. An RGBA file with straight alpha
//! must hold the paint's own colour instead, which a compositor lays with the alpha
//! over a new background. Each partly covered pixel's albedo is taken back to the film
//! that, laid with the pixel's coverage on the ground, shows it
//! ([`crate::pigment::unblend_optical`]), then lit exactly as the shade pass lights it.
//! Fully covered and bare pixels keep their shaded colour.

use ndarray::Array3;
use rayon::prelude::*;

use super::{Light, ShadeConfig, ShadeError};
use crate::canvas::Canvas;
use crate::pigment::{rgb_of_ks, unblend_optical, Pigment};

/// The straight colour of `canvas`, painted on a ground of linear RGB `ground` (the
/// scene's `[canvas] ground`), from its shaded passes `shaded` (of the same canvas and
/// `cfg`: [`super::Shaded`]'s `rgb` and `normal`), into `out` (`[h, w, 3]`, reused when
/// its shape fits).
pub fn straight_rgb(
    canvas: &Canvas,
    cfg: &ShadeConfig,
    ground: [f32; 3],
    (seen, normal): (&Array3<f32>, &Array3<f32>),
    out: &mut Array3<f32>,
) -> Result<(), ShadeError> {
    cfg.validate()?;
    let (h, w) = (canvas.height_px(), canvas.width());
    for (field, dim) in [("shaded rgb", seen.dim()), ("shaded normal", normal.dim())] {
        if dim != (h, w, 3) {
            return Err(ShadeError::Shape {
                field,
                expected: (h, w),
                found: (dim.0, dim.1),
            });
        }
    }
    if out.dim() != (h, w, 3) || !out.is_standard_layout() {
        *out = Array3::zeros((0, 0, 3));
        crate::memory::reserve::<f32>("straight colour pass", h * w * 3)?;
        *out = Array3::zeros((h, w, 3));
    }
    // The ground as the canvas holds it (through its `K/S`), so a bare pixel's albedo
    // is exactly this.
    let under = rgb_of_ks(Pigment::from_linear_rgb(ground).ks());
    let light = Light::new(cfg);
    let (seen, normal) = (seen.as_standard_layout(), normal.as_standard_layout());
    let cov = canvas.coverage.as_standard_layout();
    let (Some(seen), Some(normal), Some(cov), Some(dst)) = (
        seen.as_slice(),
        normal.as_slice(),
        cov.as_slice(),
        out.as_slice_mut(),
    ) else {
        return Ok(());
    };
    dst.par_chunks_mut(3 * w.max(1))
        .enumerate()
        .for_each(|(r, row)| {
            for (c, px) in row.chunks_exact_mut(3).enumerate() {
                let i = r * w + c;
                let a = cov[i];
                let rgb = if a > 0.0 && a < 1.0 {
                    let film = unblend_optical(under, canvas.rgb_at(r, c), a);
                    if cfg.enabled {
                        let n = [normal[3 * i], normal[3 * i + 1], normal[3 * i + 2]];
                        light.shade(n, film, a)
                    } else {
                        film
                    }
                } else {
                    [seen[3 * i], seen[3 * i + 1], seen[3 * i + 2]]
                };
                px.copy_from_slice(&rgb);
            }
        });
    Ok(())
}
