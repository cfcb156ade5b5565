//! Replaying recordings with impasto's simulator: where paint lands, mid-file colour
//! changes, the variant mapping, and the `replay` command line.

mod painter_common;

use glam::Vec2;
use impasto::brush::PresetLibrary;
use impasto::color::srgb8_to_linear;
use impasto::painter::{parse, to_stream, BrushMap, ParseOptions, ReplayOptions, Script};
use painter_common::{data, read, stamp_map, EXAMPLE1, EXAMPLE2};

fn parsed(src: &str) -> Script {
    parse(src, &ParseOptions::default()).unwrap()
}

/// Replays `script` with the stamp map, writes a PNG and reads it back.
fn replay_png(script: &Script, dir: &std::path::Path) -> image::RgbImage {
    let (stream, _) = to_stream(
        script,
        &PresetLibrary::builtin(),
        &stamp_map(),
        &ReplayOptions::default(),
    )
    .unwrap();
    let canvas = impasto::composite::paint_reference(&stream).unwrap();
    let path = dir.join("replay.png");
    impasto::output::write_frame(
        &canvas,
        &impasto::shade::ShadeConfig::default(),
        &path,
        &impasto::output::OutputOptions::default(),
    )
    .unwrap();
    image::open(&path).unwrap().to_rgb8()
}

