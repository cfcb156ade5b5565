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

#[test]
fn preview_takes_a_gltf_file_like_render() {
    let Some(src) = sample("Cameras/Cameras.gltf") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let preview = |file: &Path, extra: &[&str], out: &str| {
        let mut args = vec![
            "preview",
            file.to_str().unwrap(),
            "-o",
            out,
            "--threads",
            "1",
        ];
        args.extend(extra);
        impasto_in(d, &args)
    };
    // The file's default shot, previewed: the same picture as the preview of the scene
    // `impasto scene` writes for it.
    let (code, err) = preview(&src, &[], "glb.png");
    assert_eq!(code, 0, "{err}");
    let scene = d.join("shot.toml");
    let (code, _, err) = common::impasto(&[
        "scene",
        src.to_str().unwrap(),
        "-o",
        scene.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, err) = preview(&scene, &[], "toml.png");
    assert_eq!(code, 0, "{err}");
    let read = |name: &str| image::open(d.join(name)).unwrap().to_rgb8();
    let glb = read("glb.png");
    assert_eq!((glb.width(), glb.height()), (1280, 1280));
    assert!(glb == read("toml.png"));
    assert!(painted_fraction(&glb, (0.4, 0.6), (0.4, 0.6)) > 0.5);
    // --camera picks another camera (the orthographic one), in either form.
    let (code, err) = preview(&src, &["--camera", "nodes[2]"], "ortho.png");
    assert_eq!(code, 0, "{err}");
    let (code, err) = preview(&scene, &["--camera", "nodes[2]"], "ortho-toml.png");
    assert_eq!(code, 0, "{err}");
    let ortho = read("ortho.png");
    assert!(ortho != glb && ortho == read("ortho-toml.png"));
    // Frames outside the animation, unknown cameras and missing files are input errors.
    for (file, extra, want) in [
        (
            src.clone(),
            vec!["--frame", "2"],
            "outside the scene's frames 1-1",
        ),
        (src.clone(), vec!["--camera", "Nope"], "`Nope`"),
        (d.join("nope.glb"), vec![], "nope.glb"),
    ] {
        let (code, err) = preview(&file, &extra, "bad.png");
        assert_eq!(code, 2, "{want}: {err}");
        assert!(err.contains(want), "want `{want}` in: {err}");
    }
    assert!(!d.join("bad.png").exists());
}

/// Cameras.gltf with a red-orange point light `Lamp` at (0.5, 0.5, 2) that moves to
/// (0.5, 1.5, 2) over one second, and a directional light `Sun` shining down −Y.
fn with_lights(dir: &Path, src: &Path) -> PathBuf {
    let mut j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(src).unwrap()).unwrap();
    j["extensionsUsed"] = serde_json::json!(["KHR_lights_punctual"]);
    j["extensions"] = serde_json::json!({ "KHR_lights_punctual": { "lights": [
        { "name": "Bulb", "type": "point", "color": [1.0, 0.5, 0.25], "intensity": 40.0 },
        { "type": "directional", "color": [1.0, 1.0, 1.0] }
    ] } });
    let nodes = j["nodes"].as_array_mut().unwrap();
    nodes.push(
        serde_json::json!({ "name": "Lamp", "translation": [0.5, 0.5, 2.0],
        "extensions": { "KHR_lights_punctual": { "light": 0 } } }),
    );
    // −90° about X: the node's −Z (the light's direction) becomes −Y.
    nodes.push(
        serde_json::json!({ "name": "Sun", "rotation": [-std::f32::consts::FRAC_1_SQRT_2, 0.0, 0.0, std::f32::consts::FRAC_1_SQRT_2],
        "extensions": { "KHR_lights_punctual": { "light": 1 } } }),
    );
    j["scenes"][0]["nodes"] = serde_json::json!([0, 1, 2, 3, 4]);
    // Times 0 and 1 s for the Lamp's translation.
    let times: Vec<u8> = [0.0f32, 1.0].iter().flat_map(|v| v.to_le_bytes()).collect();
    let keys: Vec<u8> = [0.5f32, 0.5, 2.0, 0.5, 1.5, 2.0]
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let bytes: Vec<u8> = times.iter().chain(&keys).copied().collect();
    let uri = format!(
        "data:application/octet-stream;base64,{}",
        base64::encode(&bytes)
    );
    j["buffers"]
        .as_array_mut()
        .unwrap()
        .push(serde_json::json!({ "byteLength": bytes.len(), "uri": uri }));
    let b = j["buffers"].as_array().unwrap().len() - 1;
    let v = j["bufferViews"].as_array().unwrap().len();
    j["bufferViews"].as_array_mut().unwrap().extend([
        serde_json::json!({ "buffer": b, "byteOffset": 0, "byteLength": 8 }),
        serde_json::json!({ "buffer": b, "byteOffset": 8, "byteLength": 24 }),
    ]);
    let a = j["accessors"].as_array().unwrap().len();
    j["accessors"].as_array_mut().unwrap().extend([
        serde_json::json!({ "bufferView": v, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0.0], "max": [1.0] }),
        serde_json::json!({ "bufferView": v + 1, "componentType": 5126, "count": 2, "type": "VEC3" }),
    ]);
    j["animations"] = serde_json::json!([{ "name": "Move",
        "samplers": [{ "input": a, "output": a + 1, "interpolation": "LINEAR" }],
        "channels": [{ "sampler": 0, "target": { "node": 3, "path": "translation" } }] }]);
    let p = dir.join("lights.gltf");
    std::fs::write(&p, j.to_string()).unwrap();
    p
}

