//! EXR output: round trip of every pass through the `exr` reader, precision per pass,
//! windows, premultiplication, bare depth and byte-identical files across thread counts.

#![allow(clippy::needless_range_loop)] // pixel loops index several arrays at once

use std::collections::HashMap;
use std::path::Path;

use exr::prelude::*;
use impasto::output::{self, ExrColor, ExrPrecision, FramePasses, OutputOptions, Precision};
use ndarray::{Array2, Array3};

/// A 23×17 frame placed at (5, 3) in a 40×30 canvas, with distinct values everywhere.
fn passes(with_motion: bool) -> FramePasses {
    let (h, w) = (17, 23);
    FramePasses {
        x0: 5,
        y0: 3,
        full_width: 40,
        full_height: 30,
        rgb: Array3::from_shape_fn((h, w, 3), |(r, c, k)| {
            0.013 * (r * w + c) as f32 + 0.31 * k as f32 + 1.0e-4
        }),
        alpha: Array2::from_shape_fn((h, w), |(r, c)| ((r * 7 + c * 3) % 11) as f32 / 10.0),
        depth: Array2::from_shape_fn((h, w), |(r, c)| {
            if (r + c) % 5 == 0 {
                f32::INFINITY
            } else {
                100.0 + 0.001 * (r * w + c) as f32
            }
        }),
        height: Array2::from_shape_fn((h, w), |(r, c)| 0.123_456_7 * r as f32 - 0.01 * c as f32),
        normal: Array3::from_shape_fn((h, w, 3), |(r, c, k)| {
            let v = [0.01 * c as f32 - 0.1, 0.02 * r as f32 - 0.15, 0.0];
            let z = (1.0 - v[0] * v[0] - v[1] * v[1]).sqrt();
            if k == 2 {
                z
            } else {
                v[k]
            }
        }),
        motion: with_motion.then(|| {
            Array3::from_shape_fn((h, w, 2), |(r, c, k)| {
                if k == 0 {
                    1500.25 + c as f32 * 0.5
                } else {
                    -0.75 * r as f32
                }
            })
        }),
        objects: Default::default(),
        png_rgb: None,
    }
}

struct Read {
    channels: HashMap<String, (SampleType, Vec<f32>)>,
    data_origin: (i32, i32),
    size: (usize, usize),
    display: (i32, i32, usize, usize),
}

fn read_exr(path: &Path) -> Read {
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .all_layers()
        .all_attributes()
        .from_file(path)
        .unwrap();
    assert_eq!(image.layer_data.len(), 1);
    let layer = &image.layer_data[0];
    let mut channels = HashMap::new();
    for ch in &layer.channel_data.list {
        let ty = match &ch.sample_data {
            FlatSamples::F16(_) => SampleType::F16,
            FlatSamples::F32(_) => SampleType::F32,
            FlatSamples::U32(_) => SampleType::U32,
        };
        channels.insert(
            ch.name.to_string(),
            (ty, ch.sample_data.values_as_f32().collect()),
        );
    }
    let d = image.attributes.display_window;
    Read {
        channels,
        data_origin: (
            layer.attributes.layer_position.0,
            layer.attributes.layer_position.1,
        ),
        size: (layer.size.0, layer.size.1),
        display: (d.position.0, d.position.1, d.size.0, d.size.1),
    }
}

fn expect(read: &Read, name: &str, ty: SampleType, values: impl Iterator<Item = f32>) {
    let (got_ty, got) = &read.channels[name];
    assert_eq!(*got_ty, ty, "{name} precision");
    for (i, (g, v)) in got.iter().zip(values).enumerate() {
        let v = if ty == SampleType::F16 {
            f16::from_f32(v).to_f32()
        } else {
            v
        };
        // Exact after rounding to the stored precision (inf stays inf).
        assert!(
            g.to_bits() == v.to_bits(),
            "{name}[{i}]: read {g}, wrote {v}"
        );
    }
    assert_eq!(got.len(), read.size.0 * read.size.1);
}

