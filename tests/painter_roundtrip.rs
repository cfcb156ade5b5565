//! Export → parse and export → replay round trips on a synthetic stroke stream.
//!
//! Tolerances: positions, pressure, width, opacity and seeds come back bit-exact
//! (asserted as exact; the contract is 0.01 px for positions); colours exactly as 8-bit
//! sRGB; tilt within 1e-4 (it travels as Painter's tilt/bearing pair). The replayed
//! canvas must match a direct paint of the same stream to within 1e-5 per channel in
//! pigment, coverage and paint height (measured: identical); the depth pass is not
//! compared, as replay numbers depth by file order.

use glam::Vec2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use impasto::brush::{BrushPreset, PainterVariant, PresetLibrary};
use impasto::canvas::CanvasConfig;
use impasto::color::{linear_to_srgb8, srgb8_to_linear};
use impasto::painter::export::script_text;
use impasto::painter::{
    parse, to_stream, write_script, BrushMap, ExportOptions, ParseOptions, ReplayOptions,
};
use impasto::stream::StrokeStream;
use impasto::strokes::{Stroke, StrokePoint};

/// A second preset with its own Painter variant, to exercise `variant` changes.
fn soft_preset() -> BrushPreset {
    let mut p = PresetLibrary::builtin().get("stamp").unwrap().clone();
    p.name = "stamp-soft".into();
    p.painter = vec![PainterVariant {
        category: "Airbrushes".into(),
        variant: "Soft Airbrush".into(),
    }];
    p.params.hardness = 0.1;
    p.params.taper = 0.0;
    p.params.opacity = 0.6;
    p
}

fn library() -> PresetLibrary {
    let mut lib = PresetLibrary::builtin();
    lib.insert(soft_preset());
    lib
}

/// A deterministic stream with fractional positions, varying pressure, tilt, widths,
/// colours (quantised to 8-bit sRGB, as the renderer does), opacities and seeds, plus a
/// stroke of repeated points and a one-point stroke.
fn synthetic() -> StrokeStream {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let lib = PresetLibrary::builtin();
    let brushes = vec![lib.get("stamp").unwrap().clone(), soft_preset()];
    let (w, h) = (240u32, 160u32);
    let palette: Vec<[f32; 3]> = (0..4)
        .map(|_| srgb8_to_linear([0; 3].map(|_: u8| rng.random_range(0..=255u8) as f32)))
        .collect();
    let mut strokes = Vec::new();
    for i in 0..14u64 {
        let n = match i {
            5 => 1,
            _ => rng.random_range(2..9),
        };
        let mut p = Vec2::new(rng.random_range(10.0..230.0), rng.random_range(10.0..150.0));
        let mut points = Vec::new();
        for k in 0..n {
            if i != 9 || k == 0 {
                p += Vec2::new(rng.random_range(-25.0..25.0), rng.random_range(-25.0..25.0));
            }
            points.push(StrokePoint {
                pos: p,
                pressure: rng.random_range(0.2..1.0),
                tilt: rng.random_range(-1.0..1.0),
            });
        }
        if i == 3 {
            let last = *points.last().unwrap();
            points.push(last); // a repeated final point
        }
        strokes.push(Stroke {
            id: 1000 + i,
            points,
            width: if i % 3 == 0 {
                12.0
            } else {
                rng.random_range(3.0..24.0)
            },
            color: palette[(i / 3) as usize % palette.len()],
            opacity: if i < 7 {
                1.0
            } else {
                rng.random_range(0.3..1.0)
            },
            depth: 50.0 - i as f32,
            brush: usize::from(i % 4 == 1 || i % 4 == 2),
            // Strokes 0-4 follow the stream seed; the rest carry their own.
            seed: if i < 5 { 99 + i } else { rng.random() },
        });
    }
    StrokeStream {
        frame: 12,
        width: w,
        height: h,
        seed: 99,
        canvas: CanvasConfig {
            ground: srgb8_to_linear([240.0, 235.0, 220.0]),
            ..Default::default()
        },
        brushes,
        strokes,
    }
}

