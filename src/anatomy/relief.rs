//! The relief figure: whether a stroke's impasto ridges run along the stroke.
//!
//! A painter reads the relief of oil paint as ridges left by the bristles along the
//! direction of travel, not as an even crinkle. Measured on the surface the lighting
//! sees (the paint height smoothed as [`ShadeConfig::relief_smoothing`] smooths it, plus
//! the grain at [`ShadeConfig::grain_strength`]), with the structure tensor: the
//! central-difference gradient's outer product, averaged over a window of
//! `2 ·` [`WINDOW`] `+ 1` pixels on a side. Its dominant orientation
//! `½ · atan2(2 Jxy, Jxx − Jyy)` is the direction the surface slopes in; a ridge along
//! the stroke slopes across it. The figure is the share of the stroke's thick-paint
//! pixels whose orientation lies within [`TOLERANCE_DEG`] of perpendicular to the
//! stroke's direction.
//!
//! Thick paint is a pixel of the stroke's body (15% to 85% of its length, so neither
//! the landing nor the lifted end pile, whose slope runs along the stroke by design)
//! whose paint height is at least half the median height of the stroke's core.
//!
//! This module measures; it must not change how anything paints.

use crate::canvas::Canvas;
use crate::shade::{smooth_height, ShadeConfig};

/// Half the side of the structure tensor's averaging window, pixels.
pub const WINDOW: usize = 2;

/// Largest angle between a pixel's slope orientation and the perpendicular to the
/// stroke for the pixel to count as "across", degrees.
pub const TOLERANCE_DEG: f64 = 30.0;

/// A straight stroke's body on the canvas: from `(x0, y0)` to `(x1, y1)`, `width`
/// pixels wide.
#[derive(Clone, Copy, Debug)]
pub struct Body {
    /// Start of the path, pixels.
    pub from: (f32, f32),
    /// End of the path, pixels.
    pub to: (f32, f32),
    /// Brush width, pixels.
    pub width: f32,
}

/// The relief figure of `body` on `canvas`: the share of thick-paint pixels whose
/// slope runs across the stroke, and how many pixels that share is of (0 and 0 when
/// there is no thick paint).
pub fn across_share(canvas: &Canvas, cfg: &ShadeConfig, body: &Body) -> (f64, usize) {
    let (w, h) = (canvas.width(), canvas.height_px());
    if w < 3 || h < 3 {
        return (0.0, 0);
    }
    let height = canvas.height.as_standard_layout();
    let grain = canvas.grain.as_standard_layout();
    let (Some(height), Some(grain)) = (height.as_slice(), grain.as_slice()) else {
        return (0.0, 0);
    };
    let mut surface = smooth_height(height, w, h, cfg.relief_smoothing);
    for (s, g) in surface.iter_mut().zip(grain) {
        *s += cfg.grain_strength * g;
    }
    let (dx, dy) = (body.to.0 - body.from.0, body.to.1 - body.from.1);
    let len = (dx * dx + dy * dy).sqrt().max(1e-6);
    let dir = (dx / len, dy / len);
    // Stroke space of pixel centre (x, y): arc share along the path and signed
    // distance across it.
    let place = |x: usize, y: usize| {
        let (px, py) = (x as f32 + 0.5 - body.from.0, y as f32 + 0.5 - body.from.1);
        ((px * dir.0 + py * dir.1) / len, px * -dir.1 + py * dir.0)
    };
    let mut core: Vec<f32> = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let (u, t) = place(x, y);
            if (0.15..=0.5).contains(&u) && t.abs() <= 0.25 * body.width {
                core.push(height[y * w + x]);
            }
        }
    }
    if core.is_empty() {
        return (0.0, 0);
    }
    core.sort_by(f32::total_cmp);
    let thick = 0.5 * core[core.len() / 2];
    if !(thick > 0.0) {
        return (0.0, 0);
    }
    // The gradient's outer product per pixel (central differences, edges clamped).
    let mut j = vec![[0.0f64; 3]; w * h];
    for y in 0..h {
        for x in 0..w {
            let at = |x: usize, y: usize| surface[y * w + x] as f64;
            let gx = 0.5 * (at((x + 1).min(w - 1), y) - at(x.saturating_sub(1), y));
            let gy = 0.5 * (at(x, (y + 1).min(h - 1)) - at(x, y.saturating_sub(1)));
            j[y * w + x] = [gx * gx, gx * gy, gy * gy];
        }
    }
    let across = (dir.1 as f64).atan2(dir.0 as f64) + std::f64::consts::FRAC_PI_2;
    let (mut hits, mut n) = (0usize, 0usize);
    for y in WINDOW..h - WINDOW {
        for x in WINDOW..w - WINDOW {
            let (u, t) = place(x, y);
            if !(0.15..=0.85).contains(&u)
                || t.abs() > 0.5 * body.width
                || height[y * w + x] < thick
            {
                continue;
            }
            let mut m = [0.0f64; 3];
            for yy in y - WINDOW..=y + WINDOW {
                for xx in x - WINDOW..=x + WINDOW {
                    let v = j[yy * w + xx];
                    (m[0], m[1], m[2]) = (m[0] + v[0], m[1] + v[1], m[2] + v[2]);
                }
            }
            let theta = 0.5 * (2.0 * m[1]).atan2(m[0] - m[2]);
            n += 1;
            if orientation_gap(theta, across).to_degrees() <= TOLERANCE_DEG {
                hits += 1;
            }
        }
    }
    (hits as f64 / n.max(1) as f64, n)
}

