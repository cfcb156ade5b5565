//! Resolution independence (issue 17): with `[canvas] reference_resolution`, a 4K final
//! shows the painting its 1080p look-dev render shows.
//!
//! The Spot scene (`scenes/spot.toml`, 1920×1080, about 20,000 strokes) is rendered at
//! 1920×1080 and at 3840×2160 with `reference_resolution = [1920, 1080]`; the 4K frame,
//! resampled to 1080p by `impasto compare --resize`, must give SSIM ≥ 0.85 (the issue's
//! bound) and, over the cow, ≥ 0.93 (measured 0.98 with the reference, 0.89 without:
//! the grain, relief slopes and bristle spacing then stay per output pixel, so the 4K
//! relief is half as steep and twice as fine). Needs `../shared/data`.

mod common;

use std::path::{Path, PathBuf};

use impasto::compare::{compare_files, CompareOptions};

/// `scenes/spot.toml` at `width × height` (with `reference` as its reference
/// resolution), its mesh path made absolute and its output in `dir`.
fn spot(dir: &Path, name: &str, size: (u32, u32), reference: Option<[u32; 2]>) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("scenes/spot.toml")).unwrap();
    let mut v: toml::Table = toml::from_str(&text).unwrap();
    v.insert(
        "output".into(),
        dir.join(format!("{name}.####.png"))
            .display()
            .to_string()
            .into(),
    );
    let canvas = v["canvas"].as_table().cloned().unwrap();
    let mut canvas = canvas;
    canvas.insert("width".into(), (size.0 as i64).into());
    canvas.insert("height".into(), (size.1 as i64).into());
    if let Some([w, h]) = reference {
        canvas.insert(
            "reference_resolution".into(),
            toml::Value::Array(vec![(w as i64).into(), (h as i64).into()]),
        );
    }
    v.insert("canvas".into(), canvas.into());
    let objects = v["objects"].as_array_mut().unwrap();
    for o in objects {
        let t = o.as_table_mut().unwrap();
        let mesh = root.join("scenes").join(t["mesh"].as_str().unwrap());
        t.insert("mesh".into(), mesh.display().to_string().into());
    }
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, toml::to_string(&v).unwrap()).unwrap();
    path
}

fn render(scene: &Path) {
    let (code, _, err) = common::impasto(&[
        "render",
        scene.to_str().unwrap(),
        "--frames",
        "1",
        "--quiet",
    ]);
    assert_eq!(code, 0, "render {} failed: {err}", scene.display());
}

/// The SSIM of `candidate` (resampled) against `reference`, whole and over `crop`
/// (`x, y, w, h` in the reference's pixels).
fn ssim(reference: &Path, candidate: &Path, crop: (u32, u32, u32, u32)) -> (f64, f64) {
    let opts = CompareOptions {
        resize: true,
        ..Default::default()
    };
    let whole = compare_files(reference, candidate, &opts)
        .unwrap()
        .report
        .ssim;
    let dir = reference.parent().unwrap();
    let cut = |p: &Path, scale: u32, name: &str| {
        let img = image::open(p).unwrap();
        let (x, y, w, h) = crop;
        let c = img.crop_imm(x * scale, y * scale, w * scale, h * scale);
        let out = dir.join(name);
        c.save(&out).unwrap();
        out
    };
    let a = cut(reference, 1, "crop-ref.png");
    let b = cut(candidate, 2, "crop-cand.png");
    let part = compare_files(&a, &b, &opts).unwrap().report.ssim;
    (whole, part)
}

#[test]
fn a_4k_render_with_a_reference_resolution_matches_the_1080p_render() {
    let Some(_) = common::shared_data() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let hd = spot(dir.path(), "hd", (1920, 1080), None);
    let uhd = spot(dir.path(), "uhd", (3840, 2160), Some([1920, 1080]));
    render(&hd);
    render(&uhd);
    // The cow's back and a dark patch, well inside the silhouette.
    let (whole, cow) = ssim(
        &dir.path().join("hd.0001.png"),
        &dir.path().join("uhd.0001.png"),
        (800, 400, 500, 350),
    );
    eprintln!("4K (reference 1080p) against 1080p: SSIM {whole:.4}, over the cow {cow:.4}");
    assert!(whole >= 0.85, "SSIM {whole} (at least 0.85)");
    assert!(cow >= 0.93, "SSIM over the cow {cow} (at least 0.93)");
}

#[test]
fn a_reference_equal_to_the_canvas_changes_no_byte() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = common::write(
        dir.path(),
        "sq.obj",
        &common::square_obj(0.0, 0.0, 0.0, 2.0, 4),
    );
    let body = common::object(
        "sq",
        &mesh.display().to_string(),
        200.0,
        "brush = \"round-oil\"",
    )
    .replace("brush = \"stamp\"\n", "");
    let plain = common::header(160, 120, (1, 1)).replace("out/f.", "plain.") + &body;
    let same = common::header(160, 120, (1, 1))
        .replace("out/f.", "same.")
        .replace(
            "height = 120\n",
            "height = 120\nreference_resolution = [160, 120]\n",
        )
        + &body;
    for (name, text) in [("plain.toml", &plain), ("same.toml", &same)] {
        render(&common::write(dir.path(), name, text));
    }
    let a = std::fs::read(dir.path().join("plain.0001.png")).unwrap();
    let b = std::fs::read(dir.path().join("same.0001.png")).unwrap();
    assert!(
        a == b,
        "a reference resolution equal to the canvas changed the frame"
    );
}

#[test]
fn a_bad_reference_resolution_names_its_key() {
    let dir = tempfile::tempdir().unwrap();
    let text = common::header(64, 64, (1, 1)).replace(
        "height = 64\n",
        "height = 64\nreference_resolution = [0, 1080]\n",
    );
    let scene = common::write(dir.path(), "bad.toml", &text);
    let (code, _, err) = common::impasto(&["render", scene.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("canvas.reference_resolution"), "{err}");
}
