//! Height → normal known answers: a ramp (one exact tilted normal everywhere) and a
//! bump (mirror-symmetric normals, flat apex). Axes: x right, y up, z to viewer.

#![allow(clippy::needless_range_loop)] // pixel loops index several arrays at once

use impasto::canvas::{Canvas, CanvasConfig};
use impasto::shade::{self, normals_from_height, NormalKernel, ShadeConfig};
use ndarray::Array2;

fn ramp(h: usize, w: usize, a: f32, b: f32) -> Array2<f32> {
    Array2::from_shape_fn((h, w), |(r, c)| a * c as f32 + b * r as f32)
}

#[test]
fn ramp_has_one_exact_normal_everywhere_for_both_kernels() {
    // h = 0.5·col + 0.25·row, strength 2 ⇒ unnormalised (-1, +0.5, 1), length 1.5.
    let height = ramp(9, 13, 0.5, 0.25);
    let expect = [-2.0f32 / 3.0, 1.0 / 3.0, 2.0 / 3.0];
    for kernel in [NormalKernel::Central, NormalKernel::Sobel] {
        let n = normals_from_height(height.view(), 2.0, kernel);
        let first = [n[[0, 0, 0]], n[[0, 0, 1]], n[[0, 0, 2]]];
        for k in 0..3 {
            assert!(
                (first[k] - expect[k]).abs() < 1e-6,
                "{kernel:?}: {first:?} vs {expect:?}"
            );
        }
        // Every pixel, borders included, is bit-identical to the first.
        for r in 0..9 {
            for c in 0..13 {
                for k in 0..3 {
                    assert_eq!(n[[r, c, k]], first[k], "{kernel:?} pixel ({r},{c})");
                }
            }
        }
    }
}

#[test]
fn ramp_direction_follows_the_documented_axes() {
    // Rising to the right tilts the normal to the left (N.x < 0).
    let n = normals_from_height(ramp(5, 5, 1.0, 0.0).view(), 1.0, NormalKernel::Central);
    assert!(n[[2, 2, 0]] < -0.7 && n[[2, 2, 1]] == 0.0);
    // Rising towards the top of the image (row 0) tilts it down (N.y < 0).
    let n = normals_from_height(ramp(5, 5, 0.0, -1.0).view(), 1.0, NormalKernel::Central);
    assert!(n[[2, 2, 1]] < -0.7 && n[[2, 2, 0]] == 0.0);
    // Strength 0 is flat.
    let n = normals_from_height(ramp(5, 5, 3.0, 2.0).view(), 0.0, NormalKernel::Sobel);
    assert!(n
        .iter()
        .zip([0.0, 0.0, 1.0].iter().cycle())
        .all(|(a, b)| a == b));
}

fn bump(size: usize, sigma: f32) -> Array2<f32> {
    let c = (size / 2) as f32;
    Array2::from_shape_fn((size, size), |(r, col)| {
        let (x, y) = (col as f32 - c, r as f32 - c);
        (-(x * x + y * y) / (2.0 * sigma * sigma)).exp()
    })
}

#[test]
fn bump_is_symmetric_and_flat_at_the_apex() {
    let size = 21;
    let m = size / 2;
    let h = bump(size, 3.0);
    for kernel in [NormalKernel::Central, NormalKernel::Sobel] {
        let n = normals_from_height(h.view(), 4.0, kernel);
        assert_eq!(
            [n[[m, m, 0]], n[[m, m, 1]], n[[m, m, 2]]],
            [0.0, 0.0, 1.0],
            "{kernel:?} apex"
        );
        for d in 1..m {
            // Left/right mirror: N.x flips, N.y and N.z equal.
            let (l, r) = (m - d, m + d);
            assert_eq!(n[[m, r, 0]], -n[[m, l, 0]]);
            assert_eq!(n[[m, r, 2]], n[[m, l, 2]]);
            assert_eq!(n[[m, r, 1]], 0.0);
            // Up/down mirror: N.y flips.
            assert_eq!(n[[r, m, 1]], -n[[l, m, 1]]);
            // Quarter turn: the pixel d to the right and the one d below mirror each
            // other through the diagonal (x ↔ −y).
            assert_eq!(n[[m, r, 0]], -n[[r, m, 1]]);
            assert_eq!(n[[m, r, 2]], n[[r, m, 2]]);
            // Normals point away from the apex: right of it N.x > 0, below it N.y < 0.
            assert!(n[[m, r, 0]] > 0.0, "{kernel:?} d={d}");
            assert!(n[[r, m, 1]] < 0.0, "{kernel:?} d={d}");
        }
    }
}

