//! The brush-fidelity figures a painter judges single strokes by, as thresholds: each
//! is measured by `impasto brushes anatomy --json` on single strokes replayed from
//! small recordings over a mid-grey ground, from replay's default PNG (so with the
//! default impasto lighting, relief and grain), in CIELAB with CIEDE2000. See
//! `src/anatomy/mod.rs` for how each figure is taken and docs/brushes.md for the
//! before/after tables. Every one of these failed on the paint model before the
//! colour-fidelity work (core ΔE 9 for red and 16 for blue with round-oil, edges up to
//! ΔE 44 off the ground–paint line, 77% of a real recording's points painted).

mod common;

use std::process::Command;

use serde_json::Value;

/// The anatomy figures as JSON, with the real recordings if `recordings` is given.
fn anatomy(recordings: Option<&std::path::Path>) -> Value {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_impasto"));
    cmd.args(["brushes", "anatomy", "--json"]);
    if let Some(dir) = recordings {
        cmd.arg("--recordings").arg(dir);
    }
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn num(s: &Value, key: &str) -> f64 {
    s[key].as_f64().unwrap_or(f64::NAN)
}

fn label(s: &Value) -> String {
    format!("{} {} at {} px", s["preset"], s["colour"], s["width"])
}

/// Every single-stroke threshold, with every failure listed together.
#[test]
fn single_strokes_meet_the_fidelity_thresholds() {
    let v = anatomy(None);
    let strokes = v["strokes"].as_array().unwrap();
    assert!(strokes.len() >= 36, "{} strokes measured", strokes.len());
    let mut bad = Vec::new();
    for s in strokes {
        let round = s["preset"] != "flat-oil";
        // Core colour: the requested colour, for every colour at the reference width.
        if num(s, "width") == 24.0 && !(num(s, "core_delta_e") <= 3.0) {
            bad.push(format!(
                "{}: core ΔE {:.2} > 3",
                label(s),
                num(s, "core_delta_e")
            ));
        }
        // Opacity: a loaded stroke's core is opaque at every width.
        if !(num(s, "opacity") >= 0.9) {
            bad.push(format!(
                "{}: opacity {:.2} < 0.9",
                label(s),
                num(s, "opacity")
            ));
        }
        // Shape: round brushes are not rectangles.
        if round && !(num(s, "corner") < 0.5) {
            bad.push(format!(
                "{}: corner {:.2} ≥ 0.5",
                label(s),
                num(s, "corner")
            ));
        }
        // Streaks run along the stroke.
        let (across, along) = (num(s, "streak_across"), num(s, "streak_along"));
        if !(across >= 1.0 && across >= 1.3 * along) {
            bad.push(format!(
                "{}: streaks across {across:.2}, along {along:.2}",
                label(s)
            ));
        }
        // Edges blend along the ground–paint line.
        if !(num(s, "edge_p90") <= 6.0) {
            bad.push(format!(
                "{}: edge p90 {:.2} > 6",
                label(s),
                num(s, "edge_p90")
            ));
        }
    }
    for p in v["pickup"].as_array().unwrap() {
        let d = p[1].as_f64().unwrap_or(f64::NAN);
        if !(d <= 8.0) {
            bad.push(format!("pickup {}: ΔE {d:.2} > 8 three widths on", p[0]));
        }
    }
    // Relief: ridges along the stroke (the slope across it) on most thick paint, at
    // both widths, level and at 30°.
    let relief = v["relief"].as_array().unwrap();
    assert!(relief.len() >= 12, "{} relief figures", relief.len());
    for r in relief {
        if !(num(r, "across") >= 0.6 && num(r, "pixels") >= 1000.0) {
            bad.push(format!(
                "relief {} at {} px, {}°: {:.1}% of {} thick pixels slope across",
                r["preset"],
                r["width"],
                r["angle"],
                100.0 * num(r, "across"),
                r["pixels"]
            ));
        }
    }
    // Media: dry-brush broken by the grain without periodic gaps, sumi's ends taper.
    let m = &v["media"];
    let cov = num(m, "dry_coverage");
    if !((0.4..=0.8).contains(&cov) && num(m, "dry_secondary_peak") <= 0.3) {
        bad.push(format!(
            "dry-brush: coverage {cov:.2} (want 0.4-0.8), secondary peak {:.2} (want <= 0.3)",
            num(m, "dry_secondary_peak")
        ));
    }
    if !(num(m, "sumi_end_ratio") <= 0.4) {
        bad.push(format!(
            "sumi: width 5% from the ends {:.2} of the middle (want <= 0.4)",
            num(m, "sumi_end_ratio")
        ));
    }
    if !(num(m, "blender_new_pigment") <= 0.1) {
        bad.push(format!(
            "blender: core {:.1}% of the way from the ground to its own colour (want <= 10%)",
            100.0 * num(m, "blender_new_pigment")
        ));
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

/// The real Painter recordings paint the paths they were given.
#[test]
fn real_recordings_paint_their_points() {
    let Some(data) = common::shared_data() else {
        return;
    };
    let v = anatomy(Some(&data.join("painter-scripts")));
    let recs = v["recordings"].as_array().unwrap();
    let mut seen = 0;
    for r in recs {
        let name = r["name"].as_str().unwrap_or("");
        if !name.starts_with("gmltoolbox_example") {
            continue;
        }
        seen += 1;
        let p = num(r, "painted");
        assert!(p >= 0.95, "{name}: {:.1}% of points painted", 100.0 * p);
    }
    assert_eq!(seen, 3, "{recs:?}");
}
