//! `impasto brushes anatomy` end to end: the figures come out as JSON for every preset,
//! colour and width it promises, and the real recordings are replayed.

mod common;

use std::process::Command;

#[test]
fn anatomy_json_covers_presets_widths_and_recordings() {
    let Some(data) = common::shared_data() else {
        return;
    };
    let out = Command::new(env!("CARGO_BIN_EXE_impasto"))
        .args(["brushes", "anatomy", "--json", "--recordings"])
        .arg(data.join("painter-scripts"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let strokes = v["strokes"].as_array().unwrap();
    for preset in ["round-oil", "flat-oil", "impasto"] {
        for w in [8.0, 24.0, 64.0, 128.0] {
            assert!(
                strokes
                    .iter()
                    .any(|s| s["preset"] == preset && s["width"].as_f64() == Some(w)),
                "no figure for {preset} at {w} px"
            );
        }
    }
    for s in strokes {
        let de = s["core_delta_e"].as_f64().unwrap();
        let op = s["opacity"].as_f64().unwrap();
        assert!(
            de.is_finite() && de >= 0.0 && (0.0..=1.0).contains(&op),
            "{s}"
        );
    }
    assert_eq!(v["pickup"].as_array().unwrap().len(), 3);
    let recs = v["recordings"].as_array().unwrap();
    for name in [
        "gmltoolbox_example1_bigwetluscious.txt",
        "gmltoolbox_example2_blenderbristle.txt",
        "gmltoolbox_example3_capturedbristle.txt",
    ] {
        let r = recs.iter().find(|r| r["name"] == name).expect(name);
        let p = r["painted"].as_f64().unwrap_or(f64::NAN);
        assert!(p > 0.0 && p <= 1.0, "{name}: {r}");
    }
}

#[test]
fn anatomy_with_a_missing_recordings_folder_fails_with_its_name() {
    let out = Command::new(env!("CARGO_BIN_EXE_impasto"))
        .args([
            "brushes",
            "anatomy",
            "--recordings",
            "/nonexistent/recordings",
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("/nonexistent/recordings"), "{err}");
}
