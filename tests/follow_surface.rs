//! `follow_surface` (issue 17, strokes that follow the form): traced paths stay on the
//! mesh, walk great circles on a sphere when they are not steered, stop at boundaries,
//! move with the surface, and are the same on every run and thread count.

mod common;

use std::path::PathBuf;

use glam::{Mat4, Quat, Vec3};
use impasto::mesh::{Adjacency, Mesh};
use impasto::strokes::{trace, TraceSpec};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The shared unit icosphere ([`common::icosphere`]) as a mesh.
fn icosphere(levels: usize) -> Mesh {
    let (pos, tris) = common::icosphere::icosphere(levels);
    Mesh {
        source: PathBuf::from("icosphere"),
        normals: pos.clone(),
        positions: pos,
        uvs: None,
        triangles: tris,
        tri_material: Vec::new(),
        materials: Vec::new(),
    }
}

/// Distance from `p` to triangle `[a, b, c]`.
fn tri_distance(p: Vec3, [a, b, c]: [Vec3; 3]) -> f32 {
    let n = (b - a).cross(c - a);
    if n.length_squared() == 0.0 {
        return f32::INFINITY;
    }
    let n = n.normalize();
    let q = p - n * (p - a).dot(n);
    let inside = [(a, b), (b, c), (c, a)]
        .iter()
        .all(|(u, v)| (*v - *u).cross(q - *u).dot(n) >= 0.0);
    if inside {
        return (p - q).length();
    }
    let seg = |u: Vec3, v: Vec3| {
        let d = v - u;
        let t = ((p - u).dot(d) / d.length_squared()).clamp(0.0, 1.0);
        (p - (u + d * t)).length()
    };
    seg(a, b).min(seg(b, c)).min(seg(c, a))
}

fn mesh_distance(mesh: &Mesh, p: Vec3) -> f32 {
    (0..mesh.triangles.len())
        .map(|t| tri_distance(p, mesh.corners(t)))
        .fold(f32::INFINITY, f32::min)
}

fn size(mesh: &Mesh) -> f32 {
    let (lo, hi) = mesh.bounds();
    (hi - lo).length()
}

/// `n` random start points (face with positive area, barycentrics) on `mesh`.
fn starts(mesh: &Mesh, n: usize, seed: u64) -> Vec<(usize, [f32; 3], f32)> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = Vec::new();
    while out.len() < n {
        let t = rng.random_range(0..mesh.triangles.len());
        if mesh.area(t) <= 0.0 {
            continue;
        }
        let (r1, r2): (f32, f32) = (rng.random(), rng.random());
        let s = r1.sqrt();
        let b = [1.0 - s, s * (1.0 - r2), s * r2];
        out.push((t, b, rng.random_range(-3.1..3.1)));
    }
    out
}

fn spec(goal: Vec3, jitter: f32, length: f32, points: usize, max_turn_deg: f32) -> TraceSpec {
    TraceSpec {
        goal,
        jitter,
        bend: 0.0,
        length,
        anchor: 0.5,
        points,
        max_turn: max_turn_deg.to_radians(),
    }
}

/// Largest distance of traced points from the mesh, as a fraction of its size.
fn worst_surface_error(mesh: &Mesh, n: usize, length: f32, max_turn: f32) -> f32 {
    let adj = Adjacency::new(mesh);
    let mut worst = 0.0f32;
    for (t, b, jitter) in starts(mesh, n, 5) {
        let s = spec(Vec3::new(0.3, 1.0, 0.2), jitter, length, 8, max_turn);
        let (pts, _) = trace(mesh, &adj, t, b, &s);
        assert_eq!(pts.len(), 8);
        for p in pts {
            worst = worst.max(mesh_distance(mesh, p) / size(mesh));
        }
    }
    worst
}

#[test]
fn traced_points_lie_on_the_sphere_mesh() {
    let mesh = icosphere(3);
    let worst = worst_surface_error(&mesh, 300, 1.5, 90.0);
    eprintln!("icosphere: worst traced-point distance {worst:.2e} of the size");
    assert!(
        worst < 1e-4,
        "a traced point is {worst:e} of the size off the mesh"
    );
}

#[test]
fn traced_points_lie_on_spot() {
    let Some(data) = common::shared_data() else {
        return;
    };
    let mut cache = std::collections::HashMap::new();
    let mesh =
        impasto::mesh::load_obj(&data.join("meshes/spot/spot.obj"), false, &mut cache).unwrap();
    // Strokes a fifth of the model long, steered hard: many edge and seam crossings.
    let worst = worst_surface_error(&mesh, 200, 0.2 * size(&mesh), 180.0);
    eprintln!("spot: worst traced-point distance {worst:.2e} of the size");
    assert!(
        worst < 1e-4,
        "a traced point is {worst:e} of the size off the mesh"
    );
}

