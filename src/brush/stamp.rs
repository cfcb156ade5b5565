//! The `stamp` model: an anti-aliased tapered ribbon.
//!
//! The fast preview brush. Each pixel near the path gets a coverage from its distance to
//! the path against a half-width that follows pressure and tapers at both ends, with an
//! edge softness from `hardness`. It lays a flat, even film: no bristles, no depletion,
//! no grain, no pickup. It exists to be fast and to show exactly where strokes land.

use glam::Vec2;

use super::bristle::{safe_bounds, sanitized_points};
use super::path::{span_columns, PathFrame, RowNearest, Taper};
use super::{BrushModel, BrushParams, PreparedStroke};
use crate::canvas::{Canvas, Lay};
use crate::pigment::{Pigment, BANDS};
use crate::strokes::Stroke;

/// The stamp model.
pub struct Stamp;

struct PreparedStamp {
    frame: PathFrame,
    bounds: (i32, i32, i32, i32),
    reach: f32,
    half_width: f32,
    feather: f32,
    taper: f32,
    spread: f32,
    opacity: f32,
    thickness: f32,
    wetness: f32,
    ks: [f32; BANDS],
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
        let clean = Stroke {
            points: sanitized_points(stroke),
            ..stroke.clone()
        };
        let w = if stroke.width.is_finite() {
            stroke.width
        } else {
            0.0
        };
        let width = (w * params.width_scale).clamp(0.0, 4096.0);
        let half_width = (width * 0.5).max(0.5);
        // Feather: at hardness 1 a one-pixel anti-aliasing ramp; at 0 half the width.
        let feather = 1.0 + (1.0 - params.hardness) * half_width;
        // Coverage is exactly 0 beyond the widest half-width plus half the feather; the
        // pressure is linear along each segment, so its largest value is at a point.
        let spread = params.pressure_spread;
        let p_max = clean
            .points
            .iter()
            .map(|p| p.pressure)
            .fold(0.0f32, f32::max)
            .clamp(0.0, 1.0);
        let w_max = half_width * (1.0 - spread + spread * p_max).max(1.0 - spread);
        let reach = w_max + 0.5 * feather + 0.01;
        let mut lo = Vec2::splat(f32::INFINITY);
        let mut hi = Vec2::splat(f32::NEG_INFINITY);
        for p in &clean.points {
            lo = lo.min(p.pos);
            hi = hi.max(p.pos);
        }
        if clean.points.is_empty() {
            (lo, hi) = (Vec2::ZERO, Vec2::ZERO);
        }
        let op = if stroke.opacity.is_finite() {
            stroke.opacity
        } else {
            0.0
        };
        Box::new(PreparedStamp {
            frame: PathFrame::new(&clean),
            bounds: safe_bounds(lo, hi, reach),
            reach,
            half_width,
            feather,
            taper: params.taper,
            spread: params.pressure_spread,
            opacity: (params.opacity * op).clamp(0.0, 1.0),
            thickness: params.thickness,
            wetness: params.wetness,
            ks: *Pigment::from_linear_rgb(stroke.color).ks(),
            depth: if stroke.depth.is_finite() {
                stroke.depth
            } else {
                f32::MAX
            },
        })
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
        if self.opacity <= 0.0 || x0 >= x1 || y0 >= y1 {
            return;
        }
        let (canvas_x0, canvas_y0) = (canvas.x0, canvas.y0);
        let mut px = canvas.fields();
        let lay = Lay {
            ks: &self.ks,
            coverage: 0.0,
            volume: 0.0,
            pickup: 0.0,
            lift: 0.0,
            wetness: self.wetness,
            depth: self.depth,
        };
        let inv_feather = 1.0 / self.feather;
        let half_feather = 0.5 * self.feather;
        let reach2 = self.reach * self.reach;
        let taper = Taper::new(self.frame.length, self.taper);
        let mut spans = Vec::with_capacity(self.frame.segment_count());
        let mut row = RowNearest::default();
        for y in y0..y1 {
            let yc = y as f32 + 0.5;
            self.frame.row_spans(yc, self.reach, &mut spans);
            if spans.is_empty() {
                continue;
            }
            let Some((rx0, rx1)) = span_columns(&spans, x0, x1) else {
                continue;
            };
            self.frame.nearest_row(yc, &spans, rx0, rx1, &mut row);
            let base = (y - canvas_y0) as usize * px.width + (rx0 - canvas_x0) as usize;
            for k in 0..row.seg.len() {
                if row.seg[k] == RowNearest::NONE || row.d2[k] > reach2 {
                    continue;
                }
                let p = self.frame.row_point(&row, k);
                let pressure = self.frame.pressure_on(p.seg, p.frac).clamp(0.0, 1.0);
                let w =
                    self.half_width * (1.0 - self.spread + self.spread * pressure) * taper.at(p.s);
                let dist = row.d2[k].sqrt();
                let e = ((dist - w + half_feather) * inv_feather).clamp(0.0, 1.0);
                let cov = 1.0 - e * e * (3.0 - 2.0 * e);
                if cov <= 1e-4 {
                    continue;
                }
                let cov = cov * self.opacity;
                px.lay(
                    base + k,
                    &Lay {
                        coverage: cov,
                        volume: cov * self.thickness,
                        ..lay
                    },
                );
            }
        }
    }
}
