//! Phase 1 of the bristle model: a stroke's bristles, drawn from its seed, and the
//! tables over arc length that every pixel of the stroke interpolates. Runs once per
//! stroke and never touches a canvas.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use super::{
    hair_lanes, hair_reach, Hair, PreparedBristle, Sample, MAX_WIDTH, MIN_HALF, TONE_LEVELS,
};
use crate::brush::geometry::{finite_or, point_bounds, sanitized_points, PathFrame, Taper};
use crate::brush::BrushParams;
use crate::pigment::{ks_of_reflectance, Pigment, BANDS, R_MIN};
use crate::strokes::Stroke;

/// Most samples in a stroke's arc-length tables.
const MAX_SAMPLES: usize = 128;

/// The bristles of a stroke and what the hair window needs to know of them.
struct Hairs {
    hairs: Vec<Hair>,
    /// `2 / n`: rest spacing in units of the half-width.
    spacing: f32,
    mean_limp: f32,
    /// Largest `|limp - mean limp|`.
    limp_var: f32,
    /// Largest hair radius share.
    r_max: f32,
    /// Largest distance of a hair's rest position from its nominal place, in spacings.
    jitter_max: f32,
}

/// Draws the bristles from `rng`, in index order.
fn draw_hairs(params: &BrushParams, width: f32, rng: &mut ChaCha8Rng) -> Hairs {
    let n = bristle_count(params.bristles, width);
    let spacing = 2.0 / n as f32;
    let normal = Normal::new(0.0f32, 1.0).expect("unit normal");
    let mut hairs = Vec::with_capacity(n);
    for i in 0..n {
        let u = -1.0
            + spacing * (i as f32 + 0.5)
            + params.bristle_jitter * spacing * rng.random_range(-1.0f32..1.0);
        let zeta = rng.random_range(-1.0f32..1.0);
        let k = (params.stiffness + 0.15 * rng.random_range(-1.0f32..1.0)).clamp(0.0, 1.0);
        let r = params.bristle_radius
            * spacing
            * (1.0 + params.radius_jitter * rng.random_range(-1.0f32..1.0));
        let load = (params.load + params.load_jitter * normal.sample(rng)).clamp(0.0, 1.0);
        let weight = (1.0 - (1.0 - params.hardness) * 0.8 * u * u).max(0.05);
        let dep = params.depletion
            * (1.0 + params.depletion_jitter * rng.random_range(-1.0f32..1.0))
            * weight;
        hairs.push(Hair {
            u,
            zeta,
            limp: 1.0 - k,
            r,
            load,
            dep,
            weight,
        });
    }
    let mean_limp = hairs.iter().map(|h| h.limp).sum::<f32>() / n as f32;
    let limp_var = hairs
        .iter()
        .map(|h| (h.limp - mean_limp).abs())
        .fold(0.0, f32::max);
    let r_max = hairs.iter().map(|h| h.r).fold(0.0, f32::max);
    let jitter_max = hairs
        .iter()
        .enumerate()
        .map(|(i, h)| ((h.u - (-1.0 + spacing * (i as f32 + 0.5))) / spacing).abs())
        .fold(0.0, f32::max)
        * 1.001
        + 1.0e-3;

    Hairs {
        hairs,
        spacing,
        mean_limp,
        limp_var,
        r_max,
        jitter_max,
    }
}

/// The share of the half-width `half` the footprint keeps at arc length `s` of a path
/// `len` long: with `round` 1, a circle over the last `half` pixels at each end
/// (`√(1 − (1 − d/half)²)` at distance `d` from the end), with 0 none; in between, the
/// circle blended with 1. Never below 0.2, so a tip still has bristles.
fn tip(s: f32, len: f32, half: f32, round: f32) -> f32 {
    let d = s.min(len - s).max(0.0);
    if round <= 0.0 || d >= half || !(half > 0.0) {
        return 1.0;
    }
    let x = 1.0 - d / half;
    let circle = (1.0 - x * x).max(0.0).sqrt().max(0.2);
    1.0 + (circle - 1.0) * round
}

/// Each of `n` bristles' streak factor, `1 + streaks · u` with `u` uniform in
/// `[-1, 1]`, drawn after the bristles, then the last one again.
fn streak_tones(params: &BrushParams, n: usize, rng: &mut ChaCha8Rng) -> Vec<f32> {
    let mut tones: Vec<f32> = (0..n)
        .map(|_| 1.0 + params.streaks * rng.random_range(-1.0f32..1.0))
        .collect();
    tones.push(*tones.last().unwrap_or(&1.0));
    tones
}

/// The stroke colour's `K/S` at each streak level: its reflectance scaled by factors
/// evenly spread over `1 ± streaks` ([`TONE_LEVELS`] of them, or just the colour).
fn tone_levels(color: [f32; 3], streaks: f32) -> Vec<[f32; BANDS]> {
    let p = Pigment::from_linear_rgb(color);
    if !(streaks > 0.0) {
        return vec![*p.ks()];
    }
    let refl = p.reflectance();
    (0..TONE_LEVELS)
        .map(|l| {
            let f = 1.0 - streaks + 2.0 * streaks * l as f32 / (TONE_LEVELS - 1) as f32;
            refl.map(|r| ks_of_reflectance((r * f).clamp(R_MIN, 1.0)))
        })
        .collect()
}

