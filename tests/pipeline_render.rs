//! End-to-end pipeline behaviour: stickiness, occlusion, determinism, object
//! independence, and recognisable renders of the shared test meshes.

mod common;

use std::path::Path;

use common::*;
use impasto::render::{RenderOptions, Renderer};
use impasto::scene::Scene;

fn renderer(dir: &Path, toml: &str) -> Renderer {
    let p = write(dir, "scene.toml", toml);
    Renderer::new(Scene::load(&p).unwrap()).unwrap()
}

#[test]
fn strokes_stick_to_a_translating_mesh() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "sq.obj", &square_obj(0.0, 0.0, 0.0, 1.0, 4));
    let toml = header(320, 240, (1, 2))
        + &object(
            "sq",
            "sq.obj",
            30.0,
            "transform = { keys = [{ frame = 1, translate = [0, 0, 0] }, { frame = 2, translate = [0.3, -0.2, 0] }] }",
        );
    let r = renderer(dir.path(), &toml);
    let (a, _) = r.stroke_stream(1, &RenderOptions::default()).unwrap();
    let (b, _) = r.stroke_stream(2, &RenderOptions::default()).unwrap();
    assert!(a.strokes.len() > 10);
    // The plane is at depth 5 facing the camera: a translation (dx, dy) projects to
    // exactly (f·dx/5, −f·dy/5) pixels.
    let f = r.camera(1).focal_px();
    let (dx, dy) = (f * 0.3 / 5.0, -f * -0.2 / 5.0);
    let mut matched = 0;
    for s in &a.strokes {
        let Some(t) = b.strokes.iter().find(|t| t.id == s.id) else {
            continue;
        };
        for (p, q) in s.points.iter().zip(&t.points) {
            assert!(
                (q.pos.x - p.pos.x - dx).abs() < 1e-2 && (q.pos.y - p.pos.y - dy).abs() < 1e-2,
                "{:?} -> {:?}",
                p.pos,
                q.pos
            );
        }
        assert_eq!(s.color, t.color);
        assert_eq!(s.seed, t.seed);
        matched += 1;
    }
    assert!(matched > 10, "only {matched} strokes in both frames");
}

#[test]
fn occluded_particles_are_culled() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "front.obj", &square_obj(0.0, 0.0, 1.0, 0.8, 2));
    write(dir.path(), "back.obj", &square_obj(0.0, 0.0, 0.0, 2.0, 4));
    let toml = header(320, 240, (1, 1))
        + &object("front", "front.obj", 40.0, "")
        + &object("back", "back.obj", 40.0, "");
    let r = renderer(dir.path(), &toml);
    let (s, stats) = r.stroke_stream(1, &RenderOptions::default()).unwrap();
    assert!(stats.culled_hidden > 0);
    let cam = r.camera(1);
    // The front square spans ±0.4 at depth 4: anchors of back strokes must not fall inside it.
    let f = cam.focal_px();
    let half = f * 0.4 / 4.0;
    let back: Vec<_> = s.strokes.iter().filter(|t| t.id >> 32 == 1).collect();
    assert!(!back.is_empty());
    for t in back {
        // Strokes start at their particle (stroke_anchor = 0).
        let p = t.points[0].pos - glam::Vec2::new(160.0, 120.0);
        assert!(
            p.x.abs() > half - 1.5 || p.y.abs() > half - 1.5,
            "hidden back stroke painted at {p:?}"
        );
    }
    // Every front stroke survives: nothing occludes it.
    let front_particles = r.particles(0).len();
    let front_painted = s.strokes.iter().filter(|t| t.id >> 32 == 0).count();
    assert_eq!(front_painted, front_particles);
}

