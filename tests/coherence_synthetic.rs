//! The warping error and popping fraction on synthetic frame pairs with known answers:
//! identical frames, shifted images with correct and zero motion vectors, occlusion by
//! frame edge, by an unpainted target and by depth, `motion.z`, and exact popping counts.

use impasto::coherence::{warping_error, MotionFrame, WarpConfig};

const W: usize = 64;
const H: usize = 48;

/// A smooth colour texture in linear RGB, defined everywhere on the plane.
fn texture(x: f32, y: f32) -> [f32; 3] {
    [
        0.5 + 0.4 * (x * 0.21).sin() * (y * 0.13).cos(),
        0.5 + 0.4 * (x * 0.07 + y * 0.11).cos(),
        0.3 + 0.2 * (y * 0.17).sin(),
    ]
}

/// A frame showing `texture` translated by (dx, dy) (content moves by +dx, +dy).
fn shifted(dx: f32, dy: f32) -> MotionFrame {
    let mut f = MotionFrame::new(W, H);
    for y in 0..H {
        for x in 0..W {
            f.rgb[y * W + x] = texture(x as f32 - dx, y as f32 - dy);
        }
    }
    f
}

fn with_motion(mut f: MotionFrame, m: [f32; 2]) -> MotionFrame {
    f.motion = vec![m; W * H];
    f
}

fn cfg() -> WarpConfig {
    WarpConfig::default()
}

#[test]
fn identical_frames_give_zero_error_and_no_popping() {
    let a = shifted(0.0, 0.0);
    let s = warping_error(&a, &a, &cfg()).unwrap();
    assert_eq!(s.painted, (W * H) as u64);
    assert_eq!(s.compared, s.painted);
    assert_eq!(s.warping_error, Some(0.0));
    assert_eq!(s.popping, 0);
    assert_eq!(s.popping_fraction, Some(0.0));
}

#[test]
fn integer_shift_with_correct_vectors_is_exactly_zero_and_edges_are_occluded() {
    let a = with_motion(shifted(0.0, 0.0), [3.0, -2.0]);
    let b = shifted(3.0, -2.0);
    let s = warping_error(&a, &b, &cfg()).unwrap();
    assert!(s.warping_error.unwrap() < 1e-12, "{:?}", s);
    assert_eq!(s.popping, 0);
    // Targets leaving the frame: the last 3 columns and the first 2 rows.
    let inside = ((W - 3) * (H - 2)) as u64;
    assert_eq!(s.compared, inside);
    assert_eq!(s.occluded, (W * H) as u64 - inside);
}

#[test]
fn fractional_shift_with_correct_vectors_is_about_zero_and_zero_vectors_are_not() {
    let b = shifted(2.5, 1.25);
    let right = warping_error(&with_motion(shifted(0.0, 0.0), [2.5, 1.25]), &b, &cfg()).unwrap();
    let zero = warping_error(&shifted(0.0, 0.0), &b, &cfg()).unwrap();
    let (er, ez) = (right.warping_error.unwrap(), zero.warping_error.unwrap());
    // Bilinear interpolation of a smooth texture: tiny residual.
    assert!(er < 1e-3, "correct vectors: {er}");
    assert!(ez > 0.01, "zero vectors: {ez}");
    assert!(ez > 50.0 * er, "zero {ez} vs correct {er}");
    assert_eq!(right.popping, 0);
    assert!(zero.popping_fraction.unwrap() > 0.1, "{:?}", zero);
}

#[test]
fn unpainted_pixels_are_not_counted_and_unpainted_targets_are_occluded() {
    let mut a = shifted(0.0, 0.0);
    let mut b = shifted(0.0, 0.0);
    // Frame t: left 10 columns unpainted.
    for y in 0..H {
        for x in 0..10 {
            a.alpha[y * W + x] = 0.0;
        }
    }
    // Frame t+1: a 5×4 hole, and a different colour there that must not count.
    for y in 20..24 {
        for x in 30..35 {
            b.alpha[y * W + x] = 0.2;
            b.rgb[y * W + x] = [1.0, 0.0, 1.0];
        }
    }
    let s = warping_error(&a, &b, &cfg()).unwrap();
    assert_eq!(s.painted, ((W - 10) * H) as u64);
    assert_eq!(s.occluded, 20);
    assert_eq!(s.warping_error, Some(0.0));
    // A target half-way between painted and unpainted pixels is occluded too.
    let a = with_motion(a, [0.5, 0.0]);
    let s = warping_error(&a, &b, &cfg()).unwrap();
    // Column 29 (taps 29, 30) and columns 30..34 hit the hole in rows 20..24;
    // column 63's target lies outside the frame.
    assert_eq!(s.occluded, (6 * 4 + H) as u64);
}