#[test]
fn export_then_parse_gives_the_same_strokes() {
    let stream = synthetic();
    let text = script_text(&stream, &ExportOptions::default()).unwrap();
    let s = parse(&text, &ParseOptions::default()).unwrap();
    assert!(
        s.warnings.is_empty() && s.skipped.is_empty(),
        "{:?} {:?}",
        s.warnings,
        s.skipped
    );
    let c = s.canvas.as_ref().unwrap();
    assert_eq!((c.width, c.height, c.paper), (240, 160, [240, 235, 220]));
    assert_eq!(s.start_random, Some(99));
    assert_eq!(s.strokes.len(), stream.strokes.len());
    for (a, b) in stream.strokes.iter().zip(&s.strokes) {
        assert_eq!(a.points.len(), b.points.len());
        for (p, q) in a.points.iter().zip(&b.points) {
            assert!((p.pos.x - q.x).abs() <= 0.01 && (p.pos.y - q.y).abs() <= 0.01);
            assert_eq!(
                (p.pos.x, p.pos.y, p.pressure),
                (q.x, q.y, q.prs),
                "exact f32 round trip"
            );
        }
        assert_eq!(b.state.color, a.color.map(linear_to_srgb8));
        assert_eq!(b.state.max_size, Some(a.width));
        assert_eq!(b.state.opacity, Some(a.opacity));
        assert_eq!(b.seed, a.seed);
        let v = &b.state.variant.as_ref().unwrap().0;
        let want = &stream.brushes[a.brush].painter[0];
        assert_eq!(
            (v.library.as_str(), &v.category, &v.variant),
            ("Painter Brushes", &want.category, &want.variant)
        );
    }
}

#[test]
fn exported_layout_follows_painter() {
    let stream = synthetic();
    let text = script_text(&stream, &ExportOptions::default()).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let ops: Vec<&str> = lines
        .iter()
        .map(|l| l.split_whitespace().next().unwrap())
        .collect();
    assert_eq!(
        &ops[..11],
        [
            "script_version_number",
            "artist_name",
            "start_time",
            "start_random",
            "variant",
            "max_size_slider",
            "build",
            "stroke_opacity",
            "color",
            "new_3",
            "stroke_start"
        ]
    );
    assert_eq!(lines[0], "script_version_number version 10");
    assert_eq!(lines[3], "start_random 0 99");
    assert_eq!(lines[9], "new_3 \"impasto\" width 240 height 160 resolution   72.00000 width_unit 1 height_unit 1 resolution_unit 1 paper_color red 240 green 235 blue 220 movie 0 frames 1");
    assert_eq!(*ops.last().unwrap(), "end_time");
    // State lines only where the value changes.
    let changes = |f: &dyn Fn(&Stroke) -> String| {
        1 + stream
            .strokes
            .windows(2)
            .filter(|w| f(&w[0]) != f(&w[1]))
            .count()
    };
    let count = |op: &str| ops.iter().filter(|o| **o == op).count();
    assert_eq!(count("variant"), changes(&|s| s.brush.to_string()));
    assert_eq!(count("max_size_slider"), changes(&|s| s.width.to_string()));
    assert_eq!(count("build"), count("max_size_slider"));
    assert_eq!(
        count("color"),
        changes(&|s| format!("{:?}", s.color.map(linear_to_srgb8)))
    );
    assert_eq!(count("stroke_opacity"), changes(&|s| s.opacity.to_string()));
    // Seeds: the header's, then one line per stroke whose seed does not follow on.
    assert_eq!(count("start_random"), 1 + 9);
    assert_eq!(count("stroke_start"), 14);
    assert_eq!(
        count("pnt"),
        stream.strokes.iter().map(|s| s.points.len()).sum::<usize>()
    );
    // Times rise through the file.
    let times: Vec<i64> = lines
        .iter()
        .filter(|l| l.starts_with("pnt "))
        .map(|l| {
            let t: Vec<&str> = l.split_whitespace().collect();
            t[t.iter().position(|w| *w == "time").unwrap() + 1]
                .parse()
                .unwrap()
        })
        .collect();
    assert!(times.windows(2).all(|w| w[1] > w[0]), "{times:?}");
    // Deterministic bytes.
    assert_eq!(
        text,
        script_text(&stream, &ExportOptions::default()).unwrap()
    );
}

