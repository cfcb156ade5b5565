//! The docs' example scenes render, so the examples in the guide always run.

mod common;

use std::path::Path;

use common::{impasto, shared_data};

fn docs() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/docs"))
}

#[test]
fn first_scene_example_renders_with_the_demo_meshes() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (code, _, err) = impasto(&["demo", "--out", d.to_str().unwrap(), "--no-render", "-q"]);
    assert_eq!(code, 0, "{err}");
    std::fs::copy(
        docs().join("examples/first-scene.toml"),
        d.join("first-scene.toml"),
    )
    .unwrap();
    let (code, _, err) = impasto(&["render", d.join("first-scene.toml").to_str().unwrap(), "-q"]);
    assert_eq!(code, 0, "{err}");
    for f in 1..=2 {
        let img = image::open(d.join(format!("frames/first.{f:04}.png")))
            .unwrap()
            .to_rgb8();
        assert_eq!(img.dimensions(), (480, 270));
        // Something was painted: the apple's reds differ from the ground.
        let red = img
            .pixels()
            .filter(|p| p.0[0] as i32 > p.0[1] as i32 + 60)
            .count();
        assert!(red > 2000, "frame {f}: only {red} red pixels");
    }
}

/// Renders frame 1 of docs/examples/`name` (which needs ../shared/data) as it is written.
fn render_first_frame(name: &str) {
    let Some(_) = shared_data() else { return };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("frame.png");
    let scene = docs().join("examples").join(name);
    let (code, _, err) = impasto(&[
        "render",
        scene.to_str().unwrap(),
        "--frames",
        "1",
        "-o",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(code, 0, "{name}: {err}");
    assert!(out.exists(), "{name}: no frame written");
}

#[test]
fn walk_sequence_example_renders_its_first_frame() {
    render_first_frame("walk-sequence.toml");
}

#[test]
fn walk_gltf_example_renders_its_first_frame() {
    render_first_frame("walk-gltf.toml");
}

/// Renders docs/examples/`name` at 160×120: the scene text with its canvas shrunk and
/// its relative paths made absolute, written to a temporary folder.
fn render_example_small(name: &str) -> image::RgbImage {
    let ex = docs().join("examples");
    let text = std::fs::read_to_string(ex.join(name)).unwrap();
    let base = format!("\"{}/", ex.display());
    let text = text
        .replace("width = 640", "width = 160")
        .replace("height = 480", "height = 120")
        .replace("\"../", &format!("{base}../"))
        .replace("\"maps/", &format!("{base}maps/"));
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join(name);
    std::fs::write(&scene, text).unwrap();
    let out = dir.path().join("x.####.png");
    let (code, _, err) = impasto(&[
        "render",
        scene.to_str().unwrap(),
        "--frames",
        "1",
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(code, 0, "{name}: {err}");
    let img = image::open(dir.path().join("x.0001.png"))
        .unwrap()
        .to_rgb8();
    assert_eq!(img.dimensions(), (160, 120), "{name}");
    img
}

/// How many pixels differ from the top-left one (the bare ground) by more than 40.
fn painted(img: &image::RgbImage) -> usize {
    let g = img.get_pixel(0, 0).0;
    img.pixels()
        .filter(|p| {
            (0..3)
                .map(|c| (p.0[c] as i32 - g[c] as i32).abs())
                .sum::<i32>()
                > 40
        })
        .count()
}

#[test]
fn layers_example_renders_small() {
    let Some(_) = shared_data() else { return };
    let img = render_example_small("layers.toml");
    assert!(painted(&img) > 2000, "{} painted pixels", painted(&img));
}

#[test]
fn maps_example_renders_small() {
    let Some(_) = shared_data() else { return };
    let img = render_example_small("maps.toml");
    // The blue-grey backdrop covers much of the frame.
    let blue = img
        .pixels()
        .filter(|p| p.0[2] as i32 > p.0[0] as i32 + 20)
        .count();
    assert!(blue > 3000, "{blue} backdrop pixels");
}

#[test]
fn docs_link_to_files_that_exist() {
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let mut checked = 0;
    for entry in std::fs::read_dir(docs()).unwrap().flatten() {
        let p = entry.path();
        if p.extension().is_some_and(|e| e == "md") {
            let text = std::fs::read_to_string(&p).unwrap();
            for link in text.split("](").skip(1).filter_map(|s| s.split(')').next()) {
                if link.starts_with("http") || link.starts_with('#') {
                    continue;
                }
                let target = docs().join(link.split('#').next().unwrap());
                assert!(target.exists(), "{}: broken link {link}", p.display());
                checked += 1;
            }
            let name = p.file_name().unwrap().to_str().unwrap();
            assert!(
                readme.contains(&format!("docs/{name}")),
                "README does not link docs/{name}"
            );
        }
    }
    assert!(checked > 5);
}

/// Renders docs/examples/`name` (one of the art-direction examples) at a quarter of its
/// canvas size: the scene text with its `[canvas]` shrunk and its relative paths made
/// absolute, written to a temporary folder. Returns the picture and the stderr.
fn render_art_example_quarter(name: &str) -> (image::RgbImage, String) {
    let ex = docs().join("examples");
    let text = std::fs::read_to_string(ex.join(name)).unwrap();
    let mut size = (0, 0);
    let text: String = text
        .lines()
        .map(|l| {
            let n = |k: &str| l.strip_prefix(k).and_then(|v| v.trim().parse::<u32>().ok());
            if let Some(w) = n("width = ") {
                size.0 = w / 4;
                format!("width = {}", w / 4)
            } else if let Some(h) = n("height = ") {
                size.1 = h / 4;
                format!("height = {}", h / 4)
            } else {
                l.replace("\"../", &format!("\"{}/../", ex.display()))
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join(name);
    std::fs::write(&scene, text).unwrap();
    let out = dir.path().join("x.####.png");
    let (code, _, err) = impasto(&[
        "render",
        scene.to_str().unwrap(),
        "--frames",
        "1",
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(code, 0, "{name}: {err}");
    let img = image::open(dir.path().join("x.0001.png"))
        .unwrap()
        .to_rgb8();
    assert_eq!(img.dimensions(), size, "{name}");
    (img, err)
}

/// Mean colour of the `w × h` block at `(x, y)`.
fn block_mean(img: &image::RgbImage, (x, y, w, h): (u32, u32, u32, u32)) -> [f64; 3] {
    let mut s = [0.0; 3];
    for j in y..y + h {
        for i in x..x + w {
            for (k, v) in s.iter_mut().enumerate() {
                *v += img.get_pixel(i, j).0[k] as f64;
            }
        }
    }
    s.map(|v| v / (w * h) as f64)
}

#[test]
fn follow_form_example_renders_traced_strokes_on_spot() {
    let Some(_) = shared_data() else { return };
    let (img, _) = render_art_example_quarter("follow-form.toml");
    let g = img.get_pixel(0, 0).0;
    let painted = img
        .pixels()
        .filter(|p| {
            (0..3)
                .map(|c| (p.0[c] as i32 - g[c] as i32).abs())
                .sum::<i32>()
                > 40
        })
        .count();
    assert!(painted > 1500, "only {painted} painted pixels");
}

#[test]
fn cornell_example_renders_its_mtl_colours_with_missing_textures_as_warnings() {
    let Some(_) = shared_data() else { return };
    let (img, err) = render_art_example_quarter("cornell.toml");
    // The MTL names textures that do not exist: warnings, not errors.
    assert!(
        err.contains("warning") && err.contains("dummy_texture.png"),
        "{err}"
    );
    let (w, h) = img.dimensions();
    let left = block_mean(&img, (2, h / 3, w / 12, h / 3));
    let right = block_mean(&img, (w - 2 - w / 12, h / 3, w / 12, h / 3));
    assert!(
        left[0] > 2.0 * left[1] && left[0] > 2.0 * left[2],
        "left wall {left:?}"
    );
    assert!(
        right[1] > 2.0 * right[0] && right[1] > 2.0 * right[2],
        "right wall {right:?}"
    );
}

#[test]
fn background_example_renders_a_painted_gradient() {
    let Some(_) = shared_data() else { return };
    let (img, _) = render_art_example_quarter("background.toml");
    let (w, h) = img.dimensions();
    let top = block_mean(&img, (0, 0, w / 4, 4));
    let bottom = block_mean(&img, (0, h - 4, w / 4, 4));
    assert!(top[2] > top[0] + 30.0, "sky is not blue: {top:?}");
    assert!(
        bottom[0] > bottom[2] + 30.0,
        "ground is not warm: {bottom:?}"
    );
}
