//! The media figures: whether dry-brush, sumi and blender each read as their medium.
//!
//! Each is one straight stroke at 48 px on the mid-grey ground, replayed as every other
//! anatomy figure is ([`super::recording::replay`]):
//!
//! - **dry-brush, broken by the grain**: the painted share of the stroke's body (15% to
//!   85% of its length, the central 80% of its width), which should lie in 40–80%,
//!   and the largest secondary peak of the normalised autocorrelation of that painted
//!   mask, along the stroke and across it (lags from 2 px to half the body, after the
//!   autocorrelation first falls below 0), which stays at or under 0.3 when the gaps are
//!   not periodic;
//! - **sumi, ink that tapers**: the painted width 5% of the length from either end, as
//!   a share of the width at the middle (at most 0.4);
//! - **blender, moves paint more than it adds**: how far the core's median colour lies
//!   along the line from the ground to the stroke's colour, as a share (CIELAB; at most
//!   0.1 of new pigment).
//!
//! This module measures; it must not change how anything paints.

use super::lab::Lab;
use super::recording::{painted, replay, script_text, straight, Image, ScriptedStroke, GROUND};

/// The width of the media strokes, pixels.
pub const WIDTH: f32 = 48.0;

/// The media figures.
#[derive(Clone, Debug, serde::Serialize)]
pub struct MediaFigures {
    /// dry-brush: painted share of the body.
    pub dry_coverage: f64,
    /// dry-brush: largest secondary autocorrelation peak of the painted mask, along
    /// and across the stroke.
    pub dry_secondary_peak: f64,
    /// sumi: the larger of the two end widths (5% from each end) over the middle width.
    pub sumi_end_ratio: f64,
    /// blender: share of the way from the ground to its own colour.
    pub blender_new_pigment: f64,
}

/// The place of one media stroke: a 400 px path across a canvas with room around it.
struct Place {
    x0: f32,
    x1: f32,
    cy: f32,
    canvas: (u32, u32),
}

const PLACE: Place = Place {
    x0: 64.0,
    x1: 464.0,
    cy: 96.5,
    canvas: (528, 192),
};

/// Replays one stroke of `variant` in `colour` at [`WIDTH`].
fn stroke(variant: (&'static str, &'static str), colour: [u8; 3]) -> crate::Result<Image> {
    let s = ScriptedStroke {
        variant,
        color: colour,
        width: WIDTH,
        points: straight(PLACE.x0, PLACE.x1, PLACE.cy, |_| 1.0),
    };
    replay(&script_text(PLACE.canvas.0, PLACE.canvas.1, &[s]))
}

/// Whether pixel `(x, y)` is painted.
fn at(img: &Image, x: i64, y: i64) -> bool {
    img.at(x, y).is_some_and(|c| painted(c, GROUND))
}

/// Every media figure.
pub fn measure() -> crate::Result<MediaFigures> {
    let dry = stroke(("Acrylics", "Dry Brush"), [90, 60, 40])?;
    let (dry_coverage, dry_secondary_peak) = broken(&dry);
    let sumi = stroke(("Sumi-e", "Digital Sumi-e"), [20, 20, 20])?;
    let blender = stroke(("Blenders", "Soft Blender Stump"), [255, 1, 1])?;
    Ok(MediaFigures {
        dry_coverage,
        dry_secondary_peak,
        sumi_end_ratio: end_ratio(&sumi),
        blender_new_pigment: new_pigment(&blender, [255, 1, 1]),
    })
}

/// The body's painted share and the largest secondary autocorrelation peak of its mask.
fn broken(img: &Image) -> (f64, f64) {
    let len = PLACE.x1 - PLACE.x0;
    let xs = (PLACE.x0 + 0.15 * len) as i64..(PLACE.x0 + 0.85 * len) as i64;
    let half = 0.4 * WIDTH;
    let ys = (PLACE.cy - half).ceil() as i64..(PLACE.cy + half).floor() as i64;
    let mask: Vec<Vec<f64>> = ys
        .clone()
        .map(|y| xs.clone().map(|x| at(img, x, y) as u8 as f64).collect())
        .collect();
    let n = (mask.len() * mask[0].len()) as f64;
    let share = mask.iter().flatten().sum::<f64>() / n;
    let along = secondary_peak(&mask);
    let transposed: Vec<Vec<f64>> = (0..mask[0].len())
        .map(|c| mask.iter().map(|r| r[c]).collect())
        .collect();
    let across = secondary_peak(&transposed);
    (share, along.max(across))
}

