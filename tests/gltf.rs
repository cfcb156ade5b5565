//! glTF input: the Khronos samples' known facts, sampling known answers, skinning and
//! morphing, cameras and lights, and errors that name the file and the JSON path.

mod common;

use std::path::{Path, PathBuf};

use glam::{Quat, Vec3};
use impasto::mesh::gltf::{GltfAsset, GltfError, NodeKind, Projection};

/// `../shared/data/gltf/<rel>`, or `None` outside CI when the data is missing.
fn sample(rel: &str) -> Option<PathBuf> {
    Some(common::shared_data()?.join("gltf").join(rel))
}

fn load(rel: &str) -> Option<GltfAsset> {
    let p = sample(rel)?;
    Some(GltfAsset::load(&p).unwrap_or_else(|e| panic!("{rel}: {e}")))
}

/// The only mesh node's mesh under the first animation at file time `t`.
fn mesh_at(a: &GltfAsset, t: f32) -> impasto::mesh::Mesh {
    let node = a.find_node(None, NodeKind::Mesh).unwrap();
    let anim = a.find_animation(None).unwrap();
    a.mesh_at(node, anim, t).unwrap()
}

fn close(a: Vec3, b: Vec3, tol: f32) -> bool {
    (a - b).length() <= tol
}

#[test]
fn sample_counts_match_sources() {
    // (file, vertices, triangles) from SOURCES.md.
    for (rel, v, t) in [
        ("CesiumMan/CesiumMan.glb", 3273, 4672),
        ("CesiumMan/glTF/CesiumMan.gltf", 3273, 4672),
        ("BoxTextured/BoxTextured.glb", 24, 12),
        ("AnimatedMorphCube/AnimatedMorphCube.gltf", 24, 12),
        ("SimpleMorph/SimpleMorph.gltf", 3, 1),
        ("AnimatedTriangle/AnimatedTriangle.gltf", 3, 1),
        ("Fox/Fox.glb", 1728, 576),
    ] {
        let Some(a) = load(rel) else { return };
        let m = mesh_at(&a, 0.0);
        assert_eq!((m.positions.len(), m.triangles.len()), (v, t), "{rel}");
        assert_eq!(m.normals.len(), v, "{rel}");
        assert!(m.positions.iter().all(|p| p.is_finite()), "{rel}");
    }
    let Some(a) = load("BoxAnimated/BoxAnimated.glb") else {
        return;
    };
    let total: usize = a
        .nodes_with(NodeKind::Mesh)
        .iter()
        .map(|&n| a.mesh_at(n, Some(0), 0.0).unwrap().triangles.len())
        .sum();
    assert_eq!(total, 254);
    let Some(a) = load("blender/test.glb") else {
        return;
    };
    let total: usize = a
        .nodes_with(NodeKind::Mesh)
        .iter()
        .map(|&n| a.mesh_at(n, Some(0), 0.0).unwrap().triangles.len())
        .sum();
    assert_eq!(total, 972);
}

#[test]
fn animation_spans_match_sources() {
    let Some(a) = load("CesiumMan/CesiumMan.glb") else {
        return;
    };
    assert_eq!(a.animations().len(), 1);
    assert!((a.animations()[0].start - 1.0 / 24.0).abs() < 1e-3);
    assert!((a.animations()[0].end - 2.0).abs() < 1e-3);
    let Some(f) = load("Fox/Fox.glb") else { return };
    let names: Vec<(&str, f32)> = f
        .animations()
        .iter()
        .map(|a| (a.name.as_str(), a.end - a.start))
        .collect();
    assert_eq!(names.len(), 3);
    for (want, len) in [("Survey", 3.42), ("Walk", 0.71), ("Run", 1.16)] {
        let i = f.find_animation(Some(want)).unwrap().unwrap();
        assert!((names[i].1 - len).abs() < 0.02, "{want}: {:?}", names[i]);
    }
    assert!(f
        .find_animation(Some("Dance"))
        .unwrap_err()
        .to_string()
        .contains("Survey"));
    let Some(m) = load("AnimatedMorphCube/AnimatedMorphCube.gltf") else {
        return;
    };
    assert!((m.animations()[0].end - m.animations()[0].start - 4.2).abs() < 0.05);
}

#[test]
fn animated_triangle_rotation_known_answers() {
    let Some(a) = load("AnimatedTriangle/AnimatedTriangle.gltf") else {
        return;
    };
    let rest = a.mesh_at(0, None, 0.0).unwrap();
    let rot = |t: f32, q: Quat| {
        let m = mesh_at(&a, t);
        for (p, r) in m.positions.iter().zip(&rest.positions) {
            assert!(close(*p, q * *r, 1e-5), "t={t}: {p} vs {}", q * *r);
        }
    };
    let z = |deg: f32| Quat::from_rotation_z(deg.to_radians());
    rot(0.0, Quat::IDENTITY);
    rot(0.25, z(90.0));
    rot(0.5, z(180.0));
    rot(0.125, z(45.0)); // halfway between keys
    rot(0.375, z(135.0));
    // 0.75 → 1.0: keys in opposite hemispheres (270° and 360°); the short way passes 315°.
    rot(0.875, z(315.0));
    rot(5.0, Quat::IDENTITY); // held after the last key
}

#[test]
fn box_animated_parent_and_child_channels() {
    let Some(a) = load("BoxAnimated/BoxAnimated.glb") else {
        return;
    };
    // nodes[0] (translated) → nodes[1] → nodes[2] (rotated, mesh 0).
    let node = a
        .nodes_with(NodeKind::Mesh)
        .into_iter()
        .find(|&n| a.pose(Some(0), 0.0).world.len() > n && n == 2)
        .expect("nodes[2] holds a mesh");
    let c = |t: f32| {
        let (lo, hi) = a.mesh_at(node, Some(0), t).unwrap().bounds();
        (lo + hi) * 0.5
    };
    // The parent's translation moves the child's mesh between 0 and 3.7 s.
    assert!((c(0.0) - c(1.25)).length() > 1e-3 || (c(1.25) - c(3.7)).length() > 1e-3);
    let p0 = a.pose(Some(0), 0.0).world[0];
    let p1 = a.pose(Some(0), 1.0).world[0];
    assert_ne!(p0, p1, "nodes[0] translation is animated");
    // The child's rotation only runs from 1.25 to 2.5 s: before it, only the parent moves.
    let r = |t: f32| {
        let w = a.pose(Some(0), t).world;
        (w[0].inverse() * w[2]).to_scale_rotation_translation().1
    };
    assert!(r(0.0).angle_between(r(1.2)) < 1e-5);
    assert!(r(1.25).angle_between(r(2.5)) > 0.1);
}

