//! The Painter script reader against the real recordings, the thesis's single-line form,
//! line endings, skipped commands and malformed input.

mod painter_common;

use impasto::painter::{parse, PainterError, ParseOptions, Script};
use painter_common::{read, EXAMPLE1, EXAMPLE2};

fn strict(src: &str) -> Result<Script, PainterError> {
    parse(src, &ParseOptions::default())
}

fn lenient(src: &str) -> Script {
    parse(src, &ParseOptions { lenient: true }).expect("a lenient parse never fails")
}

/// The error's (line, column, message).
fn error_at(src: &str) -> (u32, u32, String) {
    match strict(src) {
        Err(PainterError::Syntax { line, col, message }) => (line, col, message),
        other => panic!("expected a syntax error for {src:?}, got {other:?}"),
    }
}

#[test]
fn example1_parses_with_counts_and_state() {
    let Some(src) = read(EXAMPLE1) else { return };
    let s = strict(&src).unwrap();
    assert!(s.warnings.is_empty());
    assert_eq!(s.strokes.len(), 5);
    assert_eq!(s.point_count(), 179);
    assert_eq!(s.version, Some(10));
    assert_eq!(s.artist.as_deref(), Some(""));
    assert_eq!(
        s.start_time.as_deref(),
        Some("date Wed, May 24, 2017 time 3:23 PM")
    );
    let c = s.canvas.as_ref().unwrap();
    assert_eq!(
        (c.width, c.height, c.paper, c.line),
        (1920, 1080, [255, 255, 255], 31)
    );
    let base = (1366653360u64 << 32) | 1884255589;
    assert_eq!(s.start_random, Some(base));
    for (i, st) in s.strokes.iter().enumerate() {
        assert_eq!(st.seed, base + i as u64);
        let (v, line) = st.state.variant.as_ref().unwrap();
        assert_eq!(
            (
                v.library.as_str(),
                v.category.as_str(),
                v.variant.as_str(),
                *line
            ),
            ("Painter Brushes", "F-X", "Big Wet Luscious", 5)
        );
        assert_eq!(st.state.max_size, Some(14.0));
        assert_eq!(st.state.min_radius_fraction, Some(0.20599));
        assert_eq!(st.state.color, [1, 109, 255]);
    }
    let p0 = s.strokes[0].points[0];
    assert_eq!(
        (p0.x, p0.y, p0.time, p0.prs, p0.tlt, p0.brg),
        (824.0, 488.0, 2225176, 1.0, 0.0, 0.0)
    );
    // Header commands impasto does not simulate are listed, with their lines.
    let pen = s
        .skipped
        .iter()
        .find(|k| k.name == "penetration_slider")
        .unwrap();
    assert_eq!((pen.line, pen.col, pen.documented), (9, 1, true));
    assert_eq!(s.skipped.len(), 20);
}

#[test]
fn example2_parses_and_colour_changes_mid_file() {
    let Some(src) = read(EXAMPLE2) else { return };
    let s = strict(&src).unwrap();
    assert!(s.warnings.is_empty());
    assert_eq!(s.strokes.len(), 20);
    assert_eq!(s.point_count(), 324);
    // Two `color` lines come back to back between strokes 8 and 9; the last one counts.
    for (i, st) in s.strokes.iter().enumerate() {
        let want = if i < 8 { [129, 123, 115] } else { [255, 1, 1] };
        assert_eq!(st.state.color, want, "stroke {i}");
        assert_eq!(st.state.max_size, None);
        assert_eq!(
            st.state.variant.as_ref().unwrap().0.category,
            "Artists' Oils"
        );
    }
    let p = s.strokes[3].points[0];
    assert_eq!((p.tlt, p.brg), (0.5, 0.25));
    // Lenient reads the same.
    assert_eq!(lenient(&src), s);
}

