//! Paint layers and reference maps (issue 17): layer independence, global layer order,
//! light-threshold fades, map-driven orientation, width, density and mask maps, and the
//! errors for bad layer and map keys.

mod common;

use std::path::Path;

use common::*;
use impasto::render::{RenderOptions, Renderer};
use impasto::scene::{layer_tag, Scene};
use impasto::strokes::{id_layer, id_object, Stroke};

fn renderer(dir: &Path, toml: &str) -> Renderer {
    let p = write(dir, "scene.toml", toml);
    Renderer::new(Scene::load(&p).unwrap()).unwrap()
}

/// The error text of a scene that must not load or prepare.
fn failure(dir: &Path, toml: &str) -> String {
    let p = write(dir, "scene.toml", toml);
    match Scene::load(&p).and_then(Renderer::new) {
        Ok(_) => panic!("the scene loaded"),
        Err(e) => e.to_string(),
    }
}

/// A unit square in the plane z = 0 facing +Z, `n × n` quads, with UVs `(x + ½, y + ½)`
/// (so the UV frame is +U = +X, +V = +Y).
fn uv_square(n: usize) -> String {
    let mut s = String::new();
    for j in 0..=n {
        for i in 0..=n {
            let (u, v) = (i as f32 / n as f32, j as f32 / n as f32);
            s += &format!("v {} {} 0\nvt {u} {v}\n", u - 0.5, v - 0.5);
        }
    }
    let at = |i: usize, j: usize| j * (n + 1) + i + 1;
    for j in 0..n {
        for i in 0..n {
            let q = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
            s += &format!(
                "f {0}/{0} {1}/{1} {2}/{2} {3}/{3}\n",
                q[0], q[1], q[2], q[3]
            );
        }
    }
    s
}

/// Writes a `w × h` PNG whose texel at (u, v) (v up, texel centres) is `f(u, v)`.
fn write_map(dir: &Path, name: &str, w: u32, h: u32, f: impl Fn(f32, f32) -> [u8; 3]) {
    let img = image::RgbImage::from_fn(w, h, |x, y| {
        let u = (x as f32 + 0.5) / w as f32;
        let v = 1.0 - (y as f32 + 0.5) / h as f32;
        image::Rgb(f(u, v))
    });
    img.save(dir.join(name)).unwrap();
}

/// A scene of one square object, head-on, 400×400, no jitter or bend, with `extra` keys.
fn square_scene(extra: &str) -> String {
    header(400, 400, (1, 1))
        + "[render]\nstroke_anchor = 0.5\n"
        + "[[lights]]\nkind = \"directional\"\ndirection = [0, 0, -1]\n"
        + "[[objects]]\nname = \"sq\"\nmesh = \"sq.obj\"\nbrush = \"stamp\"\ndensity = 400\n"
        + "width = { mean = 0.02 }\nlength = { mean = 0.08 }\n"
        + "bend = { mean = 0 }\norientation = { goal = [0, 1, 0], jitter = 0 }\n"
        + extra
        + "\n"
}

/// The UV of a stroke's middle on the head-on square: the camera at z = 5 sees the plane
/// z = 0 as a similarity, so the UV is linear in the pixel position.
fn stroke_uv(r: &Renderer, s: &Stroke) -> (f32, f32) {
    let cam = r.camera(1);
    let a = cam.project(glam::Vec3::new(-0.5, -0.5, 0.0)).unwrap().pixel;
    let b = cam.project(glam::Vec3::new(0.5, 0.5, 0.0)).unwrap().pixel;
    let mid = (s.points[0].pos + s.points[s.points.len() - 1].pos) * 0.5;
    ((mid.x - a.x) / (b.x - a.x), (mid.y - a.y) / (b.y - a.y))
}

