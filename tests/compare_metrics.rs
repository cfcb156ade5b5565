//! Known answers of the comparison metrics, and the input handling behind them
//! (alpha compositing, EXR encoding, resizing, size checks).

use impasto::color::srgb_to_linear;
use impasto::compare::{compare_files, compare_images, CompareError, CompareOptions, SrgbImage};

fn image(w: u32, h: u32, f: impl Fn(u32, u32) -> [f32; 3]) -> SrgbImage {
    let mut pixels = Vec::new();
    for y in 0..h {
        for x in 0..w {
            pixels.push(f(x, y).map(|v| v / 255.0));
        }
    }
    SrgbImage {
        width: w,
        height: h,
        pixels,
    }
}

fn pattern(x: u32, y: u32) -> [f32; 3] {
    [
        (20 + (x * 7 + y * 3) % 200) as f32,
        (30 + (x * x + y) % 190) as f32,
        (40 + (x / 4 + y / 4) % 2 * 150) as f32,
    ]
}

#[test]
fn identical_images_give_infinite_psnr_and_ssim_one() {
    let a = image(40, 30, pattern);
    let r = compare_images(&a, &a, &CompareOptions::default())
        .unwrap()
        .report;
    assert_eq!(r.psnr, None);
    assert!((r.ssim - 1.0).abs() < 1e-12, "SSIM {}", r.ssim);
    assert_eq!(r.flip_mean, 0.0);
    assert_eq!(r.mean_abs_error, [0.0; 3]);
    assert_eq!(r.max_abs_error, [0.0; 3]);
}

#[test]
fn known_noise_level_gives_known_psnr() {
    let a = image(40, 30, pattern);
    // Alternating ±4 code values in every channel: MSE 16.
    let b = image(40, 30, |x, y| {
        let s = if (x + y) % 2 == 0 { 4.0 } else { -4.0 };
        pattern(x, y).map(|v| v + s)
    });
    let r = compare_images(&a, &b, &CompareOptions::default())
        .unwrap()
        .report;
    let expected = 10.0 * (255.0f64 * 255.0 / 16.0).log10(); // 36.0853 dB
    let psnr = r.psnr.unwrap();
    assert!(
        (psnr - expected).abs() < 1e-4,
        "PSNR {psnr}, expected {expected}"
    );
    for c in 0..3 {
        assert!((r.mean_abs_error[c] - 4.0).abs() < 1e-4);
        assert!((r.max_abs_error[c] - 4.0).abs() < 1e-4);
    }
    assert!(r.ssim < 1.0 && r.ssim > 0.5, "SSIM {}", r.ssim);
    assert!(r.flip_mean > 0.0);
}

#[test]
fn one_bad_channel_shows_in_per_channel_errors() {
    let a = image(20, 20, |_, _| [100.0, 100.0, 100.0]);
    let b = image(20, 20, |x, y| {
        if (x, y) == (3, 4) {
            [100.0, 100.0, 160.0]
        } else {
            [100.0, 100.0, 100.0]
        }
    });
    let c = compare_images(&a, &b, &CompareOptions::default()).unwrap();
    let r = c.report;
    assert_eq!(r.max_abs_error[0], 0.0);
    assert!((r.max_abs_error[2] - 60.0).abs() < 1e-3);
    assert!((r.mean_abs_error[2] - 60.0 / 400.0).abs() < 1e-4);
    // MSE = 60² / (3 · 400) = 3.
    assert!((r.psnr.unwrap() - 10.0 * (65025.0f64 / 3.0).log10()).abs() < 1e-4);
    // The FLIP map peaks at the changed pixel.
    let peak = (0..c.flip_map.len())
        .max_by(|&i, &j| c.flip_map[i].total_cmp(&c.flip_map[j]))
        .unwrap();
    assert_eq!((peak % 20, peak / 20), (3, 4));
    assert!(r.flip_max > 0.05, "FLIP max {}", r.flip_max);
}

#[test]
fn ssim_of_constant_images_is_the_luminance_term() {
    // Zero variance: SSIM = (2ab + C1) / (a² + b² + C1), C1 = (0.01·255)².
    let a = image(16, 16, |_, _| [100.0; 3]);
    let b = image(16, 16, |_, _| [110.0; 3]);
    let r = compare_images(&a, &b, &CompareOptions::default())
        .unwrap()
        .report;
    let c1 = (0.01f64 * 255.0).powi(2);
    let expected = (2.0 * 100.0 * 110.0 + c1) / (100.0f64.powi(2) + 110.0f64.powi(2) + c1);
    assert!(
        (r.ssim - expected).abs() < 1e-6,
        "SSIM {} expected {expected}",
        r.ssim
    );
}

#[test]
fn too_small_and_mismatched_sizes_are_errors() {
    let a = image(10, 30, pattern);
    let e = compare_images(&a, &a, &CompareOptions::default()).unwrap_err();
    assert!(matches!(e, CompareError::TooSmall { .. }));
    assert!(e.to_string().contains("at least 11×11"), "{e}");
    let b = image(40, 30, pattern);
    let c = image(20, 15, pattern);
    let e = compare_images(&b, &c, &CompareOptions::default()).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("size mismatch") && msg.contains("40×30") && msg.contains("20×15"),
        "{msg}"
    );
    assert!(msg.contains("--resize"), "{msg}");
}