#[test]
fn unsteered_paths_on_a_sphere_are_great_circles() {
    let mesh = icosphere(5);
    let adj = Adjacency::new(&mesh);
    let mut worst = 0.0f32;
    let mut total = 0.0f32;
    let mut n = 0;
    for (t, b, jitter) in starts(&mesh, 200, 9) {
        // A constant tangent direction (no steering) for 1.2 radians of arc.
        let s = spec(Vec3::new(0.2, 1.0, -0.4), jitter, 1.2, 16, 0.0);
        let (pts, _) = trace(&mesh, &adj, t, b, &s);
        let (first, last) = (pts[0], pts[pts.len() - 1]);
        let arc: f32 = pts.windows(2).map(|w| w[0].distance(w[1])).sum();
        assert!(
            arc > 1.15 && arc < 1.21,
            "path of {arc} for a 1.2 stroke (it stopped or ran on)"
        );
        let plane = first.cross(last).normalize();
        for p in &pts {
            let d = p.dot(plane).abs();
            worst = worst.max(d);
            total += d;
            n += 1;
        }
    }
    eprintln!(
        "great circles: worst {worst:.2e}, mean {:.2e} off the plane through the centre (radius 1)",
        total / n as f32
    );
    assert!(
        worst < 0.01,
        "a path strays {worst} (radius 1) from its great circle"
    );
    // Steering towards a fixed goal makes small circles instead: the test can tell.
    let (t, b, _) = starts(&mesh, 1, 3)[0];
    let s = spec(Vec3::new(1.0, 0.4, 0.0), 1.2, 1.2, 16, 3600.0);
    let (pts, _) = trace(&mesh, &adj, t, b, &s);
    let plane = pts[0].cross(pts[15]).normalize();
    let off = pts.iter().map(|p| p.dot(plane).abs()).fold(0.0, f32::max);
    assert!(
        off > 3.0 * worst,
        "a steered path stayed on a great circle ({off})"
    );
}

#[test]
fn paths_follow_the_surface_as_it_moves() {
    let mesh = icosphere(3);
    let adj = Adjacency::new(&mesh);
    let m = Mat4::from_scale_rotation_translation(
        Vec3::splat(2.0),
        Quat::from_rotation_y(0.7) * Quat::from_rotation_x(0.3),
        Vec3::new(1.0, -2.0, 0.5),
    );
    let moved = mesh.transformed(&m);
    for (t, b, jitter) in starts(&mesh, 50, 11) {
        let goal = Vec3::new(0.0, 1.0, 0.3);
        let s = spec(goal, jitter, 0.8, 8, 90.0);
        let (a, _) = trace(&mesh, &adj, t, b, &s);
        let s2 = TraceSpec {
            goal: m.transform_vector3(goal),
            length: 1.6,
            ..s
        };
        let (b2, _) = trace(&moved, &adj, t, b, &s2);
        for (p, q) in a.iter().zip(&b2) {
            let d = m.transform_point3(*p).distance(*q);
            assert!(d < 1e-3, "moved path is {d} off the moved surface's");
        }
    }
}

