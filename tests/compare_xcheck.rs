//! Cross-check of impasto's SSIM and PSNR against scikit-image's
//! `structural_similarity(gaussian_weights=True, sigma=1.5, use_sample_covariance=False,
//! data_range=255)` and `peak_signal_noise_ratio(data_range=255)`, on generated images
//! (a colour pattern plus seeded noise, shifts, speckle and a tone change; 8-bit
//! colour and 16-bit grey). Agreement must
//! be within 1e-3. The helper tests/xcheck/ssim_skimage.py installs scikit-image from
//! PyPI when it is missing; if that fails the test fails under `CI=true` and is skipped
//! with a note otherwise.

use std::path::Path;
use std::process::Command;

use impasto::compare::{compare_files, CompareOptions};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

const W: u32 = 97;
const H: u32 = 73;

/// A smooth colour pattern with edges, values in 0–255.
fn pattern(x: u32, y: u32) -> [f64; 3] {
    let (fx, fy) = (x as f64, y as f64);
    let r = 128.0 + 100.0 * (fx * 0.11).sin() * (fy * 0.07).cos();
    let g = if (x / 12 + y / 9).is_multiple_of(2) {
        200.0
    } else {
        40.0
    };
    let b = 255.0 * fx / W as f64 * 0.6 + 80.0 * (fy / H as f64);
    [r, g, b]
}

fn save8(path: &Path, f: impl Fn(u32, u32) -> [f64; 3]) {
    let img = image::RgbImage::from_fn(W, H, |x, y| {
        image::Rgb(f(x, y).map(|v| v.round().clamp(0.0, 255.0) as u8))
    });
    img.save(path).unwrap();
}

/// A 16-bit grey PNG of the first channel (the Python side reads 16-bit grey only).
fn save16(path: &Path, f: impl Fn(u32, u32) -> [f64; 3]) {
    let img: image::ImageBuffer<image::Luma<u16>, Vec<u16>> =
        image::ImageBuffer::from_fn(W, H, |x, y| {
            image::Luma([(f(x, y)[0] / 255.0 * 65535.0).round().clamp(0.0, 65535.0) as u16])
        });
    img.save(path).unwrap();
}

fn noise(seed: u64, sigma: f64) -> Vec<[f64; 3]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = Normal::new(0.0, sigma).unwrap();
    (0..W * H)
        .map(|_| [n.sample(&mut rng), n.sample(&mut rng), n.sample(&mut rng)])
        .collect()
}

/// Runs the Python helper; `None` when scikit-image is unavailable.
fn skimage(a: &Path, b: &Path) -> Option<serde_json::Value> {
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/xcheck/ssim_skimage.py");
    let out = Command::new("python3").arg(script).arg(a).arg(b).output();
    let ci = std::env::var("CI").is_ok_and(|v| v == "true");
    let out = match out {
        Ok(o) => o,
        Err(e) => {
            assert!(!ci, "CI=true but python3 cannot be run: {e}");
            eprintln!("note: skipping scikit-image cross-check: python3 not runnable: {e}");
            return None;
        }
    };
    if out.status.code() == Some(3) {
        assert!(
            !ci,
            "CI=true but scikit-image is unavailable: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        eprintln!("note: skipping scikit-image cross-check: scikit-image unavailable");
        return None;
    }
    assert!(
        out.status.success(),
        "ssim_skimage.py failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    Some(serde_json::from_slice(&out.stdout).expect("helper prints JSON"))
}

#[test]
fn ssim_and_psnr_match_scikit_image() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let n1 = noise(1, 10.0);
    let n2 = noise(2, 25.0);
    let idx = |x: u32, y: u32| (y * W + x) as usize;
    save8(&d.join("ref.png"), pattern);
    save8(&d.join("noise10.png"), |x, y| {
        let p = pattern(x, y);
        let n = n1[idx(x, y)];
        [p[0] + n[0], p[1] + n[1], p[2] + n[2]]
    });
    save8(&d.join("noise25.png"), |x, y| {
        let p = pattern(x, y);
        let n = n2[idx(x, y)];
        [p[0] + n[0], p[1] + n[1], p[2] + n[2]]
    });
    save8(&d.join("shift.png"), |x, y| {
        pattern(x + 1, y.saturating_sub(2))
    });
    save8(&d.join("dark.png"), |x, y| {
        pattern(x, y).map(|v| v * 0.8 + 5.0)
    });
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let speckle: Vec<bool> = (0..W * H).map(|_| rng.random_bool(0.02)).collect();
    save8(&d.join("speckle.png"), |x, y| {
        if speckle[idx(x, y)] {
            [255.0, 0.0, 255.0]
        } else {
            pattern(x, y)
        }
    });
    save16(&d.join("ref16.png"), pattern);
    save16(&d.join("noise16.png"), |x, y| {
        let p = pattern(x, y);
        let n = n1[idx(x, y)];
        [p[0] + n[0], p[1] + n[1], p[2] + n[2]]
    });

    let pairs = [
        ("ref.png", "ref.png"),
        ("ref.png", "noise10.png"),
        ("ref.png", "noise25.png"),
        ("ref.png", "shift.png"),
        ("ref.png", "dark.png"),
        ("ref.png", "speckle.png"),
        ("noise10.png", "noise25.png"),
        ("ref16.png", "noise16.png"),
    ];
    let opts = CompareOptions::default();
    let mut checked = 0;
    for (a, b) in pairs {
        let (pa, pb) = (d.join(a), d.join(b));
        let Some(sk) = skimage(&pa, &pb) else { return };
        let ours = compare_files(&pa, &pb, &opts).unwrap().report;
        let sk_ssim = sk["ssim"].as_f64().unwrap();
        assert!(
            (ours.ssim - sk_ssim).abs() < 1e-3,
            "{a} vs {b}: SSIM impasto {} scikit-image {sk_ssim}",
            ours.ssim
        );
        for c in 0..3 {
            let s = sk["ssim_channels"][c].as_f64().unwrap();
            assert!(
                (ours.ssim_channels[c] - s).abs() < 1e-3,
                "{a} vs {b} channel {c}: impasto {} scikit-image {s}",
                ours.ssim_channels[c]
            );
        }
        match (ours.psnr, sk["psnr"].as_f64()) {
            (None, None) => {}
            (Some(p), Some(q)) => assert!((p - q).abs() < 1e-3, "{a} vs {b}: PSNR {p} vs {q}"),
            (p, q) => panic!("{a} vs {b}: PSNR impasto {p:?} scikit-image {q:?}"),
        }
        eprintln!(
            "{a} vs {b}: SSIM {:.6} (skimage {sk_ssim:.6}), PSNR {:?} (skimage {:?})",
            ours.ssim, ours.psnr, sk["psnr"]
        );
        checked += 1;
    }
    assert_eq!(checked, pairs.len());
}
