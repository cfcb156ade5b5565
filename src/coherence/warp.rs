//! The warping error of one frame pair (t, t+1), after Lai et al. 2018 and the
//! temporal-coherence survey of Bénard et al. 2011.
//!
//! For each painted pixel p of frame t (coverage ≥ `painted_alpha`), the target is
//! q = p + m(p) in frame t+1, in pixel-index coordinates (pixel (x, y) at (x, y)). The
//! pixel is *occluded*, and left out, when:
//! - q lies outside `[0, w-1] × [0, h-1]`;
//! - any of the bilinear taps around q with non-zero weight is not painted in t+1;
//! - any such tap fails the depth test: with `motion.z` the expected depth is
//!   Z_t(p) + motion.z(p) and the tap's Z_{t+1} must be within `depth_tolerance`
//!   (relative) of it; without `motion.z` the expected depth is Z_t(p) and the looser
//!   `depth_tolerance_without_motion_z` applies (surfaces may move in depth);
//! - a value it needs (motion, depth) is not finite.
//!
//! Every other painted pixel is *compared*: the error is ‖O_t(p) − O_{t+1}(q)‖², the
//! squared Euclidean distance in linear RGB (values as stored), with O_{t+1}(q)
//! bilinearly interpolated. The warping error is its mean over compared pixels. A
//! compared pixel *pops* when its largest per-channel absolute difference
//! (L∞ norm, linear RGB) exceeds `pop_threshold`.
//!
//! Rows are summed in parallel and the row sums added in order, so results do not
//! depend on the thread count.

use rayon::prelude::*;
use serde::Serialize;

use super::{CoherenceError, MotionFrame};

/// Settings of the warping error.
#[derive(Debug, Clone, PartialEq)]
pub struct WarpConfig {
    /// Coverage at or above which a pixel counts as painted (unitless, `[0, 1]`).
    /// Default 0.5.
    pub painted_alpha: f32,
    /// Relative depth tolerance when frame t has `motion.z` (fraction of the expected
    /// depth). Default 0.02.
    pub depth_tolerance: f32,
    /// Relative depth tolerance when frame t has no `motion.z`. Default 0.05.
    pub depth_tolerance_without_motion_z: f32,
    /// Compensated change (L∞ over linear RGB channels) above which a pixel pops.
    /// Default 0.1.
    pub pop_threshold: f32,
}

impl Default for WarpConfig {
    fn default() -> Self {
        WarpConfig {
            painted_alpha: 0.5,
            depth_tolerance: 0.02,
            depth_tolerance_without_motion_z: 0.05,
            pop_threshold: 0.1,
        }
    }
}

/// The result for one frame pair.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PairStats {
    /// Painted pixels of frame t.
    pub painted: u64,
    /// Painted pixels that were not occluded and so were compared.
    pub compared: u64,
    /// Painted pixels left out as occluded (`painted - compared`).
    pub occluded: u64,
    /// Compared pixels whose compensated change exceeds the pop threshold.
    pub popping: u64,
    /// Mean squared linear-RGB error over compared pixels; `None` when none compared.
    pub warping_error: Option<f64>,
    /// `popping / compared`; `None` when none compared.
    pub popping_fraction: Option<f64>,
}

/// What the warping error made of one pixel of frame t (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub enum PixelClass {
    /// Not painted (coverage below `painted_alpha`).
    #[default]
    Bare,
    /// Painted but left out: its target is off-frame, unpainted or fails the depth test.
    Occluded,
    /// Compared, and its compensated change is within the pop threshold.
    Steady,
    /// Compared, and its compensated change exceeds the pop threshold.
    Pops,
}

#[derive(Default, Clone, Copy)]
struct RowSum {
    painted: u64,
    compared: u64,
    popping: u64,
    err: f64,
}

/// Computes the warping error from frame `t` (with its motion field) to frame `next`.
pub fn warping_error(
    t: &MotionFrame,
    next: &MotionFrame,
    cfg: &WarpConfig,
) -> Result<PairStats, CoherenceError> {
    measure(t, next, cfg, None)
}

/// [`warping_error`], also classifying every pixel of frame `t` (row-major,
/// `width × height`): where it pops, where it is steady, where it was left out.
pub fn warping_error_with_map(
    t: &MotionFrame,
    next: &MotionFrame,
    cfg: &WarpConfig,
) -> Result<(PairStats, Vec<PixelClass>), CoherenceError> {
    let mut map = vec![PixelClass::Bare; t.width * t.height];
    let stats = measure(t, next, cfg, Some(&mut map))?;
    Ok((stats, map))
}

