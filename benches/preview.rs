//! Preview frame cost: the built-in demo scene at 1280×720 with its stroke densities
//! raised so that about 20,000 strokes are painted (the target: ≤ 40 ms a frame),
//! and the strokes made smaller in proportion so that the paint covers the canvas about
//! as often as in the demo itself.
//!
//! Measures, separately and together: building the frame's stroke stream (meshes,
//! visibility, stroke building, sorting), painting it with the `stamp` model on the fast
//! raster (approximate footprint, `src/preview/ribbon.rs`) and, for comparison, on the
//! old path (the production canvas in reusable tiles), and reading the picture out as
//! window pixels. Prints the stroke count first and, last, the CPU time of each step
//! (steadier than wall time on a shared machine) and the median frame total (stream +
//! paint + read-out, what a window shows per frame) against the 40 ms target and the
//! old path's, with their ratio.

use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use impasto::preview::{Preview, PreviewOptions, StampRaster, TilePainter};
use impasto::scene::Scene;

/// Demo densities times this paints about 20,000 strokes at frame 3.
const DENSITY_FACTOR: f64 = 6.0;
const FRAME: i64 = 3;

/// The demo scene at 1280×720 with `DENSITY_FACTOR` times the strokes; with `fine`, each
/// stroke's width and length are also divided by √`DENSITY_FACTOR`, so the paint covers
/// the canvas as often as the demo's own (about 9 layers); without it the same large
/// strokes pile up about 50 layers deep.
fn scene(dir: &std::path::Path, fine: bool) -> Scene {
    let opts = impasto::demo::DemoOptions {
        width: 1280,
        height: 720,
        ..Default::default()
    };
    let path = impasto::demo::write_demo(dir, &opts).expect("demo scene");
    let text = std::fs::read_to_string(&path).expect("scene text");
    let mut v: toml::Table = toml::from_str(&text).expect("scene toml");
    let size = if fine {
        DENSITY_FACTOR.sqrt().recip()
    } else {
        1.0
    };
    let objects = v
        .get_mut("objects")
        .and_then(|o| o.as_array_mut())
        .expect("objects");
    for o in objects {
        let o = o.as_table_mut().expect("object table");
        let d = o["density"]
            .as_float()
            .or(o["density"].as_integer().map(|i| i as f64));
        o.insert(
            "density".into(),
            (d.expect("density") * DENSITY_FACTOR).into(),
        );
        for key in ["width", "length"] {
            let t = o
                .get_mut(key)
                .and_then(|t| t.as_table_mut())
                .expect("distribution");
            for (_, x) in t.iter_mut() {
                if let Some(f) = x.as_float() {
                    *x = (f * size).into();
                }
            }
        }
    }
    std::fs::write(&path, toml::to_string(&v).expect("serialise")).expect("write scene");
    Scene::load(&path).expect("scene loads")
}

fn bench(c: &mut Criterion) {
    // The dense variant (`scene(dir, false)`) takes seconds per frame with today's stamp;
    // it is left out of the run to keep the bench short.
    workload(c, true);
}