#[test]
fn thesis_single_line_form() {
    let src = "max_size_slider 1.29752 color red 160 green 82 blue 45 new_3 \"t\" width 100 \
               height 80 stroke_start pnt x 10 y 20 time 1 prs .71 pnt x 30.5 y 40 time 1 \
               stroke_end";
    let s = strict(src).unwrap();
    assert_eq!(s.strokes.len(), 1);
    let st = &s.strokes[0];
    assert_eq!(st.state.max_size, Some(1.29752));
    assert_eq!(st.state.color, [160, 82, 45]);
    assert_eq!(st.points.len(), 2);
    assert_eq!(
        (st.points[0].x, st.points[0].y, st.points[0].prs),
        (10.0, 20.0, 0.71)
    );
    assert_eq!(
        (st.points[1].x, st.points[1].prs, st.points[1].time),
        (30.5, 1.0, 1)
    );
    assert_eq!(s.canvas.unwrap().width, 100);
}

/// The strokes with their line numbers cleared, to compare layouts.
fn without_lines(s: &Script) -> Vec<impasto::painter::ScriptStroke> {
    s.strokes
        .iter()
        .cloned()
        .map(|mut st| {
            st.line = 0;
            if let Some((_, l)) = &mut st.state.variant {
                *l = 0;
            }
            st
        })
        .collect()
}

#[test]
fn real_recording_flattened_to_one_line_reads_the_same() {
    let Some(src) = read(EXAMPLE1) else { return };
    // Every run of whitespace becomes one space (no quoted string here holds two spaces).
    let flat = src.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(!flat.contains('\n'));
    let one = strict(&flat).unwrap();
    let lines = strict(&src).unwrap();
    assert_eq!(without_lines(&one), without_lines(&lines));
    assert_eq!(one.canvas.as_ref().unwrap().width, 1920);
    assert_eq!(one.start_time, lines.start_time);
}

#[test]
fn cr_lf_and_crlf_read_the_same() {
    let Some(src) = read(EXAMPLE2) else { return };
    let lf = strict(&src).unwrap();
    assert_eq!(strict(&src.replace('\n', "\r")).unwrap(), lf);
    assert_eq!(strict(&src.replace('\n', "\r\n")).unwrap(), lf);
}

#[test]
fn unknown_commands_and_fields_are_skipped_and_listed() {
    let src = "frobnicate 1 2 \"x\"\nnew_3 \"a\" width 10 height 10\nstroke_start\n\
               pnt x 1 y 2 time 3 zzz 0.5\nwibble\nstroke_end\n";
    let s = strict(src).unwrap();
    assert_eq!(s.point_count(), 1);
    let got: Vec<_> = s
        .skipped
        .iter()
        .map(|k| (k.name.as_str(), k.line, k.col, k.documented))
        .collect();
    assert_eq!(
        got,
        [
            ("frobnicate", 1, 1, false),
            ("pnt.zzz", 4, 20, false),
            ("wibble", 5, 1, false)
        ]
    );
    assert_eq!(
        s.skipped_summary()[0],
        ("frobnicate".to_string(), 1, vec![1])
    );
}

const HEAD: &str = "new_3 \"a\" width 10 height 10\nstroke_start\n";

