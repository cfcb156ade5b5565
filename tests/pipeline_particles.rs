//! Particle placement: uniform barycentric sampling, counts that follow area × density,
//! keyed seeding, and the surface orientation construction.

use glam::Vec3;
use impasto::particles::{count_for_triangle, uniform_barycentric};
use impasto::strokes::surface_direction;
use proptest::prelude::*;
use rand::{Rng, SeedableRng};

#[test]
fn barycentric_sampling_is_uniform() {
    // Split the triangle into 16 congruent sub-triangles (subdivide each edge in 4) and
    // count samples per cell; a chi-square test with 15 degrees of freedom.
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let n = 64_000;
    let mut cells = [0u32; 16];
    for _ in 0..n {
        let [_, b, c] = uniform_barycentric(rng.random(), rng.random());
        assert!(b >= 0.0 && c >= 0.0 && b + c <= 1.0 + 1e-6);
        let (x, y) = (b * 4.0, c * 4.0);
        let (i, j) = (x.floor().min(3.0) as usize, y.floor().min(3.0) as usize);
        // In the unit square cell (i, j) a point is in the lower or upper triangle.
        let upper = (x - i as f32) + (y - j as f32) > 1.0;
        // Index the 16 cells of the subdivided triangle: row j has 2(4-j)-1 cells.
        let row_start: usize = (0..j).map(|r| 2 * (4 - r) - 1).sum();
        let idx = row_start + 2 * i + upper as usize;
        cells[idx.min(15)] += 1;
    }
    let expected = n as f64 / 16.0;
    let chi2: f64 = cells
        .iter()
        .map(|&c| (c as f64 - expected).powi(2) / expected)
        .sum();
    // The 99.9th percentile of chi-square with 15 dof is 37.7.
    assert!(chi2 < 37.7, "chi2 = {chi2}, cells = {cells:?}");
}

#[test]
fn particle_count_follows_area_times_density() {
    // 2000 triangles of area 0.37 at density 10: 7400 expected, std of the rounding
    // noise sqrt(2000 · 0.7 · 0.3) ≈ 20.5.
    let total: u32 = (0..2000)
        .map(|t| count_for_triangle(1, 99, t, 0.37, 10.0))
        .sum();
    assert!(
        (total as f64 - 7400.0).abs() < 5.0 * 20.5,
        "total = {total}"
    );
    // Each triangle gets floor or ceil of its expectation, deterministically.
    for t in 0..100 {
        let c = count_for_triangle(1, 99, t, 0.37, 10.0);
        assert!(c == 3 || c == 4);
        assert_eq!(c, count_for_triangle(1, 99, t, 0.37, 10.0));
    }
    assert_eq!(
        count_for_triangle(1, 99, 0, 0.0, 10.0),
        0,
        "zero-area faces get nothing"
    );
    assert_eq!(count_for_triangle(1, 99, 0, f32::NAN, 10.0), 0);
}

fn unit() -> impl Strategy<Value = Vec3> {
    (-1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0)
        .prop_filter("non-zero", |(x, y, z)| x * x + y * y + z * z > 1e-3)
        .prop_map(|(x, y, z)| Vec3::new(x, y, z).normalize())
}

proptest! {
    #[test]
    fn surface_direction_is_tangent_and_on_the_goal_side(goal in unit(), n in unit()) {
        let d = surface_direction(goal, n);
        prop_assert!((d.length() - 1.0).abs() < 1e-4);
        prop_assert!(d.dot(n).abs() < 1e-3, "O' must lie in the face plane");
        prop_assert!(d.dot(goal) >= -1e-4, "O' must be within 90° of O");
    }
}

#[test]
fn goal_parallel_to_normal_falls_back_to_a_stable_tangent() {
    for n in [Vec3::Y, Vec3::X, Vec3::Z, -Vec3::Y] {
        let d = surface_direction(n, n);
        assert!(d.is_finite() && d.dot(n).abs() < 1e-6 && (d.length() - 1.0).abs() < 1e-5);
        assert_eq!(
            d,
            surface_direction(n * 2.0, n),
            "stable for the same normal"
        );
    }
}