#[test]
fn strokes_follow_an_orientation_map_within_ten_degrees() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(d, "sq.obj", &uv_square(8));
    // A direction that turns half a circle across U and a little along V.
    let angle = |u: f32, v: f32| std::f32::consts::PI * (u + 0.25 * v);
    write_map(d, "flow.png", 64, 64, |u, v| {
        let a = angle(u, v);
        let e = |c: f32| ((0.5 + 0.5 * c) * 255.0).round() as u8;
        [e(a.cos()), e(a.sin()), 128]
    });
    let r = renderer(
        d,
        &square_scene("orientation_map = { file = \"flow.png\" }"),
    );
    let (st, _) = r.stroke_stream(1, &RenderOptions::default()).unwrap();
    assert!(st.strokes.len() > 200, "{} strokes", st.strokes.len());
    let mut worst = 0.0f32;
    let mut sum = 0.0f32;
    let mut n = 0;
    for s in &st.strokes {
        let (u, v) = stroke_uv(&r, s);
        // Maps wrap, like textures: within a texel of the square's edge the sample
        // blends the opposite edge's directions.
        let t = 1.5 / 64.0;
        if !(t..1.0 - t).contains(&u) || !(t..1.0 - t).contains(&v) {
            continue;
        }
        n += 1;
        let d = s.points[s.points.len() - 1].pos - s.points[0].pos;
        // Screen y points down, V up.
        let got = (-d.y).atan2(d.x);
        let want = angle(u, v);
        let mut err = (got - want).to_degrees().rem_euclid(360.0);
        if err > 180.0 {
            err = 360.0 - err;
        }
        worst = worst.max(err);
        sum += err;
    }
    assert!(n > 200, "{n} strokes inside");
    let mean = sum / n as f32;
    eprintln!("orientation map: {n} strokes, mean error {mean:.2}°, worst {worst:.2}°");
    assert!(worst < 10.0, "worst error {worst}°, mean {mean}°");
}

#[test]
fn a_grey_orientation_map_falls_back_to_the_goal() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(d, "sq.obj", &uv_square(4));
    write_map(d, "flat.png", 8, 8, |_, _| [128, 128, 128]);
    let plain = renderer(d, &square_scene(""));
    let mapped = renderer(
        d,
        &square_scene("orientation_map = { file = \"flat.png\" }"),
    );
    let o = RenderOptions::default();
    assert_eq!(
        plain.stroke_stream(1, &o).unwrap().0.strokes,
        mapped.stroke_stream(1, &o).unwrap().0.strokes
    );
}

#[test]
fn degenerate_uvs_fall_back_to_the_goal() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // Every vertex at the same UV: no face has a UV frame.
    let obj: String = uv_square(4)
        .lines()
        .map(|l| {
            if l.starts_with("vt ") {
                "vt 0.3 0.3".to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    write(d, "sq.obj", &obj);
    write_map(d, "east.png", 4, 4, |_, _| [255, 128, 128]);
    let plain = renderer(d, &square_scene(""));
    let mapped = renderer(
        d,
        &square_scene("orientation_map = { file = \"east.png\" }"),
    );
    assert!(mapped.particles(0).iter().all(|p| p.flow[0] > 0.9));
    let o = RenderOptions::default();
    let a = plain.stroke_stream(1, &o).unwrap().0.strokes;
    assert!(a.len() > 100);
    assert_eq!(a, mapped.stroke_stream(1, &o).unwrap().0.strokes);
}

#[test]
fn width_maps_scale_widths_by_their_range() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(d, "sq.obj", &uv_square(4));
    write_map(d, "w.png", 4, 4, |_, _| [255, 255, 255]);
    let plain = renderer(d, &square_scene(""));
    let mapped = renderer(
        d,
        &square_scene("width_map = { file = \"w.png\", range = [0.5, 3.0] }"),
    );
    let (a, b) = (plain.particles(0), mapped.particles(0));
    assert_eq!(a.len(), b.len());
    for (p, q) in a.iter().zip(b) {
        assert!(
            (q.width - 3.0 * p.width).abs() < 1e-6,
            "{} {}",
            p.width,
            q.width
        );
        assert_eq!(p.length, q.length);
    }
}

#[test]
fn density_and_mask_maps_remove_particles_where_they_are_dark_only() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(d, "sq.obj", &uv_square(8));
    // Black on the left half, white on the right.
    write_map(d, "half.png", 64, 64, |u, _| {
        if u < 0.5 {
            [0, 0, 0]
        } else {
            [255, 255, 255]
        }
    });
    let plain = renderer(d, &square_scene(""));
    let o = RenderOptions::default();
    let all = plain.stroke_stream(1, &o).unwrap().0.strokes;
    for key in ["density_map", "mask_map"] {
        let r = renderer(
            d,
            &square_scene(&format!("{key} = {{ file = \"half.png\" }}")),
        );
        // Every kept particle is one of the unmapped particles, unchanged.
        let kept = r.particles(0);
        assert!(kept.iter().all(|p| plain.particles(0).contains(p)), "{key}");
        let strokes = r.stroke_stream(1, &o).unwrap().0.strokes;
        // (Maps wrap: the texels at u = 0 blend with the white ones at u = 1.)
        let left = |s: &Stroke| (0.02..0.45).contains(&stroke_uv(&plain, s).0);
        let right = |s: &Stroke| (0.55..0.98).contains(&stroke_uv(&plain, s).0);
        assert_eq!(strokes.iter().filter(|s| left(s)).count(), 0, "{key}");
        let (n_right, n_all_right) = (
            strokes.iter().filter(|s| right(s)).count(),
            all.iter().filter(|s| right(s)).count(),
        );
        assert!(n_all_right > 100);
        assert_eq!(n_right, n_all_right, "{key}: right half lost strokes");
        for s in strokes.iter().filter(|s| right(s)) {
            assert!(all.contains(s), "{key}: a kept stroke changed");
        }
    }
}