#[test]
fn malformed_inputs_error_at_line_and_column() {
    let cases: &[(String, u32, u32, &str)] = &[
        (
            format!("{HEAD}pnt x 1.0 y abc time 3\nstroke_end\n"),
            3,
            13,
            "expected a number after `y`, found `abc`",
        ),
        (
            format!("{HEAD}pnt x 5 y\nstroke_end\n"),
            3,
            10,
            "expected a number after `y`, found the end of the line",
        ),
        (
            format!("{HEAD}pnt x 5 y 6 time 1.5\nstroke_end\n"),
            3,
            18,
            "expected an integer after `time`",
        ),
        (
            format!("{HEAD}pnt y 6\nstroke_end\n"),
            3,
            1,
            "pnt needs both `x` and `y`",
        ),
        (
            format!("{HEAD}pnt x 1 y 2 x 3\nstroke_end\n"),
            3,
            13,
            "`x` given twice",
        ),
        (
            "color red 300 green 0 blue 0\n".into(),
            1,
            11,
            "out of range: expected 0 to 255",
        ),
        (
            "color red 3 grn 0 blue 0\n".into(),
            1,
            13,
            "expected `green` after `3`, found `grn`",
        ),
        (
            "\n  variant \"Painter Brushes\" \"Oils\n".into(),
            2,
            29,
            "unterminated string",
        ),
        (
            "variant 12\n".into(),
            1,
            9,
            "expected two or three quoted strings",
        ),
        ("max_size_slider -3\n".into(), 1, 17, "out of range"),
        ("max_size_slider nan\n".into(), 1, 17, "expected a number"),
        (
            "new_3 \"a\" width 10 height 10\npnt x 1 y 1\n".into(),
            2,
            1,
            "pnt outside a stroke",
        ),
        (
            "stroke_end\n".into(),
            1,
            1,
            "stroke_end without a stroke_start",
        ),
        (
            format!("{HEAD}stroke_start\n"),
            3,
            1,
            "stroke_start inside the stroke begun at line 2",
        ),
        (
            format!("x\n{HEAD}pnt x 1 y 1\n"),
            3,
            1,
            "no stroke_end before the end of the file",
        ),
        ("\"stray\"\n".into(), 1, 1, "expected a command name"),
        (
            "new_3 \"a\" width 100000 height 10\n".into(),
            1,
            17,
            "at most 16384 pixels a side",
        ),
        (
            "new_3 \"a\" width 99999999999999999999999999 height 10\n".into(),
            1,
            17,
            "expected an integer",
        ),
        (
            "new_3 \"a\" height 10\n".into(),
            1,
            1,
            "needs both `width` and `height`",
        ),
        (
            "new_3 \"a\" width 10 height 10 width_unit 2\n".into(),
            1,
            41,
            "unit 1",
        ),
        (
            "new_3 \"a\" width 1 height 1\nnew_3 \"b\" width 1 height 1\n".into(),
            2,
            1,
            "a second new_3",
        ),
        (
            "start_random 1\n".into(),
            1,
            15,
            "found the end of the file",
        ),
        ("start_random 1 -5\n".into(), 1, 16, "out of range"),
        (
            format!("{HEAD}pnt x 1e9 y 1\nstroke_end\n"),
            3,
            7,
            "out of range",
        ),
    ];
    let mut wrong = Vec::new();
    for (src, line, col, msg) in cases {
        let (l, c, m) = error_at(src);
        if (l, c) != (*line, *col) || !m.contains(msg) {
            wrong.push(format!(
                "{src:?}: got {l}:{c} {m:?}, want {line}:{col} {msg:?}"
            ));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn lenient_steps_over_malformed_commands() {
    let src = format!("{HEAD}pnt x 1 y 1\npnt x 2 y abc\npnt x 3 y 3\ncolor red 999 green 0 blue 0\nstroke_end\nstroke_start\npnt x 4 y 4\n");
    let s = lenient(&src);
    assert_eq!(s.strokes.len(), 2);
    assert_eq!(
        s.strokes[0].points.iter().map(|p| p.x).collect::<Vec<_>>(),
        [1.0, 3.0]
    );
    let w: Vec<_> = s.warnings.iter().map(|w| (w.line, w.col)).collect();
    assert_eq!(w, [(4, 11), (6, 11), (8, 1)]);
    // An unterminated string runs to the end of its line.
    let s = lenient("variant \"a\" \"b\nnew_3 \"c\" width 5 height 5\n");
    assert_eq!(s.canvas.unwrap().width, 5);
}

#[test]
fn repeated_points_and_zero_dt_are_kept() {
    let src = format!("{HEAD}pnt x 5 y 5 time 7\npnt x 5 y 5 time 7\npnt x 5 y 5\nstroke_end\n");
    let s = strict(&src).unwrap();
    let pts = &s.strokes[0].points;
    assert_eq!(pts.len(), 3);
    assert!(pts.iter().all(|p| p.x == 5.0 && p.time == 7));
}
