//! Whole frames against the colours the scene asked for (issue 16, "Frames" and "The
//! preview agrees with the final").
//!
//! The full look (bristle brushes, impasto lighting, relief and grain) is compared with
//! a flat render of the same frame (every brush `stamp`, `[impasto] enabled = false`),
//! through `impasto render` and the library's `compare_files` (CIEDE2000): the mean must
//! be at most 4, the 95th percentile at most 9, and fewer than 0.2 % of the pixels may
//! show a false hue (ΔE > 15 with a hue turn over 40° between chromatic colours). On
//! Bob the preview (`impasto preview`) must also agree with the final: mean ΔE ≤ 5 and at
//! most twice the final's near-black pixels (every channel below 8 % of full scale; two
//! when the final has none).
//! Measured on the demo's frame 4 and on Bob at 1280×720; Bob needs `../shared/data`.

mod common;

use std::path::{Path, PathBuf};

use impasto::compare::{compare_files, CompareOptions, Report};

/// `scene` with its output redirected to `out` (a `####` pattern) and, with `flat`, the
/// impasto lighting switched off: the flat render's scene.
fn variant(scene: &Path, out: &Path, flat: bool, name: &str) -> PathBuf {
    let text = std::fs::read_to_string(scene).unwrap();
    let mut v: toml::Table = toml::from_str(&text).unwrap();
    v.insert("output".into(), out.display().to_string().into());
    if flat {
        let mut t = toml::Table::new();
        t.insert("enabled".into(), false.into());
        v.insert("impasto".into(), t.into());
    }
    let path = scene.with_file_name(name);
    std::fs::write(&path, toml::to_string(&v).unwrap()).unwrap();
    path
}

fn render(scene: &Path, frame: &str, extra: &[&str]) {
    let mut args = vec![
        "render",
        scene.to_str().unwrap(),
        "--frames",
        frame,
        "--quiet",
    ];
    args.extend_from_slice(extra);
    let (code, _, err) = common::impasto(&args);
    assert_eq!(code, 0, "render {} failed: {err}", scene.display());
}

fn compare(reference: &Path, candidate: &Path) -> Report {
    compare_files(reference, candidate, &CompareOptions::default())
        .unwrap()
        .report
}

/// Renders `scene`'s frame `frame` full and flat into `dir` and checks the frame
/// figures; returns the full frame's path.
fn check_full_against_flat(dir: &Path, scene: &Path, frame: i64, what: &str) -> PathBuf {
    let f = frame.to_string();
    let full = variant(scene, &dir.join("full.####.png"), false, "full.toml");
    let flat = variant(scene, &dir.join("flat.####.png"), true, "flat.toml");
    render(&full, &f, &[]);
    render(&flat, &f, &["--brush-model", "stamp"]);
    let name = |p: &str| dir.join(format!("{p}.{frame:04}.png"));
    let r = compare(&name("flat"), &name("full"));
    eprintln!(
        "{what}: full vs flat mean ΔE {:.3}, p95 {:.3}, false hue {:.3} %",
        r.delta_e_mean,
        r.delta_e_p95,
        100.0 * r.false_hue
    );
    assert!(r.delta_e_mean <= 4.0, "{what}: mean ΔE {}", r.delta_e_mean);
    assert!(r.delta_e_p95 <= 9.0, "{what}: p95 ΔE {}", r.delta_e_p95);
    assert!(
        r.false_hue < 0.002,
        "{what}: {:.3} % of pixels show a false hue (at most 0.2 %)",
        100.0 * r.false_hue
    );
    name("full")
}

#[test]
fn the_demo_frame_keeps_its_colours() {
    let dir = tempfile::tempdir().unwrap();
    let demo = dir.path().join("demo");
    let (code, _, err) = common::impasto(&[
        "demo",
        "--out",
        demo.to_str().unwrap(),
        "--no-render",
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    check_full_against_flat(dir.path(), &demo.join("scene.toml"), 4, "demo frame 4");
}

/// Pixels whose every channel is below 8 % of full scale.
fn near_black(path: &Path) -> usize {
    let img = image::open(path).unwrap().to_rgb8();
    img.pixels().filter(|p| p.0.iter().all(|&c| c < 21)).count()
}

#[test]
fn bob_keeps_its_colours_and_the_preview_agrees() {
    let Some(data) = common::shared_data() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let mesh = data.join("meshes/bob/bob_tri.obj");
    let scene = common::write(
        dir.path(),
        "bob.toml",
        &format!(
            r#"seed = 3
output = "bob.####.png"

[canvas]
width = 1280
height = 720

[frames]
start = 1
end = 1

[camera]
position = [2.2, 1.4, 2.4]
look_at = [0.0, 0.3, 0.0]
fov = 35

[[lights]]
kind = "directional"
direction = [-1.0, -1.0, -0.6]
color = [255, 246, 232]

[[objects]]
name = "bob"
mesh = "{}"
brush = "round-oil"
density = 9000
color_source = "texture"
width = {{ mean = 0.03, std = 0.005, min = 0.012, max = 0.05 }}
length = {{ mean = 0.08, std = 0.015, min = 0.03, max = 0.12 }}
color = {{ std = [6, 6, 6] }}
orientation = {{ goal = [0, 1, 0], jitter = 15 }}
"#,
            mesh.display()
        ),
    );
    let full = check_full_against_flat(dir.path(), &scene, 1, "Bob");
    let preview = dir.path().join("preview.png");
    let (code, _, err) = common::impasto(&[
        "preview",
        scene.to_str().unwrap(),
        "-o",
        preview.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let r = compare(&full, &preview);
    let (dark_final, dark_preview) = (near_black(&full), near_black(&preview));
    eprintln!(
        "Bob: preview vs final mean ΔE {:.3}, p95 {:.3}; near-black pixels {dark_preview} (preview) vs {dark_final} (final)",
        r.delta_e_mean, r.delta_e_p95
    );
    assert!(
        r.delta_e_mean <= 5.0,
        "preview vs final: mean ΔE {}",
        r.delta_e_mean
    );
    assert!(
        dark_preview <= 2 * dark_final.max(1),
        "the preview has {dark_preview} near-black pixels, the final {dark_final}"
    );
}
