//! Pinned output: hashes of what the paint path computes, so that a change meant to keep
//! the bits (a speed-up, a refactor of the SIMD seam, a module move) can show it did.
//!
//! - **Canvases.** Every built-in preset paints the fixed 20,000-stroke workload of
//!   `impasto bench` on a 1920×1080 canvas; every canvas field (pigment, volume,
//!   wetness, height, grain, coverage, depth) is hashed as bits.
//! - **Demo frames.** The decoded pixels of the built-in demo's PNGs.
//! - **Preview.** The decoded pixels of `impasto preview` on the demo scene.
//! - **Coherence shots.** The decoded channels of the first frames of
//!   `scenes/coherence-spot.toml` and `scenes/coherence-walk.toml` as EXR (decoded, so a
//!   change of EXR compression alone does not move them). These need `../shared/data`.
//!
//! Each runs in the AVX2 build (where the CPU has it) and in the portable build
//! (`IMPASTO_PORTABLE=1`, in a child process: the build is chosen once per process),
//! and both must give the pinned hashes.
//!
//! **Re-blessing.** A change that alters output on purpose re-blesses these tables in one
//! commit of its own, whose message lists the old and the new hashes. Run
//! `IMPASTO_BLESS=1 cargo test --release --test canvas_hashes -- --nocapture` to print
//! the current values in the form of the tables below. A change that is meant to keep
//! the bits must never touch this file's tables.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use impasto::bench::{stream, Workload};
use impasto::brush::PresetLibrary;
use impasto::canvas::Canvas;
use impasto::composite::{paint, CompositeOptions};

/// Canvas hashes of the 20,000-stroke workload, per preset.
const PRESETS: &[(&str, u64)] = &[
    ("blender", 0x9e5fb87fe0e3b6bf),
    ("dry-brush", 0x2a3d24e13d491eac),
    ("flat-oil", 0x7440cb0b5d04fe63),
    ("impasto", 0x0cfc63a12ed66a18),
    ("oil-blender", 0x0ce4132e3968345d),
    ("round-oil", 0x6fb4a1022ee5a34c),
    ("stamp", 0xd7b61b72d73c60d0),
    ("sumi", 0xc0738e93f61e4536),
];

/// Decoded-pixel hashes of `impasto demo` (default size), per file.
const DEMO: &[(&str, u64)] = &[
    ("apple_skin.png", 0x5e9abd5a0f06a845),
    ("frames/apple.0001.png", 0x8ebe1e7bb072667e),
    ("frames/apple.0002.png", 0xc2b983fd4fd30625),
    ("frames/apple.0003.png", 0xff513b1a2a21dbcc),
    ("frames/apple.0004.png", 0xb2496ed0e3724303),
    ("frames/apple.0005.png", 0x7339856687b61954),
    ("frames/apple.0006.png", 0x0e472406c02ae640),
    ("frames/apple.0007.png", 0x6155f1b49a26e237),
    ("frames/apple.0008.png", 0x410c562e151b69b2),
    ("frames/apple.0009.png", 0x0a5ff642b21da95a),
    ("frames/apple.0010.png", 0x2983389fe2ea6f97),
    ("frames/apple.0011.png", 0xc4cc82f14e616286),
    ("frames/apple.0012.png", 0x16ca902019115d57),
];

/// Decoded-pixel hash of `impasto preview` of the demo scene, frame 4.
const PREVIEW: u64 = 0xbad592153f6ebeb8;

/// Decoded-channel hashes of the coherence shots' first frames, per file.
const COHERENCE: &[(&str, u64)] = &[
    ("spot.0001.exr", 0x144c5ad5f14fdae1),
    ("spot.0002.exr", 0xe58bf60f13850d3c),
    ("walk.0001.exr", 0xe7d82bba2de3d380),
    ("walk.0002.exr", 0x54ee6c9f4e23c6aa),
];

/// 64-bit FNV-1a, fed 32-bit words little-endian: stable on every machine.
#[derive(Clone, Copy)]
struct Fnv(u64);

impl Fnv {
    fn new() -> Fnv {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
    fn bytes(&mut self, b: &[u8]) {
        for &x in b {
            self.0 ^= x as u64;
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }
    fn word(&mut self, w: u32) {
        self.bytes(&w.to_le_bytes());
    }
    fn floats<'a>(&mut self, v: impl IntoIterator<Item = &'a f32>) {
        for x in v {
            self.word(x.to_bits());
        }
    }
}

fn canvas_hash(c: &Canvas) -> u64 {
    let mut h = Fnv::new();
    for d in c.pigment.shape() {
        h.word(*d as u32);
    }
    h.floats(c.pigment.iter());
    for f in [
        &c.volume,
        &c.wetness,
        &c.height,
        &c.grain,
        &c.coverage,
        &c.depth,
    ] {
        h.floats(f.iter());
    }
    h.0
}

fn bless() -> bool {
    std::env::var("IMPASTO_BLESS").is_ok_and(|v| v == "1")
}

fn build() -> &'static str {
    if std::env::var("IMPASTO_PORTABLE").is_ok_and(|v| !v.is_empty() && v != "0") {
        "portable"
    } else {
        "default (AVX2 where the CPU has it)"
    }
}