#[test]
fn a_layer_mask_fades_strokes_over_its_band() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(d, "sq.obj", &uv_square(8));
    // Mask value = u: the band 0.3–0.7 fades in across the middle of the square.
    write_map(d, "ramp.png", 256, 4, |u, _| {
        let c = (u * 255.0).round() as u8;
        [c, c, c]
    });
    let r = renderer(
        d,
        &square_scene(
            "[[objects.layers]]\nname = \"m\"\norder = 0\nmask_map = { file = \"ramp.png\" }\nfade = 0.4\n",
        ),
    );
    let st = r.stroke_stream(1, &RenderOptions::default()).unwrap().0;
    let mut partial = 0;
    for s in &st.strokes {
        let u = stroke_uv(&r, s).0;
        assert!(u > 0.28, "a stroke at u = {u} is below the band");
        if u > 0.72 {
            assert!(s.opacity > 0.99, "u = {u}: opacity {}", s.opacity);
        }
        if (0.35..0.65).contains(&u) {
            assert!(
                s.opacity > 0.0 && s.opacity < 0.99,
                "u = {u}: {}",
                s.opacity
            );
            partial += 1;
        }
    }
    assert!(partial > 20, "only {partial} strokes in the fade band");
}

fn layered_scene(layers: &str) -> String {
    header(320, 240, (1, 1))
        + "[[lights]]\nkind = \"directional\"\ndirection = [-0.3, -0.5, -1]\n"
        + &object("a", "a.obj", 30.0, layers)
        + &object("b", "b.obj", 30.0, "")
}

const LAYER_UNDER: &str =
    "[[objects.layers]]\nname = \"under\"\norder = 0\nbrush = \"flat-oil\"\ndensity = 20\n";
const LAYER_BODY: &str = "[[objects.layers]]\nname = \"body\"\norder = 1\n";

