//! Speed of the image metrics on a 1920×1080 frame: the full `compare` (SSIM, PSNR,
//! FLIP, channel errors), SSIM alone, and the coherence warping error of one pair.

use criterion::{criterion_group, criterion_main, Criterion};
use impasto::coherence::{warping_error, MotionFrame, WarpConfig};
use impasto::compare::{compare_images, ssim::ssim, CompareOptions, SrgbImage};

const W: u32 = 1920;
const H: u32 = 1080;

fn frame(shift: f32) -> SrgbImage {
    let pixels = (0..W * H)
        .map(|i| {
            let (x, y) = ((i % W) as f32 + shift, (i / W) as f32);
            [
                0.5 + 0.4 * (x * 0.05).sin(),
                0.5 + 0.4 * (y * 0.03).cos(),
                0.5 + 0.3 * ((x + y) * 0.01).sin(),
            ]
        })
        .collect();
    SrgbImage {
        width: W,
        height: H,
        pixels,
    }
}

fn bench(c: &mut Criterion) {
    let a = frame(0.0);
    let b = frame(0.7);
    let opts = CompareOptions::default();
    let mut g = c.benchmark_group("metrics_1080p");
    g.sample_size(10);
    g.bench_function("compare_all", |bn| {
        bn.iter(|| compare_images(&a, &b, &opts).unwrap())
    });
    g.bench_function("ssim", |bn| bn.iter(|| ssim(&a, &b).unwrap()));
    let mut t = MotionFrame::new(W as usize, H as usize);
    t.rgb = a.pixels.clone();
    t.motion = vec![[0.7, 0.3]; t.rgb.len()];
    let mut n = MotionFrame::new(W as usize, H as usize);
    n.rgb = b.pixels.clone();
    let cfg = WarpConfig::default();
    g.bench_function("warping_error", |bn| {
        bn.iter(|| warping_error(&t, &n, &cfg).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
