//! The `stamp` model: an anti-aliased tapered ribbon.
//!
//! The fast preview brush. Each pixel near the path gets a coverage from its distance to
//! the path against a half-width that follows pressure and tapers at both ends, with an
//! edge softness from `hardness`. It lays a flat, even film: no bristles, no depletion,
//! no grain, no pickup. It exists to be fast and to show exactly where strokes land.

use glam::Vec2;

use super::bristle::{safe_bounds, sanitized_points};
use super::path::{smoothstep, taper, PathFrame};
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
        let reach = half_width + feather;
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
        if self.opacity <= 0.0 {
            return;
        }
        let mut spans = Vec::with_capacity(self.frame.segment_count());
        for y in y0..y1 {
            let yc = y as f32 + 0.5;
            self.frame.row_spans(yc, self.reach, &mut spans);
            if spans.is_empty() {
                continue;
            }
            let lo = spans.iter().map(|s| s.lo).fold(f32::INFINITY, f32::min);
            let hi = spans.iter().map(|s| s.hi).fold(f32::NEG_INFINITY, f32::max);
            let rx0 = ((lo - 0.5).floor().max(x0 as f32) as i32).max(x0);
            let rx1 = ((hi + 0.5).ceil().min(x1 as f32) as i32).min(x1);
            let r = (y - canvas.y0) as usize;
            for x in rx0..rx1 {
                let q = Vec2::new(x as f32 + 0.5, yc);
                let cands = spans
                    .iter()
                    .filter(|sp| q.x >= sp.lo && q.x <= sp.hi)
                    .map(|sp| sp.seg);
                let Some(p) = self.frame.locate_among(q, cands) else {
                    continue;
                };
                let pressure = p.pressure.clamp(0.0, 1.0);
                let w = self.half_width
                    * (1.0 - self.spread + self.spread * pressure)
                    * taper(p.s, self.frame.length, self.taper);
                let dist = (p.t * p.t + p.beyond * p.beyond).sqrt();
                if dist > self.reach {
                    continue;
                }
                let cov = 1.0 - smoothstep(w - self.feather * 0.5, w + self.feather * 0.5, dist);
                if cov <= 1e-4 {
                    continue;
                }
                let cov = cov * self.opacity;
                canvas.lay(
                    r,
                    (x - canvas.x0) as usize,
                    &Lay {
                        ks: &self.ks,
                        coverage: cov,
                        volume: cov * self.thickness,
                        pickup: 0.0,
                        lift: 0.0,
                        wetness: self.wetness,
                        depth: self.depth,
                    },
                );
            }
        }
    }
}