#[test]
fn simple_morph_known_weights() {
    let Some(a) = load("SimpleMorph/SimpleMorph.gltf") else {
        return;
    };
    // SimpleMorph.gltf: vertex 2 rests at (0.5, 0.5, 0); target 0 moves it by (-1, 1, 0),
    // target 1 by (1, 1, 0). Default weights (0.5, 0.5); keys at t = 0..4 s with weights
    // (0,0) (0,1) (1,1) (1,0) (0,0).
    let v2 = |anim: Option<usize>, t: f32| a.mesh_at(0, anim, t).unwrap().positions[2];
    assert!(close(v2(None, 0.0), Vec3::new(0.5, 1.5, 0.0), 1e-6));
    let anim = a.find_animation(None).unwrap();
    assert!(close(v2(anim, 0.0), Vec3::new(0.5, 0.5, 0.0), 1e-6));
    assert!(close(v2(anim, 0.5), Vec3::new(1.0, 1.0, 0.0), 1e-6)); // (0, 0.5)
    assert!(close(v2(anim, 2.0), Vec3::new(0.5, 2.5, 0.0), 1e-6)); // (1, 1)
    assert!(close(v2(anim, 2.5), Vec3::new(0.0, 2.0, 0.0), 1e-6)); // (1, 0.5)
                                                                   // Vertices without offsets stay put.
    assert!(close(
        a.mesh_at(0, anim, 2.5).unwrap().positions[1],
        Vec3::X,
        1e-6
    ));
}

#[test]
fn morph_cube_moves_and_keeps_topology() {
    let Some(a) = load("AnimatedMorphCube/AnimatedMorphCube.gltf") else {
        return;
    };
    let m0 = mesh_at(&a, a.animations()[0].start);
    let m1 = mesh_at(&a, a.animations()[0].start + 1.0);
    assert_eq!(m0.triangles, m1.triangles);
    assert_ne!(m0.positions, m1.positions);
    assert!(m1.normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-4));
}

#[test]
fn cesium_man_skinned_bounds() {
    let Some(a) = load("CesiumMan/CesiumMan.glb") else {
        return;
    };
    let start = a.animations()[0].start;
    let m0 = mesh_at(&a, start);
    let m1 = mesh_at(&a, start + 1.0);
    for m in [&m0, &m1] {
        let (lo, hi) = m.bounds();
        let size = hi - lo;
        // Y up, about 1.45 m tall, feet near y = 0 (the OBJ bake's facts).
        assert!((size.y - 1.45).abs() < 0.15, "height {size}");
        assert!(lo.y.abs() < 0.1, "feet at {lo}");
        assert!(size.x < 1.0 && size.z < 1.2, "{size}");
    }
    let moved = m0
        .positions
        .iter()
        .zip(&m1.positions)
        .map(|(a, b)| (*a - *b).length())
        .fold(0.0, f32::max);
    assert!(moved > 0.05, "the walk moves the limbs: {moved}");
    assert_eq!(m0.triangles, m1.triangles);
    assert!(
        m0.materials.iter().any(|m| m.texture.is_some()),
        "GLB-embedded JPEG"
    );
    assert!(m0.uvs.is_some());
}

#[test]
fn cesium_man_matches_its_obj_bake() {
    // The bake evaluated the skin at t = (k+1)/24 for file k (cesium-man-walk SOURCES).
    let Some(a) = load("CesiumMan/CesiumMan.glb") else {
        return;
    };
    let dir = common::shared_data()
        .unwrap()
        .join("meshes/cesium-man-walk");
    let mut cache = Default::default();
    for k in [0usize, 11, 30] {
        let obj = impasto::mesh::load_obj(
            &dir.join(format!("cesium_man_{k:03}.obj")),
            false,
            &mut cache,
        )
        .unwrap();
        let m = mesh_at(&a, (k + 1) as f32 / 24.0);
        assert_eq!(m.positions.len(), obj.positions.len());
        let worst = m
            .positions
            .iter()
            .zip(&obj.positions)
            .map(|(a, b)| (*a - *b).length())
            .fold(0.0, f32::max);
        // The OBJ holds 5 decimals; vertex order is the glTF's.
        assert!(worst < 1e-4, "frame {k}: worst vertex differs by {worst}");
        let uv_worst = m
            .uvs
            .as_ref()
            .unwrap()
            .iter()
            .zip(obj.uvs.as_ref().unwrap())
            .map(|(a, b)| (*a - *b).length())
            .fold(0.0, f32::max);
        assert!(uv_worst < 1e-4, "uv differs by {uv_worst}");
    }
}

#[test]
fn fox_is_large_and_animations_differ() {
    let Some(a) = load("Fox/Fox.glb") else { return };
    let node = a.find_node(None, NodeKind::Mesh).unwrap();
    let (lo, hi) = a.mesh_at(node, Some(0), 0.0).unwrap().bounds();
    assert!((hi - lo).max_element() > 50.0, "about 100 units: {lo} {hi}");
    let walk = a.find_animation(Some("Walk")).unwrap();
    let run = a.find_animation(Some("Run")).unwrap();
    let w = a.mesh_at(node, walk, 0.3).unwrap();
    let r = a.mesh_at(node, run, 0.3).unwrap();
    assert_ne!(w.positions, r.positions);
}

#[test]
fn box_textured_material() {
    let Some(a) = load("BoxTextured/BoxTextured.glb") else {
        return;
    };
    let m = mesh_at(&a, 0.0);
    let tex = m.materials[m.tri_material[0] as usize]
        .texture
        .as_ref()
        .expect("baseColorTexture");
    assert_eq!((tex.width, tex.height), (211, 211));
    assert!(m.uvs.is_some());
}

