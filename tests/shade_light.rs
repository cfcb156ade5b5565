//! The gallery light: known answers, on/off, relief contrast, determinism, config.

#![allow(clippy::needless_range_loop)] // pixel loops index several arrays at once

use impasto::canvas::{Canvas, CanvasConfig, Deposit};
use impasto::pigment::Pigment;
use impasto::shade::{self, Light, ShadeConfig};
use ndarray::Array2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A canvas with random paint, heights and grain.
fn random_canvas(w: u32, h: u32, seed: u64) -> Canvas {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut canvas = Canvas::new(&CanvasConfig::default(), w, h);
    for _ in 0..(w * h / 2) {
        let (x, y) = (rng.random_range(0..w as i32), rng.random_range(0..h as i32));
        let d = Deposit {
            pigment: Pigment::from_linear_rgb([rng.random(), rng.random(), rng.random()]),
            coverage: rng.random(),
            volume: rng.random::<f32>() * 2.0,
            depth: rng.random::<f32>() * 10.0,
        };
        canvas.deposit(x, y, &d);
    }
    canvas.grain = Array2::from_shape_fn((h as usize, w as usize), |_| rng.random());
    canvas
}

#[test]
fn disabled_lighting_returns_the_canvas_colour_exactly() {
    let canvas = random_canvas(40, 30, 1);
    let cfg = ShadeConfig {
        enabled: false,
        ..ShadeConfig::default()
    };
    let s = shade::shade(&canvas, &cfg).unwrap();
    for r in 0..30 {
        for c in 0..40 {
            let p = canvas.pigment_at(r, c).to_linear_rgb();
            for k in 0..3 {
                assert_eq!(
                    s.rgb[[r, c, k]].to_bits(),
                    p[k].to_bits(),
                    "pixel ({r},{c})"
                );
            }
        }
    }
    // And enabled lighting does change it.
    let lit = shade::shade(&canvas, &ShadeConfig::default()).unwrap();
    assert_ne!(lit.rgb, s.rgb);
    // Normals are the same either way.
    assert_eq!(lit.normal, s.normal);
}

#[test]
fn flat_bare_canvas_keeps_its_colour_under_default_light() {
    let mut canvas = Canvas::new(&CanvasConfig::default(), 8, 8);
    // A perfectly flat canvas: no grain either.
    canvas.grain.fill(0.0);
    let s = shade::shade(&canvas, &ShadeConfig::default()).unwrap();
    let g = CanvasConfig::default().ground;
    for r in 0..8 {
        for c in 0..8 {
            for k in 0..3 {
                assert!((s.rgb[[r, c, k]] - g[k]).abs() < 1e-6);
            }
        }
    }
}

#[test]
fn known_answer_flat_and_half_vector() {
    let cfg = ShadeConfig {
        elevation_deg: 30.0,
        ambient: 0.2,
        diffuse: 0.5,
        specular: 0.4,
        gloss: 10.0,
        normalize_flat: false,
        light_color: [1.0, 0.5, 2.0],
        ..ShadeConfig::default()
    };
    let light = Light::new(&cfg);
    // Flat: N·L = sin 30° = 0.5 ⇒ k = 0.2 + 0.5·0.5 = 0.45; N·H = cos 30° ⇒ spec term.
    let spec = 0.4 * 0.75 * (30f32.to_radians().cos()).powi(10);
    let v = light.shade([0.0, 0.0, 1.0], [0.5, 0.5, 0.5], 0.75);
    let expect = [
        1.0 * (0.225 + spec),
        0.5 * (0.225 + spec),
        2.0 * (0.225 + spec),
    ];
    for k in 0..3 {
        assert!((v[k] - expect[k]).abs() < 1e-6, "{v:?} vs {expect:?}");
    }
    // At N = H the highlight is at full strength: N·H = 1.
    let n = light.h;
    let ndl: f32 = (0..3).map(|i| n[i] * light.l[i]).sum();
    let v = light.shade(n, [0.5, 0.5, 0.5], 1.0);
    assert!((v[0] - (0.5 * (0.2 + 0.5 * ndl) + 0.4)).abs() < 1e-6);
    // Bare ground (coverage 0) gets no specular.
    let v = light.shade(n, [0.5, 0.5, 0.5], 0.0);
    assert!((v[0] - 0.5 * (0.2 + 0.5 * ndl)).abs() < 1e-6);
}

#[test]
fn slopes_facing_the_light_are_brighter() {
    // Light from the left (azimuth 180°). A surface rising to the right faces left.
    let mut canvas = Canvas::new(&CanvasConfig::default(), 16, 4);
    canvas.height = Array2::from_shape_fn((4, 16), |(_, c)| {
        if c < 8 {
            0.3 * c as f32
        } else {
            0.3 * (16 - c) as f32
        }
    });
    let cfg = ShadeConfig {
        azimuth_deg: 180.0,
        specular: 0.0,
        ..ShadeConfig::default()
    };
    let s = shade::shade(&canvas, &cfg).unwrap();
    let g = CanvasConfig::default().ground[1];
    assert!(
        s.rgb[[1, 3, 1]] > g * 1.05,
        "lit slope {} vs ground {g}",
        s.rgb[[1, 3, 1]]
    );
    assert!(
        s.rgb[[1, 12, 1]] < g * 0.95,
        "shaded slope {} vs ground {g}",
        s.rgb[[1, 12, 1]]
    );
}

