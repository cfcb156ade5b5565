//! An independent reader (OpenImageIO's `oiiotool`) must read our EXRs: channel names
//! and types, data and display windows, and every pixel value.
//!
//! Needs `oiiotool` (Debian package `openimageio-tools`). When it is missing the test
//! FAILS if `CI=true` and is skipped with a note otherwise.

#![allow(clippy::needless_range_loop)] // pixel loops index several arrays at once

mod common;

use std::path::Path;
use std::process::Command;

use exr::prelude::f16;
use impasto::canvas::{Canvas, CanvasConfig, Deposit};
use impasto::output::{self, FramePasses, OutputOptions};
use impasto::pigment::Pigment;
use impasto::shade::ShadeConfig;
use ndarray::{Array2, Array3, Axis};

fn oiiotool(args: &[&str]) -> String {
    let out = Command::new("oiiotool")
        .args(args)
        .output()
        .expect("run oiiotool");
    let text =
        String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "oiiotool {args:?} failed:\n{text}");
    text
}

/// A 5×4 tile at (2, 1) of a 10×8 canvas, painted, with grain and a motion pass.
fn frame() -> FramePasses {
    let mut canvas = Canvas::new_region(&CanvasConfig::default(), (2, 1, 5, 4), 10, 8);
    for (i, (x, y)) in [(2, 1), (3, 2), (4, 2), (6, 4), (5, 3)]
        .into_iter()
        .enumerate()
    {
        let d = Deposit {
            pigment: Pigment::from_linear_rgb([0.9, 0.1 * i as f32 + 0.05, 0.3]),
            coverage: 0.25 * (i % 4 + 1) as f32,
            volume: 0.4 * i as f32,
            depth: 5.0 + i as f32,
        };
        canvas.deposit(x, y, &d);
    }
    canvas.grain = Array2::from_shape_fn((4, 5), |(r, c)| ((r * 5 + c) % 3) as f32 / 2.0);
    let mut p = FramePasses::from_canvas(&canvas, &ShadeConfig::default()).unwrap();
    p.motion = Some(Array3::from_shape_fn((4, 5, 2), |(r, c, k)| {
        if k == 0 {
            0.5 * c as f32 - 1.0
        } else {
            2000.125 - r as f32
        }
    }));
    p
}

/// Expected values per pixel in oiiotool's channel order, rounded to the stored type.
fn expected(p: &FramePasses, r: usize, c: usize) -> Vec<f64> {
    let h = |v: f32| f16::from_f32(v).to_f32() as f64;
    let a = p.alpha[[r, c]];
    let mut v = vec![
        h(p.rgb[[r, c, 0]] * a),
        h(p.rgb[[r, c, 1]] * a),
        h(p.rgb[[r, c, 2]] * a),
        h(a),
    ];
    v.push(p.depth[[r, c]] as f64); // +inf where bare (the default bare_depth)
    v.push(p.height[[r, c]] as f64);
    for k in 0..3 {
        v.push(h(p.normal[[r, c, k]]));
    }
    let m = p.motion.as_ref().unwrap();
    v.push(m[[r, c, 0]] as f64);
    v.push(m[[r, c, 1]] as f64);
    v
}

#[test]
fn oiiotool_reads_channels_windows_and_pixel_values() {
    if !common::have_oiiotool() {
        return;
    }
    let p = frame();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("frame.0001.exr");
    output::write_passes(&p, &path, &OutputOptions::default()).unwrap();
    let file = path.to_str().unwrap();

    let info = oiiotool(&["--info", "-v", file]);
    let flat = info.split_whitespace().collect::<Vec<_>>().join(" ");
    for want in [
        "5 x 4, 11 channel",
        "channel list: R (half), G (half), B (half), A (half), Z (float), height (float), \
         N.x (half), N.y (half), N.z (half), motion.x (float), motion.y (float)",
        "pixel data origin: x=2, y=1",
        "full/display size: 10 x 8",
        "full/display origin: 0, 0",
        "software: \"impasto\"",
    ] {
        assert!(
            flat.contains(want),
            "oiiotool --info -v lacks `{want}`:\n{info}"
        );
    }

    let dump = oiiotool(&["--dumpdata", file]);
    let mut seen = 0;
    for line in dump
        .lines()
        .map(str::trim)
        .filter(|l| l.starts_with("Pixel ("))
    {
        let (coords, values) = line["Pixel (".len()..].split_once("):").unwrap();
        let (x, y) = coords.split_once(',').unwrap();
        let (x, y): (i32, i32) = (x.trim().parse().unwrap(), y.trim().parse().unwrap());
        let (r, c) = ((y - p.y0) as usize, (x - p.x0) as usize);
        let got: Vec<f64> = values
            .split_whitespace()
            .map(|v| v.parse().unwrap())
            .collect();
        let want = expected(&p, r, c);
        assert_eq!(got.len(), want.len(), "pixel ({x}, {y}): {line}");
        for (k, (g, w)) in got.iter().zip(&want).enumerate() {
            // oiiotool prints 9 decimals.
            let ok = if w.is_infinite() {
                g == w
            } else {
                (g - w).abs() <= 1e-9 + 1e-9 * w.abs()
            };
            assert!(ok, "pixel ({x}, {y}) channel {k}: oiiotool {g}, wrote {w}");
        }
        seen += 1;
    }
    assert_eq!(seen, 20, "expected 5×4 pixels in:\n{dump}");
    // The frame is not trivial: some paint, some bare ground, real relief.
    assert!(p.depth.iter().any(|d| d.is_infinite()) && p.depth.iter().any(|d| d.is_finite()));
    assert!(p.normal.index_axis(Axis(2), 2).iter().any(|&z| z < 0.99));
}

#[test]
fn oiiotool_reads_our_png_too() {
    if !common::have_oiiotool() {
        return;
    }
    let p = frame();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("frame.png");
    output::write_passes(&p, Path::new(&path), &OutputOptions::default()).unwrap();
    let info = oiiotool(&["--info", "-v", path.to_str().unwrap()]);
    let flat = info.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(flat.contains("5 x 4, 3 channel, uint8 png"), "{info}");
    assert!(flat.contains("sRGB"), "{info}");
}
