//! The preview paints the final render's strokes: same ids, same order, scaled geometry;
//! its reusable-tile compositor equals the production one; bad options are named.

use std::collections::BTreeSet;
use std::process::Command;

use impasto::camera::Camera;
use impasto::preview::{Preview, PreviewOptions, TilePainter};
use impasto::render::{RenderOptions, Renderer};
use impasto::scene::Scene;

fn demo(dir: &std::path::Path, w: u32, h: u32) -> std::path::PathBuf {
    let opts = impasto::demo::DemoOptions {
        width: w,
        height: h,
        ..Default::default()
    };
    impasto::demo::write_demo(dir, &opts).unwrap()
}

fn preview(scene: &std::path::Path, scale: f32) -> Preview {
    let opts = PreviewOptions {
        scale,
        ..Default::default()
    };
    Preview::new(Scene::load(scene).unwrap(), opts).unwrap()
}

#[test]
fn preview_paints_the_final_frames_stroke_ids_in_the_same_order() {
    let dir = tempfile::tempdir().unwrap();
    let scene = demo(dir.path(), 480, 270);
    let renderer = Renderer::new(Scene::load(&scene).unwrap()).unwrap();
    for frame in [1, 5] {
        let (fin, _) = renderer
            .stroke_stream(frame, &RenderOptions::default())
            .unwrap();
        let p = preview(&scene, 1.0);
        let (pre, _) = p.stream(frame, None, None).unwrap();
        assert!(
            fin.strokes.len() > 500,
            "frame {frame}: {}",
            fin.strokes.len()
        );
        let a: Vec<u64> = fin.strokes.iter().map(|s| s.id).collect();
        let b: Vec<u64> = pre.strokes.iter().map(|s| s.id).collect();
        assert_eq!(a, b, "frame {frame}: same strokes in the same order");
        // Same geometry and colour; only the model differs.
        assert_eq!(fin.strokes, pre.strokes);
        assert!(pre.brushes.iter().all(|b| b.model == "stamp"));
        assert!(fin.brushes.iter().any(|b| b.model != "stamp"));
    }
}

#[test]
fn scale_keeps_the_stroke_set_and_scales_geometry() {
    let dir = tempfile::tempdir().unwrap();
    let scene = demo(dir.path(), 480, 270);
    let full = preview(&scene, 1.0).stream(3, None, None).unwrap().0;
    let half = preview(&scene, 0.5).stream(3, None, None).unwrap().0;
    assert_eq!((half.width, half.height), (240, 135));
    let ids =
        |s: &impasto::stream::StrokeStream| s.strokes.iter().map(|s| s.id).collect::<Vec<_>>();
    assert_eq!(ids(&full), ids(&half));
    for (f, h) in full.strokes.iter().zip(&half.strokes) {
        assert!((h.width - f.width * 0.5).abs() <= 1e-4 * f.width.max(1.0));
        for (p, q) in f.points.iter().zip(&h.points) {
            assert!((q.pos - p.pos * 0.5).length() < 1e-3);
        }
    }
}