#[test]
fn blender_scene_materials_camera_light() {
    let Some(a) = load("blender/test.glb") else {
        return;
    };
    let red = a.find_node(Some("Sphere"), NodeKind::Mesh).unwrap();
    let m = a.mesh_at(red, Some(0), 0.0).unwrap();
    let kd = m.materials[m.tri_material[0] as usize].kd;
    assert!(
        (kd[0] - 0.8).abs() < 1e-3 && (kd[1] - 0.1).abs() < 1e-3,
        "{kd:?}"
    );
    let cam = a.find_node(None, NodeKind::Camera).unwrap();
    let Projection::Perspective(p) = a.camera(cam).unwrap() else {
        panic!("Blender's camera is perspective");
    };
    assert!((p.yfov - 0.7363).abs() < 1e-3);
    assert!((p.aspect.unwrap() - 1.3333).abs() < 1e-3);
    let pose0 = a.camera_pose(cam, &a.pose(Some(0), 0.0));
    let pose1 = a.camera_pose(cam, &a.pose(Some(0), 23.0 / 24.0));
    assert!(
        close(pose0.eye, Vec3::new(0.0, 3.0, 8.0), 1e-3),
        "{:?}",
        pose0.eye
    );
    assert!(
        close(pose1.eye, Vec3::new(4.0, 3.0, 7.0), 1e-3),
        "{:?}",
        pose1.eye
    );
    let lights = a.lights_in_pose(&a.pose(Some(0), 0.0));
    assert_eq!(lights.len(), 1);
    assert_eq!(
        lights[0].0.kind,
        impasto::mesh::gltf::LightKind::Directional
    );
    assert!((lights[0].0.intensity - 2049.0).abs() < 1.0);
    // The cube turns 15° per frame about +Y.
    let cube = a.find_node(Some("Cube"), NodeKind::Mesh).unwrap();
    let r = |t: f32| {
        a.pose(Some(0), t).world[cube]
            .to_scale_rotation_translation()
            .1
    };
    let turn = r(0.0).angle_between(r(1.0 / 24.0)).to_degrees();
    assert!((turn - 15.0).abs() < 0.1, "{turn}");
}

#[test]
fn cameras_sample() {
    let Some(a) = load("Cameras/Cameras.gltf") else {
        return;
    };
    let cams = a.nodes_with(NodeKind::Camera);
    assert_eq!(cams.len(), 2);
    let mut kinds = Vec::new();
    for n in cams {
        let pose = a.camera_pose(n, &a.pose(None, 0.0));
        assert!(close(pose.eye, Vec3::new(0.5, 0.5, 3.0), 1e-5));
        assert!(close(pose.forward, Vec3::NEG_Z, 1e-5));
        match a.camera(n).unwrap() {
            Projection::Perspective(p) => {
                assert!((p.yfov - 0.7).abs() < 1e-6 && (p.znear - 0.01).abs() < 1e-6);
                assert_eq!(p.aspect, Some(1.0));
                kinds.push("perspective");
            }
            Projection::Orthographic(o) => {
                assert_eq!((o.xmag, o.ymag, o.znear, o.zfar), (1.0, 1.0, 0.01, 100.0));
                kinds.push("orthographic");
            }
        }
    }
    assert_eq!(kinds, ["perspective", "orthographic"]);
}

// ---- hand-written files: sampling modes, data URIs, errors ----

fn f32s(v: &[f32]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

/// A one-triangle glTF whose node has a translation channel with `interp` over keys at
/// t = 0 and 1 (x from 0 to 2; cubic tangents 0 except out-tangent of key 0 = 6), plus a
/// rotation channel from `q0` to `q1`. `extra` is spliced into the top-level object,
/// `mode` is the primitive mode. The buffer is a data URI unless `bin_file` is given.
fn hand_gltf(
    interp: &str,
    q0: Quat,
    q1: Quat,
    mode: u32,
    extra: &str,
    bin_file: Option<&str>,
) -> (String, Vec<u8>) {
    let pos = f32s(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    let times = f32s(&[0.0, 1.0]);
    let trans = if interp == "CUBICSPLINE" {
        // (in, value, out) per key.
        f32s(&[
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 6.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0,
            0.0,
        ])
    } else {
        f32s(&[0.0, 0.0, 0.0, 2.0, 0.0, 0.0])
    };
    let rot = f32s(&[q0.x, q0.y, q0.z, q0.w, q1.x, q1.y, q1.z, q1.w]);
    let mut buf = Vec::new();
    let mut views = Vec::new();
    for part in [&pos, &times, &trans, &rot] {
        views.push(format!(
            "{{\"buffer\":0,\"byteOffset\":{},\"byteLength\":{}}}",
            buf.len(),
            part.len()
        ));
        buf.extend_from_slice(part);
    }
    let n_trans = if interp == "CUBICSPLINE" { 6 } else { 2 };
    let uri = match bin_file {
        Some(f) => f.to_string(),
        None => format!(
            "data:application/octet-stream;base64,{}",
            base64::encode(&buf)
        ),
    };
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},{extra}"scene":0,"scenes":[{{"nodes":[0]}}],
"nodes":[{{"name":"Tri","mesh":0}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"mode":{mode}}}]}}],
"accessors":[
 {{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}},
 {{"bufferView":1,"componentType":5126,"count":2,"type":"SCALAR","min":[0],"max":[1]}},
 {{"bufferView":2,"componentType":5126,"count":{n_trans},"type":"VEC3"}},
 {{"bufferView":3,"componentType":5126,"count":2,"type":"VEC4"}}],
"bufferViews":[{}],
"buffers":[{{"byteLength":{},"uri":"{uri}"}}],
"animations":[{{"channels":[{{"sampler":0,"target":{{"node":0,"path":"translation"}}}},{{"sampler":1,"target":{{"node":0,"path":"rotation"}}}}],
 "samplers":[{{"input":1,"output":2,"interpolation":"{interp}"}},{{"input":1,"output":3,"interpolation":"LINEAR"}}]}}]}}"#,
        views.join(","),
        buf.len()
    );
    (json, buf)
}

fn write_gltf(dir: &Path, name: &str, json: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, json).unwrap();
    p
}

fn x_at(a: &GltfAsset, t: f32) -> f32 {
    a.pose(Some(0), t).world[0].w_axis.x
}

#[test]
fn step_linear_cubic_sampling() {
    let dir = tempfile::tempdir().unwrap();
    let id = Quat::IDENTITY;
    let load = |interp: &str| {
        let (json, _) = hand_gltf(interp, id, id, 4, "", None);
        GltfAsset::load(&write_gltf(dir.path(), &format!("{interp}.gltf"), &json)).unwrap()
    };
    let step = load("STEP");
    assert_eq!(x_at(&step, 0.5), 0.0);
    assert_eq!(x_at(&step, 0.999), 0.0);
    assert_eq!(x_at(&step, 1.0), 2.0);
    let lin = load("LINEAR");
    assert!((x_at(&lin, 0.25) - 0.5).abs() < 1e-6);
    assert!((x_at(&lin, 0.5) - 1.0).abs() < 1e-6);
    let cub = load("CUBICSPLINE");
    // Hermite: h01(s)·2 + h10(s)·1·6; at s = 0.5: 0.5·2 + 0.125·6 = 1.75.
    assert!((x_at(&cub, 0.5) - 1.75).abs() < 1e-5, "{}", x_at(&cub, 0.5));
    // s = 0.25: h01 = 0.15625, h10 = 0.140625 → 0.3125 + 0.84375 = 1.15625.
    assert!((x_at(&cub, 0.25) - 1.15625).abs() < 1e-5);
    assert_eq!(x_at(&cub, 1.0), 2.0);
    assert_eq!(x_at(&cub, -1.0), 0.0);
    // Data URI buffer: the mesh itself.
    let m = lin.mesh_at(0, Some(0), 0.5).unwrap();
    assert!(close(m.positions[1], Vec3::new(2.0, 0.0, 0.0), 1e-6));
}