#[test]
fn round_trip_of_all_passes_with_default_precision() {
    let p = passes(true);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("frame.exr");
    output::write_passes(&p, &path, &OutputOptions::default()).unwrap();
    let r = read_exr(&path);
    let mut names: Vec<_> = r.channels.keys().cloned().collect();
    names.sort();
    assert_eq!(
        names,
        ["A", "B", "G", "N.x", "N.y", "N.z", "R", "Z", "height", "motion.x", "motion.y"]
    );
    assert_eq!(r.data_origin, (5, 3));
    assert_eq!(r.size, (23, 17));
    assert_eq!(r.display, (0, 0, 40, 30));
    let a: Vec<f32> = p.alpha.iter().copied().collect();
    for (k, name) in ["R", "G", "B"].iter().enumerate() {
        let v = p
            .rgb
            .index_axis(ndarray::Axis(2), k)
            .iter()
            .zip(&a)
            .map(|(v, a)| v * a)
            .collect::<Vec<_>>();
        expect(&r, name, SampleType::F16, v.into_iter());
    }
    expect(&r, "A", SampleType::F16, a.iter().copied());
    expect(&r, "Z", SampleType::F32, p.depth.iter().copied());
    expect(&r, "height", SampleType::F32, p.height.iter().copied());
    for (k, name) in ["N.x", "N.y", "N.z"].iter().enumerate() {
        expect(
            &r,
            name,
            SampleType::F16,
            p.normal.index_axis(ndarray::Axis(2), k).iter().copied(),
        );
    }
    let m = p.motion.as_ref().unwrap();
    expect(
        &r,
        "motion.x",
        SampleType::F32,
        m.index_axis(ndarray::Axis(2), 0).iter().copied(),
    );
    expect(
        &r,
        "motion.y",
        SampleType::F32,
        m.index_axis(ndarray::Axis(2), 1).iter().copied(),
    );
    // Bare pixels: Z is +inf by default.
    assert_eq!(r.channels["Z"].1[0], f32::INFINITY);
}

#[test]
fn every_pass_can_be_float_or_half_and_options_apply() {
    let p = passes(false);
    let dir = tempfile::tempdir().unwrap();
    for prec in [Precision::Float, Precision::Half] {
        let path = dir.path().join(format!("{prec:?}.exr"));
        let opts = OutputOptions {
            exr_precision: ExrPrecision {
                color: prec,
                alpha: prec,
                depth: prec,
                height: prec,
                normal: prec,
                motion: prec,
            },
            exr_color: ExrColor::Canvas,
            bare_depth: 1.0e4,
            ..OutputOptions::default()
        };
        output::write_passes(&p, &path, &opts).unwrap();
        let r = read_exr(&path);
        assert!(
            !r.channels.contains_key("motion.x"),
            "no motion pass was given"
        );
        let ty = if prec == Precision::Float {
            SampleType::F32
        } else {
            SampleType::F16
        };
        expect(
            &r,
            "R",
            ty,
            p.rgb.index_axis(ndarray::Axis(2), 0).iter().copied(),
        );
        expect(&r, "height", ty, p.height.iter().copied());
        expect(
            &r,
            "N.z",
            ty,
            p.normal.index_axis(ndarray::Axis(2), 2).iter().copied(),
        );
        let z = p
            .depth
            .iter()
            .map(|&d| if d.is_finite() { d } else { 1.0e4 });
        expect(&r, "Z", ty, z);
    }
}

#[test]
fn exr_bytes_do_not_depend_on_thread_count() {
    let p = passes(true);
    let dir = tempfile::tempdir().unwrap();
    let bytes = |n: usize| {
        let path = dir.path().join(format!("t{n}.exr"));
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(|| output::write_passes(&p, &path, &OutputOptions::default()).unwrap());
        std::fs::read(path).unwrap()
    };
    let one = bytes(1);
    assert_eq!(one, bytes(2));
    assert_eq!(one, bytes(7));
}

#[test]
fn mismatched_pass_shapes_are_rejected_naming_the_file() {
    let mut p = passes(false);
    p.height = Array2::zeros((3, 3));
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.exr");
    let err = output::write_passes(&p, &path, &OutputOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("bad.exr")
            && err.contains("height is (3, 3)")
            && err.contains("expected 17×23"),
        "{err}"
    );
    assert!(
        std::fs::read_dir(dir.path()).unwrap().next().is_none(),
        "nothing written"
    );
}
