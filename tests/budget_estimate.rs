//! The resource budget's memory estimate against measured peak memory.
//!
//! Each case renders one frame with the binary (`--stats` records the peak resident
//! set, `VmHWM`) and computes the library's estimate of the same job
//! (`impasto::budget::estimate`). The estimate must not be below the measured peak:
//! the budget refuses jobs on it, so an estimate that under-counts lets a job through
//! that the machine cannot hold. Nor may it be far above it, or the budget refuses jobs
//! that fit: the documented margin is at most [`MAX_OVER`] times the peak plus
//! [`SLACK`]. The cases paint every particle (a quad facing the camera), which is the
//! estimate's assumption; a closed mesh culls about half, and the estimate is then about
//! twice its peak (docs/farm.md has the table).

mod common;

use std::path::Path;

use impasto::budget::{estimate, RenderWork, Work};

/// Largest ratio of the estimate to the measured peak.
const MAX_OVER: f64 = 3.0;
/// Bytes the estimate may exceed [`MAX_OVER`] × peak by (the base of the process).
const SLACK: f64 = (64 << 20) as f64;

/// Renders `scene` with `args` and returns the peak resident set in bytes.
fn measured_peak(dir: &Path, scene: &Path, args: &[&str]) -> f64 {
    let stats = dir.join("stats.json");
    let mut all = vec![
        "render",
        scene.to_str().unwrap(),
        "--threads",
        "2",
        "-q",
        "--stats",
        stats.to_str().unwrap(),
    ];
    all.extend_from_slice(args);
    let (code, _, err) = common::impasto(&all);
    assert_eq!(code, 0, "render failed: {err}");
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&stats).unwrap()).unwrap();
    v.as_array().unwrap()[0]["peak_rss_kb"].as_u64().unwrap() as f64 * 1024.0
}

/// Checks the estimate of `work` on `scene` against the peak of the render.
fn check(name: &str, scene: &Path, work: RenderWork, args: &[&str]) {
    let dir = scene.parent().unwrap();
    let s = impasto::shot::load_scene(scene, None).unwrap();
    let est = estimate(&s, &Work::Render(RenderWork { threads: 2, ..work }));
    let peak = measured_peak(dir, scene, args);
    let mib = |b: f64| b / (1 << 20) as f64;
    eprintln!(
        "{name}: {:.0} particles, estimate {:.0} MiB, peak {:.0} MiB ({:.2}×)",
        est.particles(),
        mib(est.bytes()),
        mib(peak),
        est.bytes() / peak
    );
    assert!(
        est.bytes() >= peak,
        "{name}: the estimate {:.0} MiB is below the measured peak {:.0} MiB",
        mib(est.bytes()),
        mib(peak)
    );
    assert!(
        est.bytes() <= MAX_OVER * peak + SLACK,
        "{name}: the estimate {:.0} MiB is more than {MAX_OVER}× the peak {:.0} MiB",
        mib(est.bytes()),
        mib(peak)
    );
}

/// A quad filling most of a 960×540 view, `density` particles per unit², brush `brush`.
fn quad_scene(dir: &Path, brush: &str, density: f32) -> std::path::PathBuf {
    common::write(
        dir,
        "quad.obj",
        "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3\nf 1 3 4\n",
    );
    common::write(
        dir,
        "scene.toml",
        &format!(
            "seed = 3\noutput = \"out/q.####.png\"\n[canvas]\nwidth = 960\nheight = 540\n\
             [frames]\nstart = 1\nend = 1\n[camera]\nposition = [0, 0, 2.5]\n\
             [[objects]]\nname = \"quad\"\nmesh = \"quad.obj\"\nbrush = \"{brush}\"\n\
             density = {density}\nwidth = {{ mean = 0.02 }}\nlength = {{ mean = 0.05 }}\n"
        ),
    )
}

#[test]
fn estimate_covers_a_bristle_render() {
    let dir = tempfile::tempdir().unwrap();
    let scene = quad_scene(dir.path(), "round-oil", 25_000.0);
    check(
        "bristle, 100 k particles",
        &scene,
        RenderWork::default(),
        &[],
    );
}

#[test]
fn estimate_covers_a_stamp_render_with_exr_passes() {
    let dir = tempfile::tempdir().unwrap();
    let scene = quad_scene(dir.path(), "stamp", 25_000.0);
    let out = dir.path().join("out/q.####").display().to_string();
    check(
        "stamp, PNG + EXR with id and matte passes",
        &scene,
        RenderWork {
            exr: true,
            ids: true,
            mattes: true,
            ..Default::default()
        },
        &["--format", "both", "-o", &out, "--passes", "id,mattes"],
    );
}

#[test]
fn estimate_covers_a_large_canvas() {
    let dir = tempfile::tempdir().unwrap();
    let scene = quad_scene(dir.path(), "stamp", 2_000.0);
    let text = std::fs::read_to_string(&scene)
        .unwrap()
        .replace("width = 960\nheight = 540", "width = 3840\nheight = 2160");
    std::fs::write(&scene, text).unwrap();
    check("stamp, 3840×2160", &scene, RenderWork::default(), &[]);
}

#[test]
fn estimate_covers_a_skinned_gltf() {
    let Some(data) = common::shared_data() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let glb = dir.path().join("CesiumMan.glb");
    std::fs::copy(data.join("gltf/CesiumMan/CesiumMan.glb"), &glb).unwrap();
    let out = dir.path().join("out/c.####.png").display().to_string();
    check(
        "glTF CesiumMan (skinned, textured)",
        &glb,
        RenderWork::default(),
        &["--frames", "1", "-o", &out],
    );
}
