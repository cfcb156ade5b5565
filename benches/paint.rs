//! Paint throughput: 20,000 strokes on a 1920×1080 canvas (mean width 12 px, mean length
//! 40 px, 8 path points), single-threaded through `composite::paint_reference`, with the
//! `bristle` round-oil preset and the `stamp` preset as a baseline in the same run.
//!
//! Besides criterion's own report, prints strokes/s, covered pixels/s (pixels each stroke
//! changed, summed over strokes) and the bristle/stamp time ratio.

use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, Criterion};
use glam::Vec2;
use impasto::brush::{model_by_name, PresetLibrary};
use impasto::canvas::{Canvas, CanvasConfig};
use impasto::composite::paint_reference;
use impasto::strokes::{Stroke, StrokePoint, StrokeStream};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const N: usize = 20_000;
const W: u32 = 1920;
const H: u32 = 1080;

fn workload(preset: &str) -> StrokeStream {
    let lib = PresetLibrary::builtin();
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    let strokes = (0..N)
        .map(|i| {
            let start = Vec2::new(
                rng.random_range(0.0..W as f32),
                rng.random_range(0.0..H as f32),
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
        width: W,
        height: H,
        seed: 42,
        canvas: CanvasConfig::default(),
        brushes: vec![lib.get(preset).expect("preset").clone()],
        strokes,
    }
}

/// Pixels each stroke changes when painted alone, summed.
fn covered_pixels(stream: &StrokeStream) -> u64 {
    let preset = &stream.brushes[0];
    let model = model_by_name(&preset.model).expect("model");
    stream
        .strokes
        .iter()
        .map(|s| {
            let p = model.prepare(s, &preset.params);
            let (x0, y0, x1, y1) = p.bounds();
            let (x0, y0) = (x0.max(0), y0.max(0));
            let (x1, y1) = (x1.min(W as i32), y1.min(H as i32));
            if x0 >= x1 || y0 >= y1 {
                return 0;
            }
            let mut c = Canvas::new_region(
                &stream.canvas,
                (x0, y0, (x1 - x0) as usize, (y1 - y0) as usize),
                W,
                H,
            );
            p.paint(&mut c);
            c.coverage.iter().filter(|&&a| a > 0.0).count() as u64
        })
        .sum()
}

/// This thread's on-CPU time in seconds (Linux), so figures survive a busy machine.
fn cpu_seconds() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    Some(s.split_whitespace().next()?.parse::<f64>().ok()? * 1e-9)
}

fn report(name: &str, stream: &StrokeStream) -> f64 {
    let covered = covered_pixels(stream);
    let runs = 3;
    let t = Instant::now();
    let c0 = cpu_seconds();
    for _ in 0..runs {
        std::hint::black_box(paint_reference(stream).expect("paint"));
    }
    let wall = t.elapsed().as_secs_f64() / runs as f64;
    let cpu = c0
        .zip(cpu_seconds())
        .map(|(a, b)| (b - a) / runs as f64)
        .unwrap_or(wall);
    let secs = cpu;
    eprintln!(
        "[paint] {name:<10} {wall:.3} s/frame wall, {cpu:.3} s/frame on-CPU  {:.0} strokes/s  {covered} covered px  {:.2e} covered px/s (on-CPU)",
        N as f64 / secs,
        covered as f64 / secs
    );
    secs
}

fn bench(c: &mut Criterion) {
    let bristle = workload("round-oil");
    let stamp = workload("stamp");
    let tb = report("round-oil", &bristle);
    let ts = report("stamp", &stamp);
    eprintln!("[paint] bristle/stamp time ratio: {:.2}", tb / ts);
    let mut g = c.benchmark_group("paint_20k_1080p");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(4));
    g.bench_function("bristle_round_oil", |b| {
        b.iter(|| paint_reference(&bristle).unwrap())
    });
    g.bench_function("stamp", |b| b.iter(|| paint_reference(&stamp).unwrap()));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