#[test]
fn a_toml_light_can_come_from_a_gltf_file() {
    let Some(src) = sample("Cameras/Cameras.gltf") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let file = with_lights(d, &src);
    let scene = |lights: &str| {
        format!(
            "seed = 3\n[canvas]\nwidth = 160\nheight = 160\n[frames]\nstart = 1\nend = 25\n[camera]\ngltf = \"{}\"\nnode = \"nodes[1]\"\n[render]\nambient = 0.05\n{lights}\n[[objects]]\nname = \"sq\"\ngltf = \"{}\"\nnode = \"nodes[0]\"\nbrush = \"stamp\"\ndensity = 3000\ncolor = {{ mean = [230, 230, 230], std = [0, 0, 0] }}\nwidth = {{ mean = 0.03 }}\nlength = {{ mean = 0.06 }}\n",
            file.display(),
            file.display()
        )
    };
    let load = |name: &str, lights: &str| {
        let p = common::write(d, name, &scene(lights));
        impasto::render::Renderer::new(impasto::scene::Scene::load(&p).unwrap()).unwrap()
    };
    let from_file = load(
        "g.toml",
        "[[lights]]\ngltf = \"lights.gltf\"\nnode = \"Lamp\"\nintensity = 2\n[[lights]]\ngltf = \"lights.gltf\"\nnode = \"Sun\"\nintensity = 0.5\n",
    );
    // The same lights written out: the Lamp on frames 1 and 25 (t = 0 and 1 s).
    let srgb = |c: f32| impasto::color::linear_to_srgb(c) * 255.0;
    let written = |y: f32| {
        format!(
            "[[lights]]\nkind = \"point\"\nposition = [0.5, {y:?}, 2.0]\ncolor = [{:?}, {:?}, {:?}]\nintensity = 2\n[[lights]]\nkind = \"directional\"\ndirection = [0.0, -1.0, 0.0]\nintensity = 0.5\n",
            srgb(1.0),
            srgb(0.5),
            srgb(0.25)
        )
    };
    let opts = impasto::render::RenderOptions::default();
    let strokes =
        |r: &impasto::render::Renderer, f: i64| r.stroke_stream(f, &opts).unwrap().0.strokes;
    for (frame, y) in [(1, 0.5f32), (25, 1.5)] {
        let lights = from_file.lights(frame);
        assert_eq!(lights[0].kind, Some(impasto::scene::LightKind::Point));
        assert!(
            (lights[0].position[1] - y).abs() < 1e-5,
            "{:?}",
            lights[0].position
        );
        assert!((glam::Vec3::from(lights[1].direction) - glam::Vec3::NEG_Y).length() < 1e-5);
        let toml = load(&format!("w{frame}.toml"), &written(y));
        let (a, b) = (strokes(&from_file, frame), strokes(&toml, frame));
        assert!(a.len() > 100);
        let colour = |s: &[impasto::strokes::Stroke]| s.iter().map(|t| t.color).collect::<Vec<_>>();
        let diff = colour(&a)
            .iter()
            .zip(colour(&b))
            .filter(|(p, q)| **p != *q)
            .count();
        assert!(
            diff * 100 <= a.len(),
            "frame {frame}: {diff} of {} colours differ",
            a.len()
        );
    }
    // The lamp moving up changes the light on the square.
    assert!(strokes(&from_file, 1) != strokes(&from_file, 25));
    // Keys that do not fit.
    for (lights, want) in [
        (
            "[[lights]]\ngltf = \"lights.gltf\"\nnode = \"Nope\"\n",
            "no node is named `Nope`; its light nodes are: `Lamp`, `Sun`",
        ),
        (
            "[[lights]]\ngltf = \"lights.gltf\"\n",
            "name the node to use",
        ),
        (
            "[[lights]]\ngltf = \"lights.gltf\"\nnode = \"Lamp\"\nkind = \"point\"\n",
            "lights[0].kind: a glTF light's kind comes from the file",
        ),
        ("[[lights]]\nnode = \"Lamp\"\n", "lights[0].kind: required"),
        (
            "[[lights]]\nkind = \"point\"\nnode = \"Lamp\"\n",
            "lights[0].node: only applies with `lights[0].gltf`",
        ),
    ] {
        let p = common::write(d, "bad.toml", &scene(lights));
        let (code, _, err) =
            common::impasto(&["render", p.to_str().unwrap(), "--frames", "1", "-q"]);
        assert_eq!(code, 2, "{want}: {err}");
        assert!(err.contains(want), "want `{want}` in: {err}");
    }
}