#[test]
fn depth_occluder_is_excluded() {
    let a = with_motion(shifted(0.0, 0.0), [2.0, 0.0]);
    let mut b = shifted(2.0, 0.0);
    // A nearer object covers an 8×6 block in frame t+1, with its own colour.
    for y in 10..16 {
        for x in 20..28 {
            b.depth[y * W + x] = 0.5;
            b.rgb[y * W + x] = [0.0, 0.0, 0.0];
        }
    }
    let s = warping_error(&a, &b, &cfg()).unwrap();
    assert_eq!(
        s.occluded,
        (48 + 2 * H) as u64,
        "block plus the 2 edge columns"
    );
    assert!(s.warping_error.unwrap() < 1e-12);
    // If the occluder were at the same depth it would be compared and pop.
    for y in 10..16 {
        for x in 20..28 {
            b.depth[y * W + x] = 1.0;
        }
    }
    let s = warping_error(&a, &b, &cfg()).unwrap();
    assert_eq!(s.popping, 48);
    assert!(s.warping_error.unwrap() > 0.0);
}

#[test]
fn motion_z_sets_the_expected_depth() {
    let a = shifted(0.0, 0.0);
    let mut b = shifted(0.0, 0.0);
    b.depth = vec![1.5; W * H]; // the surface moved away by 0.5
                                // Without motion.z the 50% depth change reads as occlusion everywhere.
    let s = warping_error(&a, &b, &cfg()).unwrap();
    assert_eq!(s.compared, 0);
    assert_eq!(s.warping_error, None);
    // With the right motion.z every pixel is compared.
    let mut a2 = a.clone();
    a2.motion_z = Some(vec![0.5; W * H]);
    let s = warping_error(&a2, &b, &cfg()).unwrap();
    assert_eq!(s.compared, (W * H) as u64);
    // With a wrong one (3% off, over the 2% tolerance) nothing is.
    a2.motion_z = Some(vec![0.545; W * H]);
    assert_eq!(warping_error(&a2, &b, &cfg()).unwrap().compared, 0);
    // A small change within the no-motion.z tolerance (5%) is compared.
    b.depth = vec![1.04; W * H];
    assert_eq!(
        warping_error(&a, &b, &cfg()).unwrap().compared,
        (W * H) as u64
    );
}

#[test]
fn popping_counts_pixels_over_the_threshold_by_max_channel() {
    let a = shifted(0.0, 0.0);
    let mut b = a.clone();
    // 30 pixels change by 0.2 in red only (pop), 40 by 0.08 in all channels (no pop:
    // the L∞ norm is 0.08 although the Euclidean norm 0.139 would exceed 0.1).
    for i in 0..30 {
        b.rgb[i * 7][0] += 0.2;
    }
    for i in 0..40 {
        let j = 1000 + i * 5;
        for c in 0..3 {
            b.rgb[j][c] += 0.08;
        }
    }
    let s = warping_error(&a, &b, &cfg()).unwrap();
    let n = (W * H) as f64;
    assert_eq!(s.popping, 30);
    assert!((s.popping_fraction.unwrap() - 30.0 / n).abs() < 1e-12);
    let expected = (30.0 * 0.04 + 40.0 * 3.0 * 0.0064) / n;
    assert!(
        (s.warping_error.unwrap() - expected).abs() < 1e-7,
        "{:?} vs {expected}",
        s
    );
}

#[test]
fn bad_buffers_and_sizes_are_errors() {
    let a = shifted(0.0, 0.0);
    let mut short = a.clone();
    short.depth.pop();
    let e = warping_error(&short, &a, &cfg()).unwrap_err().to_string();
    assert!(e.contains("`depth`") && e.contains("expected 3072"), "{e}");
    let other = MotionFrame::new(10, 10);
    let e = warping_error(&a, &other, &cfg()).unwrap_err().to_string();
    assert!(
        e.contains("size mismatch") && e.contains("64×48") && e.contains("10×10"),
        "{e}"
    );
}

#[test]
fn nan_motion_is_occluded_not_a_panic() {
    let mut a = shifted(0.0, 0.0);
    a.motion[5] = [f32::NAN, 0.0];
    a.motion[6] = [f32::INFINITY, 0.0];
    let s = warping_error(&a, &a, &cfg()).unwrap();
    assert_eq!(s.occluded, 2);
}
