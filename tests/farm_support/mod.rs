//! A small animated scene for the farm tests, and helpers to compare rendered frames.
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

#[path = "../common/mod.rs"]
mod common;
pub use common::*;

/// The frames of [`animated_scene`].
pub const FRAMES: (i64, i64) = (1, 24);

/// Writes an animated scene into `dir` and returns its path: an orbiting camera, a
/// back square that turns and slides on transform keys, and a front square whose mesh
/// is an OBJ sequence (one file per frame, `wave_NN.obj`) moving across it, so frames
/// differ through the camera, the transform and the sequence. `density` is strokes per
/// square unit; `(w, h)` the canvas.
pub fn animated_scene(dir: &Path, w: u32, h: u32, density: f32) -> PathBuf {
    write(dir, "back.obj", &square_obj(0.0, 0.0, -0.5, 2.4, 6));
    for f in FRAMES.0..=FRAMES.1 {
        let x = -0.6 + 0.05 * f as f32;
        write(
            dir,
            &format!("wave_{f:02}.obj"),
            &square_obj(x, 0.1, 0.4, 0.9, 4),
        );
    }
    let toml = header(w, h, FRAMES)
        + "[camera.orbit]\nradius = 5\nheight = 0.5\nstart_angle = -20\ndegrees_per_frame = 1.5\n"
        + &object(
            "back",
            "back.obj",
            density,
            "transform = { keys = [{ frame = 1, rotate = [0, 0, 0] }, { frame = 24, translate = [0.3, -0.2, 0], rotate = [0, 0, 25] }] }",
        )
        + &object("wave", "back.obj", density, "")
            .replace("mesh = \"back.obj\"", "sequence = \"wave_{frame:02}.obj\"")
            .replace("[200, 60, 40]", "[40, 90, 200]");
    write(dir, "scene.toml", &toml)
}

/// Every regular file under `dir` (recursively), by path relative to `dir`, with its
/// bytes.
pub fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    fn walk(root: &Path, d: &Path, out: &mut BTreeMap<String, Vec<u8>>) {
        let Ok(rd) = std::fs::read_dir(d) else { return };
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                let rel = p.strip_prefix(root).unwrap().display().to_string();
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    walk(dir, dir, &mut out);
    out
}

/// Runs `impasto render` with `args`, asserting success; returns stderr.
pub fn render_ok(args: &[&str]) -> String {
    let (code, _, err) = impasto(args);
    assert_eq!(code, 0, "impasto {args:?} failed: {err}");
    err
}

/// The output pattern `dir/f.####.png` as a string.
pub fn pattern(dir: &Path) -> String {
    dir.join("f.####.png").display().to_string()
}
