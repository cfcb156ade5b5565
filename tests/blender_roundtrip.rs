//! The Blender round trip: Blender builds and exports `make_scene.py`'s shot, impasto
//! paints the export, and the frames show what Blender animated — the camera move, the
//! cube's spin carried by its strokes, and each object's base colour.
//!
//! Needs `blender` (Debian's 3.4 runs headless) and `python3-numpy` (the glTF exporter
//! imports it): under `CI=true` a missing Blender fails the test, otherwise it skips
//! with a note. Nothing is cached: every run exports into a temporary folder.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use glam::Vec3;

/// Whether `blender` runs; panics under `CI=true` when it does not.
fn have_blender() -> bool {
    let ok = Command::new("blender")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        if std::env::var("CI").is_ok_and(|v| v == "true") {
            panic!("blender is not installed (apt-get install blender python3-numpy), and CI=true: this test must not skip");
        }
        eprintln!("note: blender is not installed; skipping the Blender round trip");
    }
    ok
}

/// Runs impasto; panics with its stderr unless it exits 0. Returns stdout.
fn impasto(args: &[&str]) -> String {
    let (code, out, err) = common::impasto(args);
    assert_eq!(code, 0, "impasto {args:?}: {err}");
    out
}

/// Runs `make_scene.py` into `out`; returns the exported `test.glb`.
fn export(script: &Path, out: &Path) -> PathBuf {
    let o = Command::new("blender")
        .args([
            "-b",
            "--factory-startup",
            "--python-exit-code",
            "1",
            "--python",
        ])
        .arg(script)
        .arg("--")
        .arg(out)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "blender failed ({}):\n{}\n{}",
        o.status,
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    let glb = out.join("test.glb");
    assert!(glb.is_file(), "blender wrote no {}", glb.display());
    glb
}

/// `impasto scene`'s scene for `glb` at 320×240 (the camera's 4:3), keeping only the
/// objects named in `keep`, written to `path`.
fn small_scene(glb: &Path, path: &Path, keep: &[&str]) {
    impasto(&["scene", glb.to_str().unwrap(), "-o", path.to_str().unwrap()]);
    let mut t: toml::Table = toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let canvas = t.get_mut("canvas").and_then(|c| c.as_table_mut()).unwrap();
    canvas.insert("width".into(), 320.into());
    canvas.insert("height".into(), 240.into());
    let objects = t.get_mut("objects").and_then(|o| o.as_array_mut()).unwrap();
    objects.retain(|o| keep.contains(&o["node"].as_str().unwrap()));
    assert_eq!(objects.len(), keep.len());
    std::fs::write(path, toml::to_string(&t).unwrap()).unwrap();
}

/// Whether pixel `p` is red (the sphere's paint).
fn reddish(p: [u8; 3]) -> bool {
    let [r, g, b] = p.map(f32::from);
    r > 50.0 && r > 1.6 * g && r > 1.6 * b
}

/// The centroid of the pixels for which `f` holds, and their count.
fn centroid(img: &image::RgbImage, f: impl Fn([u8; 3]) -> bool) -> (glam::Vec2, usize) {
    let (mut sum, mut n) = (glam::DVec2::ZERO, 0usize);
    for (x, y, p) in img.enumerate_pixels() {
        if f(p.0) {
            sum += glam::DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
            n += 1;
        }
    }
    ((sum / n.max(1) as f64).as_vec2(), n)
}

/// The mean colour of the painted pixels (differing from the bare canvas `bg` by more
/// than 12 in some channel) within `r` pixels of `c`, and their count.
fn mean_paint(img: &image::RgbImage, bg: [u8; 3], c: glam::Vec2, r: f32) -> ([f32; 3], usize) {
    let (mut sum, mut n) = ([0f64; 3], 0usize);
    for (x, y, p) in img.enumerate_pixels() {
        let d = glam::Vec2::new(x as f32 + 0.5, y as f32 + 0.5) - c;
        if d.length() > r || (0..3).all(|k| (p.0[k] as i32 - bg[k] as i32).abs() <= 12) {
            continue;
        }
        for (s, &v) in sum.iter_mut().zip(&p.0) {
            *s += v as f64;
        }
        n += 1;
    }
    (sum.map(|s| (s / n.max(1) as f64) as f32), n)
}

/// Hue in degrees of an RGB colour.
fn hue([r, g, b]: [f32; 3]) -> f32 {
    let (max, min) = (r.max(g).max(b), r.min(g).min(b));
    if max - min < 1e-6 {
        return 0.0;
    }
    let h = if max == r {
        ((g - b) / (max - min)).rem_euclid(6.0)
    } else if max == g {
        (b - r) / (max - min) + 2.0
    } else {
        (r - g) / (max - min) + 4.0
    };
    h * 60.0
}

fn hue_distance(a: f32, b: f32) -> f32 {
    let d = (a - b).rem_euclid(360.0);
    d.min(360.0 - d)
}

