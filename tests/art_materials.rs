//! Materials for art direction (issue 17): MTL `Kd` and glTF `baseColorFactor` are both
//! linear and reach particles the same way, textures are sRGB-decoded, a missing
//! texture is only a warning for `constant` and `material` colours, and emissive faces
//! (`emission`, `unlit`) paint their own colour without shading.

mod common;

use std::collections::HashMap;
use std::path::Path;

use impasto::mesh::gltf::{GltfAsset, NodeKind};
use impasto::mesh::load_obj;

#[test]
fn mtl_kd_and_gltf_base_colour_are_both_linear_and_emission_is_read() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    common::write(
        d,
        "m.obj",
        "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl lamp\nf 1 2 3\n",
    );
    common::write(
        d,
        "m.mtl",
        "newmtl lamp\nKd 0.5 0.25 0.1\nKe 4 3 1\nmap_Kd nowhere.png\n",
    );
    let obj = load_obj(&d.join("m.obj"), true, &mut HashMap::new()).unwrap();
    let m = &obj.materials[0];
    assert_eq!(m.kd, [0.5, 0.25, 0.1], "Kd must not be sRGB-decoded");
    assert_eq!(m.emission, [4.0, 3.0, 1.0]);
    assert!(m.texture.is_none(), "a missing map_Kd leaves no texture");

    let pos: Vec<u8> = [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]
        .iter()
        .flat_map(|x| x.to_le_bytes())
        .collect();
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],
"nodes":[{{"name":"Tri","mesh":0}}],
"materials":[{{"name":"lamp","pbrMetallicRoughness":{{"baseColorFactor":[0.5,0.25,0.1,1]}},"emissiveFactor":[1,0.5,0]}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"material":0}}]}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}}],
"bufferViews":[{{"buffer":0,"byteLength":36}}],
"buffers":[{{"byteLength":36,"uri":"data:application/octet-stream;base64,{}"}}]}}"#,
        base64::encode(&pos)
    );
    common::write(d, "m.gltf", &json);
    let asset = GltfAsset::load(&d.join("m.gltf")).unwrap();
    let node = asset.find_node(None, NodeKind::Mesh).unwrap();
    let mesh = asset.mesh_at(node, None, 0.0).unwrap();
    let g = &mesh.materials[mesh.tri_material[0] as usize];
    assert_eq!(g.kd, m.kd, "glTF baseColorFactor and MTL Kd disagree");
    assert_eq!(g.emission, [1.0, 0.5, 0.0]);
}

/// Mean 8-bit colour of columns `x0..x1` of rows 60..100 of a 320×160 PNG (inside the squares).
fn mean(png: &Path, x0: u32, x1: u32) -> [f64; 3] {
    let img = image::open(png).unwrap().to_rgb8();
    let (mut s, mut n) = ([0.0f64; 3], 0.0);
    for y in 60..100 {
        for x in x0..x1 {
            let p = img.get_pixel(x, y).0;
            for (v, c) in s.iter_mut().zip(p) {
                *v += c as f64;
            }
            n += 1.0;
        }
    }
    s.map(|v| v / n)
}

/// Two squares in one OBJ, the left with material `panel` (dark `Kd`, bright `Ke`), the
/// right with `wall`; rendered with `extra` object keys under an ambient-only light.
fn render_panels(d: &Path, name: &str, extra: &str) -> (i32, String, [f64; 3], [f64; 3]) {
    let obj = common::two_squares_obj("p.mtl", ("panel", "wall"), 1.6, 2);
    common::write(d, "p.obj", &obj);
    common::write(
        d,
        "p.mtl",
        "newmtl panel\nKd 0.1 0.1 0.1\nKe 8 6 2\n\nnewmtl wall\nKd 0.5 0.5 0.5\nmap_Kd missing.png\n",
    );
    let scene = format!(
        "{}[render]\nambient = 0.3\n{}",
        common::header(320, 160, (1, 1)).replace("out/f.####.png", &format!("out/{name}.####.png")),
        common::object(
            "p",
            "p.obj",
            3000.0,
            &format!("color_source = \"material\"\n{extra}")
        )
    );
    let path = common::write(d, &format!("{name}.toml"), &scene);
    let (code, _, err) = common::impasto(&["render", path.to_str().unwrap()]);
    if code != 0 {
        return (code, err, [0.0; 3], [0.0; 3]);
    }
    let png = d.join(format!("out/{name}.0001.png"));
    (code, err, mean(&png, 95, 145), mean(&png, 175, 225))
}

#[test]
fn emissive_faces_paint_their_colour_unlit() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (c, err, plain_l, plain_r) = render_panels(d, "plain", "");
    assert_eq!(c, 0, "{err}");
    // The missing texture of `wall` is a warning, not an error.
    assert!(
        err.contains("warning") && err.contains("missing.png"),
        "{err}"
    );
    // Lit by ambient 0.3 only, the dark panel is dark.
    assert!(plain_l.iter().all(|v| *v < 90.0), "{plain_l:?}");

    // `emission = {}`: `panel` emits (Ke 8 6 2, scaled to 1, 0.75, 0.25), unlit.
    let (c, err, l, r) = render_panels(d, "ke", "emission = {}");
    assert_eq!(c, 0, "{err}");
    assert!(
        l[0] > 225.0 && l[1] > 195.0 && l[1] < 240.0 && l[2] < 170.0,
        "panel {l:?}"
    );
    // The wall is untouched: the same bytes' worth of colour as before.
    assert!(
        (0..3).all(|k| (r[k] - plain_r[k]).abs() < 1.0),
        "{r:?} vs {plain_r:?}"
    );

    // Named materials and a colour override.
    let (c, err, l, r) = render_panels(
        d,
        "named",
        "emission = { materials = [\"wall\"], color = [40, 200, 60] }",
    );
    assert_eq!(c, 0, "{err}");
    assert!(
        (0..3).all(|k| (l[k] - plain_l[k]).abs() < 1.0),
        "panel changed: {l:?}"
    );
    assert!(r[1] > 170.0 && r[0] < 90.0 && r[2] < 100.0, "wall {r:?}");

    // `unlit = true`: Kd 0.5 (linear) paints sRGB about 188, not 0.5 × 0.3 light.
    let (c, err, _, r) = render_panels(d, "unlit", "unlit = true");
    assert_eq!(c, 0, "{err}");
    assert!(
        r.iter().all(|v| (*v - 188.0).abs() < 14.0),
        "unlit wall {r:?}"
    );
    assert!(plain_r.iter().all(|v| *v < 140.0), "lit wall {plain_r:?}");

    // Bad values name their key.
    let (c, err, _, _) = render_panels(d, "bad", "emission = { color = [300, 0, 0] }");
    assert_eq!(c, 2, "{err}");
    assert!(err.contains("objects[0] (p).emission.color"), "{err}");
}
