//! Resume after an injected kill: a render killed with SIGKILL and restarted with
//! `--resume` ends with every frame present, byte-identical to an uninterrupted run, and
//! no temporary files left behind.

mod farm_support;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use farm_support::*;

fn frame_count(dir: &Path) -> usize {
    std::fs::read_dir(dir)
        .map(|d| {
            d.flatten()
                .filter(|e| e.file_name().to_string_lossy().ends_with(".png"))
                .filter(|e| !e.file_name().to_string_lossy().starts_with('.'))
                .count()
        })
        .unwrap_or(0)
}

/// Starts a render of every frame into `out`, waits until at least `at_least` frames
/// exist, then SIGKILLs it. Returns how many frames existed after the kill.
fn render_and_kill(scene: &Path, out: &Path, at_least: usize) -> usize {
    let mut child = Command::new(env!("CARGO_BIN_EXE_impasto"))
        .args(["render", scene.to_str().unwrap(), "--out", &pattern(out)])
        .args(["--threads", "1", "--resume", "--quiet"])
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(60);
    while frame_count(out) < at_least {
        assert!(Instant::now() < deadline, "no frame appeared within 60 s");
        if let Some(status) = child.try_wait().unwrap() {
            panic!("render finished ({status}) before it could be killed");
        }
        std::thread::sleep(Duration::from_millis(1));
    }
    child.kill().unwrap(); // SIGKILL on Unix
    let status = child.wait().unwrap();
    assert!(!status.success(), "the render was not killed: {status}");
    frame_count(out)
}

#[test]
fn killed_render_resumes_to_identical_frames() {
    let dir = tempfile::tempdir().unwrap();
    // Big enough that a frame takes tens of milliseconds, so the kill lands mid-run.
    let scene = animated_scene(dir.path(), 320, 240, 400.0);
    let total = (FRAMES.1 - FRAMES.0 + 1) as usize;

    let reference = dir.path().join("reference");
    render_ok(&[
        "render",
        scene.to_str().unwrap(),
        "--out",
        &pattern(&reference),
        "-q",
    ]);
    let want = files(&reference);
    assert_eq!(want.len(), total);

    let out = dir.path().join("out");
    let first = render_and_kill(&scene, &out, 1);
    assert!(
        first < total,
        "all {total} frames were done before the kill"
    );
    let second = render_and_kill(&scene, &out, first + 2);
    assert!(
        second < total,
        "all {total} frames were done before the second kill"
    );
    // A kill in the middle of writing leaves a temporary sibling; plant one for a frame
    // that is not done yet, as such a kill would have.
    let pending = (FRAMES.0..=FRAMES.1)
        .map(|f| format!("f.{f:04}.png"))
        .find(|n| !out.join(n).exists())
        .unwrap();
    std::fs::write(out.join(format!(".{pending}.tmp-999999-0")), b"half a PNG").unwrap();

    let err = render_ok(&[
        "render",
        scene.to_str().unwrap(),
        "--out",
        &pattern(&out),
        "--resume",
    ]);
    let skipped = err
        .lines()
        .filter(|l| l.contains("exists, skipped"))
        .count();
    assert_eq!(
        skipped, second,
        "resume must skip exactly the finished frames: {err}"
    );
    let got = files(&out);
    let leftovers: Vec<&String> = got.keys().filter(|k| k.starts_with('.')).collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
    assert_eq!(got.len(), total);
    for (name, bytes) in &want {
        assert!(
            got[name] == *bytes,
            "{name} differs from the uninterrupted run"
        );
    }
}

#[test]
fn resume_rerenders_a_frame_with_a_missing_pass() {
    let dir = tempfile::tempdir().unwrap();
    let scene = animated_scene(dir.path(), 64, 48, 30.0);
    let s = scene.to_str().unwrap();
    let out = dir.path().join("out");
    let pat = out.join("f.####").display().to_string();
    let args = [
        "render", s, "--out", &pat, "--frames", "1-2", "--format", "both",
    ];
    render_ok(&args);
    let exr2 = out.join("f.0002.exr");
    let want = std::fs::read(&exr2).unwrap();
    // As if killed between renaming frame 2's PNG and its EXR.
    std::fs::remove_file(&exr2).unwrap();
    let mut resume = args.to_vec();
    resume.push("--resume");
    let err = render_ok(&resume);
    assert!(err.contains("frame 1: exists, skipped"), "{err}");
    assert!(
        err.lines()
            .any(|l| l.starts_with("frame 2: ") && l.contains("strokes")),
        "{err}"
    );
    assert_eq!(std::fs::read(&exr2).unwrap(), want);
}
