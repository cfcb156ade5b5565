//! Steady memory over a long batch: 500 frames of a small animated scene in one process,
//! with peak RSS (`VmHWM`, from the per-frame `--stats` records) at frame 500 within 5% of
//! its value at frame 50. A leak of even a few KiB per frame would break this.

mod farm_support;

use farm_support::*;

/// Writes the 500-frame scene into `dir`: a square turning on transform keys in front
/// of an orbiting camera, painted with the stamp brush, both PNG and EXR written.
fn long_scene(dir: &std::path::Path) -> std::path::PathBuf {
    write(dir, "sq.obj", &square_obj(0.0, 0.0, 0.0, 2.0, 8));
    let toml = header(160, 120, (1, 500))
        + "[camera.orbit]\nradius = 5\nheight = 0.3\nstart_angle = -30\ndegrees_per_frame = 0.12\n"
        + &object(
            "sq",
            "sq.obj",
            100.0,
            "transform = { keys = [{ frame = 1 }, { frame = 500, translate = [0.2, 0.1, 0], rotate = [0, 20, 30], scale = 0.8 }] }",
        );
    write(dir, "scene.toml", &toml)
}

#[test]
fn peak_rss_is_steady_over_500_frames() {
    if !cfg!(target_os = "linux") {
        eprintln!("note: RSS is read from /proc/self/status; skipping off Linux");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let scene = long_scene(dir.path());
    let stats = dir.path().join("stats.json");
    let out = dir.path().join("out").join("f.####").display().to_string();
    let t = std::time::Instant::now();
    render_ok(&[
        "render",
        scene.to_str().unwrap(),
        "--out",
        &out,
        "--format",
        "both",
        "--brush-model",
        "stamp",
        "--threads",
        "2",
        "-q",
        "--stats",
        stats.to_str().unwrap(),
    ]);
    let secs = t.elapsed().as_secs_f64();
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&stats).unwrap()).unwrap();
    let recs = v.as_array().unwrap();
    assert_eq!(recs.len(), 500);
    let at = |f: usize, k: &str| recs[f - 1][k].as_u64().unwrap();
    assert_eq!(at(500, "frame"), 500);
    let painted: Vec<u64> = recs
        .iter()
        .map(|r| r["painted"].as_u64().unwrap())
        .collect();
    let (lo, hi) = (painted.iter().min().unwrap(), painted.iter().max().unwrap());
    let (p50, p500) = (at(50, "peak_rss_kb"), at(500, "peak_rss_kb"));
    let (r50, r500) = (at(50, "rss_kb"), at(500, "rss_kb"));
    eprintln!(
        "500 frames 160x120, {lo}-{hi} strokes/frame, {secs:.1} s: peak RSS {p50} KiB at \
         frame 50, {p500} KiB at frame 500 ({:+.2}%); RSS {r50} -> {r500} KiB",
        100.0 * (p500 as f64 / p50 as f64 - 1.0)
    );
    assert!(
        *lo >= 200,
        "the scene should paint a few hundred strokes, got {lo}"
    );
    // 5 %, or 1 MiB where that is more: where the allocator's per-thread arenas land
    // moves the peak by a few hundred KiB from run to run (seen once at +5.1 %, 716
    // KiB), while a leak of 2.3 KiB a frame already passes 1 MiB over these 450.
    assert!(
        p500 as f64 <= (p50 as f64 * 1.05).max(p50 as f64 + 1024.0),
        "peak RSS grew from {p50} KiB (frame 50) to {p500} KiB (frame 500)"
    );
}
