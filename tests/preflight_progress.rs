//! Progress of a long preflight on stderr (`src/cli/render/progress.rs`): a terminal
//! gets a spinner naming the step once it has taken a second; a pipe (a farm log) gets
//! only the per-frame lines of a quick job, with no escape codes; `--quiet` gets
//! nothing on either.

mod common;

use std::path::Path;
use std::process::Command;

/// A quad of side 2 facing the camera, with `density`, and (when `broken`) a second
/// object whose mesh is missing, so that preflight fails after scattering the first.
fn scene(dir: &Path, density: f64, broken: bool) -> std::path::PathBuf {
    common::write(
        dir,
        "quad.obj",
        "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3\nf 1 3 4\n",
    );
    let object = |name: &str, mesh: &str, density: f64| {
        format!(
            "[[objects]]\nname = \"{name}\"\nmesh = \"{mesh}\"\nbrush = \"stamp\"\ndensity = {density}\n\
             width = {{ mean = 0.1 }}\nlength = {{ mean = 0.2 }}\n"
        )
    };
    let mut text = "seed = 3\noutput = \"out/f.####.png\"\n[canvas]\nwidth = 64\nheight = 48\n\
                    [frames]\nstart = 1\nend = 1\n[camera]\nposition = [0, 0, 4]\n"
        .to_string()
        + &object("quad", "quad.obj", density);
    if broken {
        text += &object("gone", "gone.obj", 1.0);
    }
    common::write(dir, "scene.toml", &text)
}

/// Runs `impasto args` on a pseudo-terminal (`script`); returns (exit code, output).
fn on_terminal(dir: &Path, args: &str) -> (i32, String) {
    let cmd = format!("{} {args}", env!("CARGO_BIN_EXE_impasto"));
    let out = Command::new("script")
        .args(["-qfec", &cmd, "/dev/null"])
        .current_dir(dir)
        .output()
        .expect("script (util-linux) runs the binary on a pseudo-terminal");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
    )
}

#[test]
fn a_pipe_gets_only_frame_lines() {
    let dir = tempfile::tempdir().unwrap();
    let s = scene(dir.path(), 20.0, false);
    let (code, _, err) = common::impasto(&["render", s.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains('\x1b'), "escape codes on a pipe: {err:?}");
    assert!(
        !err.contains("preflight"),
        "a quick preflight printed: {err:?}"
    );
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "{err:?}");
    assert!(lines[0].starts_with("frame 1: 80 strokes"), "{err:?}");
}

#[test]
fn a_terminal_sees_a_long_scatter() {
    let dir = tempfile::tempdir().unwrap();
    // 8 M particles: a few seconds of scattering, then preflight fails on the missing
    // mesh, so nothing is rendered.
    scene(dir.path(), 2e6, true);
    let (code, out) = on_terminal(dir.path(), "render scene.toml --max-memory 100G");
    assert_eq!(code, 2, "{out}");
    assert!(
        out.contains("preflight: object `quad`: scattering particles ("),
        "no spinner for the scatter: {out:?}"
    );
    assert!(out.contains("gone.obj"), "{out}");
    let (code, out) = on_terminal(dir.path(), "render scene.toml --max-memory 100G -q");
    assert_eq!(code, 2, "{out}");
    assert!(
        !out.contains("preflight"),
        "--quiet showed progress: {out:?}"
    );
}
