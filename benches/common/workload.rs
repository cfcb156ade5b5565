//! The benchmark workload shared by the paint and frame benches: `n` random strokes on a
//! `w × h` canvas, mean width 12 px, mean length 40 px, 8 path points each, one preset.

use glam::Vec2;
use impasto::brush::PresetLibrary;
use impasto::canvas::CanvasConfig;
use impasto::strokes::{Stroke, StrokePoint, StrokeStream};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// `n` strokes of `preset` on a `w × h` canvas (seeded, so every run paints the same).
pub fn workload(preset: &str, n: usize, w: u32, h: u32) -> StrokeStream {
    let lib = PresetLibrary::builtin();
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    let strokes = (0..n)
        .map(|i| {
            let start = Vec2::new(
                rng.random_range(0.0..w as f32),
                rng.random_range(0.0..h as f32),
            );
            let len = rng.random_range(20.0f32..60.0);
            let a0 = rng.random_range(0.0..std::f32::consts::TAU);
            let bend = rng.random_range(-0.8f32..0.8);
            let step = len / 7.0;
            let mut p = start;
            let points = (0..8)
                .map(|k| {
                    let f = k as f32 / 7.0;
                    if k > 0 {
                        let a = a0 + bend * f;
                        p += Vec2::new(a.cos(), a.sin()) * step;
                    }
                    StrokePoint {
                        pos: p,
                        pressure: 0.5 + 0.5 * (f * 3.1).sin(),
                        tilt: 0.0,
                    }
                })
                .collect();
            Stroke {
                id: i as u64,
                points,
                width: rng.random_range(6.0..18.0),
                color: [rng.random(), rng.random(), rng.random()],
                opacity: 1.0,
                depth: 100.0 - i as f32 * 0.001,
                brush: 0,
                seed: i as u64,
            }
        })
        .collect();
    StrokeStream {
        frame: 0,
        width: w,
        height: h,
        seed: 42,
        canvas: CanvasConfig::default(),
        brushes: vec![lib.get(preset).expect("preset").clone()],
        strokes,
    }
}