#[test]
fn export_then_replay_matches_a_direct_paint() {
    let stream = synthetic();
    let direct = impasto::composite::paint_reference(&stream).unwrap();
    let mut bytes = Vec::new();
    write_script(&stream, &ExportOptions::default(), &mut bytes).unwrap();
    let script = parse(
        std::str::from_utf8(&bytes).unwrap(),
        &ParseOptions::default(),
    )
    .unwrap();
    // No brush map: the presets' own [[painter]] lists bring each variant back.
    let (back, report) = to_stream(
        &script,
        &library(),
        &BrushMap::default(),
        &ReplayOptions::default(),
    )
    .unwrap();
    assert!(
        report.mappings.iter().all(|m| m.2.contains("[[painter]]")),
        "{:?}",
        report.mappings
    );
    assert_eq!(
        (back.width, back.height, back.seed),
        (stream.width, stream.height, stream.seed)
    );
    assert_eq!(back.canvas, stream.canvas);
    for (a, b) in stream.strokes.iter().zip(&back.strokes) {
        assert_eq!(stream.brushes[a.brush], back.brushes[b.brush]);
        assert_eq!(
            (a.width, a.color, a.opacity, a.seed),
            (b.width, b.color, b.opacity, b.seed)
        );
        for (p, q) in a.points.iter().zip(&b.points) {
            assert_eq!((p.pos, p.pressure), (q.pos, q.pressure));
            assert!(
                (p.tilt - q.tilt).abs() < 1e-4,
                "tilt {} came back as {}",
                p.tilt,
                q.tilt
            );
        }
    }
    let replayed = impasto::composite::paint_reference(&back).unwrap();
    let max_diff = |a: &ndarray::ArrayViewD<f32>, b: &ndarray::ArrayViewD<f32>| {
        a.iter()
            .zip(b.iter())
            .map(|(x, y)| (x - y).abs())
            .fold(0.0f32, f32::max)
    };
    let d_pig = max_diff(
        &direct.pigment.view().into_dyn(),
        &replayed.pigment.view().into_dyn(),
    );
    let d_cov = max_diff(
        &direct.coverage.view().into_dyn(),
        &replayed.coverage.view().into_dyn(),
    );
    let d_h = max_diff(
        &direct.height.view().into_dyn(),
        &replayed.height.view().into_dyn(),
    );
    eprintln!("round trip: max abs difference pigment {d_pig}, coverage {d_cov}, height {d_h}");
    assert!(
        d_pig <= 1e-5 && d_cov <= 1e-5 && d_h <= 1e-5,
        "pigment {d_pig}, coverage {d_cov}, height {d_h}"
    );
    // The comparison can fail: the stream really paints, with both presets.
    let painted = direct.coverage.iter().filter(|c| **c > 0.3).count();
    assert!(painted > 2000, "only {painted} pixels painted");
}

#[test]
fn without_carried_seeds_replay_derives_them_from_the_header() {
    let stream = synthetic();
    let opts = ExportOptions {
        carry_seeds: false,
        ..ExportOptions::default()
    };
    let text = script_text(&stream, &opts).unwrap();
    assert_eq!(
        text.lines()
            .filter(|l| l.starts_with("start_random"))
            .count(),
        1
    );
    let s = parse(&text, &ParseOptions::default()).unwrap();
    assert!(s
        .strokes
        .iter()
        .enumerate()
        .all(|(i, st)| st.seed == 99 + i as u64));
}

#[test]
fn export_refuses_what_painter_cannot_hold() {
    let mut stream = synthetic();
    stream.brushes[1].painter.clear();
    let mut out = Vec::new();
    let err = write_script(&stream, &ExportOptions::default(), &mut out)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("`stamp-soft` names no Painter variant"),
        "{err}"
    );
    assert!(out.is_empty(), "nothing is written for an invalid stream");
    let mut stream = synthetic();
    stream.strokes[2].width = f32::NAN;
    assert!(script_text(&stream, &ExportOptions::default())
        .unwrap_err()
        .to_string()
        .contains("width NaN"));
    let mut stream = synthetic();
    stream.brushes[0].painter[0].variant = "Bad \"quote\"".into();
    assert!(script_text(&stream, &ExportOptions::default())
        .unwrap_err()
        .to_string()
        .contains("double quote"));
}

#[test]
fn cli_export_painter_input_errors() {
    let bin = env!("CARGO_BIN_EXE_impasto");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s.####.txt");
    let run = |args: &[&str]| {
        let o = std::process::Command::new(bin).args(args).output().unwrap();
        (
            o.status.code(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let (code, err) = run(&[
        "export-painter",
        "nope.toml",
        "--frames",
        "3-1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("`3-1`") && err.contains("before its start"),
        "{err}"
    );
    let (code, err) = run(&[
        "export-painter",
        "nope.toml",
        "--frames",
        "1-2",
        "--out",
        "plain.txt",
    ]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("no frame field"), "{err}");
    let (code, err) = run(&[
        "export-painter",
        "nope.toml",
        "--frames",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("nope.toml"), "{err}");
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "nothing written"
    );
}
