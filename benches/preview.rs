//! Preview frame cost: the built-in demo scene at 1280×720 with its stroke densities
//! raised so that about 20,000 strokes are painted (the target: ≤ 40 ms a frame).
//!
//! Measures, separately and together: building the frame's stroke stream (meshes,
//! visibility, stroke building, sorting), painting it with the `stamp` model through the
//! preview's reusable tiles, the production `composite::paint` on the same stream (fresh
//! canvases every frame) for comparison, and reading the picture out as window pixels.
//! Prints the stroke count first.

use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use impasto::preview::{Preview, PreviewOptions, TilePainter};
use impasto::scene::Scene;

/// Demo densities times this paints about 20,000 strokes at frame 3.
const DENSITY_FACTOR: f32 = 6.0;
const FRAME: i64 = 3;

fn scene(dir: &std::path::Path) -> Scene {
    let opts = impasto::demo::DemoOptions {
        width: 1280,
        height: 720,
        ..Default::default()
    };
    let path = impasto::demo::write_demo(dir, &opts).expect("demo scene");
    let text = std::fs::read_to_string(&path).expect("scene text");
    let text: String = text
        .lines()
        .map(|l| match l.strip_prefix("density = ") {
            Some(v) => format!(
                "density = {}",
                v.trim().parse::<f32>().expect("density") * DENSITY_FACTOR
            ),
            None => l.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(&path, text).expect("write scene");
    Scene::load(&path).expect("scene loads")
}

fn bench(c: &mut Criterion) {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut preview = Preview::new(scene(dir.path()), PreviewOptions::default()).expect("preview");
    let (stream, stats) = preview.stream(FRAME, None, None).expect("stream");
    eprintln!(
        "preview bench: {} strokes painted ({} particles) at {}×{}",
        stats.painted, stats.generated, stream.width, stream.height
    );
    let mut g = c.benchmark_group("preview");
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4));
    g.bench_function("stream", |b| {
        b.iter(|| preview.stream(FRAME, None, None).expect("stream"))
    });
    let mut painter = TilePainter::new(64);
    g.bench_function("paint_stamp_reused_tiles", |b| {
        b.iter(|| painter.paint(&stream).expect("paint"))
    });
    g.bench_function("paint_stamp_composite", |b| {
        b.iter(|| impasto::composite::paint(&stream, &Default::default()).expect("paint"))
    });
    let mut buf = Vec::new();
    g.bench_function("to_window_pixels", |b| {
        b.iter(|| painter.write_rgb32(&mut buf))
    });
    g.bench_function("frame_stream_and_paint", |b| {
        b.iter(|| preview.render(FRAME, None).expect("frame"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