/// A flat `n × n` grid of quads in z = 0 over [0, 1]² (two triangles each).
fn grid(n: usize) -> Mesh {
    let mut pos = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            pos.push(Vec3::new(i as f32 / n as f32, j as f32 / n as f32, 0.0));
        }
    }
    let at = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    let mut tris = Vec::new();
    for j in 0..n {
        for i in 0..n {
            tris.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
            tris.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    Mesh {
        source: PathBuf::from("grid"),
        normals: vec![Vec3::Z; pos.len()],
        positions: pos,
        uvs: None,
        triangles: tris,
        tri_material: Vec::new(),
        materials: Vec::new(),
    }
}

#[test]
fn a_walk_stops_at_a_boundary_edge() {
    let mesh = grid(8);
    let adj = Adjacency::new(&mesh);
    // From the middle of the grid, 2 units up +Y: the grid ends 0.5 away.
    let t = 2 * (4 * 8 + 4); // the quad at (4, 4)
    let s = TraceSpec {
        anchor: 0.0,
        ..spec(Vec3::Y, 0.0, 2.0, 9, 0.0)
    };
    let (pts, _) = trace(&mesh, &adj, t, [0.34, 0.33, 0.33], &s);
    assert!(pts.iter().all(|p| p.y <= 1.0 + 1e-5 && p.z == 0.0));
    let last = pts[8];
    assert!(
        (last.y - 1.0).abs() < 1e-5,
        "stopped at {last}, not the edge"
    );
    assert_eq!(pts[7], pts[8], "points after the boundary coincide");
    // Straight on a plane: x does not change.
    assert!(pts.iter().all(|p| (p.x - pts[0].x).abs() < 1e-5));
}

#[test]
fn a_walk_stops_at_a_non_manifold_edge_and_a_degenerate_face() {
    // grid(1): faces [0, 1, 3] (below the diagonal) and [0, 3, 2] (above it).
    let mut mesh = grid(1);
    let s = TraceSpec {
        anchor: 0.0,
        ..spec(Vec3::new(1.0, -1.0, 0.0), 0.0, 1.0, 5, 0.0)
    };
    let start = [0.2, 0.2, 0.6]; // (0.2, 0.8): above the diagonal
    let open = trace(&mesh, &Adjacency::new(&mesh), 1, start, &s).0;
    assert!(
        open[4].x > open[4].y + 0.1,
        "crossed the diagonal: {:?}",
        open[4]
    );
    // A third face on the diagonal (0, 3) makes it non-manifold: the walk stops on it.
    mesh.positions.push(Vec3::new(0.5, 0.5, 0.7));
    mesh.normals.push(Vec3::Z);
    mesh.triangles.push([0, 3, 4]);
    let adj = Adjacency::new(&mesh);
    assert_eq!(adj.across[1], [u32::MAX; 3], "{:?}", adj.across);
    let cut = trace(&mesh, &adj, 1, start, &s).0;
    assert!(cut.iter().all(|p| p.x <= p.y + 1e-5), "{cut:?}");
    assert!((cut[4].x - cut[4].y).abs() < 1e-5, "{cut:?}");
    assert!(cut[2] == cut[3] && cut[3] == cut[4], "{cut:?}");
    assert_eq!(cut, trace(&mesh, &adj, 1, start, &s).0, "not deterministic");
    // A degenerate start face gives a point stroke where the particle is.
    let mut flat = grid(1);
    flat.positions[2] = flat.positions[0];
    let (pts, _) = trace(&flat, &Adjacency::new(&flat), 1, start, &s);
    assert!(pts.iter().all(|p| p.is_finite() && *p == pts[0]), "{pts:?}");
}

#[test]
fn traced_renders_are_identical_across_thread_counts() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let mesh_text = common::icosphere::icosphere_obj(3);
    common::write(d, "ball.obj", &mesh_text);
    let scene = format!(
        "{}{}",
        common::header(160, 120, (1, 1)),
        common::object(
            "ball",
            "ball.obj",
            300.0,
            "follow_surface = { points = 10, max_turn = 45 }\ntransform = { spin = 5 }"
        )
    );
    let path = common::write(d, "s.toml", &scene);
    let mut outs = Vec::new();
    for threads in ["1", "3"] {
        let out = d.join(format!("t{threads}.png"));
        let (code, _, err) = common::impasto(&[
            "render",
            path.to_str().unwrap(),
            "--threads",
            threads,
            "-o",
            out.to_str().unwrap(),
            "-q",
        ]);
        assert_eq!(code, 0, "{err}");
        outs.push(std::fs::read(out).unwrap());
    }
    assert_eq!(outs[0], outs[1]);
    // And tracing changes the picture (the key is not ignored).
    let plain = common::write(
        d,
        "p.toml",
        &scene.replace("follow_surface", "# follow_surface"),
    );
    let out = d.join("plain.png");
    let (code, _, err) = common::impasto(&[
        "render",
        plain.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(code, 0, "{err}");
    assert_ne!(std::fs::read(out).unwrap(), outs[0]);
}

#[test]
fn follow_surface_false_is_the_same_as_no_key_and_bad_values_name_their_key() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    common::write(d, "ball.obj", &common::icosphere::icosphere_obj(2));
    let base = common::header(96, 64, (1, 1));
    let render = |extra: &str, name: &str| {
        let scene = format!("{base}{}", common::object("ball", "ball.obj", 200.0, extra));
        let path = common::write(d, &format!("{name}.toml"), &scene);
        let out = d.join(format!("{name}.png"));
        let r = common::impasto(&[
            "render",
            path.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "-q",
        ]);
        (r, out)
    };
    let ((c0, _, e0), a) = render("", "none");
    let ((c1, _, e1), b) = render("follow_surface = false", "off");
    assert_eq!((c0, c1), (0, 0), "{e0}{e1}");
    assert_eq!(std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
    let ((c, _, e), _) = render("follow_surface = { points = 1, max_turn = -3 }", "bad");
    assert_eq!(c, 2, "{e}");
    assert!(e.contains("objects[0] (ball).follow_surface.points"), "{e}");
    assert!(
        e.contains("objects[0] (ball).follow_surface.max_turn"),
        "{e}"
    );
    let ((c, _, e), _) = render("follow_surface = { pionts = 8 }", "typo");
    assert_eq!(c, 2, "{e}");
    assert!(e.contains("pionts"), "{e}");
}
