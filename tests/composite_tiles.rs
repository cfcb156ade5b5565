//! The tiled parallel compositor is bit-identical to the single-threaded reference, for
//! every registered brush model, thread count and tile size.

use glam::Vec2;
use impasto::brush::{BrushPreset, PresetLibrary, MODELS};
use impasto::canvas::{Canvas, CanvasConfig};
use impasto::composite::{paint, paint_reference, CompositeOptions};
use impasto::stream::StrokeStream;
use impasto::strokes::{Stroke, StrokePoint};
use rand::{Rng, SeedableRng};

/// 600 overlapping, curving strokes of mixed widths across a 300×200 canvas, with one
/// preset per registered model.
fn stream() -> StrokeStream {
    let lib = PresetLibrary::builtin();
    let mut brushes: Vec<BrushPreset> = Vec::new();
    for m in MODELS {
        let mut p = lib
            .iter()
            .find(|p| p.model == m.name())
            .cloned()
            .unwrap_or_else(|| lib.iter().next().unwrap().clone());
        p.model = m.name().to_string();
        brushes.push(p);
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let strokes = (0..600u64)
        .map(|i| {
            let start = Vec2::new(
                rng.random_range(-20.0..320.0),
                rng.random_range(-20.0..220.0),
            );
            let mut dir = Vec2::from_angle(rng.random_range(0.0..6.3));
            let turn = rng.random_range(-0.3..0.3);
            let step = rng.random_range(3.0..12.0);
            let mut p = start;
            let points = (0..8)
                .map(|k| {
                    let sp = StrokePoint {
                        pos: p,
                        pressure: 0.3 + 0.7 * (k as f32 / 7.0),
                        tilt: 0.0,
                    };
                    p += dir * step;
                    dir = Vec2::from_angle(turn).rotate(dir);
                    sp
                })
                .collect();
            Stroke {
                id: i,
                points,
                width: rng.random_range(3.0..40.0),
                color: [rng.random(), rng.random(), rng.random()],
                opacity: 1.0,
                depth: 100.0 - i as f32 * 0.1,
                brush: (i as usize) % brushes.len(),
                seed: rng.random(),
            }
        })
        .collect();
    StrokeStream {
        frame: 1,
        width: 300,
        height: 200,
        seed: 1,
        canvas: CanvasConfig::default(),
        brushes,
        strokes,
    }
}

fn assert_identical(a: &Canvas, b: &Canvas, what: &str) {
    let bits = |c: &Canvas| {
        let mut v: Vec<u32> = c.pigment.iter().map(|x| x.to_bits()).collect();
        for f in [
            &c.volume,
            &c.wetness,
            &c.height,
            &c.grain,
            &c.coverage,
            &c.depth,
        ] {
            v.extend(f.iter().map(|x| x.to_bits()));
        }
        v
    };
    let (x, y) = (bits(a), bits(b));
    assert_eq!(x.len(), y.len());
    if let Some(i) = (0..x.len()).find(|&i| x[i] != y[i]) {
        panic!("{what}: first difference at flat index {i}");
    }
}

#[test]
fn tiles_and_threads_match_the_reference_bit_for_bit() {
    let s = stream();
    let reference = paint_reference(&s).unwrap();
    assert!(
        reference.coverage.iter().filter(|c| **c > 0.0).count() > 30_000,
        "the strokes must cover the canvas"
    );
    for threads in [1, 2, 7] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        for tile_size in [16, 37, 64, 256] {
            let tiled = pool.install(|| paint(&s, &CompositeOptions { tile_size }).unwrap());
            assert_identical(
                &reference,
                &tiled,
                &format!("{threads} threads, {tile_size} px tiles"),
            );
        }
    }
}

#[test]
fn bad_tile_size_is_an_error() {
    let e = paint(&stream(), &CompositeOptions { tile_size: 0 })
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("tile size 0"), "{e}");
}