#[test]
fn editing_one_object_leaves_another_unchanged() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "a.obj", &square_obj(-0.6, 0.0, 0.0, 0.8, 2));
    write(dir.path(), "b.obj", &square_obj(0.6, 0.0, 0.0, 0.8, 2));
    let base = header(320, 240, (1, 1)) + &object("A", "a.obj", 50.0, "");
    let r1 = renderer(
        dir.path(),
        &(base.clone() + &object("B", "b.obj", 50.0, "")),
    );
    let b2 = object("B", "b.obj", 120.0, "").replace("[200, 60, 40]", "[20, 60, 240]");
    let r2 = renderer(dir.path(), &(base.clone() + &b2));
    let r3 = renderer(dir.path(), &base);
    let a_of = |r: &Renderer| {
        let (s, _) = r.stroke_stream(1, &RenderOptions::default()).unwrap();
        let mut v: Vec<_> = s.strokes.into_iter().filter(|t| t.id >> 32 == 0).collect();
        v.sort_by_key(|t| t.id);
        v
    };
    let a1 = a_of(&r1);
    assert!(!a1.is_empty());
    assert_eq!(
        a1,
        a_of(&r2),
        "changing B's density and colour changed A's strokes"
    );
    assert_eq!(a1, a_of(&r3), "removing B changed A's strokes");
    assert_eq!(r1.particles(0), r2.particles(0));
}

#[test]
fn same_seed_same_bytes_on_one_thread_and_many() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "a.obj", &square_obj(0.0, 0.0, 0.0, 1.5, 6));
    write(dir.path(), "b.obj", &square_obj(0.3, 0.2, 0.5, 0.8, 3));
    let toml = header(256, 192, (1, 1))
        + &object("A", "a.obj", 80.0, "")
        + &object("B", "b.obj", 80.0, "");
    let scene = write(dir.path(), "scene.toml", &toml);
    let mut outputs = Vec::new();
    for threads in ["1", "2", "5"] {
        let out = dir.path().join(format!("t{threads}.png"));
        let (code, _, err) = impasto(&[
            "render",
            scene.to_str().unwrap(),
            "--threads",
            threads,
            "-o",
            out.to_str().unwrap(),
            "--quiet",
        ]);
        assert_eq!(code, 0, "{err}");
        outputs.push(std::fs::read(out).unwrap());
    }
    assert!(
        outputs.windows(2).all(|w| w[0] == w[1]),
        "output depends on the thread count"
    );
    // A different seed gives a different painting.
    let other = write(
        dir.path(),
        "other.toml",
        &toml.replace("seed = 7", "seed = 8"),
    );
    let out = dir.path().join("seed8.png");
    let (code, _, err) = impasto(&[
        "render",
        other.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    assert_ne!(std::fs::read(out).unwrap(), outputs[0]);
}

/// Intersection over union of the painted mask and the mesh silhouette.
fn silhouette_iou(r: &Renderer, frame: i64) -> f64 {
    let (canvas, stream, _) = r.render(frame, &RenderOptions::default()).unwrap();
    assert!(
        stream.strokes.len() > 1000,
        "only {} strokes",
        stream.strokes.len()
    );
    let zbuf = r.depth_buffer(frame).unwrap();
    let (mut inter, mut union) = (0u64, 0u64);
    for y in 0..zbuf.height {
        for x in 0..zbuf.width {
            let painted = canvas.coverage[[y as usize, x as usize]] > 0.5;
            let mesh = zbuf.covered(x, y);
            inter += (painted && mesh) as u64;
            union += (painted || mesh) as u64;
        }
    }
    inter as f64 / union as f64
}

#[test]
fn spot_renders_as_a_recognisable_cow() {
    let Some(data) = shared_data() else { return };
    let dir = tempfile::tempdir().unwrap();
    let spot = data.join("meshes/spot/spot.obj");
    let toml = format!(
        "seed = 3\n[canvas]\nwidth = 480\nheight = 360\n[frames]\nstart = 1\nend = 1\n[camera]\nposition = [2.2, 0.6, 1.6]\nlook_at = [0, 0, 0.3]\nfov = 40\n[[lights]]\nkind = \"directional\"\ndirection = [-1, -1, -1]\n[render]\nstroke_anchor = 0.5\n[[objects]]\nname = \"spot\"\nmesh = \"{}\"\nbrush = \"stamp\"\ndensity = 9000\ncolor_source = \"texture\"\nwidth = {{ mean = 0.025, std = 0.004, min = 0.01, max = 0.05 }}\nlength = {{ mean = 0.05, std = 0.01, min = 0.02, max = 0.1 }}\n",
        spot.display()
    );
    let r = renderer(dir.path(), &toml);
    let iou = silhouette_iou(&r, 1);
    assert!(iou >= 0.9, "IoU of painted mask and silhouette = {iou:.3}");
    // Texture colours: Spot's texture is mostly light with dark patches; the painted cow
    // must show both, not one flat constant colour.
    let (canvas, _, _) = r.render(1, &RenderOptions::default()).unwrap();
    let mut lum: Vec<f32> = Vec::new();
    for ((y, x), c) in canvas.coverage.indexed_iter() {
        if *c > 0.9 {
            let p = canvas.pigment_at(y, x).to_linear_rgb();
            lum.push(0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]);
        }
    }
    lum.sort_by(f32::total_cmp);
    let (p10, p90) = (lum[lum.len() / 10], lum[lum.len() * 9 / 10]);
    assert!(
        p90 > 2.0 * p10,
        "texture colours should vary: p10 {p10}, p90 {p90}"
    );
}

