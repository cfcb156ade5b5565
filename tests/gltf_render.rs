//! `impasto render shot.glb`: a glTF file rendered directly with the default look — its
//! camera (picked with `--camera`) or an automatic framing, the frames of its animation —
//! and its errors (exit 2, nothing written).

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use impasto::mesh::gltf::GltfAsset;

/// `../shared/data/gltf/<rel>`, or `None` outside CI when the data is missing.
fn sample(rel: &str) -> Option<PathBuf> {
    Some(common::shared_data()?.join("gltf").join(rel))
}

/// Runs impasto in `cwd`; returns (exit code, stderr).
fn impasto_in(cwd: &Path, args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_impasto"))
        .args(args)
        .current_dir(cwd)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Every file under `dir`, relative, sorted.
fn files(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            if e.path().is_dir() {
                stack.push(e.path());
            } else {
                let rel = e.path().strip_prefix(dir).unwrap().display().to_string();
                out.push(rel);
            }
        }
    }
    out.sort();
    out
}

/// The fraction of pixels in the box (fractions of the frame) that differ from the
/// frame's top-left pixel (the bare canvas) by more than 12 in some channel.
fn painted_fraction(img: &image::RgbImage, x: (f32, f32), y: (f32, f32)) -> f64 {
    let bg = img.get_pixel(0, 0).0;
    let (w, h) = (img.width() as f32, img.height() as f32);
    let (mut n, mut painted) = (0u64, 0u64);
    for py in (y.0 * h) as u32..(y.1 * h) as u32 {
        for px in (x.0 * w) as u32..(x.1 * w) as u32 {
            let p = img.get_pixel(px, py).0;
            n += 1;
            if (0..3).any(|c| (p[c] as i32 - bg[c] as i32).abs() > 12) {
                painted += 1;
            }
        }
    }
    painted as f64 / n.max(1) as f64
}

#[test]
fn cesium_man_without_camera_is_framed_automatically() {
    let Some(glb) = sample("CesiumMan/CesiumMan.glb") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let (code, err) = impasto_in(
        dir.path(),
        &[
            "render",
            glb.to_str().unwrap(),
            "--frames",
            "1",
            "--out",
            "f.####.png",
            "--threads",
            "1",
            "-q",
        ],
    );
    assert_eq!(code, 0, "{err}");
    // Only the frame: the scene was built in memory.
    assert_eq!(files(dir.path()), ["f.0001.png"]);
    let img = image::open(dir.path().join("f.0001.png"))
        .unwrap()
        .to_rgb8();
    assert_eq!((img.width(), img.height()), (1280, 720));
    let middle = painted_fraction(&img, (0.45, 0.55), (0.3, 0.7));
    let corner = painted_fraction(&img, (0.0, 0.1), (0.0, 0.1));
    eprintln!("CesiumMan frame 1: painted {middle:.3} of the middle, {corner:.3} of a corner");
    assert!(middle > 0.5, "middle painted {middle}");
    assert!(corner < 0.05, "corner painted {corner}");
}

#[test]
fn default_frames_follow_the_animation_length() {
    let Some(glb) = sample("CesiumMan/CesiumMan.glb") else {
        return;
    };
    let a = GltfAsset::load(&glb).unwrap();
    let span = a.animations()[0].end - a.animations()[0].start;
    let last = 1 + (span * 24.0).round() as i64;
    // The walk's keys span 47/24 s at 24 fps: frames 1 to 48.
    assert_eq!(last, 48);
    let dir = tempfile::tempdir().unwrap();
    let beyond = (last + 1).to_string();
    let (code, err) = impasto_in(
        dir.path(),
        &["render", glb.to_str().unwrap(), "--frames", &beyond],
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains(&format!("outside the scene's frames 1-{last}")),
        "{err}"
    );
    assert!(files(dir.path()).is_empty());
}

/// Cameras.gltf with two named perspective cameras: `Main` (its camera 0, yfov 0.7) and
/// `Tele` (its orthographic camera 1 replaced by a perspective one with yfov 0.3).
fn two_cameras(dir: &Path, src: &Path) -> PathBuf {
    let mut j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(src).unwrap()).unwrap();
    j["nodes"][1]["name"] = "Main".into();
    j["nodes"][2]["name"] = "Tele".into();
    j["cameras"][0]["name"] = "MainCam".into();
    j["cameras"][1] = serde_json::json!({
        "name": "TeleCam",
        "type": "perspective",
        "perspective": { "aspectRatio": 1.0, "yfov": 0.3, "znear": 0.01 }
    });
    let p = dir.join("two.gltf");
    std::fs::write(&p, j.to_string()).unwrap();
    p
}

