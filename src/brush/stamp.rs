//! The `stamp` model: an anti-aliased tapered ribbon.
//!
//! The fast preview brush. Each pixel near the path gets a coverage from its distance to
//! the path against a half-width that follows pressure and tapers at both ends, with an
//! edge softness from `hardness`. It lays a flat, even film: no bristles, no depletion,
//! no grain. It exists to be fast and to show exactly where strokes land.

use glam::Vec2;

use super::path::{smoothstep, taper, PathFrame};
use super::{BrushModel, BrushParams, PreparedStroke};
use crate::canvas::{Canvas, Deposit};
use crate::pigment::Pigment;
use crate::strokes::Stroke;

/// The stamp model.
pub struct Stamp;

struct PreparedStamp {
    frame: PathFrame,
    bounds: (i32, i32, i32, i32),
    half_width: f32,
    feather: f32,
    taper: f32,
    spread: f32,
    opacity: f32,
    thickness: f32,
    pigment: Pigment,
    depth: f32,
}

impl BrushModel for Stamp {
    fn name(&self) -> &'static str {
        "stamp"
    }

    fn description(&self) -> &'static str {
        "anti-aliased tapered ribbon; fast, for previews"
    }

    fn prepare(&self, stroke: &Stroke, params: &BrushParams) -> Box<dyn PreparedStroke> {
        let width = (stroke.width * params.width_scale).clamp(0.0, 4096.0);
        let half_width = (width * 0.5).max(0.5);
        // Feather: at hardness 1 a one-pixel anti-aliasing ramp; at 0 half the width.
        let feather = 1.0 + (1.0 - params.hardness) * half_width;
        let reach = half_width + feather;
        PreparedStamp {
            frame: PathFrame::new(stroke),
            bounds: stroke.bounds(reach),
            half_width,
            feather,
            taper: params.taper,
            spread: params.pressure_spread,
            opacity: (params.opacity * stroke.opacity).clamp(0.0, 1.0),
            thickness: params.thickness,
            pigment: Pigment::from_linear_rgb(stroke.color),
            depth: stroke.depth,
        }
        .boxed()
    }
}

impl PreparedStamp {
    fn boxed(self) -> Box<dyn PreparedStroke> {
        Box::new(self)
    }
}

impl PreparedStroke for PreparedStamp {
    fn bounds(&self) -> (i32, i32, i32, i32) {
        self.bounds
    }

    fn paint(&self, canvas: &mut Canvas) {
        let (bx0, by0, bx1, by1) = self.bounds;
        let (cx0, cy0, cx1, cy1) = canvas.bounds();
        let (x0, y0, x1, y1) = (bx0.max(cx0), by0.max(cy0), bx1.min(cx1), by1.min(cy1));
        if self.opacity <= 0.0 {
            return;
        }
        for y in y0..y1 {
            for x in x0..x1 {
                let q = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                let p = self.frame.locate(q);
                let pressure = p.pressure.clamp(0.0, 1.0);
                let w = self.half_width
                    * (1.0 - self.spread + self.spread * pressure)
                    * taper(p.s, self.frame.length, self.taper);
                let dist = (p.t * p.t + p.beyond * p.beyond).sqrt();
                let cov = 1.0 - smoothstep(w - self.feather * 0.5, w + self.feather * 0.5, dist);
                if cov <= 1e-4 {
                    continue;
                }
                let cov = cov * self.opacity;
                canvas.deposit(
                    x,
                    y,
                    &Deposit {
                        pigment: self.pigment,
                        coverage: cov,
                        volume: cov * self.thickness,
                        depth: self.depth,
                    },
                );
            }
        }
    }
}
