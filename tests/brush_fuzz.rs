//! Fuzzed stroke input never puts NaN or Inf into the canvas.

use glam::Vec2;
use impasto::brush::{PresetLibrary, MODELS};
use impasto::canvas::{Canvas, CanvasConfig};
use impasto::strokes::{Stroke, StrokePoint};
use proptest::prelude::*;

fn coord() -> impl Strategy<Value = f32> {
    prop_oneof![
        -20.0f32..84.0,
        Just(10.0f32),
        -1.0e7f32..1.0e7,
        Just(f32::MAX),
        Just(-f32::MAX),
    ]
}

fn point() -> impl Strategy<Value = StrokePoint> {
    (
        coord(),
        coord(),
        prop_oneof![0.0f32..1.0, Just(0.0), -5.0f32..5.0],
        -3.0f32..3.0,
    )
        .prop_map(|(x, y, pressure, tilt)| StrokePoint {
            pos: Vec2::new(x, y),
            pressure,
            tilt,
        })
}

fn stroke() -> impl Strategy<Value = Stroke> {
    (
        prop::collection::vec(point(), 1..10),
        prop_oneof![0.0f32..40.0, Just(0.0), 1.0e3f32..1.0e6, Just(f32::MAX)],
        prop::array::uniform3(-1.0f32..2.0),
        -0.5f32..1.5,
        any::<u64>(),
        any::<bool>(),
    )
        .prop_map(|(mut points, width, color, opacity, seed, repeat)| {
            if repeat && points.len() > 1 {
                points[1] = points[0]; // repeated point
            }
            Stroke {
                id: seed,
                points,
                width,
                color,
                opacity,
                depth: 3.0,
                brush: 0,
                seed,
            }
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn canvas_stays_finite(strokes in prop::collection::vec(stroke(), 1..4)) {
        let lib = PresetLibrary::builtin();
        for preset in lib.iter() {
            let model = MODELS.iter().find(|m| m.name() == preset.model).unwrap();
            let mut c = Canvas::new(&CanvasConfig::default(), 64, 48);
            for s in &strokes {
                model.prepare(s, &preset.params).paint(&mut c);
            }
            for (name, a) in [("volume", &c.volume), ("wetness", &c.wetness), ("height", &c.height),
                              ("grain", &c.grain), ("coverage", &c.coverage)] {
                prop_assert!(a.iter().all(|v| v.is_finite()), "{} has non-finite {}", preset.name, name);
            }
            prop_assert!(c.pigment.iter().all(|v| v.is_finite() && *v >= 0.0), "{} pigment", preset.name);
            for (d, a) in c.depth.iter().zip(c.coverage.iter()) {
                prop_assert!(!d.is_nan() && (*a == 0.0 || d.is_finite()), "{} depth {d} at coverage {a}", preset.name);
            }
            prop_assert!(c.coverage.iter().all(|a| (0.0..=1.0).contains(a)));
        }
    }
}