#[test]
fn bump_normal_known_value_next_to_apex() {
    // Central difference one pixel right of the apex: gx = (h(2,0) - h(0,0)) / 2.
    let sigma = 3.0f64;
    let hf = |x: f64| (-(x * x) / (2.0 * sigma * sigma)).exp();
    let gx = (hf(2.0) - hf(0.0)) / 2.0;
    let k = 4.0f64;
    let len = ((k * gx).powi(2) + 1.0).sqrt();
    let expect = [-k * gx / len, 0.0, 1.0 / len];
    let n = normals_from_height(bump(21, 3.0).view(), 4.0, NormalKernel::Central);
    for (i, e) in expect.iter().enumerate() {
        assert!(
            (n[[10, 11, i]] as f64 - e).abs() < 1e-6,
            "component {i}: {} vs {e}",
            n[[10, 11, i]]
        );
    }
}

#[test]
fn shade_pass_uses_height_plus_scaled_grain() {
    let mut canvas = Canvas::new(&CanvasConfig::default(), 12, 7);
    canvas.height = ramp(7, 12, 0.25, 0.0);
    canvas.grain = ramp(7, 12, 0.0, 0.5);
    let cfg = ShadeConfig {
        strength: 2.0,
        grain_strength: 0.5,
        // Exact at every pixel, edges included: no smoothing (tested on its own below).
        relief_smoothing: 0,
        ..ShadeConfig::default()
    };
    // Surface = 0.25·col + 0.25·row ⇒ unnormalised (-0.5, 0.5, 1).
    let s = shade::shade(&canvas, &cfg).unwrap();
    let len = (0.5f32 * 0.5 + 0.5 * 0.5 + 1.0).sqrt();
    for r in 0..7 {
        for c in 0..12 {
            assert!((s.normal[[r, c, 0]] + 0.5 / len).abs() < 1e-6);
            assert!((s.normal[[r, c, 1]] - 0.5 / len).abs() < 1e-6);
            assert!((s.normal[[r, c, 2]] - 1.0 / len).abs() < 1e-6);
        }
    }
}

#[test]
fn one_pixel_wide_canvas_is_flat_not_nan() {
    let h = Array2::from_shape_fn((5, 1), |(r, _)| r as f32);
    let n = normals_from_height(h.view(), 1.0, NormalKernel::Central);
    assert_eq!(n[[2, 0, 0]], 0.0);
    assert!(n[[2, 0, 1]] > 0.0 && n.iter().all(|v| v.is_finite()));
}

#[test]
fn relief_smoothing_keeps_ramps_and_spreads_grooves() {
    use impasto::shade::smooth_height;
    let (w, h) = (9, 7);
    // A linear ramp is unchanged away from the clamped edges.
    let ramp: Vec<f32> = (0..w * h).map(|i| (i % w) as f32 * 0.5).collect();
    let s = smooth_height(&ramp, w, h, 2);
    for y in 0..h {
        for x in 2..w - 2 {
            assert!((s[y * w + x] - ramp[y * w + x]).abs() < 1e-6);
        }
    }
    // A one-pixel groove spreads to its neighbours and keeps its volume.
    let mut groove = vec![1.0f32; w * h];
    for y in 0..h {
        groove[y * w + 4] = 0.0;
    }
    let s = smooth_height(&groove, w, h, 1);
    assert!((s[3 * w + 4] - 0.5).abs() < 1e-6 && (s[3 * w + 3] - 0.75).abs() < 1e-6);
    assert!((s.iter().sum::<f32>() - groove.iter().sum::<f32>()).abs() < 1e-4);
    assert_eq!(smooth_height(&groove, w, h, 0), groove);
}
