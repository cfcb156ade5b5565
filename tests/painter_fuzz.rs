//! Property tests for the script reader: random bytes, token soups and mutated scripts
//! never panic; a lenient parse always succeeds; a strict parse that succeeds equals the
//! lenient one, and one that fails leaves the lenient parse at least one warning. This
//! runs in every `cargo test`; the cargo-fuzz target in `fuzz/` goes further.

use impasto::brush::PresetLibrary;
use impasto::painter::{parse, to_stream, BrushMap, ParseOptions, ReplayOptions};
use proptest::prelude::*;

fn check(src: &str) {
    let strict = parse(src, &ParseOptions { lenient: false });
    let lenient = parse(src, &ParseOptions { lenient: true }).expect("lenient never fails");
    match &strict {
        Ok(s) => assert_eq!(s, &lenient),
        Err(e) => assert!(
            !lenient.warnings.is_empty(),
            "strict failed ({e}) but lenient saw nothing"
        ),
    }
    let map = BrushMap {
        missing: Some("stamp".into()),
        ..BrushMap::default()
    };
    if let Ok((stream, _)) = to_stream(
        &lenient,
        &PresetLibrary::builtin(),
        &map,
        &ReplayOptions::default(),
    ) {
        assert!(stream.width as u64 * stream.height as u64 <= impasto::painter::MAX_CANVAS_PIXELS);
        for s in &stream.strokes {
            assert!(!s.points.is_empty() && s.width > 0.0);
            assert!(s
                .points
                .iter()
                .all(|p| p.pos.is_finite() && p.pressure.is_finite() && p.tilt.is_finite()));
        }
    }
}

const WORDS: &[&str] = &[
    "stroke_start",
    "stroke_end",
    "pnt",
    "x",
    "y",
    "time",
    "prs",
    "tlt",
    "brg",
    "whl",
    "rot",
    "color",
    "background_color",
    "red",
    "green",
    "blue",
    "new_3",
    "width",
    "height",
    "resolution",
    "width_unit",
    "paper_color",
    "movie",
    "frames",
    "variant",
    "max_size_slider",
    "min_radius_fraction_slider",
    "stroke_opacity",
    "build",
    "start_random",
    "start_time",
    "end_time",
    "date",
    "AM",
    "PM",
    "script_version_number",
    "version",
    "artist_name",
    "texture",
    "percent",
    "0",
    "1",
    "-1",
    "255",
    "256",
    "0.5",
    ".71",
    "1e9",
    "nan",
    "inf",
    "16384",
    "16385",
    "99999999999999999999",
    "4294967296",
    "\"Painter Brushes\"",
    "\"\"",
    "\"F-X\"",
    "\"unterminated",
    "\"a b\"",
    " ",
    "\n",
    "\r",
    "\r\n",
    "\t",
];

const SMALL: &str = "script_version_number version 10\nstart_random 1 2\nvariant \"Painter Brushes\" \"F-X\" \"Big Wet Luscious\"\nmax_size_slider   14.00000\nmin_radius_fraction_slider    0.20599\nbuild\ncolor red 1 green 109 blue 255\nnew_3 \"Untitled-1\" width 64 height 48 resolution   72.00000 width_unit 1 height_unit 1 resolution_unit 1 paper_color red 255 green 255 blue 255 movie 0 frames 1\nstroke_start\npnt x  24.00 y  18.00 time 2225176 prs 1.00 tlt 0.00 brg 0.00 whl 1.00 rot 0.00\npnt x  30.50 y  20.25 time 2225177 prs 0.50 tlt 0.30 brg 0.90 whl 1.00 rot 0.00\nstroke_end\nend_time date Wed, May 24, 2017 time 3:23 PM\n";

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..600)) {
        check(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn token_soup(picks in proptest::collection::vec((0..WORDS.len(), 0..3usize), 0..200)) {
        let mut s = String::new();
        for (w, sep) in picks {
            s.push_str(WORDS[w]);
            s.push_str([" ", "\n", "  "][sep]);
        }
        check(&s);
    }

    #[test]
    fn mutated_script(edits in proptest::collection::vec((0..SMALL.len(), 0..WORDS.len(), 0..3u8), 1..6)) {
        let mut s = SMALL.as_bytes().to_vec();
        for (at, w, kind) in edits {
            let at = at.min(s.len());
            match kind {
                0 => { s.splice(at..at, WORDS[w].bytes()); }
                1 => { let end = (at + WORDS[w].len()).min(s.len()); s.drain(at..end); }
                _ => { let end = (at + 1).min(s.len()); s.splice(at..end, WORDS[w].bytes()); }
            }
        }
        check(&String::from_utf8_lossy(&s));
    }
}

#[test]
fn the_unmutated_small_script_replays() {
    let s = parse(SMALL, &ParseOptions::default()).unwrap();
    assert_eq!((s.strokes.len(), s.point_count()), (1, 2));
    check(SMALL);
}
