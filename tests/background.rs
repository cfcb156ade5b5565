//! `[background]` (issue 17, backgrounds): a plate image or gradient under the paint,
//! and painted background strokes on a plane at infinity, painted before every
//! object, the same on every thread count.

mod common;

use std::path::Path;

/// A scene with a small square in the middle and `bg` appended.
fn scene(d: &Path, name: &str, bg: &str) -> std::path::PathBuf {
    common::write(d, "sq.obj", &common::square_obj(0.0, 0.0, 0.0, 0.8, 2));
    let text = format!(
        "{}{}{bg}\n",
        common::header(240, 160, (1, 1)).replace("out/f.####.png", &format!("out/{name}.####.png")),
        common::object("sq", "sq.obj", 900.0, "")
    );
    common::write(d, &format!("{name}.toml"), &text)
}

fn render(d: &Path, name: &str, bg: &str, threads: &str) -> (i32, String, Option<image::RgbImage>) {
    let path = scene(d, name, bg);
    let (code, _, err) =
        common::impasto(&["render", path.to_str().unwrap(), "--threads", threads, "-q"]);
    let img = (code == 0).then(|| {
        image::open(d.join(format!("out/{name}.0001.png")))
            .unwrap()
            .to_rgb8()
    });
    (code, err, img)
}

/// Mean colour of the `w × h` block at `(x, y)`.
fn block(img: &image::RgbImage, x: u32, y: u32, w: u32, h: u32) -> [f64; 3] {
    let mut s = [0.0; 3];
    for j in y..y + h {
        for i in x..x + w {
            for (k, v) in s.iter_mut().enumerate() {
                *v += img.get_pixel(i, j).0[k] as f64;
            }
        }
    }
    s.map(|v| v / (w * h) as f64)
}

fn near(a: [f64; 3], b: [f64; 3], tol: f64) -> bool {
    (0..3).all(|k| (a[k] - b[k]).abs() <= tol)
}

#[test]
fn a_gradient_plate_lies_under_the_paint() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (c, err, plain) = render(d, "plain", "", "2");
    assert_eq!(c, 0, "{err}");
    let plain = plain.unwrap();
    let (c, err, img) = render(
        d,
        "grad",
        "[background]\ntop = [40, 60, 160]\nbottom = [230, 200, 120]",
        "2",
    );
    assert_eq!(c, 0, "{err}");
    let img = img.unwrap();
    // The grain's relief shading moves pixels a little around the plate's colour.
    let top = block(&img, 0, 0, 240, 4);
    let bottom = block(&img, 0, 156, 240, 4);
    assert!(near(top, [40.0, 60.0, 160.0], 25.0), "top {top:?}");
    assert!(
        near(bottom, [230.0, 200.0, 120.0], 25.0),
        "bottom {bottom:?}"
    );
    // The object's paint is unchanged where it covers.
    let (a, b) = (block(&img, 110, 70, 20, 20), block(&plain, 110, 70, 20, 20));
    assert!(near(a, b, 2.0), "{a:?} vs {b:?}");
}

#[test]
fn a_plate_image_is_laid_by_fit() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // A square image, red on the left, blue on the right.
    let img = image::RgbImage::from_fn(64, 64, |x, _| {
        if x < 32 {
            image::Rgb([220, 30, 30])
        } else {
            image::Rgb([30, 30, 220])
        }
    });
    img.save(d.join("plate.png")).unwrap();
    let (c, err, s) = render(
        d,
        "stretch",
        "[background]\nplate = \"plate.png\"\nfit = \"stretch\"",
        "2",
    );
    assert_eq!(c, 0, "{err}");
    let s = s.unwrap();
    assert!(near(block(&s, 2, 2, 10, 10), [220.0, 30.0, 30.0], 30.0));
    assert!(near(block(&s, 228, 2, 10, 10), [30.0, 30.0, 220.0], 30.0));
    // Fitted on a 3:2 canvas, the square leaves bands at the sides: the gradient there.
    let (c, err, f) = render(
        d,
        "fit",
        "[background]\nplate = \"plate.png\"\nfit = \"fit\"\ntop = [20, 200, 20]",
        "2",
    );
    assert_eq!(c, 0, "{err}");
    let f = f.unwrap();
    assert!(near(block(&f, 2, 2, 10, 10), [20.0, 200.0, 20.0], 30.0));
    assert!(near(block(&f, 50, 2, 10, 10), [220.0, 30.0, 30.0], 30.0));
    // Filled, it covers the canvas (cropped top and bottom).
    let (c, err, g) = render(d, "fill", "[background]\nplate = \"plate.png\"", "2");
    assert_eq!(c, 0, "{err}");
    let g = g.unwrap();
    assert!(near(block(&g, 2, 2, 10, 10), [220.0, 30.0, 30.0], 30.0));
}

#[test]
fn painted_background_strokes_are_deterministic_and_under_the_objects() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let bg = "[background]\ntop = [40, 60, 160]\nbottom = [230, 200, 120]\n\
              [background.paint]\nbrush = \"stamp\"\ndensity = 300\ncolor = { std = [30, 30, 30] }";
    let (c, err, one) = render(d, "p1", bg, "1");
    assert_eq!(c, 0, "{err}");
    let (c, err, three) = render(d, "p3", bg, "3");
    assert_eq!(c, 0, "{err}");
    let (one, three) = (one.unwrap(), three.unwrap());
    assert_eq!(
        one.as_raw(),
        three.as_raw(),
        "thread count changed the background"
    );
    // Strokes with colour jitter: the background varies far more than the bare plate.
    let (_, _, bare) = render(
        d,
        "bare",
        "[background]\ntop = [40, 60, 160]\nbottom = [230, 200, 120]",
        "2",
    );
    let bare = bare.unwrap();
    let spread = |img: &image::RgbImage| {
        let row: Vec<f64> = (0..240).map(|x| img.get_pixel(x, 10).0[0] as f64).collect();
        let m = row.iter().sum::<f64>() / row.len() as f64;
        (row.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / row.len() as f64).sqrt()
    };
    assert!(
        spread(&one) > 2.0 * spread(&bare) + 2.0,
        "{} vs {}",
        spread(&one),
        spread(&bare)
    );
    // Painted first: the object covers the background strokes.
    let (a, b) = (block(&one, 110, 70, 20, 20), block(&bare, 110, 70, 20, 20));
    assert!(near(a, b, 3.0), "{a:?} vs {b:?}");
}

#[test]
fn background_problems_name_their_key() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (c, err, _) = render(d, "empty", "[background]", "1");
    assert_eq!(c, 2, "{err}");
    assert!(err.contains("background: give a `plate`"), "{err}");
    let (c, err, _) = render(d, "typo", "[background]\ntop = [1, 2, 3]\ncolour = 3", "1");
    assert_eq!(c, 2, "{err}");
    assert!(err.contains("colour"), "{err}");
    let (c, err, _) = render(
        d,
        "range",
        "[background]\ntop = [1, 2, 300]\n[background.paint]\ndensity = 0\nbrush = \"nope\"",
        "1",
    );
    assert_eq!(c, 2, "{err}");
    for k in [
        "background.top",
        "background.paint.density",
        "background.paint.brush",
    ] {
        assert!(err.contains(k), "{k} missing in: {err}");
    }
    let (c, err, _) = render(d, "missing", "[background]\nplate = \"nowhere.png\"", "1");
    assert_eq!(c, 2, "{err}");
    assert!(
        err.contains("background.plate") && err.contains("nowhere.png"),
        "{err}"
    );
}
