//! Painted background strokes (`[background.paint]`).
//!
//! The background is a camera-facing plane at infinity: it does not move with the
//! scene, only with the canvas, so its strokes are laid in canvas space. They sit on a
//! jittered grid, one stroke per cell, with every attribute drawn from a generator keyed
//! by the scene seed and the cell (never a shared one), so a frame's background is the
//! same on every frame, run and thread count. Each takes the plate's colour (image or
//! gradient) at its centre, unlit, plus the colour jitter. Sizes are fractions of the
//! canvas height, so the background looks the same at any resolution. Nothing here
//! paints or sorts; the renderer puts these strokes before every object's.

use glam::Vec2;
use rand::Rng;
use rand_distr::StandardNormal;

use super::{quantize, Stroke, StrokePoint};
use crate::canvas::{Plate, NO_STROKE};
use crate::color::{linear_to_srgb, srgb8_to_linear};
use crate::particles::{object_key, stream};
use crate::scene::{BackgroundPaint, Distribution};

/// The key that seeds background strokes (as an object's name seeds its particles).
const BACKGROUND_KEY: &str = "\u{0}background";
const KIND_BACKGROUND: u64 = 17;

fn gauss(rng: &mut impl Rng, d: &Distribution) -> f32 {
    let z: f32 = rng.sample(StandardNormal);
    d.clamp(d.mean + d.std * z)
}

/// The background strokes of a `width × height` canvas, in painting order (by cell,
/// row by row), each of `points` points, painted with brush `brush`.
pub(crate) fn background_strokes(
    paint: &BackgroundPaint,
    plate: &Plate,
    seed: u64,
    (width, height): (u32, u32),
    points: usize,
    brush: usize,
) -> Vec<Stroke> {
    let h = height.max(1) as f32;
    let aspect = width.max(1) as f32 / h;
    let cell = 1.0 / paint.density.max(1e-3).sqrt();
    // Cells cover the canvas plus a margin of one stroke length, so strokes reach the
    // edges.
    let margin = paint.length.mean.max(0.0) * 0.5 + cell;
    let cols = ((aspect + 2.0 * margin) / cell).ceil().max(1.0) as u32;
    let rows = ((1.0 + 2.0 * margin) / cell).ceil().max(1.0) as u32;
    let key = object_key(BACKGROUND_KEY);
    let width_d = Distribution {
        min: paint.width.min.max(1e-6),
        ..paint.width
    };
    let length_d = Distribution {
        min: paint.length.min.max(0.0),
        ..paint.length
    };
    let pressure_d = Distribution {
        min: paint.pressure.min.max(0.0),
        max: paint.pressure.max.min(1.0),
        ..paint.pressure
    };
    let k = points.max(2);
    let mut out = Vec::with_capacity((cols * rows) as usize);
    for j in 0..rows {
        for i in 0..cols {
            let index = ((j as u64) << 32) | i as u64;
            let mut rng = stream(seed, key, KIND_BACKGROUND, index);
            let cx = -margin + (i as f32 + rng.random::<f32>()) * cell;
            let cy = -margin + (j as f32 + rng.random::<f32>()) * cell;
            let centre = Vec2::new(cx, cy) * h;
            let base = plate.color_at(centre.x, centre.y, width, height);
            let srgb = base.map(|c| linear_to_srgb(c) * 255.0);
            let c = &paint.color;
            let jittered: [f32; 3] = std::array::from_fn(|ch| {
                let z: f32 = rng.sample(StandardNormal);
                (srgb[ch] + c.std[ch] * z).clamp(c.min[ch], c.max[ch])
            });
            let jz: f32 = rng.sample(StandardNormal);
            let angle = (paint.angle + paint.jitter * jz).to_radians();
            let w = gauss(&mut rng, &width_d) * h;
            let len = gauss(&mut rng, &length_d) * h;
            let pressure = gauss(&mut rng, &pressure_d);
            let bend = gauss(&mut rng, &paint.bend).to_radians();
            let stroke_seed: u64 = rng.random();
            // Counter-clockwise on the screen: y points down.
            let dir = |a: f32| Vec2::new(a.cos(), -a.sin());
            let step = len / (k - 1) as f32;
            let mut q = centre - dir(angle) * (0.5 * len);
            let mut pts = Vec::with_capacity(k);
            for s in 0..k {
                pts.push(StrokePoint {
                    pos: q,
                    pressure,
                    tilt: 0.0,
                });
                let u = (s as f32 + 0.5) / (k - 1) as f32 - 0.5;
                q += dir(angle + bend * u) * step;
            }
            out.push(Stroke {
                id: NO_STROKE,
                points: pts,
                width: w,
                color: quantize(srgb8_to_linear(jittered)),
                opacity: 1.0,
                depth: f32::INFINITY,
                brush,
                seed: stroke_seed,
            });
        }
    }
    out
}
