//! The AVX2 and baseline builds of the brush loops give the same bytes (see
//! `impasto::simd`): the built-in demo, rendered by the CLI once as usual and once with
//! `IMPASTO_PORTABLE=1`, must produce identical PNG and EXR frames. On a CPU without AVX2
//! both runs take the baseline path and the test says so.

use std::path::Path;
use std::process::Command;

fn render(dir: &Path, portable: bool) -> Vec<(String, Vec<u8>)> {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_impasto"));
    cmd.args([
        "demo", "--width", "320", "--height", "180", "--frames", "1,7",
    ])
    .arg("--out")
    .arg(dir)
    .arg("--quiet");
    if portable {
        cmd.env("IMPASTO_PORTABLE", "1");
    } else {
        cmd.env_remove("IMPASTO_PORTABLE");
    }
    let out = cmd.output().expect("run impasto demo");
    assert!(
        out.status.success(),
        "impasto demo failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut files: Vec<(String, Vec<u8>)> = walk(dir)
        .into_iter()
        .filter(|p| p.extension().is_some_and(|e| e == "png" || e == "exr"))
        .map(|p| {
            let name = p.strip_prefix(dir).unwrap().to_string_lossy().into_owned();
            (name, std::fs::read(&p).unwrap())
        })
        .collect();
    files.sort();
    files
}

fn walk(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else {
            out.push(p);
        }
    }
    out
}

#[test]
fn avx2_and_portable_builds_render_the_same_bytes() {
    if impasto::simd::isa() != impasto::simd::Isa::Avx2 {
        eprintln!("note: this CPU has no AVX2; both renders use the baseline build");
    }
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let fast = render(a.path(), false);
    let portable = render(b.path(), true);
    assert!(!fast.is_empty(), "the demo wrote no frames");
    assert_eq!(
        fast.iter().map(|f| &f.0).collect::<Vec<_>>(),
        portable.iter().map(|f| &f.0).collect::<Vec<_>>()
    );
    for ((name, x), (_, y)) in fast.iter().zip(&portable) {
        assert!(
            x == y,
            "{name} differs between the AVX2 and portable builds"
        );
    }
}
