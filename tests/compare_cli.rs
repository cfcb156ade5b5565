//! `impasto compare` through the built binary: output, JSON, diff image, threshold exit
//! codes (1) and bad-input exit codes (2) with messages checked by content.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn run(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_impasto"))
        .arg("compare")
        .args(args)
        .output()
        .expect("run impasto")
}

fn s(p: &Path) -> &std::ffi::OsStr {
    p.as_os_str()
}

fn o(t: &str) -> &std::ffi::OsStr {
    std::ffi::OsStr::new(t)
}

struct Fixture {
    _dir: tempfile::TempDir,
    a: PathBuf,
    noisy: PathBuf,
    small: PathBuf,
    dir: PathBuf,
}

fn fixture() -> Fixture {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_path_buf();
    let pat = |x: u32, y: u32| {
        [
            (x * 5 % 256) as u8,
            (y * 7 % 256) as u8,
            ((x ^ y) * 3 % 256) as u8,
        ]
    };
    let a = d.join("a.png");
    image::RgbImage::from_fn(48, 32, |x, y| image::Rgb(pat(x, y)))
        .save(&a)
        .unwrap();
    let noisy = d.join("noisy.png");
    image::RgbImage::from_fn(48, 32, |x, y| {
        let s: i32 = if (x * 31 + y * 17) % 3 == 0 { 40 } else { -40 };
        image::Rgb(pat(x, y).map(|v| (v as i32 + s).clamp(0, 255) as u8))
    })
    .save(&noisy)
    .unwrap();
    let small = d.join("small.png");
    image::RgbImage::from_fn(24, 16, |x, y| image::Rgb(pat(x * 2, y * 2)))
        .save(&small)
        .unwrap();
    Fixture {
        _dir: dir,
        a,
        noisy,
        small,
        dir: d,
    }
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn identical_images_pass_and_print_inf() {
    let f = fixture();
    let out = run(&[
        s(&f.a),
        s(&f.a),
        o("--fail-below-ssim"),
        o("0.99"),
        o("--fail-above-flip"),
        o("0.01"),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.contains("PSNR             inf dB"), "{text}");
    assert!(text.contains("SSIM             1.000000"), "{text}");
    assert!(text.contains("result           pass"), "{text}");
}

#[test]
fn json_report_has_null_psnr_for_identical_and_numbers_otherwise() {
    let f = fixture();
    let out = run(&[s(&f.a), s(&f.a), o("--json")]);
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["psnr"].is_null());
    assert_eq!(v["ssim"].as_f64(), Some(1.0));
    assert_eq!(v["pass"].as_bool(), Some(true));
    assert_eq!(v["width"].as_u64(), Some(48));

    let out = run(&[s(&f.a), s(&f.noisy), o("--json")]);
    assert_eq!(out.status.code(), Some(0), "no thresholds, no failure");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let psnr = v["psnr"].as_f64().unwrap();
    assert!(psnr > 10.0 && psnr < 30.0, "PSNR {psnr}");
    assert!(v["ssim"].as_f64().unwrap() < 0.9);
    assert!(v["flip_mean"].as_f64().unwrap() > 0.0);
    assert_eq!(v["mean_abs_error"].as_array().unwrap().len(), 3);
}

#[test]
fn ssim_threshold_failure_exits_1_and_names_the_threshold() {
    let f = fixture();
    let out = run(&[s(&f.a), s(&f.noisy), o("--fail-below-ssim"), o("0.95")]);
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    assert!(err.contains("--fail-below-ssim 0.95"), "{err}");
    assert!(!err.contains("--fail-above-flip"), "{err}");
    assert!(stdout(&out).contains("result           FAIL"));
    // A loose threshold passes.
    let out = run(&[s(&f.a), s(&f.noisy), o("--fail-below-ssim"), o("0.01")]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
}

#[test]
fn flip_threshold_failure_exits_1_and_names_the_threshold() {
    let f = fixture();
    let out = run(&[
        s(&f.a),
        s(&f.noisy),
        o("--fail-above-flip"),
        o("0.01"),
        o("--json"),
    ]);
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    assert!(
        err.contains("mean FLIP") && err.contains("--fail-above-flip 0.01"),
        "{err}"
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["pass"].as_bool(), Some(false));
    assert_eq!(v["failures"].as_array().unwrap().len(), 1);
    let out = run(&[s(&f.a), s(&f.noisy), o("--fail-above-flip"), o("0.99")]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
}

#[test]
fn diff_writes_a_heat_map_png() {
    let f = fixture();
    let diff = f.dir.join("diff.png");
    let out = run(&[s(&f.a), s(&f.noisy), o("--diff"), s(&diff)]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let img = image::open(&diff).unwrap().into_rgb8();
    assert_eq!(img.dimensions(), (48, 32));
    // Heat map of identical images is uniformly magma's zero colour; of different
    // images it is not uniform.
    let first = *img.get_pixel(0, 0);
    assert!(img.pixels().any(|p| *p != first));
    let same = f.dir.join("same.png");
    run(&[s(&f.a), s(&f.a), o("--diff"), s(&same)]);
    let img = image::open(&same).unwrap().into_rgb8();
    let first = *img.get_pixel(0, 0);
    assert!(img.pixels().all(|p| *p == first));
    // No temporary files are left behind.
    let leftovers: Vec<_> = std::fs::read_dir(&f.dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp-"))
        .collect();
    assert!(leftovers.is_empty());
}

#[test]
fn missing_file_exits_2_naming_it() {
    let f = fixture();
    let missing = f.dir.join("nope.png");
    let out = run(&[s(&f.a), s(&missing)]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(
        err.contains("nope.png") && err.contains("cannot read"),
        "{err}"
    );
}

#[test]
fn size_mismatch_exits_2_unless_resize() {
    let f = fixture();
    let out = run(&[s(&f.a), s(&f.small)]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(
        err.contains("size mismatch") && err.contains("48×32") && err.contains("24×16"),
        "{err}"
    );
    let out = run(&[s(&f.a), s(&f.small), o("--resize")]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(stdout(&out).contains("48x32 (candidate resized)"));
}

#[test]
fn unknown_format_exits_2() {
    let f = fixture();
    let txt = f.dir.join("notes.txt");
    std::fs::write(&txt, "this is not an image\n").unwrap();
    let out = run(&[s(&f.a), s(&txt)]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(
        err.contains("notes.txt") && err.contains("unknown image format"),
        "{err}"
    );
    // A BMP is a real image format impasto does not read.
    let bmp = f.dir.join("x.bmp");
    let mut bytes = b"BM".to_vec();
    bytes.extend_from_slice(&[0u8; 60]);
    std::fs::write(&bmp, bytes).unwrap();
    let out = run(&[s(&f.a), s(&bmp)]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("unknown image format"),
        "{}",
        stderr(&out)
    );
    // A truncated PNG names the decode problem.
    let bad = f.dir.join("bad.png");
    let full = std::fs::read(&f.a).unwrap();
    std::fs::write(&bad, &full[..40]).unwrap();
    let out = run(&[s(&f.a), s(&bad)]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("bad.png"), "{}", stderr(&out));
}

#[test]
fn bad_arguments_exit_2() {
    let f = fixture();
    let out = run(&[s(&f.a), s(&f.a), o("--fail-below-ssim"), o("1.5")]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("expected a number in [-1, 1]"),
        "{}",
        stderr(&out)
    );
    let out = run(&[s(&f.a), s(&f.a), o("--background"), o("1,2")]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("R,G,B"), "{}", stderr(&out));
}
