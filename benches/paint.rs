//! Paint throughput: 20,000 strokes on a 1920×1080 canvas (mean width 12 px, mean length
//! 40 px, 8 path points), on one thread through `composite::paint_reference` (and the
//! tiled `composite::paint` on a one-thread pool), with the `bristle` round-oil preset
//! and the `stamp` preset as a baseline in the same run. The one-run figures also give
//! the tiled path as a batch render runs it (a `Compositor` reusing the last frame's
//! canvas memory and grain), which leaves out the per-frame allocation.
//!
//! Times are reported as wall and as process CPU time (user + system), since wall time
//! is noisy on a shared machine. Besides criterion's own report, prints strokes/s,
//! covered pixels/s (pixels each stroke changed, summed over strokes) and the
//! bristle/stamp time ratio. `cargo bench --bench paint -- nomatch` prints only those.

use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, Criterion};
use impasto::brush::model_by_name;
use impasto::canvas::Canvas;
use impasto::composite::{paint, paint_reference, CompositeOptions, Compositor};
use impasto::stream::StrokeStream;

#[path = "common/workload.rs"]
mod workload;

const N: usize = 20_000;
const W: u32 = 1920;
const H: u32 = 1080;

fn workload(preset: &str) -> StrokeStream {
    workload::workload(preset, N, W, H)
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
    let s = std::fs::read_to_string("/proc/self/stat").ok()?;
    let f: Vec<&str> = s[s.rfind(')')? + 2..].split_whitespace().collect();
    let ticks = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

/// Runs `f` `runs` times on `pool`; mean (wall, CPU) seconds per run.
fn timed(pool: &rayon::ThreadPool, runs: usize, f: impl Fn() + Sync) -> (f64, f64) {
    let t = Instant::now();
    let c0 = cpu_seconds();
    for _ in 0..runs {
        pool.install(&f);
    }
    let wall = t.elapsed().as_secs_f64() / runs as f64;
    let cpu = c0
        .zip(cpu_seconds())
        .map(|(a, b)| (b - a) / runs as f64)
        .unwrap_or(wall);
    (wall, cpu)
}

fn report(name: &str, stream: &StrokeStream, one: &rayon::ThreadPool) -> f64 {
    let covered = covered_pixels(stream);
    let runs = 3;
    let (wall, cpu) = timed(one, runs, || {
        std::hint::black_box(paint_reference(stream).expect("paint"));
    });
    let (twall, tcpu) = timed(one, runs, || {
        std::hint::black_box(paint(stream, &CompositeOptions::default()).expect("paint"));
    });
    // As a batch render paints: the compositor keeps the last frame's canvas and grain.
    let comp = std::sync::Mutex::new(Compositor::new(CompositeOptions::default()));
    let batch_frame = || {
        let mut c = comp.lock().expect("compositor");
        let canvas = c.paint(stream).expect("paint");
        c.recycle(canvas);
    };
    one.install(batch_frame);
    let (bwall, bcpu) = timed(one, runs, batch_frame);
    eprintln!(
        "[paint] {name:<10} reference: {wall:.3} s wall, {cpu:.3} s CPU; tiled on 1 thread: {twall:.3} s wall, {tcpu:.3} s CPU; batch (canvas reused) on 1 thread: {bwall:.3} s wall, {bcpu:.3} s CPU"
    );
    eprintln!(
        "[paint] {name:<10} {:.0} strokes/s, {covered} covered px, {:.2e} covered px/s (reference, per CPU second)",
        N as f64 / cpu,
        covered as f64 / cpu
    );
    cpu
}

fn bench(c: &mut Criterion) {
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    let bristle = workload("round-oil");
    let stamp = workload("stamp");
    let tb = report("round-oil", &bristle, &one);
    let ts = report("stamp", &stamp, &one);
    eprintln!("[paint] bristle/stamp time ratio: {:.2}", tb / ts);
    let mut g = c.benchmark_group("paint_20k_1080p");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(4));
    g.bench_function("bristle_round_oil/reference_1t", |b| {
        b.iter(|| one.install(|| paint_reference(&bristle).unwrap()))
    });
    let mut comp = Compositor::new(CompositeOptions::default());
    g.bench_function("bristle_round_oil/tiled_batch_1t", |b| {
        b.iter(|| {
            one.install(|| {
                let canvas = comp.paint(&bristle).unwrap();
                comp.recycle(canvas);
            })
        })
    });
    g.bench_function("stamp/reference_1t", |b| {
        b.iter(|| one.install(|| paint_reference(&stamp).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