#[test]
fn adding_or_editing_a_layer_leaves_the_other_layers_unchanged() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(d, "a.obj", &square_obj(-0.4, 0.0, 0.0, 1.0, 4));
    write(d, "b.obj", &square_obj(0.6, 0.0, -0.5, 1.0, 4));
    let before = renderer(d, &layered_scene(&format!("{LAYER_UNDER}{LAYER_BODY}")));
    // A new layer between them, and the underpainting edited.
    let after = renderer(
        d,
        &layered_scene(&format!(
            "{}{}[[objects.layers]]\nname = \"detail\"\norder = 2\ndensity = 60\nwidth = {{ mean = 0.02 }}\n",
            LAYER_UNDER.replace("density = 20", "density = 35"),
            LAYER_BODY
        )),
    );
    let body_b = before.layer_particles(0, "body").unwrap();
    let body_a = after.layer_particles(0, "body").unwrap();
    assert!(body_b.len() > 10);
    assert_eq!(body_b, body_a);
    assert_ne!(
        before.layer_particles(0, "under").unwrap(),
        after.layer_particles(0, "under").unwrap()
    );
    assert_eq!(before.particles(1), after.particles(1));
    let o = RenderOptions::default();
    let (sb, sa) = (
        before.stroke_stream(1, &o).unwrap().0.strokes,
        after.stroke_stream(1, &o).unwrap().0.strokes,
    );
    let pick = |v: &[Stroke], object: u32, tag: u16| -> Vec<Stroke> {
        v.iter()
            .filter(|s| id_object(s.id) == object && id_layer(s.id) == tag)
            .cloned()
            .collect()
    };
    let body = layer_tag("body");
    assert!(!pick(&sb, 0, body).is_empty());
    assert_eq!(pick(&sb, 0, body), pick(&sa, 0, body));
    assert_eq!(pick(&sb, 1, 0), pick(&sa, 1, 0));
    assert!(!pick(&sa, 0, layer_tag("detail")).is_empty());
    // The layer-less object keeps its pre-layer ids: object << 32 | particle.
    assert!(pick(&sb, 1, 0).iter().all(|s| s.id >> 32 == 1));
}

#[test]
fn layer_order_is_global_across_objects() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // Object a is nearer the camera than b; a's underpainting still paints before b's
    // strokes, and a's body after all of them.
    write(d, "a.obj", &square_obj(-0.2, 0.0, 0.5, 1.0, 4));
    write(d, "b.obj", &square_obj(0.3, 0.0, -0.5, 1.4, 4));
    let r = renderer(d, &layered_scene(&format!("{LAYER_UNDER}{LAYER_BODY}")));
    let st = r.stroke_stream(1, &RenderOptions::default()).unwrap().0;
    let pass: Vec<i64> = st.strokes.iter().map(|s| r.pass_of(s.id)).collect();
    assert!(pass.windows(2).all(|w| w[0] <= w[1]), "passes out of order");
    let first_body = pass.iter().position(|&p| p == 1).expect("body strokes");
    let b_strokes: Vec<usize> = (0..st.strokes.len())
        .filter(|&i| id_object(st.strokes[i].id) == 1)
        .collect();
    let under_strokes: Vec<usize> = (0..st.strokes.len())
        .filter(|&i| id_layer(st.strokes[i].id) == layer_tag("under"))
        .collect();
    assert!(!b_strokes.is_empty() && !under_strokes.is_empty());
    assert!(b_strokes.iter().all(|&i| i < first_body));
    // Within pass 0 the far object b comes before a's near underpainting (far to near).
    assert!(b_strokes.iter().max() < under_strokes.iter().min());
    // The same passes reach the Painter script exporter, which writes the stream order.
    let mut script = Vec::new();
    impasto::painter::write_script(&st, &Default::default(), &mut script).unwrap();
    let script = String::from_utf8(script).unwrap();
    assert_eq!(script.matches("stroke_start").count(), st.strokes.len());
}

#[test]
fn light_thresholds_fade_layers_smoothly() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let n = 24;
    // A sphere lit from +X: the light goes from 0 to 1 across the visible disc.
    let mut s = String::new();
    for j in 0..=n {
        for i in 0..=2 * n {
            let th = std::f32::consts::PI * j as f32 / n as f32;
            let ph = std::f32::consts::PI * i as f32 / n as f32;
            s += &format!(
                "v {} {} {}\n",
                th.sin() * ph.cos(),
                th.cos(),
                th.sin() * ph.sin()
            );
        }
    }
    let at = |i: usize, j: usize| j * (2 * n + 1) + i + 1;
    for j in 0..n {
        for i in 0..2 * n {
            s += &format!(
                "f {} {} {} {}\n",
                at(i, j),
                at(i, j + 1),
                at(i + 1, j + 1),
                at(i + 1, j)
            );
        }
    }
    write(d, "ball.obj", &s);
    let toml = header(320, 320, (1, 1))
        + "[render]\nambient = 0\n[[lights]]\nkind = \"directional\"\ndirection = [-1, 0, 0]\n"
        + &object(
            "ball",
            "ball.obj",
            300.0,
            "[[objects.layers]]\nname = \"lit\"\norder = 0\nlight_min = 0.5\nfade = 0.2\n",
        );
    let r = renderer(d, &toml);
    let (st, stats) = r.stroke_stream(1, &RenderOptions::default()).unwrap();
    assert!(stats.culled_layer > 50, "{stats:?}");
    let mut partial = 0;
    for s in &st.strokes {
        assert!(s.opacity > 0.0);
        if s.opacity > 0.05 && s.opacity < 0.9 {
            partial += 1;
        }
    }
    // The strokes in the band 0.4–0.6 are partly faded, not switched.
    assert!(partial > 10, "only {partial} partly faded strokes");
}

