//! What a farm passes on the command line: frame specs, output patterns, stats, progress
//! lines, and the exit codes (2 for bad input before anything is written, listing every
//! problem; 1 for a frame that fails while rendering, naming it).

mod farm_support;

use std::path::Path;

use farm_support::*;

fn scene(dir: &Path) -> String {
    animated_scene(dir, 64, 48, 30.0).display().to_string()
}

fn names(dir: &Path) -> Vec<String> {
    files(dir).into_keys().collect()
}

fn frame_names(frames: impl IntoIterator<Item = i64>) -> Vec<String> {
    let mut v: Vec<String> = frames
        .into_iter()
        .map(|f| format!("f.{f:04}.png"))
        .collect();
    v.sort();
    v
}

#[test]
fn frame_specs_select_exactly_their_frames() {
    let dir = tempfile::tempdir().unwrap();
    let s = scene(dir.path());
    for (i, (spec, want)) in [
        ("1-24", (1..=24).collect::<Vec<i64>>()),
        ("1-3,5,7-20:2", vec![1, 2, 3, 5, 7, 9, 11, 13, 15, 17, 19]),
        ("12", vec![12]),
        (" 3 , 1-2 ", vec![1, 2, 3]),
    ]
    .into_iter()
    .enumerate()
    {
        let out = dir.path().join(format!("o{i}"));
        render_ok(&[
            "render",
            &s,
            "--out",
            &pattern(&out),
            "--frames",
            spec,
            "-q",
        ]);
        assert_eq!(names(&out), frame_names(want), "--frames {spec}");
    }
}

#[test]
fn both_pattern_forms_pad_the_same_way() {
    let dir = tempfile::tempdir().unwrap();
    let s = scene(dir.path());
    let hashes = dir.path().join("h");
    let braces = dir.path().join("b");
    let two = dir.path().join("two");
    let p = |d: &Path, pat: &str| d.join(pat).display().to_string();
    render_ok(&[
        "render",
        &s,
        "--out",
        &p(&hashes, "f.####.png"),
        "--frames",
        "3,12",
        "-q",
    ]);
    render_ok(&[
        "render",
        &s,
        "--out",
        &p(&braces, "f.{frame:04}.png"),
        "--frames",
        "3,12",
        "-q",
    ]);
    render_ok(&[
        "render",
        &s,
        "--out",
        &p(&two, "shot_##.png"),
        "--frames",
        "3,12",
        "-q",
    ]);
    assert_eq!(names(&hashes), frame_names([3, 12]));
    assert_eq!(files(&hashes), files(&braces));
    assert_eq!(names(&two), vec!["shot_03.png", "shot_12.png"]);
}

#[test]
fn malformed_frame_specs_exit_2_with_a_clear_message_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let s = scene(dir.path());
    let out = dir.path().join("out");
    for (spec, says) in [
        ("", "empty frame spec"),
        ("1-", "`1-`"),
        ("a-3", "`a` is not an integer"),
        ("10-1", "range end 1 is before its start 10"),
        ("1-10:0", "step must be a positive integer, got 0"),
        ("1,,3", "empty item at position 2"),
        ("5:2", "needs a range"),
        ("1-9999999999", "more than"),
    ] {
        let (code, _, err) = impasto(&[
            "render",
            &s,
            "--out",
            &pattern(&out),
            "--frames",
            spec,
            "-q",
        ]);
        assert_eq!(code, 2, "--frames `{spec}`: {err}");
        assert!(
            err.contains("--frames") && err.contains(says),
            "--frames `{spec}`: {err}"
        );
        assert!(!err.contains("panicked"), "{err}");
        assert!(!out.exists(), "--frames `{spec}` wrote output");
    }
}