#[test]
fn opposite_hemisphere_keys_take_the_short_way() {
    let dir = tempfile::tempdir().unwrap();
    let q0 = Quat::from_rotation_y(170f32.to_radians());
    // 190° written as the negated quaternion of −170°: dot(q0, q1) < 0.
    let q1 = Quat::from_rotation_y(-170f32.to_radians());
    assert!(q0.dot(q1) < 0.0);
    let (json, _) = hand_gltf("LINEAR", q0, q1, 4, "", None);
    let a = GltfAsset::load(&write_gltf(dir.path(), "hemi.gltf", &json)).unwrap();
    let r = a.pose(Some(0), 0.5).world[0]
        .to_scale_rotation_translation()
        .1;
    let off = r
        .angle_between(Quat::from_rotation_y(std::f32::consts::PI))
        .to_degrees();
    assert!(off < 0.01, "halfway is 180°, not 0°: {off}° away");
}

fn load_err(dir: &Path, name: &str, json: &str) -> String {
    match GltfAsset::load(&write_gltf(dir, name, json)) {
        Ok(_) => panic!("{name} loaded"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn missing_buffer_file_names_file_and_buffer() {
    let dir = tempfile::tempdir().unwrap();
    let id = Quat::IDENTITY;
    let (json, _) = hand_gltf("LINEAR", id, id, 4, "", Some("gone.bin"));
    let e = load_err(dir.path(), "shot.gltf", &json);
    assert!(
        e.contains("shot.gltf") && e.contains("buffers[0]") && e.contains("gone.bin"),
        "{e}"
    );
}

#[test]
fn external_buffer_file_loads() {
    let dir = tempfile::tempdir().unwrap();
    let id = Quat::IDENTITY;
    let (json, buf) = hand_gltf("LINEAR", id, id, 4, "", Some("my%20data.bin"));
    std::fs::write(dir.path().join("my data.bin"), buf).unwrap();
    let a = GltfAsset::load(&write_gltf(dir.path(), "shot.gltf", &json)).unwrap();
    assert_eq!(a.mesh_at(0, None, 0.0).unwrap().triangles.len(), 1);
}

#[test]
fn required_unknown_extension_is_unsupported() {
    let dir = tempfile::tempdir().unwrap();
    let id = Quat::IDENTITY;
    let ext = r#""extensionsUsed":["KHR_draco_mesh_compression"],"extensionsRequired":["KHR_draco_mesh_compression"],"#;
    let (json, _) = hand_gltf("LINEAR", id, id, 4, ext, None);
    let e = GltfAsset::load(&write_gltf(dir.path(), "draco.gltf", &json)).unwrap_err();
    assert!(matches!(e, GltfError::Unsupported(_)));
    let e = e.to_string();
    assert!(
        e.contains("draco.gltf")
            && e.contains("extensionsRequired[0]")
            && e.contains("KHR_draco_mesh_compression"),
        "{e}"
    );
    // KHR_lights_punctual is supported, even when required.
    let ok =
        r#""extensionsUsed":["KHR_lights_punctual"],"extensionsRequired":["KHR_lights_punctual"],"#;
    let (json, _) = hand_gltf("LINEAR", id, id, 4, ok, None);
    GltfAsset::load(&write_gltf(dir.path(), "lights.gltf", &json)).unwrap();
}

#[test]
fn lines_primitive_is_unsupported() {
    let dir = tempfile::tempdir().unwrap();
    let id = Quat::IDENTITY;
    let (json, _) = hand_gltf("LINEAR", id, id, 1, "", None);
    let e = load_err(dir.path(), "lines.gltf", &json);
    assert!(
        e.contains("lines.gltf") && e.contains("meshes[0].primitives[0]") && e.contains("Lines"),
        "{e}"
    );
}

#[test]
fn node_not_found_lists_names() {
    let dir = tempfile::tempdir().unwrap();
    let id = Quat::IDENTITY;
    let (json, _) = hand_gltf("LINEAR", id, id, 4, "", None);
    let a = GltfAsset::load(&write_gltf(dir.path(), "one.gltf", &json)).unwrap();
    let e = a
        .find_node(Some("Hero"), NodeKind::Mesh)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("one.gltf") && e.contains("`Hero`") && e.contains("`Tri`"),
        "{e}"
    );
    assert_eq!(a.find_node(Some("nodes[0]"), NodeKind::Mesh).unwrap(), 0);
    let e = a.find_node(None, NodeKind::Camera).unwrap_err().to_string();
    assert!(e.contains("no camera nodes"), "{e}");
}

#[test]
fn nan_values_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let id = Quat::IDENTITY;
    let (json, _) = hand_gltf("LINEAR", id, id, 4, "", None);
    let bad = json.replace(
        r#""name":"Tri","mesh":0"#,
        r#""name":"Tri","mesh":0,"translation":[0,1e39,0]"#,
    );
    // 1e39 overflows f32 to infinity.
    let e = load_err(dir.path(), "nan.gltf", &bad);
    assert!(e.contains("nan.gltf") && e.contains("nodes[0]"), "{e}");
    // NaN in the position data, through a data URI.
    let mut q = Quat::IDENTITY;
    q.x = f32::NAN;
    let (json, _) = hand_gltf("LINEAR", q, id, 4, "", None);
    let e = load_err(dir.path(), "nanrot.gltf", &json);
    assert!(
        e.contains("nanrot.gltf")
            && e.contains("animations[0].samplers[1]")
            && e.contains("non-finite"),
        "{e}"
    );
}

#[test]
fn garbage_is_an_error_not_a_panic() {
    let dir = tempfile::tempdir().unwrap();
    for (name, bytes) in [
        ("empty.glb", &b""[..]),
        ("junk.glb", b"glTF\x02\0\0\0\xff\xff\xff\xff"),
        (
            "junk.gltf",
            b"{\"asset\":{\"version\":\"2.0\"},\"nodes\":[{\"children\":[0]}]}",
        ),
    ] {
        let p = dir.path().join(name);
        std::fs::write(&p, bytes).unwrap();
        let e = GltfAsset::load(&p).unwrap_err().to_string();
        assert!(e.contains(name), "{e}");
    }
    let id = Quat::IDENTITY;
    let (json, _) = hand_gltf("LINEAR", id, id, 4, "", None);
    // An accessor that runs past its buffer view.
    let bad = json.replacen("\"count\":3", "\"count\":30", 1);
    let e = load_err(dir.path(), "short.gltf", &bad);
    assert!(e.contains("short.gltf") && e.contains("POSITION"), "{e}");
}

// ---- scenes: glTF objects and cameras ----

/// A Cesium Man scene; `source` is the object's source keys.
fn cesium_scene(source: &str, camera: &str) -> String {
    format!(
        "seed = 5\n[canvas]\nwidth = 240\nheight = 320\n[frames]\nstart = 1\nend = 48\nfps = 24\n{camera}\n[[lights]]\nkind = \"directional\"\ndirection = [-1, -1, -1]\n[render]\nstroke_anchor = 0.5\n[[objects]]\nname = \"man\"\n{source}\nbrush = \"stamp\"\ndensity = 12000\ncolor_source = \"texture\"\nwidth = {{ mean = 0.02, std = 0.002, min = 0.008, max = 0.03 }}\nlength = {{ mean = 0.03, std = 0.005, min = 0.01, max = 0.05 }}\n"
    )
}

const CESIUM_CAMERA: &str =
    "[camera]\nposition = [2.6, 0.9, 2.6]\nlook_at = [0, 0.75, 0]\nfov = 40";

#[test]
fn cesium_man_scene_matches_the_obj_bake() {
    let Some(data) = common::shared_data() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let glb = data.join("gltf/CesiumMan/CesiumMan.glb");
    let seq = data.join("meshes/cesium-man-walk/cesium_man_{frame:03}.obj");
    // Frames start at 1; file k of the bake is t = (k+1)/24 s, the glTF's first key is at
    // 1/24 s. So scene frame N is bake file N − 1 (frame_offset = −1) and glTF time
    // 1/24 + (N − 1)/24: the same instant with time_offset = 0.
    let g = common::write(
        dir.path(),
        "gltf.toml",
        &cesium_scene(&format!("gltf = \"{}\"", glb.display()), CESIUM_CAMERA),
    );
    let o = common::write(
        dir.path(),
        "obj.toml",
        &cesium_scene(
            &format!("sequence = \"{}\"\nframe_offset = -1", seq.display()),
            CESIUM_CAMERA,
        ),
    );
    // The same particles: the glTF's vertex order is the bake's.
    let rg = impasto::render::load(&g).unwrap();
    let ro = impasto::render::load(&o).unwrap();
    // The bake's positions are rounded to 5 decimals, so a few faces' areas differ in the
    // last bits, and a face whose expected count sits at a rounding edge can get one
    // particle more or less; every later particle then draws from a shifted stream.
    let (pg, po) = (rg.particles(0), ro.particles(0));
    let prefix = pg
        .iter()
        .zip(po)
        .take_while(|(a, b)| a.face == b.face && a.bary == b.bary)
        .count();
    let per_face = |p: &[impasto::particles::Particle]| {
        let mut n = vec![0u32; 4672];
        for x in p {
            n[x.face as usize] += 1;
        }
        n
    };
    let (ng, no) = (per_face(pg), per_face(po));
    let faces_differ = ng.iter().zip(&no).filter(|(a, b)| a != b).count();
    println!(
        "particles: glTF {}, OBJ {}; identical prefix {prefix}; faces with other counts {faces_differ}",
        pg.len(),
        po.len()
    );
    assert!(faces_differ <= 5, "{faces_differ} faces differ in count");
    for (scene, name) in [(&g, "g"), (&o, "o")] {
        let out = dir.path().join(format!("{name}.####.png"));
        let (code, _, err) = common::impasto(&[
            "render",
            scene.to_str().unwrap(),
            "--frames",
            "1,25",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{err}");
    }
    for f in ["0001", "0025"] {
        let a = dir.path().join(format!("o.{f}.png"));
        let b = dir.path().join(format!("g.{f}.png"));
        let (code, out, err) =
            common::impasto(&["compare", a.to_str().unwrap(), b.to_str().unwrap()]);
        assert!(code == 0 || code == 1, "{err}");
        println!("frame {f}: OBJ bake vs glTF\n{out}");
        let psnr: f32 = out
            .lines()
            .find_map(|l| l.strip_prefix("PSNR"))
            .and_then(|v| v.split_whitespace().next())
            .and_then(|v| v.parse().ok())
            .unwrap_or(f32::INFINITY);
        assert!(psnr > 30.0, "frame {f}: PSNR {psnr} dB\n{out}");
    }
    // The walk moves: frames 1 and 25 of the glTF render differ.
    let a = dir.path().join("g.0001.png");
    let b = dir.path().join("g.0025.png");
    let (_, out, _) = common::impasto(&["compare", a.to_str().unwrap(), b.to_str().unwrap()]);
    assert!(!out.contains("PSNR             inf"), "{out}");
}

fn scene_error(dir: &Path, toml: &str) -> String {
    let p = common::write(dir, "bad.toml", toml);
    let out = dir.join("o.####.png");
    let (code, _, err) = common::impasto(&[
        "render",
        p.to_str().unwrap(),
        "--frames",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    err
}

#[test]
fn scene_errors_exit_2_and_name_the_problem() {
    let Some(data) = common::shared_data() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let glb = data.join("gltf/CesiumMan/CesiumMan.glb");
    let src = format!("gltf = \"{}\"", glb.display());
    // Both `mesh` and `gltf`.
    let e = scene_error(
        dir.path(),
        &cesium_scene(&format!("{src}\nmesh = \"x.obj\""), CESIUM_CAMERA),
    );
    assert!(
        e.contains("objects[0] (man)") && e.contains("`mesh` and `gltf`"),
        "{e}"
    );
    // A node that is not there.
    let e = scene_error(
        dir.path(),
        &cesium_scene(&format!("{src}\nnode = \"Hero\""), CESIUM_CAMERA),
    );
    assert!(
        e.contains("CesiumMan.glb") && e.contains("`Hero`") && e.contains("`Cesium_Man`"),
        "{e}"
    );
    // `node` without `gltf`.
    let e = scene_error(
        dir.path(),
        &cesium_scene("mesh = \"x.obj\"\nnode = \"Hero\"", CESIUM_CAMERA),
    );
    assert!(e.contains("objects[0] (man).node"), "{e}");
    // An unknown animation.
    let e = scene_error(
        dir.path(),
        &cesium_scene(&format!("{src}\nanimation = \"Dance\""), CESIUM_CAMERA),
    );
    assert!(e.contains("no animation `Dance`"), "{e}");
    // A camera from a file without cameras.
    let cam = format!("[camera]\ngltf = \"{}\"", glb.display());
    let e = scene_error(dir.path(), &cesium_scene(&src, &cam));
    assert!(
        e.contains("camera:") && e.contains("no camera nodes"),
        "{e}"
    );
    // An orthographic camera with `projection` keys of its own.
    let cams = data.join("gltf/Cameras/Cameras.gltf");
    let cam = format!(
        "[camera]\ngltf = \"{}\"\nnode = \"nodes[2]\"\nprojection = \"orthographic\"\nview_height = 2",
        cams.display(),
    );
    let e = scene_error(dir.path(), &cesium_scene(&src, &cam));
    assert!(
        e.contains("camera.gltf") && e.contains("remove `projection` and `view_height`"),
        "{e}"
    );
    // A missing file.
    let e = scene_error(
        dir.path(),
        &cesium_scene("gltf = \"nope.glb\"", CESIUM_CAMERA),
    );
    assert!(e.contains("nope.glb") && e.contains("object `man`"), "{e}");
}

#[test]
fn blender_camera_moves_the_view() {
    let Some(data) = common::shared_data() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let glb = data.join("gltf/blender/test.glb");
    let toml = format!(
        "seed = 3\n[canvas]\nwidth = 160\nheight = 120\n[frames]\nstart = 0\nend = 23\n[camera]\ngltf = \"{g}\"\n[[objects]]\nname = \"cube\"\ngltf = \"{g}\"\nnode = \"Cube\"\nbrush = \"stamp\"\ndensity = 200\nwidth = {{ mean = 0.1 }}\nlength = {{ mean = 0.2 }}\n",
        g = glb.display()
    );
    let p = common::write(dir.path(), "b.toml", &toml);
    let r = impasto::render::load(&p).unwrap();
    let (c0, c23) = (r.camera(0), r.camera(23));
    assert!(
        (c0.eye - Vec3::new(0.0, 3.0, 8.0)).length() < 1e-3,
        "{}",
        c0.eye
    );
    assert!(
        (c23.eye - Vec3::new(4.0, 3.0, 7.0)).length() < 1e-3,
        "{}",
        c23.eye
    );
    assert!((c0.fov_y - 0.7363).abs() < 1e-3);
    // The cube turns 15° per frame: frame 1 shows t = 1/24 s.
    let m0 = r.mesh_at(0, 0, &mut Default::default()).unwrap();
    let m1 = r.mesh_at(0, 1, &mut Default::default()).unwrap();
    assert_eq!(m0.triangles, m1.triangles);
    assert_ne!(m0.positions, m1.positions);
}

#[test]
fn time_offset_and_animation_pick_the_pose() {
    let Some(data) = common::shared_data() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let fox = data.join("gltf/Fox/Fox.glb");
    let scene = |extra: &str| {
        let toml = format!(
            "[canvas]\nwidth = 64\nheight = 64\n[frames]\nstart = 10\nend = 40\nfps = 30\n[camera]\nposition = [0, 50, 300]\nlook_at = [0, 50, 0]\n[[objects]]\nname = \"fox\"\ngltf = \"{}\"\n{extra}\nbrush = \"stamp\"\ndensity = 0.001\nwidth = {{ mean = 1 }}\nlength = {{ mean = 2 }}\n",
            fox.display()
        );
        impasto::render::load(&common::write(dir.path(), "fox.toml", &toml)).unwrap()
    };
    let asset = GltfAsset::load(&fox).unwrap();
    let node = asset.find_node(None, NodeKind::Mesh).unwrap();
    let run = asset.find_animation(Some("Run")).unwrap();
    let start = asset.animations()[run.unwrap()].start;
    // Frame 25 at 30 fps from start 10 is 0.5 s, plus 0.25 s offset.
    let r = scene("animation = \"Run\"\ntime_offset = 0.25");
    let m = r.mesh_at(0, 25, &mut Default::default()).unwrap();
    let want = asset.mesh_at(node, run, start + 0.75).unwrap();
    assert_eq!(m.positions, want.positions);
    // The default is the first animation (Survey).
    let r = scene("");
    let m = r.mesh_at(0, 10, &mut Default::default()).unwrap();
    let s0 = asset.animations()[0].start;
    assert_eq!(
        m.positions,
        asset.mesh_at(node, Some(0), s0).unwrap().positions
    );
}

#[test]
fn cesium_man_evaluation_time() {
    // Printed with --nocapture; no timing assertion.
    let Some(a) = load("CesiumMan/CesiumMan.glb") else {
        return;
    };
    let node = a.find_node(None, NodeKind::Mesh).unwrap();
    let n = 200;
    let t0 = std::time::Instant::now();
    let mut v = 0.0;
    for i in 0..n {
        v += a
            .mesh_at(node, Some(0), i as f32 / 100.0)
            .unwrap()
            .positions[0]
            .x;
    }
    let per = t0.elapsed().as_secs_f64() / n as f64;
    println!(
        "CesiumMan (3273 vertices): {:.3} ms per frame evaluation ({v})",
        per * 1e3
    );
    // A frame with the settings of docs/examples/walk-sequence.toml (640×640, round-oil).
    let dir = tempfile::tempdir().unwrap();
    let toml = format!(
        "seed = 7\n[canvas]\nwidth = 640\nheight = 640\n[frames]\nstart = 1\nend = 48\n[camera]\nposition = [2.4, 1.0, 2.4]\nlook_at = [0.0, 0.75, 0.0]\nfov = 38\n[[lights]]\nkind = \"directional\"\ndirection = [-1.0, -1.0, -0.7]\n[render]\nstroke_anchor = 0.5\n[[objects]]\nname = \"walker\"\ngltf = \"{}\"\nbrush = \"round-oil\"\ndensity = 9000\ncolor_source = \"texture\"\nwidth = {{ mean = 0.018, std = 0.003, min = 0.008, max = 0.03 }}\nlength = {{ mean = 0.035, std = 0.008, min = 0.01, max = 0.06 }}\n",
        a.path.display()
    );
    let r = impasto::render::load(&common::write(dir.path(), "walk.toml", &toml)).unwrap();
    let (_, _, st) = r.render(12, &Default::default()).unwrap();
    let total = st.t_meshes + st.t_visibility + st.t_strokes + st.t_paint;
    println!(
        "CesiumMan frame 12 at 640x640, {} strokes: meshes {:.2} ms of {:.1} ms ({:.2} %)",
        st.painted,
        st.t_meshes * 1e3,
        total * 1e3,
        100.0 * st.t_meshes / total
    );
}

/// Writes a skinned, morphed `side`×`side` grid (two joints, one morph target, both
/// animated over 1 s) as `grid.gltf` + `grid.bin` in `dir`.
fn write_skinned_grid(dir: &Path, side: usize) -> PathBuf {
    let n = side * side;
    let (mut pos, mut nrm, mut jnt, mut wgt, mut tgt) = (vec![], vec![], vec![], vec![], vec![]);
    for j in 0..side {
        for i in 0..side {
            let (x, y) = (i as f32 / (side - 1) as f32, j as f32 / (side - 1) as f32);
            pos.extend([x, y, 0.0]);
            nrm.extend([0.0f32, 0.0, 1.0]);
            jnt.extend([0u16, 1, 0, 0]);
            wgt.extend([1.0 - x, x, 0.0, 0.0]);
            tgt.extend([0.0, 0.0, 0.1 * (6.0 * x).sin()]);
        }
    }
    let mut idx: Vec<u32> = Vec::new();
    for j in 0..side - 1 {
        for i in 0..side - 1 {
            let a = (j * side + i) as u32;
            let s = side as u32;
            idx.extend([a, a + 1, a + s + 1, a, a + s + 1, a + s]);
        }
    }
    let ibm: Vec<f32> = [
        glam::Mat4::IDENTITY,
        glam::Mat4::from_translation(Vec3::new(-0.5, 0.0, 0.0)),
    ]
    .iter()
    .flat_map(|m| m.to_cols_array())
    .collect();
    let q = Quat::from_rotation_y(0.6);
    let parts: Vec<Vec<u8>> = vec![
        f32s(&pos),
        f32s(&nrm),
        jnt.iter().flat_map(|v| v.to_le_bytes()).collect(),
        f32s(&wgt),
        idx.iter().flat_map(|v| v.to_le_bytes()).collect(),
        f32s(&tgt),
        f32s(&ibm),
        f32s(&[0.0, 1.0]),
        f32s(&[0.0, 0.0, 0.0, 1.0, q.x, q.y, q.z, q.w]),
        f32s(&[0.0, 1.0]),
    ];
    let mut buf = Vec::new();
    let mut views = Vec::new();
    for p in &parts {
        views.push(format!(
            "{{\"buffer\":0,\"byteOffset\":{},\"byteLength\":{}}}",
            buf.len(),
            p.len()
        ));
        buf.extend_from_slice(p);
    }
    std::fs::write(dir.join("grid.bin"), &buf).unwrap();
    let acc = |v: usize, ct: u32, count: usize, ty: &str, extra: &str| {
        format!("{{\"bufferView\":{v},\"componentType\":{ct},\"count\":{count},\"type\":\"{ty}\"{extra}}}")
    };
    let accessors = [
        acc(0, 5126, n, "VEC3", ",\"min\":[0,0,0],\"max\":[1,1,0]"),
        acc(1, 5126, n, "VEC3", ""),
        acc(2, 5123, n, "VEC4", ""),
        acc(3, 5126, n, "VEC4", ""),
        acc(4, 5125, idx.len(), "SCALAR", ""),
        acc(5, 5126, n, "VEC3", ",\"min\":[0,0,-0.1],\"max\":[0,0,0.1]"),
        acc(6, 5126, 2, "MAT4", ""),
        acc(7, 5126, 2, "SCALAR", ",\"min\":[0],\"max\":[1]"),
        acc(8, 5126, 2, "VEC4", ""),
        acc(9, 5126, 2, "SCALAR", ""),
    ];
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0,1]}}],
"nodes":[{{"name":"Grid","mesh":0,"skin":0}},{{"name":"root","children":[2]}},{{"name":"tip","translation":[0.5,0,0]}}],
"skins":[{{"joints":[1,2],"inverseBindMatrices":6}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0,"NORMAL":1,"JOINTS_0":2,"WEIGHTS_0":3}},"indices":4,"targets":[{{"POSITION":5}}]}}],"weights":[0]}}],
"accessors":[{}],"bufferViews":[{}],"buffers":[{{"byteLength":{},"uri":"grid.bin"}}],
"animations":[{{"channels":[{{"sampler":0,"target":{{"node":2,"path":"rotation"}}}},{{"sampler":1,"target":{{"node":0,"path":"weights"}}}}],
 "samplers":[{{"input":7,"output":8}},{{"input":7,"output":9}}]}}]}}"#,
        accessors.join(","),
        views.join(","),
        buf.len()
    );
    let p = dir.join("grid.gltf");
    std::fs::write(&p, json).unwrap();
    p
}

