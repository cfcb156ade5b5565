//! Bad input: every case exits non-zero with a message naming the file, line or key, and
//! leaves no output file.

mod common;

use common::*;

/// Renders `scene_toml` (with extra files) and returns (exit code, stderr), asserting
/// that no frame was written.
fn render_fails(files: &[(&str, &str)], scene_toml: &str) -> (i32, String) {
    let dir = tempfile::tempdir().unwrap();
    for (n, t) in files {
        write(dir.path(), n, t);
    }
    let scene = write(dir.path(), "scene.toml", scene_toml);
    let (code, _, err) = impasto(&["render", scene.to_str().unwrap(), "--quiet"]);
    assert_ne!(code, 0, "expected a failure; stderr: {err}");
    assert!(!err.contains("panicked"), "panicked: {err}");
    let out = dir.path().join("out");
    let written: Vec<_> = std::fs::read_dir(&out)
        .map(|d| d.flatten().map(|e| e.path()).collect())
        .unwrap_or_default();
    assert!(
        written.is_empty(),
        "partial output left behind: {written:?}"
    );
    (code, err)
}

fn scene_with(obj_extra: &str) -> String {
    header(64, 48, (1, 1)) + &object("sq", "sq.obj", 10.0, obj_extra)
}

const TRI: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

#[test]
fn missing_mesh() {
    let (code, err) = render_fails(&[], &scene_with(""));
    assert_eq!(code, 2);
    assert!(
        err.contains("sq.obj") && err.contains("cannot read mesh"),
        "{err}"
    );
}

#[test]
fn nan_in_obj_names_the_line() {
    let (code, err) = render_fails(
        &[("sq.obj", "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n")],
        &scene_with(""),
    );
    assert_eq!(code, 2);
    assert!(
        err.contains("sq.obj") && err.contains("line 3") && err.contains("NaN"),
        "{err}"
    );
}

#[test]
fn out_of_range_index_names_the_line() {
    let (code, err) = render_fails(
        &[("sq.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n")],
        &scene_with(""),
    );
    assert_eq!(code, 2);
    assert!(
        err.contains("sq.obj") && err.contains("line 5") && err.contains("vertex 9"),
        "{err}"
    );
}

fn sequence_scene() -> String {
    header(64, 48, (1, 3)).replace("[[objects]]", "")
        + "[[objects]]\nname = \"walker\"\nsequence = \"seq_{frame:02}.obj\"\nbrush = \"stamp\"\ndensity = 10\nwidth = { mean = 0.05 }\nlength = { mean = 0.1 }\n"
}

#[test]
fn missing_sequence_frame() {
    let (code, err) = render_fails(
        &[("seq_01.obj", TRI), ("seq_02.obj", TRI)],
        &sequence_scene(),
    );
    assert_eq!(code, 2);
    assert!(
        err.contains("seq_03.obj") && err.contains("frame 3") && err.contains("walker"),
        "{err}"
    );
}

#[test]
fn changed_topology_names_object_frame_and_counts() {
    let quad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
    let (code, err) = render_fails(
        &[
            ("seq_01.obj", quad),
            ("seq_02.obj", quad),
            ("seq_03.obj", TRI),
        ],
        &sequence_scene(),
    );
    assert_eq!(code, 2);
    assert!(err.contains("`walker`") && err.contains("frame 3"), "{err}");
    assert!(
        err.contains("3 vertices and 1 faces") && err.contains("4 vertices and 2 faces"),
        "{err}"
    );
}

#[test]
fn negative_or_nan_standard_deviation() {
    let s = scene_with("").replace("std = 0.01, min = 0.02", "std = -0.5, min = 0.02");
    let (code, err) = render_fails(&[("sq.obj", TRI)], &s);
    assert_eq!(code, 2);
    assert!(
        err.contains("scene.toml") && err.contains("width.std") && err.contains("-0.5"),
        "{err}"
    );
    let s = scene_with("").replace("std = 0.03,", "std = nan,");
    let (_, err) = render_fails(&[("sq.obj", TRI)], &s);
    assert!(err.contains("length.std") && err.contains("NaN"), "{err}");
}

#[test]
fn min_greater_than_max() {
    let s = scene_with("").replace("min = 0.05, max = 0.4", "min = 3, max = 1");
    let (code, err) = render_fails(&[("sq.obj", TRI)], &s);
    assert_eq!(code, 2);
    assert!(
        err.contains("length") && err.contains("min 3 > max 1"),
        "{err}"
    );
}

#[test]
fn zero_and_huge_canvas() {
    let (code, err) = render_fails(
        &[("sq.obj", TRI)],
        &scene_with("").replace("width = 64", "width = 0"),
    );
    assert_eq!(code, 2);
    assert!(err.contains("canvas.width: 0 px"), "{err}");
    let s = scene_with("").replace("width = 64", "width = 100000");
    let (_, err) = render_fails(&[("sq.obj", TRI)], &s);
    assert!(
        err.contains("canvas.width: 100000 px is outside 1..=16384"),
        "{err}"
    );
    let s = scene_with("")
        .replace("width = 64", "width = 16000")
        .replace("height = 48", "height = 16000");
    let (_, err) = render_fails(&[("sq.obj", TRI)], &s);
    assert!(err.contains("exceeds the limit"), "{err}");
}

#[test]
fn unknown_brush_preset() {
    let s = scene_with("").replace("brush = \"stamp\"", "brush = \"no-such-brush\"");
    let (code, err) = render_fails(&[("sq.obj", TRI)], &s);
    assert_eq!(code, 2);
    assert!(
        err.contains("unknown brush preset `no-such-brush`") && err.contains("stamp"),
        "{err}"
    );
}

#[test]
fn unknown_key_is_named_with_its_line() {
    let s = scene_with("densty = 3");
    let (code, err) = render_fails(&[("sq.obj", TRI)], &s);
    assert_eq!(code, 2);
    assert!(
        err.contains("unknown field `densty`") && err.contains("line"),
        "{err}"
    );
}

#[test]
fn all_problems_are_reported_at_once() {
    let s = scene_with("")
        .replace("width = 64", "width = 0")
        .replace("brush = \"stamp\"", "brush = \"nope\"");
    let (_, err) = render_fails(&[("sq.obj", TRI)], &s);
    assert!(
        err.contains("canvas.width") && err.contains("`nope`"),
        "{err}"
    );
}

#[test]
fn degenerate_faces_are_skipped() {
    let dir = tempfile::tempdir().unwrap();
    write(
        dir.path(),
        "sq.obj",
        "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n",
    );
    let scene = write(dir.path(), "scene.toml", &scene_with(""));
    let (code, _, err) = impasto(&["render", scene.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, 0, "{err}");
    assert!(dir.path().join("out/f.0001.png").exists());
}
