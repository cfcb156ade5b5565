//! PNG output: sRGB code values at known linear values, 8 and 16 bit, RGB and RGBA.

#![allow(clippy::needless_range_loop)] // pixel loops index several arrays at once

use std::fs::File;
use std::path::Path;

use impasto::canvas::{Canvas, CanvasConfig, Deposit};
use impasto::color::linear_to_srgb8;
use impasto::output::{self, FramePasses, OutputOptions, PngDepth};
use impasto::pigment::Pigment;
use impasto::shade::ShadeConfig;
use ndarray::{Array2, Array3};

/// Linear values and their expected 8-bit / 16-bit sRGB codes (IEC 61966-2-1,
/// computed independently in f64). Out-of-range and NaN values clip.
const KNOWN: [(f32, u8, u16); 8] = [
    (0.0, 0, 0),
    (0.001, 3, 847),
    (0.18, 118, 30235),
    (0.5, 188, 48192),
    (1.0, 255, 65535),
    (2.5, 255, 65535),
    (-1.0, 0, 0),
    (f32::NAN, 0, 0),
];

fn passes() -> FramePasses {
    let w = KNOWN.len();
    let rgb = Array3::from_shape_fn((2, w, 3), |(_, c, k)| {
        if k == 1 {
            KNOWN[c].0
        } else {
            KNOWN[(c + 1) % w].0
        }
    });
    let alpha = Array2::from_shape_fn((2, w), |(r, c)| {
        if r == 0 {
            0.5
        } else {
            c as f32 / (w - 1) as f32
        }
    });
    FramePasses {
        x0: 0,
        y0: 0,
        full_width: w as u32,
        full_height: 2,
        rgb,
        alpha,
        depth: Array2::from_elem((2, w), 1.0),
        height: Array2::zeros((2, w)),
        normal: Array3::from_shape_fn((2, w, 3), |(_, _, k)| (k == 2) as u8 as f32),
        motion: None,
        objects: Default::default(),
        png_rgb: None,
    }
}

fn read_png(path: &Path) -> (png::OutputInfo, Vec<u8>, bool) {
    let dec = png::Decoder::new(std::io::BufReader::new(File::open(path).unwrap()));
    let mut reader = dec.read_info().unwrap();
    let srgb = reader.info().srgb.is_some();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    (info, buf, srgb)
}

#[test]
fn eight_bit_srgb_codes_at_known_values() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("f.png");
    let written = output::write_passes(&passes(), &path, &OutputOptions::default()).unwrap();
    assert_eq!(written, vec![path.clone()]);
    let (info, buf, srgb) = read_png(&path);
    assert!(srgb, "sRGB chunk missing");
    assert_eq!((info.width, info.height), (KNOWN.len() as u32, 2));
    assert_eq!(info.color_type, png::ColorType::Rgb);
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    for (c, &(v, code, _)) in KNOWN.iter().enumerate() {
        assert_eq!(buf[3 * c + 1], code, "linear {v} → {}", buf[3 * c + 1]);
    }
}

#[test]
fn sixteen_bit_srgb_codes_at_known_values() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("f.png");
    let opts = OutputOptions {
        png_depth: PngDepth::Sixteen,
        ..OutputOptions::default()
    };
    output::write_passes(&passes(), &path, &opts).unwrap();
    let (info, buf, _) = read_png(&path);
    assert_eq!(info.bit_depth, png::BitDepth::Sixteen);
    for (c, &(v, _, code)) in KNOWN.iter().enumerate() {
        let i = 6 * c + 2;
        let got = u16::from_be_bytes([buf[i], buf[i + 1]]);
        assert_eq!(got, code, "linear {v} → {got}");
    }
}

#[test]
fn rgba_png_carries_coverage_as_straight_linear_alpha() {
    let dir = tempfile::tempdir().unwrap();
    for depth in [PngDepth::Eight, PngDepth::Sixteen] {
        let path = dir.path().join(format!("a{depth:?}.png"));
        let opts = OutputOptions {
            png_alpha: true,
            png_depth: depth,
            ..OutputOptions::default()
        };
        output::write_passes(&passes(), &path, &opts).unwrap();
        let (info, buf, _) = read_png(&path);
        assert_eq!(info.color_type, png::ColorType::Rgba);
        let w = KNOWN.len();
        match depth {
            PngDepth::Eight => {
                assert_eq!(buf[3], 128); // row 0 alpha 0.5
                assert_eq!(buf[4 * w + 3], 0); // row 1 first: 0
                assert_eq!(buf[4 * (2 * w - 1) + 3], 255); // row 1 last: 1
                                                           // Colour stays unassociated: same code as the RGB PNG.
                assert_eq!(buf[1], KNOWN[0].1);
                assert_eq!(buf[4 * 2 + 1], KNOWN[2].1);
            }
            PngDepth::Sixteen => {
                assert_eq!(u16::from_be_bytes([buf[6], buf[7]]), 32768);
                assert_eq!(
                    u16::from_be_bytes([buf[8 * (2 * w - 1) + 6], buf[8 * (2 * w - 1) + 7]]),
                    65535
                );
            }
        }
    }
}

#[test]
fn write_frame_of_an_unlit_canvas_is_the_canvas_colour() {
    let mut canvas = Canvas::new(&CanvasConfig::default(), 6, 4);
    canvas.deposit(
        2,
        1,
        &Deposit {
            pigment: Pigment::from_linear_rgb([0.18, 0.5, 0.9]),
            coverage: 1.0,
            volume: 1.0,
            depth: 3.0,
        },
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("frame.png");
    let cfg = ShadeConfig {
        enabled: false,
        ..ShadeConfig::default()
    };
    output::write_frame(&canvas, &cfg, &path, &OutputOptions::default()).unwrap();
    let (_, buf, _) = read_png(&path);
    for r in 0..4 {
        for c in 0..6 {
            let p = canvas.pigment_at(r, c).to_linear_rgb();
            for k in 0..3 {
                assert_eq!(buf[(r * 6 + c) * 3 + k], linear_to_srgb8(p[k]));
            }
        }
    }
    assert_eq!(&buf[(6 + 2) * 3..(6 + 2) * 3 + 3], &[118, 188, 243]);
}
