//! Fuzzes the glTF reader: any bytes as a `.glb` (or JSON `.gltf`: a GLB reader falls
//! back to JSON when the magic is missing), loaded with its buffers and images, then
//! every mesh node evaluated at two times of every animation and every camera read.
//! It may refuse, never panic, hang or run out of memory; a mesh it gives has finite
//! positions and normals, one normal per position, and triangles that index them.
//!
//! `GltfAsset::load` catches a panic inside the `gltf` crate and returns it as an error
//! (the last guard for files its checks did not foresee); this target lets such a
//! caught panic pass silently and counts only those that escape.
#![no_main]

use impasto::mesh::gltf::{GltfAsset, NodeKind};
use libfuzzer_sys::fuzz_target;
use std::path::PathBuf;
use std::sync::{Once, OnceLock};

/// One file per fuzzing process, in memory-backed `/dev/shm` where there is one.
fn path() -> &'static PathBuf {
    static P: OnceLock<PathBuf> = OnceLock::new();
    P.get_or_init(|| {
        let dir = if std::path::Path::new("/dev/shm").is_dir() {
            PathBuf::from("/dev/shm")
        } else {
            std::env::temp_dir()
        };
        dir.join(format!("impasto-fuzz-{}.glb", std::process::id()))
    })
}

fuzz_target!(|data: &[u8]| {
    static QUIET: Once = Once::new();
    // libfuzzer-sys's hook aborts on any panic, caught or not; without it a caught
    // panic passes, and one that escapes still ends the run as a crash (the harness
    // aborts when the input's call unwinds). Rerun a crash input through
    // tests/fuzz_regressions.rs for its message.
    QUIET.call_once(|| std::panic::set_hook(Box::new(|_| {})));
    std::fs::write(path(), data).expect("write the input");
    let Ok(asset) = GltfAsset::load(path()) else {
        return;
    };
    let animations: Vec<Option<usize>> = std::iter::once(None)
        .chain((0..asset.animations().len()).map(Some))
        .collect();
    for node in asset.nodes_with(NodeKind::Mesh) {
        for &anim in &animations {
            for t in [0.0, 0.37] {
                if let Ok(mesh) = asset.mesh_at(node, anim, t) {
                    let n = mesh.positions.len();
                    assert!(mesh.positions.iter().all(|p| p.is_finite()));
                    assert_eq!(mesh.normals.len(), n);
                    assert!(mesh.normals.iter().all(|v| v.is_finite()));
                    assert!(mesh.triangles.iter().flatten().all(|&i| (i as usize) < n));
                    assert_eq!(mesh.tri_material.len(), mesh.triangles.len());
                }
            }
        }
    }
    for node in asset.nodes_with(NodeKind::Camera) {
        let _ = asset.camera(node);
    }
});