#[test]
fn skinned_grid_deforms_and_reports_its_cost() {
    // Timings are printed (--nocapture), never asserted.
    let dir = tempfile::tempdir().unwrap();
    let side = 224; // 50,176 vertices
    let p = write_skinned_grid(dir.path(), side);
    let a = GltfAsset::load(&p).unwrap();
    let m0 = a.mesh_at(0, Some(0), 0.0).unwrap();
    let m1 = a.mesh_at(0, Some(0), 1.0).unwrap();
    assert_eq!(m0.positions.len(), side * side);
    // At t = 0 the rest pose with no morph: the grid is flat.
    assert!(m0.positions.iter().all(|p| p.z.abs() < 1e-6));
    // At t = 1 the x = 1 edge (all weight on the tip joint) is turned 0.6 rad about the
    // tip at x = 0.5, and the morph target is fully on.
    let corner = m1.positions[side - 1];
    let want = Vec3::new(0.5, 0.0, 0.0)
        + Quat::from_rotation_y(0.6) * Vec3::new(0.5, 0.0, 0.1 * 6f32.sin());
    assert!(close(corner, want, 1e-5), "{corner} vs {want}");
    let reps = 20;
    let t0 = std::time::Instant::now();
    for i in 0..reps {
        std::hint::black_box(a.mesh_at(0, Some(0), i as f32 / reps as f32).unwrap());
    }
    let eval = t0.elapsed().as_secs_f64() / reps as f64;
    // A frame of the same object: 640×640, about 20k strokes.
    let toml = format!(
        "[canvas]\nwidth = 640\nheight = 640\n[frames]\nstart = 0\nend = 24\n[camera]\nposition = [0.5, 0.5, 2.2]\nlook_at = [0.5, 0.5, 0]\n[[lights]]\nkind = \"directional\"\n[[objects]]\nname = \"grid\"\ngltf = \"{}\"\nbrush = \"round-oil\"\ndensity = 20000\nwidth = {{ mean = 0.012 }}\nlength = {{ mean = 0.03 }}\n",
        p.display()
    );
    let r = impasto::render::load(&common::write(dir.path(), "grid.toml", &toml)).unwrap();
    let (_, _, st) = r.render(12, &Default::default()).unwrap();
    let total = st.t_meshes + st.t_visibility + st.t_strokes + st.t_paint;
    println!(
        "skinned+morphed grid, {} vertices: evaluation {:.2} ms; frame 12 at 640x640, {} strokes: meshes {:.2} ms of {:.1} ms ({:.2} %)",
        side * side,
        eval * 1e3,
        st.painted,
        st.t_meshes * 1e3,
        total * 1e3,
        100.0 * st.t_meshes / total
    );
}