/// `impasto coherence --json`'s mean warping error for frames 1-4 of `pattern`.
fn warping_error(pattern: &Path) -> f64 {
    let out = impasto(&[
        "coherence",
        pattern.to_str().unwrap(),
        "--frames",
        "1-4",
        "--json",
    ]);
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    j["mean_warping_error"].as_f64().unwrap()
}

#[test]
fn blender_export_paints_what_blender_animated() {
    let Some(data) = common::shared_data() else {
        return;
    };
    if !have_blender() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let t = std::time::Instant::now();
    let glb = export(&data.join("gltf/blender/make_scene.py"), &d.join("export"));
    eprintln!("blender export: {:.1} s", t.elapsed().as_secs_f64());

    // The whole shot, frames 1 and 24 (Blender's frames 0 and 23, the camera's ends).
    let shot = d.join("shot.toml");
    small_scene(&glb, &shot, &["Sphere", "Cube"]);
    let text = std::fs::read_to_string(&shot).unwrap();
    assert!(text.contains("end = 24"), "{text}");
    let png = d.join("full.####.png");
    impasto(&[
        "render",
        shot.to_str().unwrap(),
        "--frames",
        "1,24",
        "--out",
        png.to_str().unwrap(),
        "-q",
    ]);
    let img = |f: u32| {
        image::open(d.join(format!("full.{f:04}.png")))
            .unwrap()
            .to_rgb8()
    };
    let (a, b) = (img(1), img(24));
    let r = impasto::render::load(&shot).unwrap();
    // Blender's (x, y, z) is glTF's (x, z, −y).
    let sphere = Vec3::new(-1.5, 1.0, 0.0);
    let cube = Vec3::new(1.5, 0.75, 0.0);
    let at = |f: i64, p: Vec3| r.camera(f).project(p).unwrap().pixel;

    // The camera move: the static sphere's paint moves across the frame as the camera
    // explains.
    let (ca, na) = centroid(&a, reddish);
    let (cb, nb) = centroid(&b, reddish);
    let (pa, pb) = (at(1, sphere), at(24, sphere));
    eprintln!(
        "sphere centroid: frame 1 {ca} ({na} px, projected {pa}), frame 24 {cb} ({nb} px, projected {pb}); shift {} px, projected {} px",
        cb - ca,
        pb - pa
    );
    assert!(na > 500 && nb > 500, "{na} {nb}");
    assert!((ca - pa).length() < 6.0 && (cb - pb).length() < 6.0);
    assert!((pb - pa).length() > 8.0, "{}", pb - pa);
    assert!(((cb - ca) - (pb - pa)).length() < 0.15 * (pb - pa).length());

    // Each object's base colour shows: the mean paint over its middle has the hue of its
    // base colour, sRGB-encoded like the PNG (Sphere (0.8, 0.1, 0.1) linear: 0°; Cube
    // (0.1, 0.2, 0.8): 225.2°), and is saturated. The script's materials are the truth.
    let bg = a.get_pixel(0, 0).0;
    for (name, centre, base, radius) in [
        ("Sphere", sphere, [0.8f32, 0.1, 0.1], 0.5),
        ("Cube", cube, [0.1, 0.2, 0.8], 0.4),
    ] {
        let cam = r.camera(1);
        let c = at(1, centre);
        let depth = cam.project(centre).unwrap().depth;
        let px = cam.focal_px() * radius / depth;
        let (m, n) = mean_paint(&a, bg, c, px);
        let (h, hb) = (hue(m), hue(base.map(impasto::color::linear_to_srgb)));
        eprintln!(
            "{name}: mean paint within {px:.1} px of its centre {m:?} over {n} px, hue {h:.1}° (base {hb:.1}°)"
        );
        assert!(n > 200, "{name}: {n} px");
        assert!(hue_distance(h, hb) < 10.0, "{name}: hue {h} vs {hb}");
        let (max, min) = (m[0].max(m[1]).max(m[2]), m[0].min(m[1]).min(m[2]));
        assert!((max - min) / max > 0.35, "{name}: {m:?} is not saturated");
    }

    // The cube's strokes turn with it: its warping error is well below the reseed
    // baseline's (strokes scattered afresh every frame).
    let cube_scene = d.join("cube.toml");
    small_scene(&glb, &cube_scene, &["Cube"]);
    let mut errs = Vec::new();
    for mode in ["none", "reseed"] {
        let exr = d.join(format!("cube-{mode}.####.exr"));
        impasto(&[
            "render",
            cube_scene.to_str().unwrap(),
            "--frames",
            "1-4",
            "--out",
            exr.to_str().unwrap(),
            "--baseline",
            mode,
            "-q",
        ]);
        errs.push(warping_error(&exr));
    }
    eprintln!(
        "cube warping error, frames 1-4: normal {:.6}, reseed {:.6} (ratio {:.3}); total {:.1} s",
        errs[0],
        errs[1],
        errs[0] / errs[1],
        t.elapsed().as_secs_f64()
    );
    assert!(errs[0] < 0.5 * errs[1], "{errs:?}");
}
