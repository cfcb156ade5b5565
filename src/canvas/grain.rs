//! Procedural canvas grain: woven canvas or paper tooth.
//!
//! The grain is a height texture in `[0, 1]` that is a pure function of ABSOLUTE pixel
//! coordinates and the [`GrainConfig`], so a tile and the whole canvas hold the same
//! values at the same pixel. Peaks are at 1 and the deepest valleys at `1 - strength`:
//! `1 - grain` is how deep below the tooth's tips a pixel lies, which is what brushes
//! compare against how far their bristles reach. This module only evaluates the
//! texture; it never stores or paints anything.

use serde::{Deserialize, Serialize};

/// The kind of ground texture.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "lowercase")]
pub enum GrainKind {
    /// A plain-weave linen canvas: over-under threads on a square grid.
    #[default]
    Weave,
    /// Paper tooth: smooth two-octave value noise.
    Paper,
    /// A perfectly smooth ground (grain 1 everywhere).
    Smooth,
}

/// Canvas grain settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct GrainConfig {
    /// Texture kind. Default: `weave`.
    pub kind: GrainKind,
    /// Feature size in pixels: the thread spacing of a weave, the tooth size of paper.
    /// Range `[1, 256]`. Default: 4.
    pub scale: f32,
    /// Depth of the valleys below the peaks, `[0, 1]`; 0 is smooth. Default: 0.6.
    pub strength: f32,
    /// Seed of the random irregularities (paper tooth, thread thickness). Default: 0.
    pub seed: u64,
}

impl Default for GrainConfig {
    fn default() -> Self {
        GrainConfig {
            kind: GrainKind::Weave,
            scale: 4.0,
            strength: 0.6,
            seed: 0,
        }
    }
}

impl GrainConfig {
    /// Every value outside its documented range, as `key: problem` lines with `key` the
    /// path of the `[canvas.grain]` key under `prefix` (empty when all are valid). The
    /// texture itself clamps, so this is what keeps a typo from being silently ignored.
    pub fn problems(&self, prefix: &str) -> Vec<String> {
        let mut errs = Vec::new();
        if !(self.scale.is_finite() && (1.0..=256.0).contains(&self.scale)) {
            errs.push(format!(
                "{prefix}.scale: {} px is outside [1, 256]",
                self.scale
            ));
        }
        if !(self.strength.is_finite() && (0.0..=1.0).contains(&self.strength)) {
            errs.push(format!(
                "{prefix}.strength: {} is outside [0, 1]",
                self.strength
            ));
        }
        errs
    }
}

/// A 32-bit integer hash of a lattice point, mapped to `[0, 1)`.
#[inline]
fn hash01(x: i32, y: i32, seed: u64) -> f32 {
    let mut h = (x as u32 as u64)
        .wrapping_mul(0x9E37_79B9_7F4A_7C15)
        .wrapping_add((y as u32 as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F))
        .wrapping_add(seed.wrapping_mul(0x1656_67B1_9E37_79F9));
    h ^= h >> 29;
    h = h.wrapping_mul(0xBF58_476D_1CE4_E5B9);
    h ^= h >> 32;
    (h >> 40) as f32 / (1u64 << 24) as f32
}

/// Smoothly interpolated lattice noise in `[0, 1]`.
fn value_noise(x: f32, y: f32, seed: u64) -> f32 {
    let (xi, yi) = (ffloor(x), ffloor(y));
    let (fx, fy) = (x - xi, y - yi);
    let (i, j) = (xi as i32, yi as i32);
    let sx = fx * fx * (3.0 - 2.0 * fx);
    let sy = fy * fy * (3.0 - 2.0 * fy);
    let a = hash01(i, j, seed);
    let b = hash01(i + 1, j, seed);
    let c = hash01(i, j + 1, seed);
    let d = hash01(i + 1, j + 1, seed);
    let top = a + (b - a) * sx;
    let bot = c + (d - c) * sx;
    top + (bot - top) * sy
}

/// `x.floor()` without a libm call (finite `x` inside the i32 range).
#[inline]
fn ffloor(x: f32) -> f32 {
    let i = x as i32 as f32;
    if i > x {
        i - 1.0
    } else {
        i
    }
}

fn weave(x: f32, y: f32, seed: u64) -> f32 {
    let (i, j) = (ffloor(x), ffloor(y));
    let (fu, fv) = (x - i, y - j);
    let (i, j) = (i as i32, j as i32);
    // Thread cross-section: 0 between threads, 1 at a thread's crown.
    let prof = |f: f32| 4.0 * f * (1.0 - f);
    // Slightly uneven threads.
    let warp_w = 0.85 + 0.15 * hash01(i, 0x5151, seed);
    let weft_w = 0.85 + 0.15 * hash01(0x7373, j, seed);
    let warp = prof(fu) * warp_w;
    let weft = prof(fv) * weft_w;
    // Over-under: alternate which thread is on top per cell.
    let v = if (i + j) & 1 == 0 {
        warp.max(0.45 * weft)
    } else {
        weft.max(0.45 * warp)
    };
    (0.9 * v + 0.1 * hash01((x * 7.0) as i32, (y * 13.0) as i32, seed)).clamp(0.0, 1.0)
}

