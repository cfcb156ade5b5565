//! Temporal coherence machinery: exact motion vectors, and a draw order that stays put
//! under small camera moves.

mod common;

use common::*;
use impasto::render::{RenderOptions, Renderer};
use impasto::scene::Scene;

#[test]
fn motion_vectors_of_a_translating_plane_are_exact() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "sq.obj", &square_obj(0.0, 0.0, 0.0, 1.2, 6));
    let toml = header(200, 160, (1, 3))
        + &object(
            "sq",
            "sq.obj",
            20.0,
            "transform = { keys = [{ frame = 1, translate = [0, 0, 0] }, { frame = 3, translate = [0.6, -0.4, 0] }] }",
        );
    let p = write(dir.path(), "scene.toml", &toml);
    let r = Renderer::new(Scene::load(&p).unwrap()).unwrap();
    let m = r.motion(1).unwrap();
    let zbuf = r.depth_buffer(1).unwrap();
    // Per frame the plane moves (0.3, -0.2) at depth 5: (f·0.3/5, +f·0.2/5) pixels, y down.
    let f = r.camera(1).focal_px();
    let (ex, ey) = (f * 0.3 / 5.0, f * 0.2 / 5.0);
    let mut n = 0;
    for y in 0..160 {
        for x in 0..200 {
            if zbuf.covered(x, y) {
                let (mx, my) = (
                    m[[y as usize, x as usize, 0]],
                    m[[y as usize, x as usize, 1]],
                );
                assert!(
                    (mx - ex).abs() < 2e-3 && (my - ey).abs() < 2e-3,
                    "({x},{y}): ({mx},{my}) vs ({ex},{ey})"
                );
                n += 1;
            }
        }
    }
    assert!(n > 2000, "{n} covered pixels");
    // Off the surface the field carries the nearest surface's motion, a few pixels out.
    let edge_x = (0..200).find(|&x| zbuf.covered(x, 80)).unwrap();
    assert!(edge_x > 3);
    assert!((m[[80, (edge_x - 2) as usize, 0]] - ex).abs() < 2e-3);
}

#[test]
fn nearly_coplanar_strokes_keep_their_order_under_a_tiny_camera_move() {
    let dir = tempfile::tempdir().unwrap();
    // A plane facing the camera: its strokes' depths are all equal to within the tiny
    // differences a 4 mm sideways camera move introduces (and reverses).
    write(dir.path(), "sq.obj", &square_obj(0.0, 0.0, 0.0, 1.5, 6));
    let scene = |eye_x: f32, tol: f32| {
        let toml = header(240, 180, (1, 1)).replace(
            "position = [0, 0, 5]",
            &format!("position = [{eye_x}, 0, 5]"),
        ) + &format!("[render]\norder_tolerance = {tol}\n")
            + &object("sq", "sq.obj", 120.0, "");
        let p = write(dir.path(), "scene.toml", &toml);
        let r = Renderer::new(Scene::load(&p).unwrap()).unwrap();
        r.stroke_stream(1, &RenderOptions::default())
            .unwrap()
            .0
            .strokes
    };
    // Overlapping stroke pairs whose relative order differs: the pairs that visibly pop.
    let swaps = |a: &[impasto::strokes::Stroke], b: &[impasto::strokes::Stroke]| {
        let pos: std::collections::HashMap<u64, usize> =
            b.iter().enumerate().map(|(i, s)| (s.id, i)).collect();
        let overlap = |p: &impasto::strokes::Stroke, q: &impasto::strokes::Stroke| {
            let (a0, a1, a2, a3) = p.bounds(p.width * 0.5);
            let (b0, b1, b2, b3) = q.bounds(q.width * 0.5);
            a0 < b2 && b0 < a2 && a1 < b3 && b1 < a3
        };
        let mut n = 0u64;
        for i in 0..a.len() {
            for j in i + 1..a.len() {
                if let (Some(pi), Some(pj)) = (pos.get(&a[i].id), pos.get(&a[j].id)) {
                    n += (pi > pj && overlap(&a[i], &a[j])) as u64;
                }
            }
        }
        n
    };
    let (a, b) = (scene(0.002, 0.02), scene(-0.002, 0.02));
    let layered = swaps(&a, &b);
    let (c, d) = (scene(0.002, 0.0), scene(-0.002, 0.0));
    let exact = swaps(&c, &d);
    eprintln!("swapped pairs: layered {layered}, exact {exact}");
    assert!(a.len() > 200);
    // Exact depth sorting flips many overlapping pairs; the offset order almost none.
    assert!(exact > 1000, "exact depth order swapped only {exact} pairs");
    assert!(
        layered * 50 < exact,
        "layered order swapped {layered} pairs, exact {exact}"
    );
}

#[test]
fn moving_closer_keeps_coverage_without_new_strokes() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "sq.obj", &square_obj(0.0, 0.0, 0.0, 1.0, 8));
    // The camera dollies from 6 to 3 units away over frames 1–2.
    let toml = header(240, 180, (1, 2)).replace(
        "position = [0, 0, 5]",
        "position = [0, 0, 6]\nkeys = [{ frame = 1, position = [0, 0, 6] }, { frame = 2, position = [0, 0, 3] }]\ninterpolation = \"linear\"",
    ) + "[render]\nstroke_anchor = 0.5\n"
        + &object("sq", "sq.obj", 400.0, "");
    let p = write(dir.path(), "scene.toml", &toml);
    let r = Renderer::new(Scene::load(&p).unwrap()).unwrap();
    let coverage = |frame| {
        let (canvas, stream, _) = r.render(frame, &RenderOptions::default()).unwrap();
        let zbuf = r.depth_buffer(frame).unwrap();
        let (mut inside, mut painted) = (0u32, 0u32);
        for y in 0..180 {
            for x in 0..240 {
                if zbuf.covered(x, y) {
                    inside += 1;
                    painted += (canvas.coverage[[y as usize, x as usize]] > 0.5) as u32;
                }
            }
        }
        let ids: std::collections::BTreeSet<u64> = stream.strokes.iter().map(|s| s.id).collect();
        (
            painted as f64 / inside as f64,
            ids,
            stream.strokes.iter().map(|s| s.width).sum::<f32>() / stream.strokes.len() as f32,
        )
    };
    let (far, far_ids, far_w) = coverage(1);
    let (near, near_ids, near_w) = coverage(2);
    assert!(
        far > 0.97 && near > 0.97,
        "coverage far {far:.3}, near {near:.3}"
    );
    // The same particles paint both frames: nothing pops in as the camera approaches…
    assert_eq!(far_ids, near_ids);
    // …because the strokes grow with perspective instead (twice as close, twice as wide).
    assert!(
        (near_w / far_w - 2.0).abs() < 0.05,
        "width ratio {}",
        near_w / far_w
    );
}
