//! The farm job scripts: `docs/farm.md` quotes them verbatim (so the doc cannot rot),
//! and run outside any farm they render exactly the chunk they are given.

mod farm_support;

use std::path::{Path, PathBuf};
use std::process::Command;

use farm_support::*;

fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

#[test]
fn the_doc_quotes_every_farm_script_verbatim() {
    let doc = std::fs::read_to_string(repo("docs/farm.md")).unwrap();
    for script in ["farm/slurm_render.sh", "farm/render_chunk.sh"] {
        let text = std::fs::read_to_string(repo(script)).unwrap();
        let fenced = format!("```bash\n{}\n```", text.trim_end());
        assert!(
            doc.contains(&fenced),
            "docs/farm.md does not quote {script} verbatim"
        );
        assert!(
            doc.contains(&format!("(../{script})")),
            "docs/farm.md does not link {script}"
        );
    }
}

fn run(script: &str, args: &[&str], env: &[(&str, &str)]) -> (i32, String) {
    let out = Command::new(repo(script))
        .args(args)
        .env("IMPASTO", env!("CARGO_BIN_EXE_impasto"))
        .envs(env.iter().copied())
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned() + &String::from_utf8_lossy(&out.stdout),
    )
}

#[test]
fn chunk_wrapper_renders_start_to_end_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let scene = animated_scene(dir.path(), 64, 48, 30.0);
    let scene = scene.to_str().unwrap();
    let local = dir.path().join("local");
    render_ok(&[
        "render",
        scene,
        "--frames",
        "5-8",
        "--out",
        &pattern(&local),
        "-q",
    ]);
    let out = dir.path().join("chunk");
    let pat = pattern(&out);
    let (code, log) = run(
        "farm/render_chunk.sh",
        &["5", "8", scene, "--out", &pat],
        &[("IMPASTO_THREADS", "1")],
    );
    assert_eq!(code, 0, "{log}");
    assert_eq!(files(&out), files(&local));
    let (code, log) = run(
        "farm/render_chunk.sh",
        &["5", "8", scene, "--out", &pat],
        &[],
    );
    assert_eq!(code, 0, "{log}");
    assert_eq!(log.matches("exists, skipped").count(), 4, "{log}");
}

#[test]
fn chunk_wrapper_passes_exit_codes_through() {
    let dir = tempfile::tempdir().unwrap();
    let scene = animated_scene(dir.path(), 64, 48, 30.0);
    let (code, log) = run(
        "farm/render_chunk.sh",
        &[
            "8",
            "5",
            scene.to_str().unwrap(),
            "--out",
            &pattern(dir.path()),
        ],
        &[],
    );
    assert_eq!(code, 2, "{log}");
    assert!(log.contains("range end 5 is before its start 8"), "{log}");
    let (code, log) = run("farm/render_chunk.sh", &["1"], &[]);
    assert_ne!(code, 0);
    assert!(
        log.contains("usage: render_chunk.sh START END SCENE"),
        "{log}"
    );
}

/// The Slurm script's chunk arithmetic, with the variables Slurm would set.
#[test]
fn slurm_script_renders_its_chunk_and_clips_the_last_one() {
    let dir = tempfile::tempdir().unwrap();
    let scene = animated_scene(dir.path(), 64, 48, 30.0);
    let scene = scene.to_str().unwrap();
    let out = dir.path().join("out");
    let pat = pattern(&out);
    for (task, frames) in [("4", vec![4, 5, 6]), ("10", vec![10, 11])] {
        let (code, log) = run(
            "farm/slurm_render.sh",
            &[scene, "11", "--out", &pat],
            &[
                ("SLURM_ARRAY_TASK_ID", task),
                ("SLURM_ARRAY_TASK_STEP", "3"),
            ],
        );
        assert_eq!(code, 0, "{log}");
        let first = frames[0];
        let last = frames[frames.len() - 1];
        assert!(log.contains(&format!("frames {first}-{last}")), "{log}");
        for f in frames {
            assert!(
                out.join(format!("f.{f:04}.png")).is_file(),
                "frame {f}: {log}"
            );
        }
    }
    assert_eq!(files(&out).len(), 5, "only frames 4-6 and 10-11");
    let (code, log) = run("farm/slurm_render.sh", &[scene, "11"], &[]);
    assert_ne!(code, 0);
    assert!(log.contains("not an array task"), "{log}");
}
