//! Fuzzes the scene reader: any bytes as a scene file, parsed (`deny_unknown_fields`,
//! key paths in errors) and, when it parses, validated. Neither may panic or hang; the
//! meshes are not loaded (that is the OBJ target's job).
#![no_main]

use impasto::scene::Scene;
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let src = String::from_utf8_lossy(data);
    if let Ok(scene) = Scene::from_toml(&src, Path::new("/fuzz/scene.toml")) {
        let _ = scene.validate();
        let _ = scene.frame_range();
    }
});
