//! Scale-free authoring (issue 17): stroke sizes in pixels, densities as a stroke count
//! or a coverage target, resolved once on the init frame, the same whatever the model's
//! units.
//!
//! A square facing the camera is authored once and built at scale 1 and at scale 500
//! (mesh and camera together, so the picture is the same): pixel widths come out as
//! stated within 10 %, `strokes = N` scatters about N particles, and `coverage = c` puts
//! about `c` strokes over each covered pixel, at both scales.

mod common;

use std::path::{Path, PathBuf};

use impasto::render::{RenderOptions, Renderer};
use impasto::scene::Scene;

/// A scene of one square of side `2 · scale` at the origin, the camera at
/// `(0, 0, 5 · scale)`, with `object` (extra keys of the object table).
fn square_scene(dir: &Path, name: &str, scale: f32, canvas: &str, object: &str) -> PathBuf {
    let mesh = common::write(
        dir,
        &format!("{name}.obj"),
        &common::square_obj(0.0, 0.0, 0.0, 2.0 * scale, 8),
    );
    let text = format!(
        "seed = 7\noutput = \"{name}.####.png\"\n[canvas]\nwidth = 160\nheight = 120\n{canvas}\n[frames]\nstart = 1\nend = 2\n[camera]\nposition = [0, 0, {}]\nlook_at = [0, 0, 0]\nfov = 40\n[[objects]]\nname = \"sq\"\nmesh = \"{}\"\nbrush = \"stamp\"\n{object}\n",
        5.0 * scale,
        mesh.display()
    );
    common::write(dir, &format!("{name}.toml"), &text)
}

fn renderer(path: &Path) -> Renderer {
    Renderer::new(Scene::load(path).unwrap()).unwrap()
}

fn median(mut v: Vec<f32>) -> f32 {
    v.sort_by(f32::total_cmp);
    v[v.len() / 2]
}

/// The square's side in pixels: 2 units at distance 5 with a 40° field over 120 rows.
fn square_pixels() -> f32 {
    2.0 * 60.0 / (20f32.to_radians().tan() * 5.0)
}

#[test]
fn pixel_widths_are_the_stated_pixels_at_any_model_scale() {
    let dir = tempfile::tempdir().unwrap();
    let object = "size_units = \"pixels\"\nstrokes = 400\nwidth = { mean = 6, std = 1, min = 2 }\nlength = { mean = 14, std = 2 }";
    for scale in [1.0, 500.0] {
        for (canvas, want) in [("", 6.0), ("reference_resolution = [320, 240]", 3.0)] {
            let path = square_scene(dir.path(), "px", scale, canvas, object);
            let r = renderer(&path);
            let (stream, _) = r.stroke_stream(1, &RenderOptions::default()).unwrap();
            assert!(
                stream.strokes.len() > 100,
                "{} strokes",
                stream.strokes.len()
            );
            let w = median(stream.strokes.iter().map(|s| s.width).collect());
            let l = median(stream.strokes.iter().map(|s| s.length()).collect());
            eprintln!("scale {scale}, `{canvas}`: median width {w:.3} px, length {l:.3} px");
            assert!(
                (w / want - 1.0).abs() <= 0.1,
                "scale {scale}: width {w} px, want {want}"
            );
            let want_l = 14.0 * want / 6.0;
            assert!(
                (l / want_l - 1.0).abs() <= 0.1,
                "scale {scale}: length {l} px, want {want_l}"
            );
        }
    }
}

#[test]
fn a_stroke_count_is_kept_at_any_model_scale() {
    let dir = tempfile::tempdir().unwrap();
    let object = "strokes = 1500\nwidth = { mean = 0.02 }\nlength = { mean = 0.05 }";
    let mut counts = Vec::new();
    for scale in [1.0, 500.0] {
        let text = object
            .replace("0.02", &(0.02 * scale).to_string())
            .replace("0.05", &(0.05 * scale).to_string());
        let r = renderer(&square_scene(dir.path(), "n", scale, "", &text));
        counts.push(r.particles(0).len());
    }
    eprintln!("strokes = 1500: {counts:?} particles at scale 1 and 500");
    for n in &counts {
        assert!(
            (*n as f32 / 1500.0 - 1.0).abs() <= 0.05,
            "{n} particles for 1500"
        );
    }
}

#[test]
fn a_coverage_target_puts_that_many_strokes_over_each_pixel() {
    let dir = tempfile::tempdir().unwrap();
    for scale in [1.0, 500.0] {
        let object =
            "size_units = \"pixels\"\ncoverage = 2.5\nwidth = { mean = 5 }\nlength = { mean = 12 }";
        let r = renderer(&square_scene(dir.path(), "c", scale, "", object));
        let (stream, _) = r.stroke_stream(1, &RenderOptions::default()).unwrap();
        let stroke_pixels: f32 = stream
            .strokes
            .iter()
            .map(|s| s.width * (s.length() + s.width))
            .sum();
        let covered = square_pixels() * square_pixels();
        let c = stroke_pixels / covered;
        eprintln!(
            "coverage 2.5 at scale {scale}: {} strokes of {} particles, median width {} px, {c:.3} strokes a pixel",
            stream.strokes.len(),
            r.particles(0).len(),
            median(stream.strokes.iter().map(|s| s.width).collect()),
        );
        assert!((c / 2.5 - 1.0).abs() <= 0.15, "scale {scale}: coverage {c}");
    }
}

#[test]
fn density_targets_are_checked() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            "width = { mean = 0.02 }\nlength = { mean = 0.05 }",
            "give the stroke density as one of `density`, `strokes` or `coverage`",
        ),
        (
            "density = 10\nstrokes = 100\nwidth = { mean = 0.02 }\nlength = { mean = 0.05 }",
            "`density` and `strokes` are alternatives",
        ),
        (
            "coverage = -1\nwidth = { mean = 0.02 }\nlength = { mean = 0.05 }",
            "objects[0] (sq).coverage: -1 must be a finite number > 0",
        ),
        (
            "size_units = \"inches\"\ndensity = 10\nwidth = { mean = 0.02 }\nlength = { mean = 0.05 }",
            "size_units",
        ),
    ];
    for (i, (object, phrase)) in cases.iter().enumerate() {
        let path = square_scene(dir.path(), &format!("bad{i}"), 1.0, "", object);
        let (code, _, err) = common::impasto(&["render", path.to_str().unwrap()]);
        assert_eq!(code, 2, "case {i}: {err}");
        assert!(err.contains(phrase), "case {i}: `{phrase}` not in: {err}");
        assert!(!dir.path().join(format!("bad{i}.0001.png")).exists());
    }
}

#[test]
fn a_coverage_target_out_of_view_is_an_error_naming_the_object() {
    let dir = tempfile::tempdir().unwrap();
    let path = square_scene(
        dir.path(),
        "away",
        1.0,
        "",
        "coverage = 2\nwidth = { mean = 0.02 }\nlength = { mean = 0.05 }\ntransform = { keys = [{ frame = 1, translate = [0, 0, 10] }] }",
    );
    let (code, _, err) = common::impasto(&["render", path.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains(
            "object `sq`: coverage needs some of the object in view on its init frame (1)"
        ),
        "{err}"
    );
}
