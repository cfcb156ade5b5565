//! The interactive preview window under Xvfb: it opens, shows painted strokes, follows a
//! mouse drag, steps a frame, toggles the full brushes, writes its camera and closes.
//!
//! Needs the Debian packages `xvfb`, `xdotool` and `imagemagick` (for `import`). Without
//! them the test skips with a note, except under `CI=true`, where it fails.

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

mod common;
use common::{collect, count, wait_for};

/// Kills the children (window first, then the X server) however the test ends.
#[derive(Default)]
struct Guard(Vec<Child>);

impl Drop for Guard {
    fn drop(&mut self) {
        for c in self.0.iter_mut().rev() {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

fn have(tool: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {tool}")])
        .stdout(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// Runs an X client with a 20 s limit.
fn x(display: &str, args: &[&str]) -> std::process::Output {
    let o = Command::new("timeout")
        .arg("20")
        .args(args)
        .env("DISPLAY", display)
        .stdin(Stdio::null())
        .output()
        .unwrap_or_else(|e| panic!("{args:?}: {e}"));
    assert!(
        o.status.success(),
        "{args:?} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// A key press held long enough to be seen between two window updates.
fn key(display: &str, k: &str) {
    x(display, &["xdotool", "keydown", k]);
    std::thread::sleep(Duration::from_millis(150));
    x(display, &["xdotool", "keyup", k]);
}

fn shot(display: &str, win: &str, path: &Path) -> image::RgbImage {
    x(display, &["import", "-window", win, path.to_str().unwrap()]);
    image::open(path).unwrap().to_rgb8()
}

fn differing(a: &image::RgbImage, b: &image::RgbImage) -> usize {
    a.pixels()
        .zip(b.pixels())
        .filter(|(p, q)| p.0.iter().zip(q.0).any(|(u, v)| u.abs_diff(v) > 16))
        .count()
}

#[test]
fn window_under_xvfb_shows_strokes_and_follows_the_mouse_and_keys() {
    let missing: Vec<&str> = ["Xvfb", "xdotool", "import", "timeout"]
        .into_iter()
        .filter(|t| !have(t))
        .collect();
    if !missing.is_empty() {
        let msg =
            format!("missing {missing:?}; install the Debian packages xvfb xdotool imagemagick");
        if std::env::var("CI").is_ok_and(|v| v == "true") {
            panic!("{msg} (CI=true: this test must not skip)");
        }
        eprintln!("note: {msg}; skipping the window test");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let opts = impasto::demo::DemoOptions {
        width: 320,
        height: 180,
        ..Default::default()
    };
    let scene = impasto::demo::write_demo(dir.path(), &opts).unwrap();
    let mut guard = Guard::default();

    // The X server picks a free display and tells us which on stdout.
    let mut xvfb = Command::new("Xvfb")
        .args([
            "-displayfd",
            "1",
            "-screen",
            "0",
            "800x600x24",
            "-nolisten",
            "tcp",
        ])
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("start Xvfb");
    let out = xvfb.stdout.take().unwrap();
    guard.0.push(xvfb);
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let mut l = String::new();
        let _ = BufReader::new(out).read_line(&mut l);
        let _ = tx.send(l);
    });
    let n = rx
        .recv_timeout(Duration::from_secs(20))
        .expect("Xvfb reported no display within 20 s");
    let display = format!(":{}", n.trim());
    assert!(n.trim().parse::<u32>().is_ok(), "Xvfb said {n:?}");

    let cam_out = dir.path().join("camera.toml");
    let mut win = Command::new(env!("CARGO_BIN_EXE_impasto"))
        .args([
            "preview",
            scene.to_str().unwrap(),
            "--window",
            "--camera-out",
        ])
        .arg(&cam_out)
        .env("DISPLAY", &display)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let err = collect(win.stderr.take().unwrap());
    let stdout = collect(win.stdout.take().unwrap());
    guard.0.push(win);
    wait_for(&err, 60, "the first render", |l| {
        count(l, "frame 1 [stamp]") >= 1
    });

    // Find the window (its title starts with "impasto preview").
    let t = Instant::now();
    let id = loop {
        let o = Command::new("timeout")
            .args(["5", "xdotool", "search", "--name", "impasto preview"])
            .env("DISPLAY", &display)
            .output()
            .unwrap();
        let s = String::from_utf8_lossy(&o.stdout).trim().to_string();
        if let Some(first) = s.lines().next() {
            break first.to_string();
        }
        assert!(
            t.elapsed() < Duration::from_secs(20),
            "no preview window appeared"
        );
        std::thread::sleep(Duration::from_millis(200));
    };
    std::thread::sleep(Duration::from_millis(500));
    let shots = dir.path();
    let a = shot(&display, &id, &shots.join("a.png"));
    assert_eq!(a.dimensions(), (320, 180));
    let ground = [214u8, 204, 182];
    let painted = a
        .pixels()
        .filter(|p| p.0.iter().zip(ground).any(|(u, v)| u.abs_diff(v) > 24))
        .count();
    let red = a
        .pixels()
        .filter(|p| p.0[0] as i32 > p.0[1] as i32 + 50)
        .count();
    let total = (320 * 180) as usize;
    assert!(
        painted > total / 3,
        "painted strokes cover {painted} of {total} pixels"
    );
    assert!(red > total / 50, "the red apple shows: {red} pixels");

    // Drag with the left button: the camera orbits and the picture changes.
    let renders = count(&err.lock().unwrap(), "[stamp]");
    x(
        &display,
        &[
            "xdotool",
            "mousemove",
            "--window",
            &id,
            "160",
            "90",
            "mousedown",
            "1",
            "sleep",
            "0.1",
            "mousemove",
            "--window",
            &id,
            "200",
            "95",
            "sleep",
            "0.1",
            "mousemove",
            "--window",
            &id,
            "240",
            "100",
            "sleep",
            "0.1",
            "mouseup",
            "1",
        ],
    );
    wait_for(&err, 30, "a render after the drag", |l| {
        count(l, "[stamp]") > renders
    });
    std::thread::sleep(Duration::from_millis(700));
    let b = shot(&display, &id, &shots.join("b.png"));
    let d = differing(&a, &b);
    assert!(d > total / 20, "the drag changed only {d} pixels");

    // Right steps a frame, B switches to the full brushes.
    key(&display, "Right");
    wait_for(&err, 30, "frame 2", |l| count(l, "frame 2 [stamp]") >= 1);
    key(&display, "b");
    wait_for(&err, 120, "the full-brush render", |l| {
        count(l, "frame 2 [full brushes]") >= 1
    });
    std::thread::sleep(Duration::from_millis(700));
    let c = shot(&display, &id, &shots.join("c.png"));
    assert!(
        differing(&b, &c) > total / 50,
        "full brushes look different"
    );

    // C prints the camera and writes it; it is a valid scene camera, and not the scene's.
    key(&display, "c");
    wait_for(&stdout, 20, "the camera snippet", |l| {
        count(l, "[camera]") >= 1
    });
    let t = Instant::now();
    while !cam_out.exists() && t.elapsed() < Duration::from_secs(10) {
        std::thread::sleep(Duration::from_millis(50));
    }
    #[derive(serde::Deserialize)]
    struct Wrap {
        camera: impasto::scene::CameraSpec,
    }
    let w: Wrap = toml::from_str(&std::fs::read_to_string(&cam_out).unwrap()).unwrap();
    let p = glam::Vec3::from(w.camera.position);
    assert!(
        (p - glam::Vec3::new(0.0, 1.1, 4.6)).length() > 0.1,
        "moved camera {p:?}"
    );
    assert!((p.length() - glam::Vec3::new(0.0, 1.0, 4.6).length()).abs() < 0.5);

    // Q closes the window and the process exits cleanly.
    key(&display, "q");
    let win = &mut guard.0[1];
    let t = Instant::now();
    let status = loop {
        if let Some(s) = win.try_wait().unwrap() {
            break s;
        }
        assert!(
            t.elapsed() < Duration::from_secs(20),
            "the window did not close on Q"
        );
        std::thread::sleep(Duration::from_millis(100));
    };
    assert!(status.success(), "exit status {status:?}");
}
