//! `impasto coherence` through the built binary on small EXR sequences written here
//! with the exr crate (channels `R,G,B,A,Z,motion.x,motion.y`, half or float): table
//! and JSON output, and exit code 2 with clear messages for bad input.

use std::path::Path;
use std::process::{Command, Output};

use exr::prelude::*;

const W: usize = 32;
const H: usize = 24;

fn texture(x: f32, y: f32) -> [f32; 3] {
    [
        0.5 + 0.4 * (x * 0.3).sin(),
        0.5 + 0.4 * (y * 0.25).cos(),
        0.4 + 0.3 * ((x + y) * 0.1).sin(),
    ]
}

/// Writes frame `f` of a sequence in which the texture moves 1 px right per frame and
/// frame t's vectors are `motion`. `half` stores every channel as f16.
fn write_frame(path: &Path, f: i64, motion: [f32; 2], half: bool, skip: Option<&str>) {
    let mut chans: Vec<(&str, Vec<f32>)> = vec![
        ("R", vec![]),
        ("G", vec![]),
        ("B", vec![]),
        ("A", vec![]),
        ("Z", vec![]),
        ("motion.x", vec![]),
        ("motion.y", vec![]),
    ];
    for y in 0..H {
        for x in 0..W {
            let c = texture(x as f32 - f as f32, y as f32);
            let vals = [c[0], c[1], c[2], 1.0, 4.0, motion[0], motion[1]];
            for (ch, v) in chans.iter_mut().zip(vals) {
                ch.1.push(v);
            }
        }
    }
    let list: Vec<AnyChannel<FlatSamples>> = chans
        .into_iter()
        .filter(|(n, _)| Some(*n) != skip)
        .map(|(n, v)| {
            let samples = if half {
                FlatSamples::F16(v.into_iter().map(f16::from_f32).collect())
            } else {
                FlatSamples::F32(v)
            };
            AnyChannel::new(n, samples)
        })
        .collect();
    let layer = Layer::new(
        (W, H),
        LayerAttributes::default(),
        Encoding::FAST_LOSSLESS,
        AnyChannels::sort(list.into()),
    );
    Image::from_layer(layer).write().to_file(path).unwrap();
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_impasto"))
        .arg("coherence")
        .args(args)
        .output()
        .expect("run impasto")
}

/// Frames `1..=n` of two sequences in `d`: `good.####.exr`, whose motion vectors are
/// right for its one-pixel-a-frame pan (in half storage on even frames when
/// `alternate_half`), and `still.####.exr`, the same pictures with zero vectors.
fn write_good_and_still(d: &Path, n: i64, alternate_half: bool) {
    for f in 1..=n {
        let half = alternate_half && f % 2 == 0;
        write_frame(
            &d.join(format!("good.{f:04}.exr")),
            f,
            [1.0, 0.0],
            half,
            None,
        );
        write_frame(
            &d.join(format!("still.{f:04}.exr")),
            f,
            [0.0, 0.0],
            false,
            None,
        );
    }
}