fn relief_contrast(thickness: f32) -> f32 {
    // Parallel ridges, like brush-mark furrows, scaled by paint thickness.
    let mut canvas = Canvas::new(&CanvasConfig::default(), 64, 16);
    canvas.height = Array2::from_shape_fn((16, 64), |(_, c)| {
        thickness * (1.0 + (c as f32 * 0.8).sin())
    });
    canvas.coverage.fill(1.0);
    // Only the paint's relief: the canvas weave is measured elsewhere.
    canvas.grain.fill(0.0);
    let s = shade::shade(&canvas, &ShadeConfig::default()).unwrap();
    let lum: Vec<f32> = (0..64).map(|c| s.rgb[[8, c, 1]]).collect();
    let max = lum.iter().cloned().fold(f32::MIN, f32::max);
    let min = lum.iter().cloned().fold(f32::MAX, f32::min);
    max - min
}

#[test]
fn thin_paint_shows_little_relief_thick_paint_strong_relief() {
    let thin = relief_contrast(0.02);
    let thick = relief_contrast(1.0);
    assert!(thin < 0.05, "thin relief contrast {thin}");
    assert!(thick > 0.4, "thick relief contrast {thick}");
    assert!(thick > 8.0 * thin);
}

#[test]
fn bit_identical_for_any_thread_count() {
    let canvas = random_canvas(97, 61, 7);
    let cfg = ShadeConfig::default();
    let run = |n: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(|| shade::shade(&canvas, &cfg).unwrap())
    };
    let one = run(1);
    for n in [2, 7] {
        let other = run(n);
        assert!(one
            .rgb
            .iter()
            .zip(other.rgb.iter())
            .all(|(a, b)| a.to_bits() == b.to_bits()));
        assert!(one
            .normal
            .iter()
            .zip(other.normal.iter())
            .all(|(a, b)| a.to_bits() == b.to_bits()));
    }
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Scene {
    impasto: ShadeConfig,
}

#[test]
fn impasto_table_parses_with_defaults_and_rejects_unknown_keys() {
    let s: Scene = toml::from_str("[impasto]\n").unwrap();
    assert_eq!(s.impasto, ShadeConfig::default());
    let s: Scene = toml::from_str(
        "[impasto]\nenabled = false\nstrength = 3.5\ngrain_strength = 0.0\nkernel = \"sobel\"\n\
         azimuth_deg = 90\nelevation_deg = 20\nlight_color = [1.0, 0.9, 0.8]\nambient = 0.1\n\
         diffuse = 0.9\nspecular = 0.3\ngloss = 50\nnormalize_flat = false\n",
    )
    .unwrap();
    assert!(!s.impasto.enabled);
    assert_eq!(s.impasto.kernel, impasto::shade::NormalKernel::Sobel);
    assert_eq!(s.impasto.light_color, [1.0, 0.9, 0.8]);
    let err = toml::from_str::<Scene>("[impasto]\nglos = 3\n")
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("glos") && err.contains("gloss"), "{err}");
}

#[test]
fn out_of_range_settings_name_the_key() {
    let cfg = ShadeConfig {
        elevation_deg: 0.0,
        ..ShadeConfig::default()
    };
    let err = cfg.validate().unwrap_err().to_string();
    assert_eq!(
        err,
        "impasto.elevation_deg = 0: expected degrees in (0, 90]"
    );
    let cfg = ShadeConfig {
        gloss: 0.5,
        ..ShadeConfig::default()
    };
    let canvas = Canvas::new(&CanvasConfig::default(), 2, 2);
    let err = shade::shade(&canvas, &cfg).unwrap_err().to_string();
    assert!(
        err.contains("impasto.gloss") && err.contains(">= 1"),
        "{err}"
    );
    let cfg = ShadeConfig {
        strength: f32::NAN,
        ..ShadeConfig::default()
    };
    assert!(cfg
        .validate()
        .unwrap_err()
        .to_string()
        .contains("impasto.strength"));
}

#[test]
fn frame_pass_equals_the_per_pixel_light_model() {
    let canvas = random_canvas(33, 21, 3);
    for gloss in [24.0, 7.5] {
        let cfg = ShadeConfig {
            gloss,
            ..ShadeConfig::default()
        };
        let s = shade::shade(&canvas, &cfg).unwrap();
        let light = Light::new(&cfg);
        for r in 0..21 {
            for c in 0..33 {
                let n = [
                    s.normal[[r, c, 0]],
                    s.normal[[r, c, 1]],
                    s.normal[[r, c, 2]],
                ];
                let v = light.shade(
                    n,
                    canvas.pigment_at(r, c).to_linear_rgb(),
                    canvas.coverage[[r, c]],
                );
                for k in 0..3 {
                    assert_eq!(
                        s.rgb[[r, c, k]].to_bits(),
                        v[k].to_bits(),
                        "gloss {gloss} pixel ({r},{c})"
                    );
                }
            }
        }
    }
}

#[test]
fn mis_shaped_canvas_field_is_an_error_not_a_panic() {
    let mut canvas = Canvas::new(&CanvasConfig::default(), 8, 6);
    canvas.grain = Array2::zeros((6, 7));
    let err = shade::shade(&canvas, &ShadeConfig::default())
        .unwrap_err()
        .to_string();
    assert_eq!(
        err,
        "canvas.grain is (6, 7): expected (6, 8) like canvas.volume"
    );
}