#[test]
fn resize_resamples_the_candidate() {
    // A smooth gradient downsampled 2× stays close to the reference.
    let big = image(80, 60, |x, y| [x as f32 * 3.0, y as f32 * 4.0, 128.0]);
    let small = image(40, 30, |x, y| {
        [x as f32 * 6.0 + 1.5, y as f32 * 8.0 + 2.0, 128.0]
    });
    let opts = CompareOptions {
        resize: true,
        ..CompareOptions::default()
    };
    let r = compare_images(&big, &small, &opts).unwrap().report;
    assert!(r.resized);
    assert_eq!((r.width, r.height), (80, 60));
    assert!(r.psnr.unwrap() > 30.0, "PSNR {:?}", r.psnr);
}

#[test]
fn alpha_is_composited_over_the_background() {
    let dir = tempfile::tempdir().unwrap();
    let clear = dir.path().join("clear.png");
    let white = dir.path().join("white.png");
    let grey = dir.path().join("grey.png");
    let half = dir.path().join("half.png");
    image::RgbaImage::from_pixel(16, 16, image::Rgba([10, 200, 30, 0]))
        .save(&clear)
        .unwrap();
    image::RgbImage::from_pixel(16, 16, image::Rgb([255, 255, 255]))
        .save(&white)
        .unwrap();
    image::RgbImage::from_pixel(16, 16, image::Rgb([128, 64, 0]))
        .save(&grey)
        .unwrap();
    // Black at coverage 128/255 over white is linear 1 - 128/255 = 0.49804, which
    // sRGB-encodes to 1.055 · 0.49804^(1/2.4) − 0.055 = 0.73405, code 187.18.
    image::RgbaImage::from_pixel(16, 16, image::Rgba([0, 0, 0, 128]))
        .save(&half)
        .unwrap();
    let opts = CompareOptions::default();
    assert_eq!(
        compare_files(&clear, &white, &opts).unwrap().report.psnr,
        None
    );
    let over_grey = CompareOptions {
        background: [128, 64, 0],
        ..opts.clone()
    };
    assert_eq!(
        compare_files(&clear, &grey, &over_grey)
            .unwrap()
            .report
            .psnr,
        None
    );
    let loaded = impasto::compare::load::load_image(&half, [255, 255, 255]).unwrap();
    let v = loaded.pixels[0][0] * 255.0;
    assert!((v - 187.18).abs() < 0.05, "50% black over white: {v}");
}

#[test]
fn linear_exr_is_encoded_to_srgb_and_alpha_is_premultiplied() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("ref.png");
    let exr = dir.path().join("cand.exr");
    let img = image::RgbImage::from_fn(24, 20, |x, y| image::Rgb(pattern(x, y).map(|v| v as u8)));
    img.save(&png).unwrap();
    // The same picture as linear float, the top-left 4×4 block fully transparent
    // (premultiplied, so colour 0), which over white must match a white PNG block.
    exr::prelude::write_rgba_file(&exr, 24, 20, |x, y| {
        if x < 4 && y < 4 {
            (0.0f32, 0.0f32, 0.0f32, 0.0f32)
        } else {
            let p = pattern(x as u32, y as u32).map(|v| srgb_to_linear(v / 255.0));
            (p[0], p[1], p[2], 1.0f32)
        }
    })
    .unwrap();
    let mut expected = img.clone();
    for y in 0..4 {
        for x in 0..4 {
            expected.put_pixel(x, y, image::Rgb([255, 255, 255]));
        }
    }
    let exp_png = dir.path().join("expected.png");
    expected.save(&exp_png).unwrap();
    let r = compare_files(&exp_png, &exr, &CompareOptions::default())
        .unwrap()
        .report;
    for c in 0..3 {
        assert!(
            r.max_abs_error[c] < 0.01,
            "channel {c} max error {}",
            r.max_abs_error[c]
        );
    }
    assert!(r.psnr.is_none_or(|p| p > 80.0), "PSNR {:?}", r.psnr);
    // And the plain PNG differs exactly in the transparent block.
    let r = compare_files(&png, &exr, &CompareOptions::default())
        .unwrap()
        .report;
    assert!(r.max_abs_error.iter().any(|&e| e > 100.0));
}

#[test]
fn sixteen_bit_png_is_read_at_full_precision() {
    let dir = tempfile::tempdir().unwrap();
    let p16 = dir.path().join("a16.png");
    let p8 = dir.path().join("a8.png");
    // 16-bit code 32961 is 128.502 in 8-bit units (8-bit 128 is 16-bit 32896), half
    // a code value from 8-bit 128; reading through 8 bits would lose it.
    let img16: image::ImageBuffer<image::Rgb<u16>, Vec<u16>> =
        image::ImageBuffer::from_pixel(16, 16, image::Rgb([32961, 32961, 32961]));
    img16.save(&p16).unwrap();
    image::RgbImage::from_pixel(16, 16, image::Rgb([128, 128, 128]))
        .save(&p8)
        .unwrap();
    let r = compare_files(&p8, &p16, &CompareOptions::default())
        .unwrap()
        .report;
    for c in 0..3 {
        assert!(
            (r.max_abs_error[c] - 32961.0 * 255.0 / 65535.0 + 128.0).abs() < 1e-3,
            "{:?}",
            r.max_abs_error
        );
    }
}