fn seg_dist(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    let ab = b - a;
    let t = if ab.length_squared() > 0.0 {
        ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.distance(a + ab * t)
}

/// Checks that paint lies along the recorded paths: most points have paint within a few
/// pixels, and every pixel farther than `reach` from every path is bare paper.
fn check_coverage(script: &Script, img: &image::RgbImage, default_size: f32) {
    let paper = script.canvas.as_ref().unwrap().paper;
    let bare = |x: u32, y: u32| img.get_pixel(x, y).0 == paper;
    let (mut near, mut total) = (0, 0);
    for s in &script.strokes {
        for p in &s.points {
            total += 1;
            let (x, y) = (p.x.round() as i32, p.y.round() as i32);
            let found = (-3..=3).any(|dy| {
                (-3..=3).any(|dx| {
                    let (px, py) = (x + dx, y + dy);
                    px >= 0
                        && py >= 0
                        && (px as u32) < img.width()
                        && (py as u32) < img.height()
                        && !bare(px as u32, py as u32)
                })
            });
            near += usize::from(found);
        }
    }
    // Stroke ends taper to nothing, so a few end points may be bare.
    assert!(
        near as f32 >= 0.9 * total as f32,
        "only {near} of {total} points have paint near them"
    );
    // Far from every path: bare. Scan a coarse grid of pixels.
    let mut far_checked = 0;
    for y in (0..img.height()).step_by(4) {
        for x in (0..img.width()).step_by(4) {
            let q = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            let far = script.strokes.iter().all(|s| {
                let reach = s.state.max_size.unwrap_or(default_size) * 0.5 + 3.0;
                let pts: Vec<Vec2> = s.points.iter().map(|p| Vec2::new(p.x, p.y)).collect();
                let d = if pts.len() == 1 {
                    q.distance(pts[0])
                } else {
                    pts.windows(2)
                        .map(|w| seg_dist(q, w[0], w[1]))
                        .fold(f32::INFINITY, f32::min)
                };
                d > reach
            });
            if far {
                far_checked += 1;
                assert!(
                    bare(x, y),
                    "paint at ({x}, {y}), far from every recorded path"
                );
            }
        }
    }
    assert!(
        far_checked > 10_000,
        "the emptiness check saw only {far_checked} pixels"
    );
}

#[test]
fn example1_paint_lies_along_the_points() {
    let Some(src) = read(EXAMPLE1) else { return };
    let s = parsed(&src);
    let dir = tempfile::tempdir().unwrap();
    let img = replay_png(&s, dir.path());
    assert_eq!(img.dimensions(), (1920, 1080));
    check_coverage(&s, &img, 20.0);
    // The paint is the recording's blue (1, 109, 255), nearly opaque at a path's middle.
    let p = s.strokes[0].points[10];
    let px = img.get_pixel(p.x as u32, p.y as u32).0;
    assert!(
        px[2] > 240 && px[0] < 60 && (90..150).contains(&px[1]),
        "{px:?}"
    );
}

#[test]
fn example2_paint_lies_along_the_points_and_colour_changes_take_effect() {
    let Some(src) = read(EXAMPLE2) else { return };
    let s = parsed(&src);
    let dir = tempfile::tempdir().unwrap();
    let img = replay_png(&s, dir.path());
    check_coverage(&s, &img, 20.0);
    let (stream, _) = to_stream(
        &s,
        &PresetLibrary::builtin(),
        &stamp_map(),
        &ReplayOptions::default(),
    )
    .unwrap();
    assert_eq!(stream.strokes.len(), 20);
    for (i, st) in stream.strokes.iter().enumerate() {
        let want = if i < 8 {
            [129.0, 123.0, 115.0]
        } else {
            [255.0, 1.0, 1.0]
        };
        assert_eq!(st.color, srgb8_to_linear(want), "stroke {i}");
    }
    // In the image: a point of each stroke that no later stroke paints over shows that
    // stroke's colour (grey-brown before the change, red after).
    let (mut grey, mut red) = (0, 0);
    for (i, st) in s.strokes.iter().enumerate() {
        let later: Vec<Vec2> = s.strokes[i + 1..]
            .iter()
            .flat_map(|t| t.points.iter().map(|p| Vec2::new(p.x, p.y)))
            .collect();
        let pts = &st.points;
        let Some(p) = pts[pts.len() / 4..pts.len() * 3 / 4 + 1]
            .iter()
            .find(|p| later.iter().all(|q| q.distance(Vec2::new(p.x, p.y)) > 45.0))
        else {
            continue;
        };
        let c = img.get_pixel(p.x as u32, p.y as u32).0.map(i32::from);
        if i < 8 {
            assert!(
                (c[0] - c[1]).abs() < 25 && c[0] < 200,
                "stroke {i} at ({}, {}): {c:?}",
                p.x,
                p.y
            );
            grey += 1;
        } else {
            // Red paint laid by a bristle brush mixes (subtractively) with the wet paint and
            // the cream ground under it: red to orange-red, clearly not the grey strokes.
            assert!(
                c[0] > 150 && c[0] > c[1] + 50 && c[0] > c[2] + 100,
                "stroke {i} at ({}, {}): {c:?}",
                p.x,
                p.y
            );
            red += 1;
        }
    }
    assert!(
        grey >= 2 && red >= 2,
        "checked {grey} grey and {red} red strokes"
    );
}

#[test]
fn example1_state_reaches_the_stream() {
    let Some(src) = read(EXAMPLE1) else { return };
    let (stream, report) = to_stream(
        &parsed(&src),
        &PresetLibrary::builtin(),
        &stamp_map(),
        &ReplayOptions::default(),
    )
    .unwrap();
    assert_eq!((stream.width, stream.height), (1920, 1080));
    assert_eq!(stream.canvas.ground, [1.0, 1.0, 1.0]);
    assert_eq!(stream.seed, (1366653360u64 << 32) | 1884255589);
    assert_eq!(stream.brushes.len(), 1);
    // min_radius_fraction_slider 0.20599 → pressure_spread 1 - 0.20599.
    assert!((stream.brushes[0].params.pressure_spread - 0.79401).abs() < 1e-6);
    for (i, st) in stream.strokes.iter().enumerate() {
        assert_eq!(
            (st.id, st.width, st.opacity, st.brush),
            (i as u64, 14.0, 1.0, 0)
        );
        assert_eq!(st.seed, stream.seed + i as u64);
        assert_eq!(st.depth, (5 - i) as f32);
        // tlt 0: upright everywhere.
        assert!(st.points.iter().all(|p| p.tilt == 0.0 && p.pressure == 1.0));
    }
    assert_eq!(report.points, 179);
    assert_eq!(report.mappings[0].0, "F-X / Big Wet Luscious");
    assert_eq!(report.mappings[0].1, "stamp");
}

#[test]
fn missing_preset_is_a_clear_error_and_missing_fallback_works() {
    let src = "variant \"Painter Brushes\" \"F-X\" \"Big Wet Luscious\"\nnew_3 \"a\" width 20 height 20\nstroke_start\npnt x 1 y 1\nstroke_end\n";
    let lib = PresetLibrary::builtin();
    let mut lib_without_impasto = PresetLibrary::default();
    lib_without_impasto.insert(lib.get("stamp").unwrap().clone());
    let err = to_stream(
        &parsed(src),
        &lib_without_impasto,
        &BrushMap::default(),
        &ReplayOptions::default(),
    )
    .unwrap_err()
    .to_string();
    for want in [
        "\"F-X\" \"Big Wet Luscious\"",
        "line 1",
        "`impasto`",
        "category \"F-X\"",
        "available: stamp",
        "--brush-map",
    ] {
        assert!(err.contains(want), "{err:?} lacks {want:?}");
    }
    let map = BrushMap::from_toml("missing = \"stamp\"", "m.toml").unwrap();
    let (stream, report) = to_stream(
        &parsed(src),
        &lib_without_impasto,
        &map,
        &ReplayOptions::default(),
    )
    .unwrap();
    assert_eq!(stream.brushes[0].name, "stamp");
    assert!(report.mappings[0].2.contains("missing"));
}

#[test]
fn brush_map_rejects_unknown_keys() {
    let err = BrushMap::from_toml("[categorys]\n\"Oils\" = \"stamp\"\n", "my-map.toml")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("my-map.toml") && err.contains("categorys"),
        "{err}"
    );
    let err = BrushMap::from_toml("default = 3\n", "m.toml")
        .unwrap_err()
        .to_string();
    assert!(err.contains("default"), "{err}");
}