fn err(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn correct_vectors_measure_about_zero_and_zero_vectors_do_not() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // The "good" frames alternate half and float storage.
    write_good_and_still(d, 4, true);
    let good = d.join("good.####.exr");
    let out = run(&[good.to_str().unwrap(), "--frames", "1-4", "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}", err(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let pairs = v["pairs"].as_array().unwrap();
    assert_eq!(pairs.len(), 3);
    assert_eq!(pairs[0]["from"].as_i64(), Some(1));
    assert_eq!(pairs[2]["to"].as_i64(), Some(4));
    for p in pairs {
        assert_eq!(p["compared"].as_u64(), Some(((W - 1) * H) as u64));
        // Half storage rounds colours to ~1e-3, so "about zero".
        assert!(p["warping_error"].as_f64().unwrap() < 1e-5, "{p}");
        assert_eq!(p["popping"].as_u64(), Some(0));
    }
    assert!(v["mean_warping_error"].as_f64().unwrap() < 1e-5);

    let still = d.join("still.{frame:04}.exr");
    let out = run(&[still.to_str().unwrap(), "--frames", "1-4"]);
    assert_eq!(out.status.code(), Some(0), "{}", err(&out));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("warp error") && text.contains("mean"),
        "{text}"
    );
    eprintln!("{text}");
    let mean_line = text
        .lines()
        .find(|l| l.trim_start().starts_with("mean"))
        .unwrap();
    let mean: f64 = mean_line
        .split_whitespace()
        .nth(1)
        .unwrap()
        .parse()
        .unwrap();
    assert!(mean > 1e-3, "zero vectors on moving content: {mean}");
}

#[test]
fn missing_frames_are_all_listed_before_any_output() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write_frame(&d.join("s.0001.exr"), 1, [0.0, 0.0], false, None);
    write_frame(&d.join("s.0003.exr"), 3, [0.0, 0.0], false, None);
    let pat = d.join("s.####.exr");
    let out = run(&[pat.to_str().unwrap(), "--frames", "1-5"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    let e = err(&out);
    assert!(
        e.contains("missing frame files") && e.contains("s.0002.exr"),
        "{e}"
    );
    assert!(e.contains("s.0004.exr") && e.contains("s.0005.exr"), "{e}");
    assert!(!e.contains("s.0001.exr"), "{e}");
}

#[test]
fn missing_channel_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write_frame(
        &d.join("s.0001.exr"),
        1,
        [0.0, 0.0],
        false,
        Some("motion.x"),
    );
    write_frame(&d.join("s.0002.exr"), 2, [0.0, 0.0], false, None);
    let pat = d.join("s.####.exr");
    let out = run(&[pat.to_str().unwrap(), "--frames", "1-2"]);
    assert_eq!(out.status.code(), Some(2));
    let e = err(&out);
    assert!(
        e.contains("s.0001.exr") && e.contains("no `motion.x` channel"),
        "{e}"
    );
}

#[test]
fn bad_specs_and_patterns_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let pat = dir.path().join("s.####.exr");
    let p = pat.to_str().unwrap();
    let out = run(&[p, "--frames", "5-1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        err(&out).contains("--frames") && err(&out).contains("before its start"),
        "{}",
        err(&out)
    );
    let out = run(&[p, "--frames", "1-9:2"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(err(&out).contains("no consecutive pair"), "{}", err(&out));
    let out = run(&["s.exr", "--frames", "1-3"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(err(&out).contains("no frame placeholder"), "{}", err(&out));
    let out = run(&[p, "--frames", "1-3", "--pop-threshold", "-1"]);
    assert_eq!(out.status.code(), Some(2));
    // Not an EXR at all.
    std::fs::write(dir.path().join("s.0001.exr"), "text").unwrap();
    std::fs::write(dir.path().join("s.0002.exr"), "text").unwrap();
    let out = run(&[p, "--frames", "1-2"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(err(&out).contains("s.0001.exr"), "{}", err(&out));
}

/// Counts the pixels of `png` with colour `rgb`, by column.
fn columns_with(png: &Path, rgb: [u8; 3]) -> (usize, Vec<usize>) {
    let img = image::open(png).unwrap().to_rgb8();
    assert_eq!((img.width() as usize, img.height() as usize), (W, H));
    let mut cols = vec![0; W];
    for (x, _, p) in img.enumerate_pixels() {
        if p.0 == rgb {
            cols[x as usize] += 1;
        }
    }
    (cols.iter().sum(), cols)
}

#[test]
fn pop_map_marks_exactly_the_popping_and_occluded_pixels() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write_good_and_still(d, 3, false);
    // Correct vectors: nothing pops, and the last column (whose target is off-frame) is
    // occluded, all of it and nothing else.
    let maps = d.join("maps/good.####.png");
    let good = d.join("good.####.exr");
    let args = [good.to_str().unwrap(), "--frames", "1-3", "--json"];
    let out = run(&[&args[..], &["--pop-map", maps.to_str().unwrap()]].concat());
    assert_eq!(out.status.code(), Some(0), "{}", err(&out));
    for f in [1, 2] {
        let png = d.join(format!("maps/good.{f:04}.png"));
        assert_eq!(columns_with(&png, impasto::coherence::popmap::POP).0, 0);
        let (n, cols) = columns_with(&png, impasto::coherence::popmap::OCCLUDED);
        assert_eq!((n, cols[W - 1]), (H, H), "{cols:?}");
    }
    assert!(
        !d.join("maps/good.0003.png").exists(),
        "frame 3 has no pair"
    );

    // Zero vectors on moving content: the red pixels are exactly the JSON's count.
    let maps = d.join("still-pop.{frame:04}.png");
    let still = d.join("still.####.exr");
    let args = [still.to_str().unwrap(), "--frames", "1-3", "--json"];
    let out = run(&[&args[..], &["--pop-map", maps.to_str().unwrap()]].concat());
    assert_eq!(out.status.code(), Some(0), "{}", err(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for (k, f) in [1, 2].into_iter().enumerate() {
        let popping = v["pairs"][k]["popping"].as_u64().unwrap() as usize;
        assert!(popping > 0, "the moving texture pops somewhere");
        let png = d.join(format!("still-pop.{f:04}.png"));
        assert_eq!(
            columns_with(&png, impasto::coherence::popmap::POP).0,
            popping
        );
    }

    // A pattern without a placeholder, or not a PNG, is refused before anything runs.
    for bad in ["pop.png", "pop.####.exr"] {
        let p = d.join(bad);
        let out = run(&[
            good.to_str().unwrap(),
            "--frames",
            "1-3",
            "--pop-map",
            p.to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(2));
        assert!(
            err(&out).contains("--pop-map") && err(&out).contains("PNG"),
            "{}",
            err(&out)
        );
    }
}
