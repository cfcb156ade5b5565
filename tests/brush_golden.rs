//! One golden image per preset: the preset's gallery row, unshaded sRGB.
//!
//! Tolerance: none. Every channel value must equal the golden's. The paint path uses
//! exactly rounded IEEE operations only (no fused multiply-add; the SIMD tokens give the
//! portable bits), so output is the same on every machine; `tests/canvas_hashes.rs`
//! pins the canvases behind these rows in both builds. A mismatch reports how many
//! values differ and by how much at most.
//!
//! Regenerate after an intended change with `IMPASTO_BLESS=1 cargo test --release --test
//! brush_golden`, and look at the images before committing them.

use impasto::brush::PresetLibrary;
use impasto::gallery;

#[test]
fn gallery_rows_match_goldens() {
    let dir = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden"));
    let bless = std::env::var("IMPASTO_BLESS").is_ok_and(|v| v == "1");
    let mut failures = Vec::new();
    for p in PresetLibrary::builtin().iter() {
        let img = gallery::render_row(p).unwrap().to_srgb8();
        let path = dir.join(format!("{}.png", p.name));
        if bless {
            gallery::write_png(&img, &path).unwrap();
            continue;
        }
        let golden = match image::open(&path) {
            Ok(g) => g.to_rgb8(),
            Err(e) => {
                failures.push(format!(
                    "{}: {e} (bless with IMPASTO_BLESS=1)",
                    path.display()
                ));
                continue;
            }
        };
        if golden.dimensions() != img.dimensions() {
            failures.push(format!(
                "{}: size {:?} vs {:?}",
                p.name,
                golden.dimensions(),
                img.dimensions()
            ));
            continue;
        }
        let diffs: Vec<u8> = img
            .as_raw()
            .iter()
            .zip(golden.as_raw())
            .map(|(a, b)| a.abs_diff(*b))
            .collect();
        let off = diffs.iter().filter(|&&d| d > 0).count();
        let max = diffs.iter().copied().max().unwrap_or(0);
        if off > 0 {
            failures.push(format!(
                "{}: {off} of {} values differ, by at most {max}",
                p.name,
                diffs.len()
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "golden mismatch:\n{}",
        failures.join("\n")
    );
}
