//! Preset files: round trips, error messages, the documented TOML, docs in sync.

use impasto::brush::{params, BrushPreset, PresetError, PresetLibrary};

#[test]
fn builtins_round_trip_through_toml() {
    let lib = PresetLibrary::builtin();
    assert!(lib.names().len() >= 7, "{:?}", lib.names());
    for p in lib.iter() {
        let back = BrushPreset::from_toml(&p.to_toml(), "roundtrip.toml").unwrap();
        assert_eq!(&back, p, "{}", p.name);
        let doc = BrushPreset::from_toml(&p.to_documented_toml(), "documented.toml").unwrap();
        assert_eq!(&doc, p, "{} (documented form)", p.name);
        assert!(!p.painter.is_empty(), "{} names no Painter variant", p.name);
    }
}

#[test]
fn the_six_looks_are_there() {
    let lib = PresetLibrary::builtin();
    for name in [
        "round-oil",
        "flat-oil",
        "dry-brush",
        "impasto",
        "blender",
        "oil-blender",
        "sumi",
        "stamp",
    ] {
        lib.get(name).unwrap();
    }
    assert_eq!(lib.get("impasto").unwrap().model, "bristle");
}

fn err(text: &str) -> String {
    match BrushPreset::from_toml(text, "brushes/bad.toml") {
        Err(e @ PresetError::Invalid { .. }) => e.to_string(),
        other => panic!("expected an invalid-preset error, got {other:?}"),
    }
}

#[test]
fn invalid_presets_name_the_file_and_key() {
    let e = err("name = \"x\"\nmodel = \"bristle\"\n[params]\nbristels = 3\n");
    assert!(
        e.contains("brushes/bad.toml") && e.contains("bristels"),
        "{e}"
    );
    let e = err("name = \"x\"\nmodel = \"bristle\"\n[params]\nload = 1.5\n");
    assert!(
        e.contains("brushes/bad.toml") && e.contains("`load`") && e.contains("[0, 1]"),
        "{e}"
    );
    let e = err("name = \"x\"\nmodel = \"hairy\"\n");
    assert!(
        e.contains("hairy") && e.contains("bristle") && e.contains("stamp"),
        "{e}"
    );
    let e = err("name = \"x\"\nmodel = \"stamp\"\ncolour = 3\n");
    assert!(e.contains("colour"), "{e}");
    let e = err("name = \"x\"\nmodel = \"stamp\"\n[params]\nopacity = \"high\"\n");
    assert!(e.contains("opacity"), "{e}");
    let e = err("name = \"\"\nmodel = \"stamp\"\n");
    assert!(e.contains("`name`"), "{e}");
}

#[test]
fn docs_hold_the_current_parameter_table() {
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/brushes.md"))
        .expect("docs/brushes.md");
    let table = params::markdown_table();
    assert!(
        doc.contains(&table),
        "docs/brushes.md is out of date; paste this table into it:\n{table}"
    );
}