#[test]
fn no_canvas_is_an_error() {
    let err = to_stream(
        &parsed("stroke_start\npnt x 1 y 1\nstroke_end\n"),
        &PresetLibrary::builtin(),
        &stamp_map(),
        &ReplayOptions::default(),
    )
    .unwrap_err();
    assert!(err.to_string().contains("no `new_3`"), "{err}");
}

#[test]
fn repeated_points_zero_dt_and_empty_strokes_replay() {
    let src = "new_3 \"a\" width 40 height 40 paper_color red 0 green 0 blue 0\ncolor red 255 green 255 blue 255\nmax_size_slider 8\n\
               stroke_start\nstroke_end\n\
               stroke_start\npnt x 10 y 10 time 5\npnt x 10 y 10 time 5\npnt x 30 y 10 time 5\npnt x 30 y 10 time 5\nstroke_end\n\
               stroke_start\npnt x 20 y 30 time 6\npnt x 20 y 30 time 6\nstroke_end\n";
    let (stream, report) = to_stream(
        &parsed(src),
        &PresetLibrary::builtin(),
        &stamp_map(),
        &ReplayOptions::default(),
    )
    .unwrap();
    assert_eq!(report.empty_strokes, [4]);
    assert_eq!(stream.strokes.len(), 2);
    let canvas = impasto::composite::paint_reference(&stream).unwrap();
    assert!(canvas.pigment.iter().all(|v| v.is_finite()));
    assert!(
        canvas.coverage[[10, 20]] > 0.5,
        "the moving stroke paints its middle"
    );
    assert_eq!(canvas.coverage[[0, 0]], 0.0);
    assert_eq!(canvas.coverage[[39, 39]], 0.0);
}

fn impasto_bin() -> std::process::Command {
    std::process::Command::new(env!("CARGO_BIN_EXE_impasto"))
}

#[test]
fn cli_replay_writes_png_and_reports_skipped_commands() {
    let Some(path) = data(EXAMPLE1) else { return };
    let dir = tempfile::tempdir().unwrap();
    let map = dir.path().join("map.toml");
    std::fs::write(&map, "[categories]\n\"F-X\" = \"stamp\"\n").unwrap();
    let out = dir.path().join("ex1.png");
    let o = impasto_bin()
        .arg("replay")
        .arg(&path)
        .arg("-o")
        .arg(&out)
        .arg("--brush-map")
        .arg(&map)
        .arg("--verbose")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("5 strokes, 179 points"), "{err}");
    assert!(err.contains("skipped 20 commands"), "{err}");
    assert!(err.contains("penetration_slider ×1 at line 9"), "{err}");
    assert_eq!(
        image::open(&out).unwrap().to_rgb8().dimensions(),
        (1920, 1080)
    );
}

#[test]
fn cli_replay_errors() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.txt");
    std::fs::write(&bad, "new_3 \"a\" width 10 height 10\r\nstroke_start\r\npnt x 1.0 y abc time 3\r\nstroke_end\r\n").unwrap();
    let out = dir.path().join("o.png");
    let o = impasto_bin()
        .arg("replay")
        .arg(&bad)
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("bad.txt: line 3, column 13: expected a number after `y`, found `abc`"),
        "{err}"
    );
    assert!(!out.exists());
    // --lenient paints what it can and says what it skipped.
    let o = impasto_bin()
        .arg("replay")
        .arg(&bad)
        .arg("-o")
        .arg(&out)
        .arg("--lenient")
        .arg("-v")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("line 3, column 13: skipped"), "{err}");
    assert!(
        err.contains("line 2: stroke with no points dropped"),
        "{err}"
    );
    // EXR output works like PNG.
    let exr = dir.path().join("o.exr");
    let o = impasto_bin()
        .arg("replay")
        .arg(&bad)
        .arg("-o")
        .arg(&exr)
        .arg("--lenient")
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(exr.exists());
    // A missing file.
    let o = impasto_bin()
        .arg("replay")
        .arg(dir.path().join("nope.txt"))
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("nope.txt: cannot open recording"));
}
