//! `color_source = "material"` (issue 17, Materials): each face takes its own MTL `Kd`.
//! Two squares share one OBJ, the left one with a red material and the right one with
//! a green one; painted with the stamp brush, the left half of the frame reads red and
//! the right half green. A mesh without materials is a scene error (exit 2).

mod common;

use std::path::Path;

/// Mean 8-bit colour of the painted pixels (those farther than 60 codes, summed over the
/// channels, from the top-left pixel's bare ground) of columns `x0..x1`.
fn mean_colour(png: &Path, x0: u32, x1: u32) -> [f64; 3] {
    let img = image::open(png).unwrap().to_rgb8();
    let ground = *img.get_pixel(0, 0);
    let (mut sum, mut n) = ([0.0f64; 3], 0usize);
    for (x, _, p) in img.enumerate_pixels() {
        let off: i32 = (0..3)
            .map(|c| (p.0[c] as i32 - ground.0[c] as i32).abs())
            .sum();
        if x >= x0 && x < x1 && off > 60 {
            for (s, v) in sum.iter_mut().zip(p.0) {
                *s += v as f64;
            }
            n += 1;
        }
    }
    assert!(n > 500, "only {n} painted pixels in columns {x0}..{x1}");
    sum.map(|s| s / n as f64)
}

#[test]
fn each_face_takes_its_materials_kd() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // Two squares of 2×2 quads; the second's vertices follow the first's nine.
    let obj = common::two_squares_obj("two.mtl", ("red", "green"), 1.4, 2);
    common::write(d, "two.obj", &obj);
    common::write(
        d,
        "two.mtl",
        "newmtl red\nKd 0.8 0.05 0.03\n\nnewmtl green\nKd 0.04 0.6 0.05\n",
    );
    let scene = format!(
        "{}{}",
        common::header(320, 160, (1, 1)),
        common::object("two", "two.obj", 400.0, "color_source = \"material\"")
    );
    let path = common::write(d, "s.toml", &scene);
    let (code, _, err) = common::impasto(&["render", path.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, 0, "{err}");
    let png = d.join("out/f.0001.png");
    let l = mean_colour(&png, 0, 150);
    let r = mean_colour(&png, 170, 320);
    assert!(
        l[0] > 2.0 * l[1] && l[0] > 2.0 * l[2],
        "left half is not red: {l:?}"
    );
    assert!(
        r[1] > 2.0 * r[0] && r[1] > 2.0 * r[2],
        "right half is not green: {r:?}"
    );

    // Without materials, `material` is an error naming the object and the mesh.
    common::write(d, "bare.obj", &common::square_obj(0.0, 0.0, 0.0, 1.0, 2));
    let bare = format!(
        "{}{}",
        common::header(64, 64, (1, 1)),
        common::object("bare", "bare.obj", 50.0, "color_source = \"material\"")
    );
    let path = common::write(d, "bare.toml", &bare);
    let (code, _, err) = common::impasto(&["render", path.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("color_source = \"material\"")
            && err.contains("bare.obj")
            && err.contains("no materials"),
        "{err}"
    );
}
