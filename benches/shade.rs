//! Impasto shading and frame encoding of a 1920×1080 canvas.
//!
//! `cargo bench --bench shade`. Groups: `shade` (normals + lighting) on 1 and 2 rayon
//! threads, and `encode` (PNG 8-bit, EXR default passes) into memory.

use std::hint::black_box;
use std::io::Cursor;
use std::path::Path;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use impasto::canvas::{Canvas, CanvasConfig};
use impasto::output::{
    exr::encode_exr, png::encode_png, ExrCompression, FramePasses, OutputOptions,
};
use impasto::shade::{self, ShadeConfig};
use ndarray::Array2;

fn canvas() -> Canvas {
    let (w, h) = (1920usize, 1080usize);
    let mut c = Canvas::new(&CanvasConfig::default(), w as u32, h as u32);
    c.height = Array2::from_shape_fn((h, w), |(r, x)| {
        let (x, r) = (x as f32, r as f32);
        (0.5 + 0.5 * (x * 0.21).sin() * (r * 0.13).cos()).max(0.0) * ((x + r) * 0.01).sin().abs()
    });
    c.grain = Array2::from_shape_fn((h, w), |(r, x)| (((r * 7 + x * 13) % 17) as f32) / 16.0);
    c.coverage = Array2::from_shape_fn(
        (h, w),
        |(r, x)| if (r / 40 + x / 40) % 3 == 0 { 0.0 } else { 1.0 },
    );
    c
}

fn bench(c: &mut Criterion) {
    let canvas = canvas();
    let cfg = ShadeConfig::default();
    let mut g = c.benchmark_group("shade");
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        g.bench_function(format!("1920x1080/{threads}t"), |b| {
            b.iter(|| pool.install(|| black_box(shade::shade(&canvas, &cfg).unwrap())))
        });
        let mut out = shade::shade(&canvas, &cfg).unwrap();
        g.bench_function(format!("1920x1080/{threads}t/reuse"), |b| {
            b.iter(|| {
                pool.install(|| shade::shade_into(&canvas, &cfg, black_box(&mut out)).unwrap())
            })
        });
    }
    g.finish();

    let passes = FramePasses::from_canvas(&canvas, &cfg).unwrap();
    let opts = OutputOptions::default();
    let mut g = c.benchmark_group("encode");
    g.bench_function("png8/1920x1080", |b| {
        b.iter(|| {
            let mut buf = Vec::with_capacity(8 << 20);
            encode_png(&passes, &opts, &mut buf, Path::new("bench.png")).unwrap();
            black_box(buf.len())
        })
    });
    for comp in [
        ExrCompression::None,
        ExrCompression::Rle,
        ExrCompression::Zip,
        ExrCompression::Piz,
    ] {
        let opts = OutputOptions {
            exr_compression: comp,
            ..OutputOptions::default()
        };
        g.bench_function(format!("exr-{comp:?}/1920x1080"), |b| {
            b.iter(|| {
                let mut buf = Cursor::new(Vec::with_capacity(32 << 20));
                encode_exr(&passes, &opts, &mut buf, Path::new("bench.exr")).unwrap();
                black_box(buf.into_inner().len())
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).measurement_time(Duration::from_secs(3)).warm_up_time(Duration::from_secs(1));
    targets = bench
}
criterion_main!(benches);
