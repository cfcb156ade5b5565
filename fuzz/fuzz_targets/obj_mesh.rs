//! Fuzzes the OBJ/MTL reader (tobj plus impasto's diagnostics): any bytes as an OBJ
//! file, with materials. It may refuse, never panic; a mesh it accepts has finite
//! positions and normals, one normal per position, and triangles that index them.
#![no_main]

use impasto::mesh::load_obj;
use libfuzzer_sys::fuzz_target;
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::OnceLock;

/// One file per fuzzing process, in memory-backed `/dev/shm` where there is one.
fn path() -> &'static PathBuf {
    static P: OnceLock<PathBuf> = OnceLock::new();
    P.get_or_init(|| {
        let dir = if std::path::Path::new("/dev/shm").is_dir() {
            PathBuf::from("/dev/shm")
        } else {
            std::env::temp_dir()
        };
        dir.join(format!("impasto-fuzz-{}.obj", std::process::id()))
    })
}

fuzz_target!(|data: &[u8]| {
    std::fs::write(path(), data).expect("write the input");
    let mut cache = HashMap::new();
    if let Ok(mesh) = load_obj(path(), true, &mut cache) {
        let n = mesh.positions.len();
        assert!(mesh.positions.iter().all(|p| p.is_finite()));
        assert_eq!(mesh.normals.len(), n);
        assert!(mesh.normals.iter().all(|v| v.is_finite()));
        assert!(mesh.triangles.iter().flatten().all(|&i| (i as usize) < n));
        assert_eq!(mesh.tri_material.len(), mesh.triangles.len());
    }
});