#[test]
fn cesium_man_walk_renders_recognisably_on_three_frames() {
    let Some(data) = shared_data() else { return };
    let dir = tempfile::tempdir().unwrap();
    let seq = data.join("meshes/cesium-man-walk/cesium_man_{frame:03}.obj");
    let toml = format!(
        "seed = 5\n[canvas]\nwidth = 360\nheight = 480\n[frames]\nstart = 1\nend = 48\n[camera]\nposition = [2.6, 0.9, 2.6]\nlook_at = [0, 0.75, 0]\nfov = 40\n[[lights]]\nkind = \"directional\"\ndirection = [-1, -1, -1]\n[render]\nstroke_anchor = 0.5\n[[objects]]\nname = \"man\"\nsequence = \"{}\"\nframe_offset = -1\nbrush = \"stamp\"\ndensity = 30000\ncolor_source = \"texture\"\nwidth = {{ mean = 0.014, std = 0.002, min = 0.008, max = 0.03 }}\nlength = {{ mean = 0.025, std = 0.005, min = 0.01, max = 0.05 }}\n",
        seq.display()
    );
    let r = renderer(dir.path(), &toml);
    for frame in [1, 17, 33] {
        let iou = silhouette_iou(&r, frame);
        assert!(iou >= 0.9, "frame {frame}: IoU = {iou:.3}");
    }
}

/// Median stroke width of frame 1, in pixels.
fn median_width(r: &Renderer) -> f32 {
    let (s, _) = r.stroke_stream(1, &RenderOptions::default()).unwrap();
    assert!(s.strokes.len() > 20, "{} strokes", s.strokes.len());
    let mut w: Vec<f32> = s.strokes.iter().map(|s| s.width).collect();
    w.sort_by(f32::total_cmp);
    w[w.len() / 2]
}

#[test]
fn width_follows_the_surface_only_when_asked() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "sq.obj", &square_obj(0.0, 0.0, 0.0, 1.0, 4));
    // Vertical strokes (goal +Y, no jitter) on a square turned 60° about Y: the width
    // lies across the turn, so it should foreshorten by cos 60° = 0.5.
    let scene = |turn: f32, follow: bool| {
        let toml = header(320, 240, (1, 1))
            + &format!("[render]\nwidth_follows_surface = {follow}\n")
            + &object(
                "sq",
                "sq.obj",
                60.0,
                &format!(
                    "orientation = {{ goal = [0, 1, 0], jitter = 0 }}\ntransform = {{ keys = [{{ frame = 1, rotate = [0, {turn}, 0] }}] }}"
                ),
            );
        renderer(dir.path(), &toml)
    };
    let flat_turned = median_width(&scene(60.0, false));
    let follow_turned = median_width(&scene(60.0, true));
    let flat_facing = median_width(&scene(0.0, false));
    let follow_facing = median_width(&scene(0.0, true));
    // Facing the camera, both widths agree (the projected width at the particle).
    assert!(
        (follow_facing / flat_facing - 1.0).abs() < 0.02,
        "{follow_facing} vs {flat_facing}"
    );
    // Turned away, the flat width keeps its size and the following width halves.
    assert!(
        (flat_turned / flat_facing - 1.0).abs() < 0.1,
        "{flat_turned} vs {flat_facing}"
    );
    let ratio = follow_turned / flat_turned;
    assert!((0.42..=0.58).contains(&ratio), "ratio {ratio}");
}
