//! Helpers shared by the `painter_*` integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

use impasto::painter::BrushMap;

/// Path of a file in `../shared/data/painter-scripts`, or `None` (with a note) when the
/// data is missing. With `CI=true` missing data is a failure, not a skip.
pub fn data(name: &str) -> Option<PathBuf> {
    let p = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../shared/data/painter-scripts"
    ))
    .join(name);
    if p.is_file() {
        return Some(p);
    }
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!("test data {} is missing (CI=true)", p.display());
    }
    eprintln!("note: skipping, test data {} is missing", p.display());
    None
}

/// The text of a recording in the shared data, or `None` (see [`data`]).
pub fn read(name: &str) -> Option<String> {
    data(name).map(|p| std::fs::read_to_string(p).expect("test data is readable"))
}

pub const EXAMPLE1: &str = "gmltoolbox_example1_bigwetluscious.txt";
pub const EXAMPLE2: &str = "gmltoolbox_example2_blenderbristle.txt";

/// A brush map that paints every variant with the built-in `stamp` preset, so tests do
/// not depend on which bristle presets exist.
pub fn stamp_map() -> BrushMap {
    BrushMap::from_toml(
        "default = \"stamp\"\nmissing = \"stamp\"\n[categories]\n\"F-X\" = \"stamp\"\n\"Artists' Oils\" = \"stamp\"\n",
        "stamp_map",
    )
    .expect("the test brush map is valid")
}
