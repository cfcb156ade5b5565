//! Inputs the fuzz targets (`fuzz/fuzz_targets/`) once crashed on, kept as regression
//! tests: each file of `tests/fuzz_regressions/` goes through the same reader as its
//! target, named by its prefix (`scene_toml-`, `obj_mesh-`, `gltf_mesh-`), and must be refused or
//! read, never panic.

use std::collections::HashMap;
use std::path::Path;

#[test]
fn every_saved_crash_input_is_handled() {
    let dir = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fuzz_regressions"
    ));
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        let bytes = std::fs::read(&p).unwrap();
        if name.starts_with("scene_toml-") {
            let src = String::from_utf8_lossy(&bytes);
            if let Ok(scene) = impasto::scene::Scene::from_toml(&src, Path::new("/fuzz/scene.toml"))
            {
                let _ = scene.validate();
            }
        } else if name.starts_with("obj_mesh-") {
            let tmp = tempfile::tempdir().unwrap();
            let obj = tmp.path().join("input.obj");
            std::fs::write(&obj, &bytes).unwrap();
            let _ = impasto::mesh::load_obj(&obj, true, &mut HashMap::new());
        } else if name.starts_with("gltf_mesh-") {
            let tmp = tempfile::tempdir().unwrap();
            let glb = tmp.path().join("input.glb");
            std::fs::write(&glb, &bytes).unwrap();
            if let Ok(a) = impasto::mesh::gltf::GltfAsset::load(&glb) {
                use impasto::mesh::gltf::NodeKind;
                for node in a.nodes_with(NodeKind::Mesh) {
                    for anim in std::iter::once(None).chain((0..a.animations().len()).map(Some)) {
                        let _ = a.mesh_at(node, anim, 0.37);
                    }
                }
                for node in a.nodes_with(NodeKind::Camera) {
                    let _ = a.camera(node);
                }
            }
        } else {
            panic!("{name}: no target prefix (scene_toml-, obj_mesh- or gltf_mesh-)");
        }
        n += 1;
    }
    assert!(n > 0, "no saved inputs in {}", dir.display());
}
