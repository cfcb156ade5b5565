//! Painter-script throughput: parsing a large recording, and exporting a stream.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use impasto::painter::{parse, ExportOptions, ParseOptions};

/// A recording of `strokes` strokes of `points` points each, in Painter 2017's layout.
fn recording(strokes: usize, points: usize) -> String {
    let mut s = String::from("script_version_number version 10\nstart_random 1 2\nvariant \"Painter Brushes\" \"Oils\" \"Round Camelhair\"\nmax_size_slider   14.00000\nbuild\ncolor red 1 green 109 blue 255\nnew_3 \"Untitled-1\" width 1920 height 1080 resolution   72.00000 width_unit 1 height_unit 1 resolution_unit 1 paper_color red 255 green 255 blue 255 movie 0 frames 1\n");
    let mut t = 2225176;
    for k in 0..strokes {
        s.push_str("stroke_start\n");
        for i in 0..points {
            let x = 100.0 + (i * 7 % 1700) as f32 + 0.25;
            let y = 100.0 + ((i + k) * 13 % 900) as f32 + 0.5;
            s.push_str(&format!(
                "pnt x {x:>7.2} y {y:>7.2} time {t} prs 1.00 tlt 0.00 brg 0.00 whl 1.00 rot 0.00\n"
            ));
            t += 1;
        }
        s.push_str("stroke_end\n");
    }
    s.push_str("end_time date Wed, May 24, 2017 time 3:23 PM\n");
    s
}

fn bench(c: &mut Criterion) {
    let text = recording(1000, 100);
    let mut g = c.benchmark_group("painter");
    g.throughput(Throughput::Bytes(text.len() as u64));
    g.bench_function("parse 100k points", |b| {
        b.iter(|| parse(&text, &ParseOptions::default()).unwrap())
    });
    let script = parse(&text, &ParseOptions::default()).unwrap();
    let map = impasto::painter::BrushMap {
        missing: Some("stamp".into()),
        ..Default::default()
    };
    let (stream, _) = impasto::painter::to_stream(
        &script,
        &impasto::brush::PresetLibrary::builtin(),
        &map,
        &Default::default(),
    )
    .unwrap();
    g.bench_function("export 100k points", |b| {
        b.iter(|| {
            impasto::painter::export::script_text(&stream, &ExportOptions::default()).unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