fn workload(c: &mut Criterion, fine: bool) {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut preview =
        Preview::new(scene(dir.path(), fine), PreviewOptions::default()).expect("preview");
    let exact = PreviewOptions {
        exact_stamp: true,
        ..Default::default()
    };
    let mut old = Preview::new(scene(dir.path(), fine), exact).expect("preview");
    let (stream, stats) = preview.stream(FRAME, None, None).expect("stream");
    let area: f64 = stream
        .strokes
        .iter()
        .map(|s| s.width as f64 * (s.length() + s.width) as f64)
        .sum();
    let name = if fine {
        "preview_fine"
    } else {
        "preview_dense"
    };
    eprintln!(
        "{name}: {} strokes painted ({} particles) at {}×{}, stroke area {:.1}× the canvas",
        stats.painted,
        stats.generated,
        stream.width,
        stream.height,
        area / (stream.width as f64 * stream.height as f64)
    );
    let mut g = c.benchmark_group(name);
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4));
    g.bench_function("stream", |b| {
        b.iter(|| preview.stream(FRAME, None, None).expect("stream"))
    });
    let mut raster = StampRaster::new(128);
    g.bench_function("paint_fast_raster", |b| {
        b.iter(|| raster.paint(&stream).expect("paint"))
    });
    let mut painter = TilePainter::new(64);
    g.bench_function("paint_stamp_reused_tiles_old", |b| {
        b.iter(|| painter.paint(&stream).expect("paint"))
    });
    let mut buf = Vec::new();
    g.bench_function("to_window_pixels_fast", |b| {
        b.iter(|| raster.write_rgb32(&mut buf))
    });
    g.bench_function("to_window_pixels_old", |b| {
        b.iter(|| painter.write_rgb32(&mut buf))
    });
    g.bench_function("frame_stream_and_paint", |b| {
        b.iter(|| preview.render(FRAME, None).expect("frame"))
    });
    // What a window shows per frame: the frame and its read-out as window pixels.
    g.bench_function("frame_stream_paint_and_read_out", |b| {
        b.iter(|| {
            preview.render(FRAME, None).expect("frame");
            preview.write_rgb32(&mut buf);
        })
    });
    g.bench_function("frame_stream_and_paint_old", |b| {
        b.iter(|| old.render(FRAME, None).expect("frame"))
    });
    let half = PreviewOptions {
        scale: 0.5,
        ..Default::default()
    };
    let mut small = Preview::new(scene(dir.path(), fine), half).expect("preview");
    g.bench_function("frame_stream_and_paint_scale_0.5", |b| {
        b.iter(|| small.render(FRAME, None).expect("frame"))
    });
    g.finish();

    // The frame total against the target and the old path, in the same run. On a
    // shared machine the wall time depends on what else runs, so the process CPU time
    // per frame is printed too (from /proc; the frame uses every core, so on an idle
    // machine with N cores the wall time is about CPU time / N).
    let measure = |p: &mut Preview| {
        let n = 15;
        let mut words = Vec::new();
        let cpu0 = cpu_seconds();
        let mut t: Vec<(f64, f64, f64, f64)> = (0..n)
            .map(|_| {
                let s = p.render(FRAME, None).expect("frame");
                let t0 = std::time::Instant::now();
                p.write_rgb32(&mut words);
                let r = t0.elapsed().as_secs_f64();
                (s.t_stream + s.t_paint + r, s.t_stream, s.t_paint, r)
            })
            .collect();
        let cpu = cpu_seconds().zip(cpu0).map(|(b, a)| (b - a) / n as f64);
        t.sort_by(|a, b| a.0.total_cmp(&b.0));
        (t[t.len() / 2], cpu.unwrap_or(f64::NAN))
    };
    // CPU time per step (all threads together), which the other work on a shared
    // machine disturbs far less than the wall time.
    let cpu_ms = |f: &mut dyn FnMut()| {
        let n = 20;
        f();
        let t0 = cpu_seconds();
        for _ in 0..n {
            f();
        }
        cpu_seconds()
            .zip(t0)
            .map_or(f64::NAN, |(b, a)| (b - a) / n as f64 * 1e3)
    };
    let s_cpu = cpu_ms(&mut || drop(preview.stream(FRAME, None, None).expect("stream")));
    let p_cpu = cpu_ms(&mut || raster.paint(&stream).expect("paint"));
    let r_cpu = cpu_ms(&mut || raster.write_rgb32(&mut buf));
    eprintln!(
        "{name}: CPU per step: stream {s_cpu:.1} ms, fast paint {p_cpu:.1} ms, read-out \
         {r_cpu:.1} ms"
    );
    let ((new, new_s, new_p, new_r), new_cpu) = measure(&mut preview);
    let ((was, was_s, was_p, was_r), was_cpu) = measure(&mut old);
    eprintln!(
        "{name}: frame (stream + paint + read-out) median {:.1} ms (stream {:.1}, paint \
         {:.1}, read-out {:.1}; CPU {:.1} ms) against the 40 ms target: {}; old path \
         (exact stamp canvas) {:.1} ms (stream {:.1}, paint {:.1}, read-out {:.1}; CPU \
         {:.1} ms): {:.1}× faster (CPU {:.1}×)",
        new * 1e3,
        new_s * 1e3,
        new_p * 1e3,
        new_r * 1e3,
        new_cpu * 1e3,
        if new <= 0.040 { "met" } else { "NOT met" },
        was * 1e3,
        was_s * 1e3,
        was_p * 1e3,
        was_r * 1e3,
        was_cpu * 1e3,
        was / new,
        was_cpu / new_cpu
    );
}

/// User + system CPU seconds of this process so far (Linux `/proc/self/stat`, in clock
/// ticks of 1/100 s), or `None` elsewhere.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks: f64 = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

criterion_group!(benches, bench);
criterion_main!(benches);