#[test]
fn scene_command_writes_a_scene_that_renders() {
    let Some(glb) = sample("blender/test.glb") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    // Printed: absolute paths, loads from anywhere.
    let (code, out, err) = common::impasto(&["scene", glb.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(out.matches("[[objects]]").count(), 2, "{out}");
    assert!(
        out.contains("node = \"Sphere\"") && out.contains("node = \"Cube\""),
        "{out}"
    );
    assert!(
        out.contains("[camera]\ngltf = ") && out.contains("node = \"Camera\""),
        "{out}"
    );
    assert!(out.contains("kind = \"directional\""), "{out}");
    let abs = std::fs::canonicalize(&glb).unwrap();
    assert!(
        out.contains(&format!("gltf = \"{}\"", abs.display())),
        "{out}"
    );
    // The base colours, sRGB: 0.8 → 231, 0.1 → 89.
    assert!(out.contains("mean = [231, 89, 89]"), "{out}");
    // Written with -o: relative to the file's folder.
    let sub = dir.path().join("shots/a");
    std::fs::create_dir_all(&sub).unwrap();
    let scene = sub.join("shot.toml");
    let (code, _, err) = common::impasto(&[
        "scene",
        glb.to_str().unwrap(),
        "-o",
        scene.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&scene).unwrap();
    assert!(text.contains("gltf = \"../"), "{text}");
    let frames = dir.path().join("f.####.png");
    let (code, _, err) = common::impasto(&[
        "render",
        scene.to_str().unwrap(),
        "--frames",
        "1",
        "--out",
        frames.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(dir.path().join("f.0001.png").is_file());
    // Bad input exits 2 and names the file.
    let (code, _, err) = common::impasto(&["scene", "nope.glb"]);
    assert_eq!(code, 2);
    assert!(err.contains("nope.glb"), "{err}");
}

#[test]
fn corrupted_files_are_errors_not_panics() {
    use rand::{Rng, SeedableRng};
    let dir = tempfile::tempdir().unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(18);
    let mut sources: Vec<(&str, Vec<u8>)> = Vec::new();
    for rel in [
        "BoxAnimated/BoxAnimated.glb",
        "SimpleMorph/SimpleMorph.gltf",
        "AnimatedTriangle/AnimatedTriangle.gltf",
        "CesiumMan/CesiumMan.glb",
    ] {
        let Some(p) = sample(rel) else { return };
        sources.push((rel, std::fs::read(p).unwrap()));
    }
    let id = Quat::IDENTITY;
    sources.push((
        "hand",
        hand_gltf("CUBICSPLINE", id, id, 4, "", None).0.into_bytes(),
    ));
    let mut loaded = 0;
    for (rel, bytes) in &sources {
        // CesiumMan is large: corrupt its JSON chunk (the first 12 KB) only.
        let span = bytes.len().min(12_000);
        for case in 0..150 {
            let mut b = bytes.clone();
            for _ in 0..rng.random_range(1..4) {
                let i = rng.random_range(0..span);
                b[i] = if rng.random_bool(0.5) {
                    rng.random()
                } else {
                    b"0123456789-.e[]{},\""[rng.random_range(0..19)]
                };
            }
            let ext = if rel.ends_with(".glb") { "glb" } else { "gltf" };
            let p = dir.path().join(format!("c.{ext}"));
            std::fs::write(&p, &b).unwrap();
            let r = std::panic::catch_unwind(|| {
                let Ok(a) = GltfAsset::load(&p) else {
                    return false;
                };
                for n in a.nodes_with(NodeKind::Mesh) {
                    for t in [-1.0, 0.0, 0.3, 1.7, 100.0] {
                        let _ = a.mesh_at(n, a.find_animation(None).ok().flatten(), t);
                    }
                }
                for n in a.nodes_with(NodeKind::Camera) {
                    let _ = a.camera(n);
                }
                true
            });
            match r {
                Ok(ok) => loaded += ok as usize,
                Err(_) => panic!("{rel}, case {case}: panicked"),
            }
        }
    }
    println!(
        "{loaded} of {} corrupted files still loaded",
        150 * sources.len()
    );
}

#[test]
fn joints_below_the_skinned_node_without_skeleton() {
    // The skinned node is moved by 10 along x and is the joints' parent (no `skeleton`
    // property). The joints carry that move; the node's own transform is ignored for
    // skinning, so the mesh moves by 10, not 20.
    let dir = tempfile::tempdir().unwrap();
    let p = write_skinned_grid(dir.path(), 8);
    let json = std::fs::read_to_string(&p).unwrap();
    let json = json
        .replace(
            r#"{"name":"Grid","mesh":0,"skin":0}"#,
            r#"{"name":"Grid","mesh":0,"skin":0,"translation":[10,0,0],"children":[1]}"#,
        )
        .replace(
            r#""scenes":[{"nodes":[0,1]}]"#,
            r#""scenes":[{"nodes":[0]}]"#,
        );
    assert!(!json.contains("skeleton"));
    std::fs::write(&p, json).unwrap();
    let a = GltfAsset::load(&p).unwrap();
    let m = a.mesh_at(0, Some(0), 0.0).unwrap();
    assert!(
        close(m.positions[0], Vec3::new(10.0, 0.0, 0.0), 1e-5),
        "{}",
        m.positions[0]
    );
    assert!(
        close(m.positions[7], Vec3::new(11.0, 0.0, 0.0), 1e-5),
        "{}",
        m.positions[7]
    );
}

#[test]
fn external_image_and_buffer_resolve_next_to_the_gltf() {
    let (Some(sep), Some(glb)) = (
        load("CesiumMan/glTF/CesiumMan.gltf"),
        load("CesiumMan/CesiumMan.glb"),
    ) else {
        return;
    };
    let (a, b) = (mesh_at(&sep, 1.0), mesh_at(&glb, 1.0));
    assert_eq!(a.positions, b.positions);
    let tex = |m: &impasto::mesh::Mesh| {
        let t = m.materials[m.tri_material[0] as usize]
            .texture
            .clone()
            .unwrap();
        (t.width, t.height, t.sample(glam::Vec2::new(0.3, 0.6)))
    };
    assert_eq!(tex(&a), tex(&b));
    assert_eq!((tex(&a).0, tex(&a).1), (1024, 1024));
}