/// The angle between two orientations (directions modulo π), in `[0, π/2]`.
fn orientation_gap(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::PI);
    d.min(std::f64::consts::PI - d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::canvas::CanvasConfig;

    /// A canvas whose height is `f(x, y)` on a band wider than the horizontal body
    /// measured (so the band's own edges stay out of the windows), no grain.
    fn canvas_with(f: impl Fn(usize, usize) -> f32) -> (Canvas, ShadeConfig, Body) {
        let mut c = Canvas::new(&CanvasConfig::default(), 80, 40);
        for ((y, x), v) in c.height.indexed_iter_mut() {
            *v = if (4..36).contains(&y) { f(x, y) } else { 0.0 };
        }
        let cfg = ShadeConfig {
            grain_strength: 0.0,
            relief_smoothing: 0,
            ..ShadeConfig::default()
        };
        let body = Body {
            from: (0.0, 20.0),
            to: (80.0, 20.0),
            width: 16.0,
        };
        (c, cfg, body)
    }

    #[test]
    fn ridges_along_the_stroke_count_as_across() {
        // Height varies across the stroke only: ridges along it.
        let (c, cfg, body) = canvas_with(|_, y| 1.0 + 0.5 * (y as f32 * 1.3).sin());
        let (share, n) = across_share(&c, &cfg, &body);
        assert!(n > 100, "{n} thick pixels");
        assert!(share > 0.95, "share {share}");
    }

    #[test]
    fn ridges_across_the_stroke_do_not() {
        // Height varies along the stroke only: ribs across it.
        let (c, cfg, body) = canvas_with(|x, _| 1.0 + 0.5 * (x as f32 * 1.3).sin());
        let (share, n) = across_share(&c, &cfg, &body);
        assert!(n > 100, "{n} thick pixels");
        assert!(share < 0.2, "share {share}");
    }

    #[test]
    fn orientation_gap_is_modulo_half_a_turn() {
        use std::f64::consts::PI;
        assert!(orientation_gap(0.0, PI).abs() < 1e-12);
        assert!((orientation_gap(0.1, PI - 0.1) - 0.2).abs() < 1e-12);
        assert!((orientation_gap(0.0, PI / 2.0) - PI / 2.0).abs() < 1e-12);
    }
}