#[test]
fn camera_flag_picks_the_named_camera() {
    let Some(src) = sample("Cameras/Cameras.gltf") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let render = |file: &Path, cam: Option<&str>, out: &str| {
        let mut args = vec![
            "render",
            file.to_str().unwrap(),
            "--out",
            out,
            "--threads",
            "1",
            "-q",
        ];
        if let Some(c) = cam {
            args.extend(["--camera", c]);
        }
        impasto_in(d, &args)
    };
    let read = |name: &str| image::open(d.join(name)).unwrap().to_rgb8();
    // The sample: its perspective camera is the default and `nodes[1]` / `cameras[0]`.
    for (cam, out) in [
        (None, "default.####.png"),
        (Some("nodes[1]"), "node1.####.png"),
        (Some("cameras[0]"), "cam0.####.png"),
    ] {
        let (code, err) = render(&src, cam, out);
        assert_eq!(code, 0, "{cam:?}: {err}");
    }
    let default = read("default.0001.png");
    assert_eq!((default.width(), default.height()), (1280, 1280));
    assert!(painted_fraction(&default, (0.4, 0.6), (0.4, 0.6)) > 0.5);
    assert!(default == read("node1.0001.png") && default == read("cam0.0001.png"));
    // Its orthographic camera renders another picture (tests/camera_ortho.rs checks its
    // extent); an unknown name lists the cameras.
    let (code, err) = render(&src, Some("nodes[2]"), "ortho.####.png");
    assert_eq!(code, 0, "{err}");
    assert!(read("ortho.0001.png") != default);
    let (code, err) = render(&src, Some("Nope"), "nope.####.png");
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("`Nope`")
            && err.contains("nodes[1] (cameras[0], perspective)")
            && err.contains("nodes[2] (cameras[1], orthographic)"),
        "{err}"
    );
    // Two perspective cameras: by node or camera name, and different pictures.
    let two = two_cameras(d, &src);
    for (cam, out) in [
        ("Main", "main.####.png"),
        ("Tele", "tele.####.png"),
        ("TeleCam", "telecam.####.png"),
    ] {
        let (code, err) = render(&two, Some(cam), out);
        assert_eq!(code, 0, "{cam}: {err}");
    }
    let (main, tele) = (read("main.0001.png"), read("tele.0001.png"));
    assert!(tele == read("telecam.0001.png"));
    // The narrower field of view fills more of the frame with the square.
    let (fm, ft) = (
        painted_fraction(&main, (0.0, 1.0), (0.0, 1.0)),
        painted_fraction(&tele, (0.0, 1.0), (0.0, 1.0)),
    );
    eprintln!("painted: Main (yfov 0.7) {fm:.3}, Tele (yfov 0.3) {ft:.3}");
    assert!(main != tele && ft > fm + 0.2, "Main {fm}, Tele {ft}");
    assert!(!d.join("nope.0001.png").exists());
    // `impasto scene --camera` writes the same choice.
    let (code, out, err) =
        common::impasto(&["scene", two.to_str().unwrap(), "--camera", "TeleCam"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("node = \"Tele\""), "{out}");
}

#[test]
fn camera_flag_with_a_toml_scene() {
    let Some(src) = sample("Cameras/Cameras.gltf") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let two = two_cameras(d, &src);
    // A scene whose camera comes from the file: --camera replaces its `node`.
    let (code, _, err) = common::impasto(&[
        "scene",
        two.to_str().unwrap(),
        "-o",
        d.join("s.toml").to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let scene = d.join("s.toml");
    let text = std::fs::read_to_string(&scene).unwrap();
    assert!(text.contains("node = \"Main\""), "{text}");
    let s = scene.to_str().unwrap();
    let args = |cam: &str, out: &'static str| {
        let mut v = vec!["render", s, "--out", out, "--threads", "1", "-q"];
        if !cam.is_empty() {
            v.extend(["--camera", cam]);
        }
        v.into_iter().map(String::from).collect::<Vec<_>>()
    };
    for (cam, out) in [("", "a.####.png"), ("TeleCam", "b.####.png")] {
        let a = args(cam, out);
        let (code, err) = impasto_in(d, &a.iter().map(String::as_str).collect::<Vec<_>>());
        assert_eq!(code, 0, "{err}");
    }
    let read = |name: &str| image::open(d.join(name)).unwrap().to_rgb8();
    assert!(read("a.0001.png") != read("b.0001.png"));
    let a = args("Nope", "c.####.png");
    let (code, err) = impasto_in(d, &a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("`Nope`") && err.contains("`Tele`"), "{err}");
    // A scene whose camera is not from a glTF file: a clear error.
    let plain = common::write(
        d,
        "plain.toml",
        &(common::header(64, 64, (1, 1)) + &common::object("sq", "sq.obj", 100.0, "")),
    );
    common::write(d, "sq.obj", &common::square_obj(0.0, 0.0, 0.0, 1.0, 2));
    let (code, err) = impasto_in(
        d,
        &["render", plain.to_str().unwrap(), "--camera", "Main", "-q"],
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("plain.toml") && err.contains("does not come from a glTF file"),
        "{err}"
    );
    assert!(!d.join("c.0001.png").exists() && !d.join("out").exists());
}

#[test]
fn gltf_render_errors_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // A missing file, a file that is not glTF, a file with no mesh.
    std::fs::write(d.join("bad.glb"), b"not a glb at all").unwrap();
    std::fs::write(
        d.join("empty.gltf"),
        r#"{"asset":{"version":"2.0"},"nodes":[{"name":"N"}],"scenes":[{"nodes":[0]}]}"#,
    )
    .unwrap();
    for (file, needle) in [
        ("nope.glb", "nope.glb"),
        ("bad.glb", "bad.glb"),
        ("empty.gltf", "no mesh nodes"),
    ] {
        let (code, err) = impasto_in(d, &["render", file, "--out", "x.####.png"]);
        assert_eq!(code, 2, "{file}: {err}");
        assert!(err.contains(needle) && err.contains(file), "{file}: {err}");
    }
    // --camera on a file without cameras.
    if let Some(glb) = sample("CesiumMan/CesiumMan.glb") {
        let (code, err) = impasto_in(
            d,
            &[
                "render",
                glb.to_str().unwrap(),
                "--camera",
                "Cam",
                "--out",
                "x.####.png",
            ],
        );
        assert_eq!(code, 2, "{err}");
        assert!(
            err.contains("CesiumMan.glb") && err.contains("no camera nodes"),
            "{err}"
        );
    }
    let left: Vec<String> = files(d)
        .into_iter()
        .filter(|f| !["bad.glb", "empty.gltf"].contains(&f.as_str()))
        .collect();
    assert!(left.is_empty(), "{left:?}");
}