#[test]
fn every_input_problem_is_listed_before_any_frame_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let s = scene(dir.path());
    // Break the sequence late in the range: frame 9 missing, frame 6 a different
    // topology, frame 7 a parse error.
    std::fs::remove_file(dir.path().join("wave_09.obj")).unwrap();
    write(
        dir.path(),
        "wave_06.obj",
        &square_obj(0.0, 0.0, 0.4, 0.9, 3),
    );
    write(
        dir.path(),
        "wave_07.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 nan\nf 1 2 3\n",
    );
    let out = dir.path().join("out");
    let (code, _, err) = impasto(&[
        "render",
        &s,
        "--out",
        &pattern(&out),
        "--frames",
        "1-10",
        "--tile-size",
        "0",
        "--brush-model",
        "crayon",
    ]);
    assert_eq!(code, 2, "{err}");
    for needle in [
        "5 problems found before rendering",
        "--tile-size: 0",
        "unknown brush model `crayon`",
        "wave_09.obj",
        "frame 6",
        "wave_07.obj",
        "line 3",
    ] {
        assert!(err.contains(needle), "missing `{needle}` in: {err}");
    }
    assert!(
        !out.exists(),
        "output written despite bad input: {:?}",
        names(&out)
    );
}

#[test]
fn every_missing_init_mesh_is_listed() {
    let dir = tempfile::tempdir().unwrap();
    let s = scene(dir.path());
    std::fs::remove_file(dir.path().join("back.obj")).unwrap();
    std::fs::remove_file(dir.path().join("wave_01.obj")).unwrap();
    std::fs::remove_file(dir.path().join("wave_04.obj")).unwrap();
    let out = dir.path().join("out");
    let (code, _, err) = impasto(&["render", &s, "--out", &pattern(&out), "--frames", "1-5"]);
    assert_eq!(code, 2, "{err}");
    for needle in ["object `back`", "back.obj", "wave_01.obj", "wave_04.obj"] {
        assert!(err.contains(needle), "missing `{needle}` in: {err}");
    }
    assert!(!out.exists());
}

#[test]
fn scene_and_option_errors_are_reported_together() {
    let dir = tempfile::tempdir().unwrap();
    let s = write(
        dir.path(),
        "scene.toml",
        &(header(64, 48, (1, 4)).replace("width = 64", "width = 0")
            + &object("a", "a.obj", 10.0, "")),
    );
    let (code, _, err) = impasto(&[
        "render",
        s.to_str().unwrap(),
        "--frames",
        "4-1",
        "--threads",
        "0",
    ]);
    assert_eq!(code, 2, "{err}");
    for needle in [
        "--frames",
        "range end 1 is before its start 4",
        "--threads",
        "canvas.width",
    ] {
        assert!(err.contains(needle), "missing `{needle}` in: {err}");
    }
    assert!(!dir.path().join("out").exists());
}

#[test]
fn bad_output_patterns_exit_2_before_writing() {
    let dir = tempfile::tempdir().unwrap();
    let s = scene(dir.path());
    let out = dir.path().join("out");
    let no_field = out.join("f.png").display().to_string();
    let (code, _, err) = impasto(&["render", &s, "--out", &no_field, "--frames", "1-3"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("no frame field"), "{err}");
    let jpg = out.join("f.####.jpg").display().to_string();
    let (code, _, err) = impasto(&["render", &s, "--out", &jpg, "--frames", "1-3"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains(".png or .exr"), "{err}");
    assert!(!out.exists());
}

#[test]
fn a_frame_that_fails_while_rendering_exits_1_and_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let s = scene(dir.path());
    let out = dir.path().join("out");
    std::fs::create_dir_all(&out).unwrap();
    // Frame 3's folder cannot be created: a regular file is in the way.
    std::fs::write(out.join("0003"), b"not a folder").unwrap();
    let pat = out.join("####").join("f.png").display().to_string();
    let stats = dir.path().join("stats.json");
    let (code, _, err) = impasto(&[
        "render",
        &s,
        "--out",
        &pat,
        "--frames",
        "1-5",
        "--stats",
        stats.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("frame 3 failed") && err.contains("0003"),
        "{err}"
    );
    assert!(out.join("0001/f.png").is_file() && out.join("0002/f.png").is_file());
    assert!(
        !out.join("0004").exists(),
        "rendering went on after the failure"
    );
    // The stats of the frames that were written survive the failure.
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&stats).unwrap()).unwrap();
    let frames: Vec<i64> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["frame"].as_i64().unwrap())
        .collect();
    assert_eq!(frames, vec![1, 2]);
}