/// Bristles across a brush `width` pixels wide whose preset asks for `bristles` at
/// [`REFERENCE_WIDTH`]: `bristles · √(width / REFERENCE_WIDTH)`, in `[3, 256]` (fewer
/// only if the preset asks for fewer).
/// The number of arc-length samples and of bristles [`prepare`] makes for a stroke
/// `width` pixels wide and `length` pixels long.
pub(super) fn table_sizes(params: &BrushParams, width: f32, length: f32) -> (usize, usize) {
    let m = ((length.max(0.0).ceil() as usize) + 1).clamp(2, MAX_SAMPLES);
    (m, bristle_count(params.bristles, width.min(MAX_WIDTH)))
}

fn bristle_count(bristles: f32, width: f32) -> usize {
    let n = bristles * (width.max(1.0) / REFERENCE_WIDTH).sqrt();
    let floor = bristles.round().clamp(1.0, 3.0);
    (n.round().clamp(floor, 256.0)) as usize
}

/// The brush width, pixels, at which a preset's `bristles` is the bristle count.
pub const REFERENCE_WIDTH: f32 = 24.0;

/// The contact integral a bristle's depletion sees after a true integral of `cum`
/// pixels, for a brush whose bristles keep `reserve` of their load: a saturating
/// `K·(1 − e^(−cum/K))` with `K = (1 − reserve) · load / depletion`, so a mean bristle
/// loses at most `1 − reserve` of its load; linear (Strassmann) when `reserve` is 0.
fn depleted_contact(cum: f32, params: &BrushParams) -> f32 {
    let k = (1.0 - params.reserve) * params.load / params.depletion;
    if params.reserve <= 0.0 || !(k.is_finite() && k > 0.0) {
        return cum;
    }
    k * (1.0 - (-cum / k).exp())
}

/// The arc-length tables of `frame`'s path for a brush of `width` pixels (half-width
/// `half`): samples `ds` apart, about one a pixel; returns them and `ds`.
fn tables(frame: &PathFrame, params: &BrushParams, width: f32, half: f32) -> (Vec<Sample>, f32) {
    let len = frame.length;
    // Tables over arc length.
    let m = ((len.ceil() as usize) + 1).clamp(2, MAX_SAMPLES);
    let ds = if len > 0.0 { len / (m - 1) as f32 } else { 1.0 };
    let lag_len = params.lag * width;
    let probe = (0.5 * half).max(ds);
    let mut samples = Vec::with_capacity(m);
    let mut cum = 0.0f32;
    let mut prev_c = 0.0f32;
    // Every argument of the segment searches below grows with `j`, so each search
    // resumes where the last one ended.
    let (mut at_s, mut at_lo, mut at_hi) = (0, 0, 0);
    let taper = Taper::new(len, params.taper);
    for j in 0..m {
        let s = j as f32 * ds;
        let (p_raw, tilt) = frame.pressure_tilt_in(frame.seek(s, &mut at_s), s);
        let p = p_raw.clamp(0.0, 1.0) * taper.at(s);
        let h = (half
            * (1.0 - params.pressure_spread + params.pressure_spread * p)
            * tip(s, len, half, params.tip))
        .max(MIN_HALF);
        let kappa = if len > 0.0 {
            let a = frame.dir_of(frame.seek((s - probe).max(0.0), &mut at_lo));
            let b = frame.dir_of(frame.seek((s + probe).min(len), &mut at_hi));
            (a.perp_dot(b) / (2.0 * probe)).clamp(-1.0 / half, 1.0 / half)
        } else {
            0.0
        };
        let off = (0.5 * kappa * lag_len * lag_len).clamp(-half, half);
        let fan = (-s / (half + 1.0)).exp() + (kappa.abs() * half * 2.0).min(1.0);
        let sp = params.splay * fan;
        let c = 0.15 + 0.85 * p;
        if j > 0 {
            cum += 0.5 * (c + prev_c) * ds;
        }
        prev_c = c;
        let end = len - s;
        // `exp` of less than -104 is exactly 0 in `f32` (below the least subnormal),
        // so the call is skipped there, for the same value.
        let arg = -(((end - 0.4 * half) / (0.6 * half)).powi(2));
        let pile = params.plow * if arg < -104.0 { 0.0 } else { arg.exp() };
        samples.push(Sample([
            p,
            h,
            sp,
            off,
            tilt * params.tilt_shift * h,
            tilt,
            depleted_contact(cum, params),
            pile,
        ]));
    }

    (samples, ds)
}

