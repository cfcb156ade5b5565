//! The full frame path: `composite::paint` (tiled, parallel) followed by impasto shading,
//! the round-oil bristle preset, on 1 and 2 rayon threads.
//!
//! `cargo bench --bench frame` runs 1920×1080 with 20,000 strokes. The 3840×2160 /
//! 80,000-stroke group is opt-in (`IMPASTO_BENCH_4K=1`), as one of its samples takes
//! several seconds. Before criterion's own report, each configuration is run once and
//! reported with wall time, process CPU time (user + system, which survives a busy
//! machine better than wall time), strokes/s, and the peak resident memory of that run
//! (the kernel's high-water mark, reset before the run). It also reports the busiest
//! thread's CPU time, which is what the wall time would be on an otherwise idle machine,
//! and the speed-up the division of the work allows (all threads' CPU / busiest).
//! `cargo bench --bench frame -- nomatch` prints only these one-run figures.
//! The criterion group measures each configuration twice: a fresh canvas per frame
//! (`composite::paint`), and `…/batch`, a `Compositor` that reuses the previous frame's
//! canvas memory and grain as a batch render does.
//!
//! `frame/strokes/…` times stroke building (`Renderer::stroke_stream`: meshes, depth
//! buffer, building, culling, sorting) for a generated icosphere at 1920×1080 with
//! straight strokes and with `follow_surface` (8 points), and one run reports the
//! building time per 10,000 strokes against the same frame's paint time.

use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, Criterion};
use impasto::composite::{paint, CompositeOptions, Compositor};
use impasto::shade::{self, ShadeConfig};
use impasto::stream::StrokeStream;

#[path = "../tests/common/icosphere.rs"]
mod icosphere;
#[path = "common/workload.rs"]
mod workload;

/// Process CPU time (user + system) in seconds, from `/proc/self/stat` (10 ms ticks).
fn cpu_seconds() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/stat").ok()?;
    let f: Vec<&str> = s[s.rfind(')')? + 2..].split_whitespace().collect();
    let ticks = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

/// On-CPU seconds of every thread of this process, by thread id (`schedstat`, ns).
fn thread_cpu() -> std::collections::HashMap<String, f64> {
    let mut out = std::collections::HashMap::new();
    if let Ok(dir) = std::fs::read_dir("/proc/self/task") {
        for e in dir.flatten() {
            let tid = e.file_name().to_string_lossy().into_owned();
            if let Ok(s) = std::fs::read_to_string(e.path().join("schedstat")) {
                if let Some(ns) = s
                    .split_whitespace()
                    .next()
                    .and_then(|v| v.parse::<f64>().ok())
                {
                    out.insert(tid, ns * 1e-9);
                }
            }
        }
    }
    out
}

/// Peak resident set size in MB (`VmHWM`).
fn peak_mb() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    Some(line.split_whitespace().nth(1)?.parse::<f64>().ok()? / 1024.0)
}

/// Resets the peak RSS to the current RSS (Linux ≥ 4.0).
fn reset_peak() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

fn frame(stream: &StrokeStream, cfg: &ShadeConfig) -> usize {
    let canvas = paint(stream, &CompositeOptions::default()).expect("paint");
    let shaded = shade::shade(&canvas, cfg).expect("shade");
    std::hint::black_box(shaded.rgb.len())
}

/// One frame of a batch render, as `impasto render` paints and shades it: the compositor
/// keeps the previous frame's canvas memory and grain (`Renderer::recycle`), and the
/// shading reuses the previous frame's pass buffers (`FramePasses::refill`).
fn batch_frame(
    comp: &mut Compositor,
    shaded: &mut shade::Shaded,
    stream: &StrokeStream,
    cfg: &ShadeConfig,
) -> usize {
    let canvas = comp.paint(stream).expect("paint");
    shade::shade_into(&canvas, cfg, shaded).expect("shade");
    comp.recycle(canvas);
    std::hint::black_box(shaded.rgb.len())
}

fn report(name: &str, stream: &StrokeStream, threads: usize) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool");
    let cfg = ShadeConfig::default();
    // Start the pool's threads before the per-thread snapshot.
    pool.broadcast(|_| ());
    reset_peak();
    let before = thread_cpu();
    let t = Instant::now();
    let c0 = cpu_seconds();
    pool.install(|| frame(stream, &cfg));
    let wall = t.elapsed().as_secs_f64();
    let cpu = c0
        .zip(cpu_seconds())
        .map(|(a, b)| b - a)
        .unwrap_or(f64::NAN);
    let per_thread: Vec<f64> = thread_cpu()
        .into_iter()
        .map(|(tid, c)| c - before.get(&tid).copied().unwrap_or(0.0))
        .filter(|c| *c > 0.005)
        .collect();
    let busiest = per_thread.iter().copied().fold(0.0, f64::max);
    let total: f64 = per_thread.iter().sum();
    // On an idle machine the wall time is about the busiest thread's CPU time; on a
    // shared machine that is the figure that survives, and total / busiest is the
    // speed-up the division of the work allows.
    eprintln!(
        "[frame] {name} {threads}t: {wall:.3} s wall, {cpu:.2} s CPU; busiest thread {busiest:.3} s CPU \
         (all threads {total:.3} s, speed-up {:.2}x); {:.0} strokes per CPU-s; peak RSS {:.0} MB",
        total / busiest,
        stream.strokes.len() as f64 / total,
        peak_mb().unwrap_or(f64::NAN)
    );
}

