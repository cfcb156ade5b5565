//! Orthographic cameras: known pixel extents and depths, stroke sizes that do not change
//! with depth, preflight of the TOML keys, and the glTF sample's orthographic camera.

mod common;

use std::path::Path;

use common::*;
use impasto::render::{RenderOptions, Renderer};
use impasto::scene::Scene;

fn renderer(dir: &Path, toml: &str) -> Renderer {
    let p = write(dir, "scene.toml", toml);
    Renderer::new(Scene::load(&p).unwrap()).unwrap()
}

/// A 200×100 canvas looking down −Z from `[0, 0, 5]` through an orthographic camera
/// `view_height` units tall.
fn ortho_header(view_height: f32) -> String {
    header(200, 100, (1, 1)).replace(
        "fov = 40\n",
        &format!("projection = \"orthographic\"\nview_height = {view_height}\n"),
    )
}

/// The columns and rows of `zbuf` that a surface covers: (first, last) of each.
fn covered_extent(zbuf: &impasto::visibility::DepthBuffer) -> ((u32, u32), (u32, u32)) {
    let (mut x0, mut x1, mut y0, mut y1) = (u32::MAX, 0, u32::MAX, 0);
    for y in 0..zbuf.height {
        for x in 0..zbuf.width {
            if zbuf.covered(x, y) {
                (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
            }
        }
    }
    ((x0, x1), (y0, y1))
}

#[test]
fn a_two_unit_quad_fills_a_view_two_units_tall() {
    let dir = tempfile::tempdir().unwrap();
    // From −1 to 1 in x and y at z = 0; the view is 2 units tall, so 50 px a unit.
    write(dir.path(), "sq.obj", &square_obj(0.0, 0.0, 0.0, 2.0, 4));
    let r = renderer(
        dir.path(),
        &(ortho_header(2.0) + &object("sq", "sq.obj", 40.0, "")),
    );
    let cam = r.camera(1);
    assert!(cam.is_orthographic());
    assert!((cam.focal_px() - 50.0).abs() < 1e-5);
    let zbuf = r.depth_buffer(1).unwrap();
    // Every row, and the middle 100 of the 200 columns.
    assert_eq!(covered_extent(&zbuf), ((50, 149), (0, 99)));
    assert!((zbuf.at(100, 50).unwrap() - 5.0).abs() < 1e-5);
    // The same quad twice as far away is exactly as big (a perspective camera's is not).
    write(dir.path(), "far.obj", &square_obj(0.0, 0.0, -5.0, 2.0, 4));
    let far = renderer(
        dir.path(),
        &(ortho_header(2.0) + &object("sq", "far.obj", 40.0, "")),
    );
    let zfar = far.depth_buffer(1).unwrap();
    assert_eq!(covered_extent(&zfar), ((50, 149), (0, 99)));
    assert!((zfar.at(100, 50).unwrap() - 10.0).abs() < 1e-5);
    // A 4-unit view halves it.
    let wide = renderer(
        dir.path(),
        &(ortho_header(4.0) + &object("sq", "sq.obj", 40.0, "")),
    );
    assert_eq!(
        covered_extent(&wide.depth_buffer(1).unwrap()),
        ((75, 124), (25, 74))
    );
    // The painting covers what the depth buffer does (strokes overhang a little).
    let (s, _) = r.stroke_stream(1, &RenderOptions::default()).unwrap();
    assert!(s.strokes.len() > 100);
    for t in &s.strokes {
        let p = t.points[0].pos;
        assert!(
            (49.0..151.0).contains(&p.x) && (-1.0..101.0).contains(&p.y),
            "{p:?}"
        );
    }
}

#[test]
fn orthographic_depth_is_linear_across_a_sloped_face() {
    // A quad whose depth changes along x: z = x/2 for x in [−1, 1].
    let dir = tempfile::tempdir().unwrap();
    write(
        dir.path(),
        "slope.obj",
        "v -1 -1 -0.5\nv 1 -1 0.5\nv 1 1 0.5\nv -1 1 -0.5\nf 1 2 3 4\n",
    );
    let r = renderer(
        dir.path(),
        &(ortho_header(2.0) + &object("s", "slope.obj", 40.0, "")),
    );
    let zbuf = r.depth_buffer(1).unwrap();
    for x in [52u32, 70, 99, 100, 131, 147] {
        // Pixel centre x + 0.5 is scene x = (x + 0.5 − 100) / 50, at depth 5 − x/2.
        let sx = (x as f32 + 0.5 - 100.0) / 50.0;
        let want = 5.0 - 0.5 * sx;
        let got = zbuf.at(x as i32, 30).unwrap();
        assert!(
            (got - want).abs() < 1e-4,
            "column {x}: depth {got}, want {want}"
        );
    }
}

/// Stroke widths of objects `near` (id 0) and `far` (id 1).
fn widths_by_object(r: &Renderer) -> (Vec<f32>, Vec<f32>) {
    let (s, _) = r.stroke_stream(1, &RenderOptions::default()).unwrap();
    let of = |o: u64| -> Vec<f32> {
        s.strokes
            .iter()
            .filter(|t| t.id >> 32 == o)
            .map(|t| t.width)
            .collect()
    };
    (of(0), of(1))
}

#[test]
fn stroke_pixel_width_does_not_change_with_depth() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "near.obj", &square_obj(-0.6, 0.0, 0.0, 1.0, 2));
    write(dir.path(), "far.obj", &square_obj(0.6, 0.0, -3.0, 1.0, 2));
    let fixed = "width = { mean = 0.08, std = 0.0 }";
    let objects = |h: String| {
        h + &object("near", "near.obj", 60.0, "").replace(
            "width = { mean = 0.08, std = 0.01, min = 0.02, max = 0.2 }",
            fixed,
        ) + &object("far", "far.obj", 60.0, "").replace(
            "width = { mean = 0.08, std = 0.01, min = 0.02, max = 0.2 }",
            fixed,
        )
    };
    let ortho = renderer(dir.path(), &objects(ortho_header(3.0)));
    let (near, far) = widths_by_object(&ortho);
    assert!(
        near.len() > 20 && far.len() > 20,
        "{} {}",
        near.len(),
        far.len()
    );
    // 0.08 units at 100/3 px a unit, at depth 5 and at depth 8 alike.
    for w in near.iter().chain(&far) {
        assert!((w - 0.08 * 100.0 / 3.0).abs() < 1e-3, "{w}");
    }
    // Through a perspective camera the far strokes are narrower by 5/8.
    let persp = renderer(dir.path(), &objects(header(200, 100, (1, 1))));
    let (near, far) = widths_by_object(&persp);
    let mean = |v: &[f32]| v.iter().sum::<f32>() / v.len() as f32;
    let ratio = mean(&far) / mean(&near);
    assert!((ratio - 5.0 / 8.0).abs() < 1e-3, "{ratio}");
}