#[test]
fn a_scaled_camera_projects_to_the_scaled_strokes() {
    // Verifies the premise of `--scale`: projecting with a half-size camera gives half the
    // pixel coordinates and half the widths (widths come from projection).
    let dir = tempfile::tempdir().unwrap();
    let scene = demo(dir.path(), 480, 270);
    let r = Renderer::new(Scene::load(&scene).unwrap()).unwrap();
    let cam = r.camera(3);
    let small = Camera::look_at(
        cam.eye,
        cam.target,
        cam.up,
        cam.fov_y.to_degrees(),
        cam.near,
        240,
        135,
    );
    let opts = RenderOptions::default();
    let (full, _) = r.stroke_stream(3, &opts).unwrap();
    let (half, _) = r.stroke_stream_with_camera(3, &opts, &small).unwrap();
    assert_eq!((half.width, half.height), (240, 135));
    let by_id: std::collections::HashMap<u64, &impasto::strokes::Stroke> =
        full.strokes.iter().map(|s| (s.id, s)).collect();
    let mut matched = 0;
    for h in &half.strokes {
        let Some(f) = by_id.get(&h.id) else { continue };
        matched += 1;
        assert!(
            (h.width - f.width * 0.5).abs() <= 1e-3 * f.width.max(1.0),
            "{} vs {}",
            h.width,
            f.width
        );
        for (p, q) in f.points.iter().zip(&h.points) {
            assert!(
                (q.pos - p.pos * 0.5).length() < 1e-2,
                "{:?} vs {:?}",
                q.pos,
                p.pos
            );
        }
    }
    // The depth buffer's resolution changes a few borderline visibility decisions, which
    // is why the preview scales the full-size strokes instead.
    let a: BTreeSet<u64> = full.strokes.iter().map(|s| s.id).collect();
    let b: BTreeSet<u64> = half.strokes.iter().map(|s| s.id).collect();
    assert!(
        matched as f64 >= 0.95 * a.len() as f64,
        "{matched} of {}",
        a.len()
    );
    assert!(a.symmetric_difference(&b).count() as f64 <= 0.05 * a.len() as f64);
}

#[test]
fn reused_tiles_paint_exactly_what_the_compositor_paints() {
    let dir = tempfile::tempdir().unwrap();
    let scene = demo(dir.path(), 320, 180);
    let p = preview(&scene, 1.0);
    let mut painter = TilePainter::new(48);
    for frame in [2, 6] {
        let (stream, _) = p.stream(frame, None, None).unwrap();
        painter.paint(&stream).unwrap();
        let ours = painter.to_canvas();
        let theirs = impasto::composite::paint(&stream, &Default::default()).unwrap();
        assert_eq!(ours.pigment, theirs.pigment, "frame {frame}");
        assert_eq!(ours.volume, theirs.volume);
        assert_eq!(ours.height, theirs.height);
        assert_eq!(ours.coverage, theirs.coverage);
        assert_eq!(ours.depth, theirs.depth);
        let img = painter.to_rgb8();
        assert_eq!(
            img,
            theirs.to_srgb8(),
            "window pixels match the canvas colour"
        );
    }
}

#[test]
fn bad_options_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let scene = demo(dir.path(), 64, 36);
    let load = || Scene::load(&scene).unwrap();
    let e = Preview::new(
        load(),
        PreviewOptions {
            scale: 0.0,
            ..Default::default()
        },
    )
    .err()
    .unwrap()
    .to_string();
    assert!(e.contains("scale 0") && e.contains("(0, 4]"), "{e}");
    let e = Preview::new(
        load(),
        PreviewOptions {
            brush_model: "crayon".into(),
            ..Default::default()
        },
    )
    .err()
    .unwrap()
    .to_string();
    assert!(e.contains("`crayon`") && e.contains("stamp"), "{e}");
}

#[test]
fn cli_writes_a_scaled_preview_and_rejects_a_frame_outside_the_scene() {
    let dir = tempfile::tempdir().unwrap();
    let scene = demo(dir.path(), 320, 180);
    let out = dir.path().join("p.png");
    let o = Command::new(env!("CARGO_BIN_EXE_impasto"))
        .args([
            "preview",
            scene.to_str().unwrap(),
            "--frame",
            "4",
            "--scale",
            "0.5",
            "-o",
        ])
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("frame 4:") && err.contains("strokes"), "{err}");
    let img = image::open(&out).unwrap().to_rgb8();
    assert_eq!(img.dimensions(), (160, 90));
    let ground = image::Rgb([214u8, 204, 182]);
    let painted = img
        .pixels()
        .filter(|p| p.0.iter().zip(ground.0).any(|(a, b)| a.abs_diff(b) > 24))
        .count();
    assert!(painted > 160 * 90 / 4, "painted pixels {painted}");

    let o = Command::new(env!("CARGO_BIN_EXE_impasto"))
        .args(["preview", scene.to_str().unwrap(), "--frame", "99", "-o"])
        .arg(dir.path().join("q.png"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("frame 99 is outside") && err.contains("1-12"),
        "{err}"
    );
    assert!(!dir.path().join("q.png").exists());
}