/// A renderer for a level-5 icosphere (20,480 faces) filling a 1920×1080 frame, with
/// about 20,000 particles (about 10,000 facing the camera); `extra` is added to the
/// object. The files live in `dir`.
fn sphere_renderer(dir: &std::path::Path, extra: &str) -> impasto::render::Renderer {
    let obj = icosphere::icosphere_obj(5);
    std::fs::write(dir.join("ball.obj"), obj).expect("write");
    let scene = format!(
        "seed = 1\n[canvas]\nwidth = 1920\nheight = 1080\n[frames]\nstart = 1\nend = 1\n\
         [camera]\nposition = [0, 0, 3.2]\nfov = 40\n[[lights]]\nkind = \"directional\"\n\
         [render]\nstroke_anchor = 0.5\n[[objects]]\nname = \"ball\"\nmesh = \"ball.obj\"\n\
         density = 1592\nwidth = {{ mean = 0.03, std = 0.005, min = 0.01 }}\n\
         length = {{ mean = 0.12, std = 0.02, min = 0.02 }}\n{extra}\n"
    );
    let path = dir.join(format!("ball{}.toml", extra.len()));
    std::fs::write(&path, scene).expect("write");
    impasto::render::load(&path).expect("scene")
}

/// One run of stroke building with and without tracing, against the frame's paint time.
fn report_strokes(plain: &impasto::render::Renderer, traced: &impasto::render::Renderer) {
    let opts = impasto::render::RenderOptions::default();
    let time = |r: &impasto::render::Renderer| {
        let _ = r.stroke_stream(1, &opts).expect("strokes"); // warm
        let runs = 5;
        let t = Instant::now();
        let mut n = 0;
        for _ in 0..runs {
            n = r.stroke_stream(1, &opts).expect("strokes").0.strokes.len();
        }
        (t.elapsed().as_secs_f64() / runs as f64, n)
    };
    let (tp, np) = time(plain);
    let (tt, nt) = time(traced);
    let (stream, _) = traced.stroke_stream(1, &opts).expect("strokes");
    let t = Instant::now();
    let canvas = paint(&stream, &CompositeOptions::default()).expect("paint");
    let paint_s = t.elapsed().as_secs_f64();
    std::hint::black_box(canvas.width());
    let per10k = tt * 1e4 / nt.max(1) as f64;
    eprintln!(
        "[frame] strokes 1920x1080: straight {np} strokes built in {:.1} ms; traced (8 points) {nt} \
         in {:.1} ms = {:.1} ms per 10,000 traced strokes (tracing adds {:.1} ms); this frame paints \
         in {:.1} ms: building is {:.1}% of painting",
        tp * 1e3,
        tt * 1e3,
        per10k * 1e3,
        (tt - tp) * 1e3,
        paint_s * 1e3,
        100.0 * tt / paint_s
    );
}

fn bench(c: &mut Criterion) {
    let dir = tempfile::tempdir().expect("tempdir");
    let plain = sphere_renderer(dir.path(), "");
    let traced = sphere_renderer(dir.path(), "follow_surface = { points = 8 }");
    report_strokes(&plain, &traced);
    {
        let opts = impasto::render::RenderOptions::default();
        let mut g = c.benchmark_group("frame/strokes");
        g.sample_size(10)
            .warm_up_time(Duration::from_millis(100))
            .measurement_time(Duration::from_secs(3));
        for (name, r) in [("straight", &plain), ("traced", &traced)] {
            g.bench_function(name, |b| {
                b.iter(|| {
                    std::hint::black_box(
                        r.stroke_stream(1, &opts).expect("strokes").0.strokes.len(),
                    )
                })
            });
        }
        g.finish();
    }
    let mut configs = vec![(
        "1920x1080/20k",
        workload::workload("round-oil", 20_000, 1920, 1080),
    )];
    if std::env::var("IMPASTO_BENCH_4K").is_ok_and(|v| v == "1") {
        configs.push((
            "3840x2160/80k",
            workload::workload("round-oil", 80_000, 3840, 2160),
        ));
    }
    for (name, stream) in &configs {
        for threads in [1, 2] {
            report(name, stream, threads);
        }
    }
    let cfg = ShadeConfig::default();
    let mut g = c.benchmark_group("frame");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(100))
        .measurement_time(Duration::from_secs(5));
    for (name, stream) in &configs {
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("pool");
            g.bench_function(format!("{name}/{threads}t"), |b| {
                b.iter(|| pool.install(|| frame(stream, &cfg)))
            });
            let mut comp = Compositor::default();
            let mut shaded = shade::Shaded::default();
            g.bench_function(format!("{name}/{threads}t/batch"), |b| {
                b.iter(|| pool.install(|| batch_frame(&mut comp, &mut shaded, stream, &cfg)))
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