/// Compares `got` with the pinned table, or prints it when blessing.
fn check(what: &str, got: &[(String, u64)], want: &[(&str, u64)]) {
    if bless() {
        println!("{what} ({}):", build());
        for (k, v) in got {
            println!("    (\"{k}\", 0x{v:016x}),");
        }
        return;
    }
    let want: Vec<(String, u64)> = want.iter().map(|(k, v)| (k.to_string(), *v)).collect();
    let diff: Vec<String> = got
        .iter()
        .zip(&want)
        .filter(|(g, w)| g != w)
        .map(|(g, w)| format!("{}: 0x{:016x}, pinned {} 0x{:016x}", g.0, g.1, w.0, w.1))
        .collect();
    assert!(
        got.len() == want.len() && diff.is_empty(),
        "{what} in the {} build differ from the pinned hashes ({} computed, {} pinned):\n{}",
        build(),
        got.len(),
        want.len(),
        diff.join("\n")
    );
}

/// Runs test `name` of this binary again in a child process with `IMPASTO_PORTABLE=1`.
fn in_portable_build(name: &str) {
    if std::env::var("IMPASTO_PORTABLE").is_ok() {
        return; // already the child (or the whole run is portable)
    }
    let out = Command::new(std::env::current_exe().unwrap())
        .args([name, "--exact", "--nocapture", "--test-threads", "1"])
        .env("IMPASTO_PORTABLE", "1")
        .output()
        .expect("run this test binary again");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    if bless() {
        print!("{text}");
    }
    assert!(out.status.success(), "the portable build failed:\n{text}");
    assert!(text.contains("1 passed"), "the child ran no test:\n{text}");
}

#[test]
fn preset_canvases() {
    if impasto::simd::isa() != impasto::simd::Isa::Avx2 {
        eprintln!("note: this CPU has no AVX2; the default build is the portable one");
    }
    let lib = PresetLibrary::builtin();
    let wl = Workload {
        strokes: 20_000,
        width: 1920,
        height: 1080,
        stroke_width: 12.0,
        threads: 1,
    };
    let got: Vec<(String, u64)> = lib
        .names()
        .into_iter()
        .map(|name| {
            let s = stream(&wl, lib.get(&name).unwrap());
            let canvas = paint(&s, &CompositeOptions::default()).unwrap();
            let h = canvas_hash(&canvas);
            (name, h)
        })
        .collect();
    check("preset canvases", &got, PRESETS);
}

#[test]
fn preset_canvases_portable() {
    in_portable_build("preset_canvases");
}

fn impasto() -> Command {
    Command::new(env!("CARGO_BIN_EXE_impasto"))
}

fn run(cmd: &mut Command) {
    let out = cmd.output().expect("run impasto");
    assert!(
        out.status.success(),
        "{cmd:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn files_with(dir: &Path, ext: &str) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|e| e == ext) {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// Hash of a PNG's decoded pixels (16-bit where the file is), with its size and layout.
fn png_hash(p: &Path) -> u64 {
    let img = image::open(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    let mut h = Fnv::new();
    h.word(img.width());
    h.word(img.height());
    h.bytes(format!("{:?}", img.color()).as_bytes());
    h.bytes(img.as_bytes());
    h.0
}

/// Hash of an EXR's decoded channels: every layer, every channel by name, every sample
/// as `f32` bits (or `u32`), so compression and pixel type storage do not enter.
fn exr_hash(p: &Path) -> u64 {
    use exr::prelude::*;
    let img = read_all_flat_layers_from_file(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    let mut h = Fnv::new();
    for layer in &img.layer_data {
        h.word(layer.size.0 as u32);
        h.word(layer.size.1 as u32);
        for ch in &layer.channel_data.list {
            h.bytes(ch.name.to_string().as_bytes());
            match &ch.sample_data {
                FlatSamples::F16(v) => v.iter().for_each(|x| h.word(x.to_f32().to_bits())),
                FlatSamples::F32(v) => h.floats(v.iter()),
                FlatSamples::U32(v) => v.iter().for_each(|x| h.word(*x)),
            }
        }
    }
    h.0
}

fn relative(dir: &Path, p: &Path) -> String {
    p.strip_prefix(dir)
        .unwrap()
        .to_string_lossy()
        .replace('\\', "/")
}

#[test]
fn demo_frames() {
    let dir = tempfile::tempdir().unwrap();
    run(impasto().args(["demo", "--quiet", "--out"]).arg(dir.path()));
    let got: Vec<(String, u64)> = files_with(dir.path(), "png")
        .iter()
        .map(|p| (relative(dir.path(), p), png_hash(p)))
        .collect();
    assert!(!got.is_empty(), "the demo wrote no PNG");
    check("demo frames", &got, DEMO);

    let preview = dir.path().join("preview.png");
    run(impasto()
        .arg("preview")
        .arg(dir.path().join("scene.toml"))
        .args(["--frame", "4", "-o"])
        .arg(&preview));
    check(
        "preview",
        &[("preview".to_string(), png_hash(&preview))],
        &[("preview", PREVIEW)],
    );
}

#[test]
fn demo_frames_portable() {
    in_portable_build("demo_frames");
}

#[test]
fn coherence_shots() {
    let Some(_) = common::shared_data() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut got = Vec::new();
    for shot in ["spot", "walk"] {
        let pattern = dir.path().join(format!("{shot}.####.exr"));
        run(impasto()
            .arg("render")
            .arg(root.join(format!("scenes/coherence-{shot}.toml")))
            .args(["--frames", "1-2", "--quiet", "--out"])
            .arg(&pattern));
    }
    for p in files_with(dir.path(), "exr") {
        got.push((relative(dir.path(), &p), exr_hash(&p)));
    }
    assert_eq!(got.len(), 4, "expected two frames of each shot: {got:?}");
    check("coherence shots", &got, COHERENCE);
}

#[test]
fn coherence_shots_portable() {
    in_portable_build("coherence_shots");
}