fn measure(
    t: &MotionFrame,
    next: &MotionFrame,
    cfg: &WarpConfig,
    map: Option<&mut [PixelClass]>,
) -> Result<PairStats, CoherenceError> {
    t.validate()?;
    next.validate()?;
    if (t.width, t.height) != (next.width, next.height) {
        return Err(CoherenceError::SizeMismatch {
            first: "frame t".into(),
            first_size: (t.width, t.height),
            second: "frame t+1".into(),
            second_size: (next.width, next.height),
        });
    }
    let rows: Vec<RowSum> = match map {
        Some(map) if t.width > 0 => map
            .par_chunks_mut(t.width)
            .enumerate()
            .map(|(y, row)| row_sum(t, next, cfg, y, Some(row)))
            .collect(),
        _ => (0..t.height)
            .into_par_iter()
            .map(|y| row_sum(t, next, cfg, y, None))
            .collect(),
    };
    let mut s = RowSum::default();
    for r in rows {
        s.painted += r.painted;
        s.compared += r.compared;
        s.popping += r.popping;
        s.err += r.err;
    }
    let (warping_error, popping_fraction) = if s.compared == 0 {
        (None, None)
    } else {
        let n = s.compared as f64;
        (Some(s.err / n), Some(s.popping as f64 / n))
    };
    Ok(PairStats {
        painted: s.painted,
        compared: s.compared,
        occluded: s.painted - s.compared,
        popping: s.popping,
        warping_error,
        popping_fraction,
    })
}

fn row_sum(
    t: &MotionFrame,
    next: &MotionFrame,
    cfg: &WarpConfig,
    y: usize,
    mut classes: Option<&mut [PixelClass]>,
) -> RowSum {
    let (w, h) = (t.width, t.height);
    let mut s = RowSum::default();
    for x in 0..w {
        let i = y * w + x;
        let class = if t.alpha[i].is_nan() || t.alpha[i] < cfg.painted_alpha {
            PixelClass::Bare
        } else if let Some(sample) = target(t, next, cfg, x, y, w, h) {
            s.painted += 1;
            let o = t.rgb[i];
            let mut e = 0.0f64;
            let mut linf = 0.0f32;
            for c in 0..3 {
                let d = o[c] - sample[c];
                e += (d as f64) * (d as f64);
                linf = linf.max(d.abs());
            }
            s.compared += 1;
            s.err += e;
            if linf > cfg.pop_threshold {
                s.popping += 1;
                PixelClass::Pops
            } else {
                PixelClass::Steady
            }
        } else {
            s.painted += 1;
            PixelClass::Occluded
        };
        if let Some(row) = classes.as_deref_mut() {
            row[x] = class;
        }
    }
    s
}

/// The bilinear colour of `next` at p + m(p), or `None` when p is occluded.
fn target(
    t: &MotionFrame,
    next: &MotionFrame,
    cfg: &WarpConfig,
    x: usize,
    y: usize,
    w: usize,
    h: usize,
) -> Option<[f32; 3]> {
    let i = y * w + x;
    let [mx, my] = t.motion[i];
    let qx = x as f32 + mx;
    let qy = y as f32 + my;
    if !(qx >= 0.0 && qy >= 0.0 && qx <= (w - 1) as f32 && qy <= (h - 1) as f32) {
        return None; // also catches NaN motion
    }
    let (expected, tol) = match &t.motion_z {
        Some(dz) => (t.depth[i] + dz[i], cfg.depth_tolerance),
        None => (t.depth[i], cfg.depth_tolerance_without_motion_z),
    };
    if !expected.is_finite() {
        return None;
    }
    let (x0, y0) = (qx.floor() as usize, qy.floor() as usize);
    let (fx, fy) = (qx - x0 as f32, qy - y0 as f32);
    let mut rgb = [0.0f32; 3];
    let taps = [
        (x0, y0, (1.0 - fx) * (1.0 - fy)),
        (x0 + 1, y0, fx * (1.0 - fy)),
        (x0, y0 + 1, (1.0 - fx) * fy),
        (x0 + 1, y0 + 1, fx * fy),
    ];
    for (tx, ty, wt) in taps {
        if wt <= 0.0 {
            continue;
        }
        // wt > 0 implies the tap is inside: fx > 0 only when x0 < w - 1.
        let j = ty * w + tx;
        let a = next.alpha[j];
        if a.is_nan() || a < cfg.painted_alpha {
            return None;
        }
        let z = next.depth[j];
        if !z.is_finite() || (z - expected).abs() > tol * expected.abs() {
            return None;
        }
        for (o, v) in rgb.iter_mut().zip(next.rgb[j]) {
            *o += wt * v;
        }
    }
    Some(rgb)
}