#[test]
fn stats_json_has_counts_and_stage_timings_per_frame() {
    let dir = tempfile::tempdir().unwrap();
    let s = scene(dir.path());
    let out = dir.path().join("out");
    let stats = dir.path().join("stats.json");
    render_ok(&[
        "render",
        &s,
        "--out",
        &pattern(&out),
        "--frames",
        "2-4",
        "-q",
        "--stats",
        stats.to_str().unwrap(),
    ]);
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&stats).unwrap()).unwrap();
    let recs = v.as_array().unwrap();
    assert_eq!(recs.len(), 3);
    for (r, f) in recs.iter().zip(2..) {
        let n = |k: &str| {
            r[k].as_u64()
                .unwrap_or_else(|| panic!("{k} missing in {r}"))
        };
        let t = |k: &str| {
            r[k].as_f64()
                .unwrap_or_else(|| panic!("{k} missing in {r}"))
        };
        assert_eq!(r["frame"], f);
        assert!(n("painted") > 0);
        assert_eq!(
            n("generated"),
            n("painted") + n("culled_view") + n("culled_backface") + n("culled_hidden")
        );
        assert_eq!(
            n("culled_visibility"),
            n("culled_backface") + n("culled_hidden")
        );
        assert!(
            n("culled_hidden") > 0,
            "the front square hides part of the back one"
        );
        let stages = [
            "t_meshes",
            "t_visibility",
            "t_strokes",
            "t_paint",
            "t_shade",
            "t_motion",
            "t_write",
        ];
        let sum: f64 = stages.iter().map(|k| t(k)).sum();
        assert!(stages.iter().all(|k| t(k) >= 0.0));
        assert!(t("t_paint") > 0.0 && t("t_write") > 0.0 && t("t_strokes") > 0.0);
        assert!(
            sum <= t("seconds") + 1e-6,
            "stages {sum} > total {}",
            t("seconds")
        );
        let path = out.join(format!("f.{f:04}.png")).display().to_string();
        assert_eq!(r["output"], serde_json::json!([path]));
        if cfg!(target_os = "linux") {
            assert!(n("rss_kb") > 0 && n("peak_rss_kb") >= n("rss_kb"));
        }
    }
}

#[test]
fn plain_progress_lines_for_farm_logs_and_quiet_silence() {
    let dir = tempfile::tempdir().unwrap();
    let s = scene(dir.path());
    let out = dir.path().join("out");
    // stderr is a pipe here, not a terminal: one plain line per frame.
    let err = render_ok(&["render", &s, "--out", &pattern(&out), "--frames", "1-3"]);
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 3, "{err}");
    for (l, f) in lines.iter().zip(1..) {
        let path = out.join(format!("f.{f:04}.png")).display().to_string();
        assert!(l.starts_with(&format!("frame {f}: ")), "{l}");
        assert!(
            l.contains(" strokes ") && l.contains(" s -> ") && l.ends_with(&path),
            "{l}"
        );
    }
    let err = render_ok(&[
        "render",
        &s,
        "--out",
        &pattern(&out),
        "--frames",
        "1-3",
        "--resume",
    ]);
    assert_eq!(
        err.lines()
            .filter(|l| l.contains("exists, skipped"))
            .count(),
        3,
        "{err}"
    );
    let err = render_ok(&[
        "render",
        &s,
        "--out",
        &pattern(&out),
        "--frames",
        "4-5",
        "--quiet",
    ]);
    assert!(err.is_empty(), "--quiet printed: {err}");
}

#[test]
fn an_unwritable_stats_path_exits_2_before_rendering() {
    let dir = tempfile::tempdir().unwrap();
    let s = scene(dir.path());
    let out = dir.path().join("out");
    // A missing folder is created (as for output paths); a folder that cannot be made,
    // because a file is in the way, is bad input.
    std::fs::write(dir.path().join("blocker"), "").unwrap();
    let stats = dir.path().join("blocker/stats.json");
    let (code, _, err) = impasto(&[
        "render",
        &s,
        "--out",
        &pattern(&out),
        "--frames",
        "1-2",
        "--stats",
        stats.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--stats") && err.contains("stats.json"),
        "{err}"
    );
    assert!(!out.exists());
}