/// The config's strength and scale, clamped to their ranges (non-finite values fall back
/// to no grain and the default 4 px scale).
fn strength_and_scale(cfg: &GrainConfig) -> (f32, f32) {
    let strength = if cfg.strength.is_finite() {
        cfg.strength.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let scale = if cfg.scale.is_finite() {
        cfg.scale.clamp(1.0, 256.0)
    } else {
        4.0
    };
    (strength, scale)
}

/// The grain height at the centre of absolute pixel `(x, y)`, in `[1 - strength, 1]`.
pub fn grain_at(cfg: &GrainConfig, x: i32, y: i32) -> f32 {
    let (strength, scale) = strength_and_scale(cfg);
    let (u, v) = ((x as f32 + 0.5) / scale, (y as f32 + 0.5) / scale);
    let pattern = match cfg.kind {
        GrainKind::Smooth => 1.0,
        GrainKind::Weave => weave(u, v, cfg.seed),
        GrainKind::Paper => {
            let n = 0.65 * value_noise(u, v, cfg.seed)
                + 0.35 * value_noise(u * 2.03 + 17.0, v * 2.03 + 5.0, cfg.seed ^ 0xA5A5);
            // Stretch contrast so the tooth has clear peaks and valleys.
            ((n - 0.5) * 1.8 + 0.5).clamp(0.0, 1.0)
        }
    };
    1.0 - strength * (1.0 - pattern)
}

/// [`grain_at`] of pixels `x0..x0 + out.len()` of row `y`, into `out`, with the weave's
/// per-row and per-column terms computed once (the same expressions, so the same bits).
pub fn grain_row(cfg: &GrainConfig, x0: i32, y: i32, out: &mut [f32]) {
    if cfg.kind != GrainKind::Weave {
        for (c, v) in out.iter_mut().enumerate() {
            *v = grain_at(cfg, x0 + c as i32, y);
        }
        return;
    }
    let (strength, scale) = strength_and_scale(cfg);
    let seed = cfg.seed;
    let yv = (y as f32 + 0.5) / scale;
    let j = ffloor(yv);
    let fv = yv - j;
    let j = j as i32;
    let prof = |f: f32| 4.0 * f * (1.0 - f);
    let weft = prof(fv) * (0.85 + 0.15 * hash01(0x7373, j, seed));
    let hy = (yv * 13.0) as i32;
    let mut cell = (i32::MIN, 0.0f32);
    for (c, v) in out.iter_mut().enumerate() {
        let x = (x0 + c as i32) as f32 + 0.5;
        let xu = x / scale;
        let i = ffloor(xu);
        let fu = xu - i;
        let i = i as i32;
        if cell.0 != i {
            cell = (i, 0.85 + 0.15 * hash01(i, 0x5151, seed));
        }
        let warp = prof(fu) * cell.1;
        let w = if (i + j) & 1 == 0 {
            warp.max(0.45 * weft)
        } else {
            weft.max(0.45 * warp)
        };
        let pattern = (0.9 * w + 0.1 * hash01((xu * 7.0) as i32, hy, seed)).clamp(0.0, 1.0);
        *v = 1.0 - strength * (1.0 - pattern);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_and_variation() {
        for kind in [GrainKind::Weave, GrainKind::Paper] {
            let cfg = GrainConfig {
                kind,
                ..Default::default()
            };
            let vals: Vec<f32> = (0..64)
                .flat_map(|y| (0..64).map(move |x| (x, y)))
                .map(|(x, y)| grain_at(&cfg, x, y))
                .collect();
            let lo = vals.iter().cloned().fold(f32::INFINITY, f32::min);
            let hi = vals.iter().cloned().fold(f32::NEG_INFINITY, f32::max);
            assert!(
                lo >= 1.0 - cfg.strength - 1e-6 && hi <= 1.0,
                "{kind:?} {lo} {hi}"
            );
            assert!(hi - lo > 0.3, "{kind:?} has too little relief: {lo}..{hi}");
        }
    }

    #[test]
    fn rows_match_pointwise() {
        for kind in [GrainKind::Weave, GrainKind::Paper, GrainKind::Smooth] {
            for scale in [1.0, 3.7, 4.0, 11.0] {
                let cfg = GrainConfig {
                    kind,
                    scale,
                    seed: 9,
                    ..Default::default()
                };
                for y in [-37, -1, 0, 5, 1079] {
                    let mut row = vec![0.0; 300];
                    grain_row(&cfg, -150, y, &mut row);
                    for (c, &v) in row.iter().enumerate() {
                        let want = grain_at(&cfg, -150 + c as i32, y);
                        assert_eq!(v.to_bits(), want.to_bits(), "{kind:?} {scale} ({c}, {y})");
                    }
                }
            }
        }
    }

    #[test]
    fn smooth_and_zero_strength_are_flat() {
        let cfg = GrainConfig {
            strength: 0.0,
            ..Default::default()
        };
        assert_eq!(grain_at(&cfg, 3, 9), 1.0);
        let cfg = GrainConfig {
            kind: GrainKind::Smooth,
            ..Default::default()
        };
        assert_eq!(grain_at(&cfg, -5, 100), 1.0);
    }
}
