//! `impasto preview --watch` as a child process: a valid edit re-renders, a broken edit
//! prints its error and the process keeps running, fixing it renders again.

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

mod common;
use common::{collect, count, wait_for};

/// Kills the child when the test ends, however it ends.
struct Guard(Child);

impl Drop for Guard {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Saves like an editor does: write a sibling, rename it over the file.
fn save(path: &Path, text: &str) {
    let tmp = path.with_extension("toml.swp");
    std::fs::write(&tmp, text).unwrap();
    std::fs::rename(&tmp, path).unwrap();
}

#[test]
fn watch_rerenders_on_edits_and_survives_a_broken_one() {
    let dir = tempfile::tempdir().unwrap();
    let opts = impasto::demo::DemoOptions {
        width: 160,
        height: 90,
        ..Default::default()
    };
    let scene = impasto::demo::write_demo(dir.path(), &opts).unwrap();
    let original = std::fs::read_to_string(&scene).unwrap();
    let out = dir.path().join("watch.png");
    let child = Command::new(env!("CARGO_BIN_EXE_impasto"))
        .args([
            "preview",
            scene.to_str().unwrap(),
            "--watch",
            "--frame",
            "2",
            "-o",
        ])
        .arg(&out)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut guard = Guard(child);
    let lines = collect(guard.0.stderr.take().unwrap());

    wait_for(&lines, 60, "the first render", |l| {
        count(l, "watching ") == 1
    });
    assert_eq!(count(&lines.lock().unwrap(), "rendered frame 2:"), 1);
    let first = std::fs::read(&out).unwrap();

    // A valid change: a different ground colour.
    save(
        &scene,
        &original.replace("ground = [214, 204, 182]", "ground = [40, 60, 90]"),
    );
    wait_for(&lines, 30, "a re-render", |l| {
        count(l, "rendered frame 2:") == 2
    });
    {
        let l = lines.lock().unwrap();
        assert!(
            l.iter()
                .any(|x| x.starts_with("changed: ") && x.contains("scene.toml")),
            "{l:?}"
        );
    }
    let second = std::fs::read(&out).unwrap();
    assert_ne!(first, second, "the new ground shows in the output");
    let img = image::load_from_memory(&second).unwrap().to_rgb8();
    assert_eq!(img.dimensions(), (160, 90));
    let corner = img.get_pixel(2, 2).0;
    assert!(
        corner[2] > corner[0],
        "blue-ish new ground at the corner: {corner:?}"
    );

    // A broken change: an unknown key. The error is printed; the process lives on.
    save(&scene, &original.replace("[canvas]", "[canvas]\ngrond = 3"));
    wait_for(&lines, 30, "the error", |l| count(l, "error:") == 1);
    {
        // The error may span lines (TOML's excerpt); read it as one text.
        let all = lines.lock().unwrap().join("\n");
        let e = &all[all.find("error:").unwrap()..];
        let e = &e[..e.find("still watching").unwrap_or(e.len())];
        assert!(e.contains("scene.toml") && e.contains("grond"), "{e}");
    }
    std::thread::sleep(Duration::from_millis(500));
    assert!(
        guard.0.try_wait().unwrap().is_none(),
        "watch mode must not exit on a broken edit"
    );
    assert_eq!(
        std::fs::read(&out).unwrap(),
        second,
        "a failed render leaves the last output"
    );

    // A broken mesh is reported too, and the fix renders again.
    save(&scene, &original);
    wait_for(&lines, 30, "the render after the fix", |l| {
        count(l, "rendered frame 2:") == 3
    });
    std::fs::write(dir.path().join("leaf.obj"), "v 0 0 0\nf 1 2 3\n").unwrap();
    wait_for(&lines, 30, "the mesh error", |l| count(l, "error:") == 2);
    {
        let l = lines.lock().unwrap();
        let all = l.join("\n");
        let e = &all[all.rfind("error:").unwrap()..];
        assert!(e.contains("leaf"), "{e}");
        assert!(
            l.iter()
                .any(|x| x.starts_with("changed: ") && x.contains("leaf.obj")),
            "{l:?}"
        );
    }
    assert!(guard.0.try_wait().unwrap().is_none());
    assert_eq!(
        std::fs::read(&out).unwrap(),
        first,
        "the fixed scene rendered the original"
    );
}