#[test]
fn orthographic_keys_are_checked_in_preflight() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "sq.obj", &square_obj(0.0, 0.0, 0.0, 1.0, 2));
    let obj = object("sq", "sq.obj", 40.0, "");
    let cases = [
        (
            header(64, 64, (1, 1)).replace("fov = 40\n", "projection = \"orthographic\"\n"),
            "camera.view_height: projection = \"orthographic\" needs",
        ),
        (
            ortho_header(-1.0),
            "camera.view_height: -1 must be a positive",
        ),
        (
            header(64, 64, (1, 1)) + "view_height = 2\n",
            "camera.view_height: only applies with projection = \"orthographic\"",
        ),
        (
            ortho_header(2.0) + "[[camera.keys]]\nframe = 1\nfov = 30\n",
            "camera.keys[0].fov: an orthographic camera has no field of view",
        ),
        (
            header(64, 64, (1, 1)).replace("fov = 40\n", "projection = \"fisheye\"\n"),
            "fisheye",
        ),
    ];
    for (i, (head, want)) in cases.iter().enumerate() {
        let scene = write(dir.path(), &format!("s{i}.toml"), &(head.clone() + &obj));
        let (code, _, err) = impasto(&["render", scene.to_str().unwrap(), "-q"]);
        assert_eq!(code, 2, "{want}: {err}");
        assert!(err.contains(want), "want `{want}` in: {err}");
    }
    // The problems are reported together.
    let both =
        ortho_header(-1.0).replace("fov = 40", "") + "[[camera.keys]]\nframe = 1\nfov = 30\n";
    let scene = write(dir.path(), "both.toml", &(both + &obj));
    let (code, _, err) = impasto(&["render", scene.to_str().unwrap(), "-q"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("view_height: -1") && err.contains("keys[0].fov"),
        "{err}"
    );
}

#[test]
fn the_cameras_sample_renders_through_its_orthographic_camera() {
    let Some(data) = shared_data() else {
        return;
    };
    let src = data.join("gltf/Cameras/Cameras.gltf");
    // nodes[2] holds cameras[1]: xmag = ymag = 1 at (0.5, 0.5, 3), so the view spans
    // x and y from −0.5 to 1.5 and the square canvas (aspect xmag / ymag) has 640 px a
    // unit. The unit square, turned 45° about X, spans x 0–1 and y 0–0.707.
    let scene = impasto::shot::shot_scene(&src, Some("nodes[2]")).unwrap();
    assert_eq!(
        (scene.file.canvas.width, scene.file.canvas.height),
        (1280, 1280)
    );
    let r = Renderer::new(scene).unwrap();
    let cam = r.camera(1);
    assert!(cam.is_orthographic() && (cam.focal_px() - 640.0).abs() < 1e-3);
    let ((x0, x1), (y0, y1)) = covered_extent(&r.depth_buffer(1).unwrap());
    let near = |a: u32, b: f32| (a as f32 - b).abs() <= 1.0;
    assert!(
        near(x0, 320.0) && near(x1, 959.0) && near(y0, 507.5) && near(y1, 959.0),
        "{:?}",
        ((x0, x1), (y0, y1))
    );
    // From the command line, by node name; the perspective camera stays the default.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o.####.png");
    let (code, _, err) = impasto(&[
        "render",
        src.to_str().unwrap(),
        "--camera",
        "nodes[2]",
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(code, 0, "{err}");
    let img = image::open(dir.path().join("o.0001.png"))
        .unwrap()
        .to_rgb8();
    // White paint (the glTF default material) on the beige ground (about 206, 196, 175).
    let painted = |x: u32, y: u32| img.get_pixel(x, y).0[2] > 215;
    assert!(painted(640, 740) && painted(400, 600) && painted(900, 900));
    assert!(!painted(640, 300) && !painted(200, 740) && !painted(1100, 740));
}