/// The largest normalised autocorrelation, along the rows of `m`, at lags from 2 to
/// half the row after it first falls below 0 (or 0 if it never does). A periodic
/// pattern comes back up to a peak near 1; broken noise stays near 0.
fn secondary_peak(m: &[Vec<f64>]) -> f64 {
    let all: Vec<f64> = m.iter().flatten().copied().collect();
    let mean = all.iter().sum::<f64>() / all.len() as f64;
    let var = all.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / all.len() as f64;
    if !(var > 1e-9) {
        return 0.0;
    }
    let w = m[0].len();
    let r = |lag: usize| {
        let (mut s, mut k) = (0.0, 0usize);
        for row in m {
            for x in 0..w - lag {
                s += (row[x] - mean) * (row[x + lag] - mean);
                k += 1;
            }
        }
        s / k.max(1) as f64 / var
    };
    let mut fallen = false;
    let mut peak: f64 = 0.0;
    for lag in 2..w / 2 {
        let v = r(lag);
        if fallen {
            peak = peak.max(v);
        } else if v < 0.0 {
            fallen = true;
        }
    }
    peak
}

/// The painted width across column `x`: from the first to the last painted pixel.
fn width_at(img: &Image, x: i64) -> f64 {
    let ys: Vec<i64> = (0..img.height as i64).filter(|&y| at(img, x, y)).collect();
    match (ys.first(), ys.last()) {
        (Some(a), Some(b)) => (b - a + 1) as f64,
        _ => 0.0,
    }
}

/// The larger end width (5% of the length from each end) over the middle width.
fn end_ratio(img: &Image) -> f64 {
    let len = PLACE.x1 - PLACE.x0;
    let x = |f: f32| (PLACE.x0 + f * len) as i64;
    let mid = width_at(img, x(0.5));
    if !(mid > 0.0) {
        return f64::NAN;
    }
    width_at(img, x(0.05)).max(width_at(img, x(0.95))) / mid
}

/// How far the core's median colour lies from the ground toward `colour`, as a share of
/// the way (projected onto the line between them in CIELAB).
fn new_pigment(img: &Image, colour: [u8; 3]) -> f64 {
    let len = PLACE.x1 - PLACE.x0;
    let (xa, xb) = (
        (PLACE.x0 + 0.15 * len) as i64,
        (PLACE.x0 + 0.5 * len) as i64,
    );
    let (ya, yb) = (
        (PLACE.cy - WIDTH / 4.0) as i64,
        (PLACE.cy + WIDTH / 4.0) as i64,
    );
    let labs: Vec<Lab> = (ya..yb)
        .flat_map(|y| (xa..xb).map(move |x| (x, y)))
        .filter_map(|(x, y)| img.at(x, y))
        .map(Lab::from_srgb8)
        .collect();
    let core = super::median_lab(&labs);
    let (g, p) = (Lab::from_srgb8(GROUND), Lab::from_srgb8(colour));
    let d = [p.l - g.l, p.a - g.a, p.b - g.b];
    let c = [core.l - g.l, core.a - g.a, core.b - g.b];
    let dd: f64 = d.iter().map(|v| v * v).sum();
    (c[0] * d[0] + c[1] * d[1] + c[2] * d[2]) / dd.max(1e-9)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stripes_have_a_secondary_peak_and_noise_does_not() {
        let stripes: Vec<Vec<f64>> = (0..20)
            .map(|_| (0..200).map(|x| ((x / 6) % 2) as f64).collect())
            .collect();
        assert!(secondary_peak(&stripes) > 0.8);
        // A fixed pseudo-random mask (an LCG), half painted.
        let mut state = 12345u64;
        let noise: Vec<Vec<f64>> = (0..20)
            .map(|_| {
                (0..200)
                    .map(|_| {
                        state = state.wrapping_mul(6364136223846793005).wrapping_add(1);
                        ((state >> 33) & 1) as f64
                    })
                    .collect()
            })
            .collect();
        assert!(secondary_peak(&noise) < 0.1);
    }
}