#[test]
fn bad_layer_and_map_keys_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(d, "a.obj", &square_obj(0.0, 0.0, 0.0, 1.0, 2));
    write(d, "b.obj", &square_obj(0.0, 0.0, -1.0, 1.0, 2));
    write(d, "sq.obj", &uv_square(2));
    let e = failure(
        d,
        &layered_scene("[[objects.layers]]\nname = \"x\"\norder = 0\nwidht = 3\n"),
    );
    assert!(e.contains("widht"), "{e}");
    let e = failure(
        d,
        &layered_scene("[[objects.layers]]\nname = \"x\"\norder = 0\nlight_min = 0.8\nlight_max = 0.2\n[[objects.layers]]\nname = \"x\"\norder = 1\nfade = -1\n"),
    );
    assert!(
        e.contains("objects[0] (a).layers[0] (x): light_min 0.8 > light_max 0.2"),
        "{e}"
    );
    assert!(
        e.contains("objects[0] (a).layers[1] (x).name: duplicate layer name"),
        "{e}"
    );
    assert!(e.contains("objects[0] (a).layers[1] (x).fade: -1"), "{e}");
    let e = failure(
        d,
        &layered_scene("[[objects.layers]]\nname = \"x\"\norder = 0\nbrush = \"nope\"\n"),
    );
    assert!(e.contains("objects[0] (a).layers[0] (x).brush"), "{e}");
    let e = failure(
        d,
        &layered_scene("[[objects.layers]]\nname = \"x\"\norder = 0\nmask_map = { file = \"m.png\", range = [0, 1] }\n"),
    );
    assert!(
        e.contains(
            "objects[0] (a).layers[0] (x).mask_map.range: only `width_map` and `length_map`"
        ),
        "{e}"
    );
    // A map on a mesh without UVs.
    write_map(d, "m.png", 2, 2, |_, _| [255, 255, 255]);
    let e = failure(
        d,
        &layered_scene(
            "[[objects.layers]]\nname = \"x\"\norder = 0\nmask_map = { file = \"m.png\" }\n",
        ),
    );
    assert!(
        e.contains(
            "objects[0] (a).layers[0] (x).mask_map: `m.png` is sampled at the particles' UVs"
        ) && e.contains("a.obj has no texture coordinates"),
        "{e}"
    );
    // A missing image.
    let e = failure(d, &square_scene("width_map = { file = \"missing.png\" }"));
    assert!(
        e.contains("objects[0] (sq).width_map: cannot read the map `missing.png`"),
        "{e}"
    );
}

#[test]
fn layer_ids_keep_the_object_and_part_the_layers() {
    use impasto::output::ids::{pass_object_id, pass_stroke_id};
    use impasto::strokes::{stroke_id, stroke_id_in_layer};
    let (a, b) = (layer_tag("body"), layer_tag("highlights"));
    assert_ne!(a, b);
    assert!(a != 0 && a != 0xffff && b != 0 && b != 0xffff);
    // Tag 0 is the pre-layer id.
    assert_eq!(stroke_id_in_layer(3, 0, 7), stroke_id(3, 7));
    let (ia, ib) = (stroke_id_in_layer(3, a, 7), stroke_id_in_layer(3, b, 7));
    assert_eq!((id_object(ia), id_layer(ia)), (3, a));
    assert_eq!(pass_object_id(ia), 4);
    assert_ne!(pass_stroke_id(ia, a as u32), pass_stroke_id(ib, b as u32));
    assert_ne!(
        pass_stroke_id(ia, a as u32),
        pass_stroke_id(stroke_id(3, 7), 0)
    );
}
