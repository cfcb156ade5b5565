//! Fuzzes the Painter script reader and the replay's stream builder: any bytes, strict and
//! lenient. Neither may panic, hang or allocate without bound; a lenient parse must
//! always succeed. Painting is left out (a legal canvas can be 2^28 pixels).
#![no_main]

use impasto::brush::PresetLibrary;
use impasto::painter::{parse, to_stream, BrushMap, ParseOptions, ReplayOptions};
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;

static LIBRARY: OnceLock<PresetLibrary> = OnceLock::new();

fuzz_target!(|data: &[u8]| {
    let src = String::from_utf8_lossy(data);
    let _ = parse(&src, &ParseOptions { lenient: false });
    let script = parse(&src, &ParseOptions { lenient: true }).expect("lenient parse never fails");
    let map = BrushMap {
        missing: Some("stamp".into()),
        ..BrushMap::default()
    };
    if let Ok((stream, _)) = to_stream(&script, LIBRARY.get_or_init(PresetLibrary::builtin), &map, &ReplayOptions::default()) {
        assert_eq!(stream.strokes.len(), script.strokes.iter().filter(|s| !s.points.is_empty()).count());
    }
});