/// Per segment, the squared distance beyond which no pixel whose nearest segment it is
/// can be painted (see [`PreparedBristle`]'s `seg_cut2`), then the `-∞` end entry; and
/// the brush's reach, the largest lateral extent over the samples.
fn reach_and_cuts(frame: &PathFrame, samples: &[Sample], ds: f32, hs: &Hairs) -> (f32, Vec<f32>) {
    let (spacing, mean_limp, limp_var, r_max) = (hs.spacing, hs.mean_limp, hs.limp_var, hs.r_max);
    let lateral = |smp: &Sample| {
        smp.h() * (1.0 + smp.sp() * (1.0 + spacing))
            + smp.off().abs() * (mean_limp + limp_var)
            + smp.tilt_off().abs()
            + hair_reach(r_max, smp.h())
    };
    let reach = samples.iter().map(lateral).fold(0.0, f32::max) * 1.05 + 1.0;
    // One more entry than segments, pushed below, so the table is allocated once.
    let mut seg_cut2 = Vec::with_capacity(frame.segment_count() + 1);
    seg_cut2.extend((0..frame.segment_count()).map(|i| {
        let (s0, s1) = frame.segment_range(i);
        let j0 = ((s0 / ds) as usize).saturating_sub(1);
        let j1 = ((s1 / ds) as usize + 2).min(samples.len());
        let win = &samples[j0.min(j1.saturating_sub(1))..j1];
        // The window's largest values, each folded from 0 in sample order.
        let (mut h, mut sp, mut off, mut toff) = (0.0f32, 0.0f32, 0.0f32, 0.0f32);
        for m in win {
            h = h.max(m.h());
            sp = sp.max(m.sp());
            off = off.max(m.off().abs());
            toff = toff.max(m.tilt_off().abs());
        }
        let rho = hair_reach(r_max, h);
        let local =
            h * (1.0 + sp * (1.0 + spacing)).max(0.0) + off * (mean_limp + limp_var) + toff + rho;
        let cut = (local * local + rho * rho) * 1.01 + 0.01;
        let finite = win.iter().all(|m| {
            m.h().is_finite()
                && m.sp().is_finite()
                && m.off().is_finite()
                && m.tilt_off().is_finite()
        });
        if finite && cut.is_finite() {
            cut
        } else {
            f32::INFINITY
        }
    }));
    (reach, seg_cut2)
}

/// Prepares `stroke` with `params`.
pub(super) fn prepare(stroke: &Stroke, params: &BrushParams) -> PreparedBristle {
    let points = sanitized_points(stroke);
    let frame = PathFrame::new(&points);
    let width = (finite_or(stroke.width, 0.0) * params.width_scale).clamp(0.0, MAX_WIDTH);
    let half = (width * 0.5).max(0.5);
    let mut rng = ChaCha8Rng::seed_from_u64(stroke.seed);
    let hs = draw_hairs(params, width, &mut rng);
    let tones = streak_tones(params, hs.hairs.len(), &mut rng);
    let (samples, ds) = tables(&frame, params, width, half);
    let (reach, mut seg_cut2) = reach_and_cuts(&frame, &samples, ds, &hs);
    let bounds = point_bounds(&points, reach);
    // A pixel is painted only by its nearest segment, and only when its squared
    // distance is below both `2 · reach²` and that segment's cut, so rows are
    // clipped to the largest of those radii (one radius for every segment, so the
    // nearest segment of every pixel within it is among the row's spans).
    let cut_max = seg_cut2.iter().copied().fold(0.0f32, f32::max);
    let span_reach = (2.0f32.sqrt() * reach).min(cut_max.sqrt());
    // The cut of "no segment" (`RowNearest::NONE`, clamped to the last entry).
    seg_cut2.push(f32::NEG_INFINITY);
    PreparedBristle {
        frame,
        bounds,
        reach,
        span_reach,
        seg_cut2,
        inv_ds: 1.0 / ds,
        samples,
        n_hairs: hs.hairs.len(),
        lanes: hair_lanes(&hs.hairs, hs.spacing),
        spacing: hs.spacing,
        inv_spacing: 1.0 / hs.spacing,
        limp_var: hs.limp_var,
        jitter_max: hs.jitter_max,
        mean_limp: hs.mean_limp,
        r_max: hs.r_max,
        ks: *Pigment::from_linear_rgb(stroke.color).ks(),
        tone_ks: tone_levels(stroke.color, params.streaks),
        tone_lo: 1.0 - params.streaks,
        tone_inv_step: if params.streaks > 0.0 {
            (TONE_LEVELS - 1) as f32 / (2.0 * params.streaks)
        } else {
            0.0
        },
        tones,
        opacity: (params.opacity * finite_or(stroke.opacity, 0.0)).clamp(0.0, 1.0),
        thickness: params.thickness,
        ridges: params.ridges,
        grain_fill: params.grain_fill,
        grain_response: params.grain_response,
        flow: params.flow,
        pickup: params.pickup,
        lift: params.lift,
        wetness: params.wetness,
        tint: params.tint,
        wet_edge: params.wet_edge,
        depth: finite_or(stroke.depth, f32::MAX),
        stroke: stroke.id,
    }
}
