//! Helpers shared by the integration tests.
#![allow(dead_code)]

pub mod icosphere;

use std::path::{Path, PathBuf};

/// `../shared/data`, or `None` (with a note) when it is missing outside CI.
/// Under `CI=true` a missing data folder fails the test instead of skipping it.
pub fn shared_data() -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data");
    if p.join("meshes").is_dir() {
        return Some(p);
    }
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!(
            "test data {} is missing, and CI=true: tests that need it must not skip",
            p.display()
        );
    }
    eprintln!("note: {} is missing; skipping this test", p.display());
    None
}

/// Writes `text` to `dir/name` and returns the path.
pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// An OBJ square in the plane z = `z`, side `size`, centred on (cx, cy), facing +Z,
/// split into `n × n` quads.
pub fn square_obj(cx: f32, cy: f32, z: f32, size: f32, n: usize) -> String {
    let mut s = String::new();
    for j in 0..=n {
        for i in 0..=n {
            let x = cx - size / 2.0 + size * i as f32 / n as f32;
            let y = cy - size / 2.0 + size * j as f32 / n as f32;
            s += &format!("v {x} {y} {z}\n");
        }
    }
    let at = |i: usize, j: usize| j * (n + 1) + i + 1;
    for j in 0..n {
        for i in 0..n {
            s += &format!(
                "f {} {} {} {}\n",
                at(i, j),
                at(i + 1, j),
                at(i + 1, j + 1),
                at(i, j + 1)
            );
        }
    }
    s
}

/// Two squares of `n × n` quads in one OBJ, side `size`, centred on x = ∓0.9: the left
/// with material `left`, the right with `right`, from the library `mtllib`.
pub fn two_squares_obj(mtllib: &str, (left, right): (&str, &str), size: f32, n: usize) -> String {
    let l = square_obj(-0.9, 0.0, 0.0, size, n);
    let r = square_obj(0.9, 0.0, 0.0, size, n);
    let (lv, lf): (Vec<&str>, Vec<&str>) = l.lines().partition(|l| l.starts_with("v "));
    let (rv, rf): (Vec<&str>, Vec<&str>) = r.lines().partition(|l| l.starts_with("v "));
    // The right square's vertices follow the left's.
    let shift = |f: &str| {
        let idx: Vec<String> = f[2..]
            .split_whitespace()
            .map(|i| (i.parse::<usize>().unwrap() + lv.len()).to_string())
            .collect();
        format!("f {}", idx.join(" "))
    };
    format!(
        "mtllib {mtllib}\n{}\n{}\nusemtl {left}\n{}\nusemtl {right}\n{}\n",
        lv.join("\n"),
        rv.join("\n"),
        lf.join("\n"),
        rf.iter().map(|f| shift(f)).collect::<Vec<_>>().join("\n")
    )
}

/// A scene header: canvas, frames, a camera on +Z looking at the origin.
pub fn header(w: u32, h: u32, frames: (i64, i64)) -> String {
    format!(
        "seed = 7\noutput = \"out/f.####.png\"\n[canvas]\nwidth = {w}\nheight = {h}\n[frames]\nstart = {}\nend = {}\n[camera]\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\nfov = 40\n",
        frames.0, frames.1
    )
}

/// An `[[objects]]` table painting `mesh` with the stamp brush.
pub fn object(name: &str, mesh: &str, density: f32, extra: &str) -> String {
    format!(
        "[[objects]]\nname = \"{name}\"\nmesh = \"{mesh}\"\nbrush = \"stamp\"\ndensity = {density}\nwidth = {{ mean = 0.08, std = 0.01, min = 0.02, max = 0.2 }}\nlength = {{ mean = 0.2, std = 0.03, min = 0.05, max = 0.4 }}\ncolor = {{ mean = [200, 60, 40], std = [10, 10, 10] }}\n{extra}\n"
    )
}

/// Runs the impasto binary; returns (exit code, stdout, stderr).
pub fn impasto(args: &[&str]) -> (i32, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_impasto"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Lines a child process printed, collected as they arrive (see [`collect`]).
pub type Lines = std::sync::Arc<std::sync::Mutex<Vec<String>>>;

/// Collects the lines of `r` (a child's stdout or stderr) on a background thread.
pub fn collect(r: impl std::io::Read + Send + 'static) -> Lines {
    use std::io::BufRead;
    let lines: Lines = Default::default();
    let sink = lines.clone();
    std::thread::spawn(move || {
        for l in std::io::BufReader::new(r).lines().map_while(Result::ok) {
            match sink.lock() {
                Ok(mut v) => v.push(l),
                Err(_) => break,
            }
        }
    });
    lines
}

/// Waits up to `secs` for `cond` on the collected lines; panics with them if it never holds.
pub fn wait_for(lines: &Lines, secs: u64, what: &str, cond: impl Fn(&[String]) -> bool) {
    let t = std::time::Instant::now();
    while t.elapsed() < std::time::Duration::from_secs(secs) {
        if cond(&lines.lock().unwrap()) {
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    panic!(
        "timed out waiting for {what}; output so far:\n{}",
        lines.lock().unwrap().join("\n")
    );
}

/// How many of `lines` contain `needle`.
pub fn count(lines: &[String], needle: &str) -> usize {
    lines.iter().filter(|l| l.contains(needle)).count()
}

/// Whether `oiiotool` (OpenImageIO) runs here. Under `CI=true` a missing tool fails the
/// test instead of skipping it.
pub fn have_oiiotool() -> bool {
    let found = std::process::Command::new("oiiotool")
        .arg("--help")
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    if !found {
        if std::env::var("CI").as_deref() == Ok("true") {
            panic!("oiiotool not found but CI=true: install the Debian package openimageio-tools");
        }
        eprintln!("note: skipping OpenImageIO validation, oiiotool not found (apt-get install openimageio-tools)");
    }
    found
}
