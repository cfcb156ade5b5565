//! The `bristle` model: a hairy brush after Strassmann (1986) and Lee (1999).
//!
//! A brush is a row of bristles across its width. Each bristle has a rest lateral
//! position, a contact radius, a paint load, a depletion rate and a stiffness, all drawn
//! in [`Bristle::prepare`] from a `ChaCha8Rng` seeded by the stroke's seed.
//!
//! **Prepare (per stroke, never touches a canvas).** Everything that depends on the path
//! is tabulated over arc length `s` at about one sample per pixel: the pressure after
//! the taper, the footprint half-width (which widens with pressure as the bristles
//! bend, Lee), the splay (bristles fan out at touch-down and in curves), the sideways
//! shift of lagging bristles in curves (a bristle trailing `lag` behind the handle cuts
//! in toward the inside of a curve by about `κ·lag²/2`), the tilt shift, the running
//! integral of contact (for depletion), and the plow pile near the end. A bristle's
//! load at `s` is its initial load minus its depletion rate times that contact
//! integral (Strassmann's linear depletion): bristles with less paint or faster
//! depletion run dry first, which breaks up the end of a stroke.
//!
//! **Paint (per pixel, in any order).** Rows are clipped to the path's capsule with
//! [`PathFrame::row_spans`], so only pixels near the path are visited, each once. A
//! pixel centre is mapped to stroke space `(s, t)`; the tables are interpolated at `s`;
//! only the few bristles whose positions can reach `t` are examined (their order across
//! the brush is preserved by construction, so a small index window suffices; they are
//! evaluated four at a time, branch-free, as `wide::f32x4` lanes, and in the AVX2 build
//! for two pixels at once, one in each half of an 8-lane register, with the same
//! arithmetic per lane). Each
//! contributes a smooth bump profile, prefiltered by the pixel size so sub-pixel
//! bristles do not alias, weighted by contact and by its remaining load. The grain then
//! gates the result: the brush reaches `grain_fill` deep into the tooth at full
//! pressure and load, less when light or dry, so dry passes catch only the peaks.
//! Candidate pixels are gathered into blocks of 64 (across rows) and evaluated phase by
//! phase over the block, so the per-pixel scalar work vectorises across pixels; each
//! pixel's arithmetic is its own, so the blocking changes no value.
//!
//! **Pickup and smear (local by design).** The compositor paints tiles in parallel, so
//! a pixel's result may depend only on the prepared stroke and that pixel's prior
//! state. What a bristle "carries" is therefore modelled locally: at each pixel the
//! brush's paint is its prepared load colour mixed with the wet paint under that pixel,
//! weighted by `pickup` and the pixel's wetness, and then blended into the pixel by
//! volume against the wet paint there; `lift` removes part of the wet paint picked up.
//! The smear this gives is a blend and flattening of wet paint along the brush's
//! streaks, not a transport of colour from one pixel to the next: the canvas result is
//! the same whatever the tile boundaries.

use glam::Vec2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use super::path::{ceil_with, floor_with, span_columns, taper, PathFrame, RowNearest, RowSpan};
use super::{BrushModel, BrushParams, PreparedStroke};
use crate::canvas::{Canvas, Lay};
use crate::math::smoothstep;
use crate::pigment::{Pigment, BANDS};
use crate::strokes::{Stroke, StrokePoint};

/// The bristle model.
pub struct Bristle;

/// Most samples in a stroke's arc-length tables.
const MAX_SAMPLES: usize = 128;
/// Largest coordinate magnitude kept (pixels); farther points are clamped.
const MAX_COORD: f32 = 1.0e6;
/// Largest brush width (pixels).
const MAX_WIDTH: f32 = 4096.0;
/// Smallest footprint half-width (pixels), so the brush never collapses to nothing.
const MIN_HALF: f32 = 0.25;
/// Half the pixel size: the prefilter radius added to every bristle.
const PIXEL_R2: f32 = 0.25;

/// One bristle, in units of the brush's rest half-width.
#[derive(Clone, Copy, Debug)]
struct Hair {
    /// Rest lateral position in `[-1, 1]`, increasing with the index.
    u: f32,
    /// Splay direction and amount in `[-1, 1]`.
    zeta: f32,
    /// `1 - stiffness` of this bristle: how much it lags.
    limp: f32,
    /// Contact radius as a share of the footprint half-width.
    r: f32,
    /// Initial load.
    load: f32,
    /// Load lost per unit of contact integral.
    dep: f32,
    /// Contact weight (outer bristles of a soft brush touch less).
    weight: f32,
}

/// Path-dependent quantities at one arc length. Eight `f32`s in this order (`repr(C)`),
/// so the AVX2 prologue loads a sample as one vector, aligned to 32 bytes so that the
/// load never spans two cache lines.
#[derive(Clone, Copy, Debug, Default)]
#[repr(C, align(32))]
struct Sample {
    /// Pressure after the taper, `[0, 1]`.
    p: f32,
    /// Footprint half-width in pixels.
    h: f32,
    /// Splay factor.
    sp: f32,
    /// Lateral offset of a fully limp bristle from lag in curves (pixels).
    off: f32,
    /// Lateral offset from tilt (pixels).
    tilt_off: f32,
    /// Tilt in `[-1, 1]`.
    tilt: f32,
    /// Integral of contact from the start (pixels).
    cum: f32,
    /// Plow pile factor.
    pile: f32,
}

impl Sample {
    #[inline]
    fn lerp(&self, o: &Sample, f: f32) -> Sample {
        let l = |a: f32, b: f32| a + (b - a) * f;
        Sample {
            p: l(self.p, o.p),
            h: l(self.h, o.h),
            sp: l(self.sp, o.sp),
            off: l(self.off, o.off),
            tilt_off: l(self.tilt_off, o.tilt_off),
            tilt: l(self.tilt, o.tilt),
            cum: l(self.cum, o.cum),
            pile: l(self.pile, o.pile),
        }
    }
}

/// Hairs per [`HairLanes`] group.
const LANES: usize = 4;

use wide::{f32x4, CmpGt, CmpLt};

/// [`LANES`] hairs, one field per array, so the per-pixel hair loop runs branch-free
/// over whole groups (and vectorises). Padding hairs sit far off the brush with no load.
#[derive(Clone, Copy, Debug)]
struct HairLanes {
    /// Rest position `u`.
    u: f32x4,
    /// Splay coefficient `u + zeta · spacing`.
    u2: f32x4,
    /// `1 - stiffness`.
    limp: f32x4,
    /// Squared contact radius share `r²`.
    r2: f32x4,
    /// Initial load.
    load: f32x4,
    /// Depletion rate.
    dep: f32x4,
    /// Contact weight.
    weight: f32x4,
    /// Tilt side factor `0.5 · u`.
    side: f32x4,
}

/// A group of padding hairs only: it touches no pixel, and every sum it adds to is an
/// exact `+0`. [`hair_lanes`] ends the table with one, past every window, so that
/// [`PreparedBristle::hairs`] can pad the shorter window of a pixel pair with it.
const NULL_GROUP: HairLanes = HairLanes {
    u: f32x4::new([1.0e6; LANES]),
    u2: f32x4::ZERO,
    limp: f32x4::ZERO,
    r2: f32x4::ZERO,
    load: f32x4::ZERO,
    dep: f32x4::ZERO,
    weight: f32x4::ZERO,
    side: f32x4::ZERO,
};

/// The hairs as [`HairLanes`] groups, then one [`NULL_GROUP`].
fn hair_lanes(hairs: &[Hair], spacing: f32) -> Vec<HairLanes> {
    hairs
        .chunks(LANES)
        .map(|c| {
            // One field of the group's hairs; padding lanes keep the null group's value.
            // Generic rather than a `fn` pointer, so that each field's loop is inlined.
            fn lane(c: &[Hair], pad: f32x4, f: impl Fn(&Hair) -> f32) -> f32x4 {
                let mut v = pad.to_array();
                for (v, h) in v.iter_mut().zip(c) {
                    *v = f(h);
                }
                f32x4::new(v)
            }
            let n = NULL_GROUP;
            HairLanes {
                u: lane(c, n.u, |h| h.u),
                u2: lane(c, n.u2, |h| h.u + h.zeta * spacing),
                limp: lane(c, n.limp, |h| h.limp),
                r2: lane(c, n.r2, |h| h.r * h.r),
                load: lane(c, n.load, |h| h.load),
                dep: lane(c, n.dep, |h| h.dep),
                weight: lane(c, n.weight, |h| h.weight),
                side: lane(c, n.side, |h| 0.5 * h.u),
            }
        })
        .chain(std::iter::once(NULL_GROUP))
        .collect()
}

struct PreparedBristle {
    frame: PathFrame,
    bounds: (i32, i32, i32, i32),
    reach: f32,
    /// Distance from the path beyond which no pixel is painted (pixels): the row
    /// clipping radius, `min(√2 · reach, √max(seg_cut2))`.
    span_reach: f32,
    /// Per segment, a squared distance at or beyond which [`PreparedBristle::evaluate`]
    /// is sure to return `None` for a pixel whose nearest segment it is (a true upper
    /// bound, with margin, of `local² + rho_max²` over the segment's samples), so
    /// such pixels skip the stroke-space lookup. Purely a shortcut: it never changes
    /// which pixels are painted or how. One more entry, `-∞`, ends the table: the cut
    /// of a pixel that no segment holds.
    seg_cut2: Vec<f32>,
    inv_ds: f32,
    samples: Vec<Sample>,
    /// Number of hairs.
    n_hairs: usize,
    lanes: Vec<HairLanes>,
    /// `2 / n`: rest spacing in units of the half-width.
    spacing: f32,
    /// `n / 2`.
    inv_spacing: f32,
    /// Largest `|limp - mean limp|`.
    limp_var: f32,
    /// Largest distance of a hair's rest position from its nominal place, in spacings.
    jitter_max: f32,
    mean_limp: f32,
    /// Largest hair radius share.
    r_max: f32,
    ks: [f32; BANDS],
    opacity: f32,
    thickness: f32,
    ridges: f32,
    grain_fill: f32,
    grain_response: f32,
    flow: f32,
    pickup: f32,
    lift: f32,
    wetness: f32,
    wet_edge: f32,
    depth: f32,
}

/// How far from its centre a bristle of radius share `r` reaches at footprint
/// half-width `h` (pixels): the prefiltered radius `√(r²h² + PIXEL_R2)` of the hair
/// loop's touch test, with a margin for rounding. An upper bound for every hair whose
/// share is at most `r`, so window and clipping tests built on it are conservative.
#[inline(always)]
fn hair_reach(r: f32, h: f32) -> f32 {
    let rh = r * h;
    (rh * rh + PIXEL_R2).sqrt() * 1.001 + 1.0e-3
}

/// `v`, or `d` when `v` is NaN or infinite.
pub(crate) fn finite_or(v: f32, d: f32) -> f32 {
    if v.is_finite() {
        v
    } else {
        d
    }
}

/// A copy of `stroke`'s points with every value made finite and in range.
pub(crate) fn sanitized_points(stroke: &Stroke) -> Vec<StrokePoint> {
    stroke
        .points
        .iter()
        .filter(|p| p.pos.is_finite())
        .map(|p| StrokePoint {
            pos: p.pos.clamp(Vec2::splat(-MAX_COORD), Vec2::splat(MAX_COORD)),
            pressure: finite_or(p.pressure, 0.0).clamp(0.0, 1.0),
            tilt: finite_or(p.tilt, 0.0).clamp(-1.0, 1.0),
        })
        .collect()
}

/// Pixel bounds of the box around `points` (the origin if there are none), widened by
/// `reach`, in a safe i32 range.
pub(crate) fn point_bounds(points: &[StrokePoint], reach: f32) -> (i32, i32, i32, i32) {
    let (lo, hi) = if points.is_empty() {
        (Vec2::ZERO, Vec2::ZERO)
    } else {
        points.iter().fold(
            (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(p.pos), hi.max(p.pos)),
        )
    };
    safe_bounds(lo, hi, reach)
}

/// Pixel bounds of a box around `[lo, hi]`, widened by `reach`, in a safe i32 range.
fn safe_bounds(lo: Vec2, hi: Vec2, reach: f32) -> (i32, i32, i32, i32) {
    let lim = 1.0e9_f32;
    let f = |v: f32| v.clamp(-lim, lim) as i32;
    (
        f((lo.x - reach).floor()),
        f((lo.y - reach).floor()),
        f((hi.x + reach).ceil()) + 1,
        f((hi.y + reach).ceil()) + 1,
    )
}

impl BrushModel for Bristle {
    fn name(&self) -> &'static str {
        "bristle"
    }

    fn description(&self) -> &'static str {
        "hairy brush: per-bristle load and depletion, pressure spread, lag and splay, grain"
    }

    fn prepare(&self, stroke: &Stroke, params: &BrushParams) -> Box<dyn PreparedStroke> {
        let points = sanitized_points(stroke);
        let frame = PathFrame::new(&points);
        let len = frame.length;
        let width = (finite_or(stroke.width, 0.0) * params.width_scale).clamp(0.0, MAX_WIDTH);
        let half = (width * 0.5).max(0.5);
        let mut rng = ChaCha8Rng::seed_from_u64(stroke.seed);

        // Bristles.
        let n = (params.bristles.round() as usize).clamp(1, 256);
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
            let load = (params.load + params.load_jitter * normal.sample(&mut rng)).clamp(0.0, 1.0);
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
        for j in 0..m {
            let s = j as f32 * ds;
            let (p_raw, tilt) = frame.pressure_tilt_in(frame.seek(s, &mut at_s), s);
            let p = p_raw.clamp(0.0, 1.0) * taper(s, len, params.taper);
            let h =
                (half * (1.0 - params.pressure_spread + params.pressure_spread * p)).max(MIN_HALF);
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
            samples.push(Sample {
                p,
                h,
                sp,
                off,
                tilt_off: tilt * params.tilt_shift * h,
                tilt,
                cum,
                pile,
            });
        }

        let lateral = |smp: &Sample| {
            smp.h * (1.0 + smp.sp * (1.0 + spacing))
                + smp.off.abs() * (mean_limp + limp_var)
                + smp.tilt_off.abs()
                + hair_reach(r_max, smp.h)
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
                h = h.max(m.h);
                sp = sp.max(m.sp);
                off = off.max(m.off.abs());
                toff = toff.max(m.tilt_off.abs());
            }
            let rho = hair_reach(r_max, h);
            let local = h * (1.0 + sp * (1.0 + spacing)).max(0.0)
                + off * (mean_limp + limp_var)
                + toff
                + rho;
            let cut = (local * local + rho * rho) * 1.01 + 0.01;
            let finite = win.iter().all(|m| {
                m.h.is_finite() && m.sp.is_finite() && m.off.is_finite() && m.tilt_off.is_finite()
            });
            if finite && cut.is_finite() {
                cut
            } else {
                f32::INFINITY
            }
        }));
        let bounds = point_bounds(&points, reach);
        // A pixel is painted only by its nearest segment, and only when its squared
        // distance is below both `2 · reach²` and that segment's cut, so rows are
        // clipped to the largest of those radii (one radius for every segment, so the
        // nearest segment of every pixel within it is among the row's spans).
        let cut_max = seg_cut2.iter().copied().fold(0.0f32, f32::max);
        let span_reach = (2.0f32.sqrt() * reach).min(cut_max.sqrt());
        // The cut of "no segment" ([`RowNearest::NONE`], clamped to the last entry).
        seg_cut2.push(f32::NEG_INFINITY);
        Box::new(PreparedBristle {
            frame,
            bounds,
            reach,
            span_reach,
            seg_cut2,
            inv_ds: 1.0 / ds,
            samples,
            n_hairs: hairs.len(),
            lanes: hair_lanes(&hairs, spacing),
            spacing,
            inv_spacing: 1.0 / spacing,
            limp_var,
            jitter_max,
            mean_limp,
            r_max,
            ks: *Pigment::from_linear_rgb(stroke.color).ks(),
            opacity: (params.opacity * finite_or(stroke.opacity, 0.0)).clamp(0.0, 1.0),
            thickness: params.thickness,
            ridges: params.ridges,
            grain_fill: params.grain_fill,
            grain_response: params.grain_response,
            flow: params.flow,
            pickup: params.pickup,
            lift: params.lift,
            wetness: params.wetness,
            wet_edge: params.wet_edge,
            depth: finite_or(stroke.depth, f32::MAX),
        })
    }
}

impl PreparedBristle {
    /// Phase 2 of [`Block`] processing: the tables at each pixel's `s`, the quick
    /// rejections and the bristle index window, for every pixel of the block. Written
    /// branch-free over fixed-size arrays so that it vectorises; a rejected pixel gets
    /// `ok = false` and its other values are never used.
    #[inline(always)]
    fn prologue<const AVX2: bool>(&self, b: &mut Block) {
        let last = self.samples.len() - 1;
        #[cfg(target_arch = "x86_64")]
        let tabled = AVX2 && last > 0 && {
            // SAFETY: `AVX2` is true only in the AVX2 build of the paint, which runs only
            // where the CPU has AVX2.
            unsafe { self.tables_avx2(b) };
            true
        };
        #[cfg(not(target_arch = "x86_64"))]
        let tabled = false;
        if !tabled {
            for n in 0..b.n {
                let smp = if last == 0 {
                    self.samples[0]
                } else {
                    let f = (b.s[n] * self.inv_ds).max(0.0);
                    // `s` is clamped to the path, so `f` is a small non-negative number.
                    let j = (f as i32 as usize).min(last - 1);
                    let fr = (f - j as f32).clamp(0.0, 1.0);
                    self.samples[j].lerp(&self.samples[j + 1], fr)
                };
                b.p[n] = smp.p;
                b.h[n] = smp.h;
                b.sp[n] = smp.sp;
                b.off[n] = smp.off;
                b.toff[n] = smp.tilt_off;
                b.tilt[n] = smp.tilt;
                b.cum[n] = smp.cum;
                b.pile[n] = smp.pile;
            }
        }
        let n_max = (self.n_hairs - 1) as f32;
        for n in 0..b.lanes() {
            let (t, beyond) = (b.t[n], b.beyond[n]);
            let (h, sp, off, toff) = (b.h[n], b.sp[n], b.off[n], b.toff[n]);
            let near = !(t.abs() > self.reach || beyond > self.reach);
            let scale = h * (1.0 + sp);
            let common = off * self.mean_limp + toff;
            // No bristle reaches beyond this lateral distance here.
            let rho_max = hair_reach(self.r_max, h);
            let local = h * (1.0 + sp * (1.0 + self.spacing))
                + off.abs() * (self.mean_limp + self.limp_var)
                + toff.abs()
                + rho_max;
            let inside = !(t.abs() >= local || beyond >= rho_max);
            // Nominal hair coordinate and the index window that can reach it.
            let inv_scale = 1.0 / scale;
            let ub = (t - common) * inv_scale;
            // Hair `i` sits at `scale · u_i + h · sp · ζ_i · spacing + off · limp_i + toff`
            // with `|ζ_i| ≤ 1` and `u_i` within `jitter_max` spacings of its nominal
            // place, so it can touch only if its index is within `slack` of `fi`; the
            // last term covers rounding.
            let slack = (rho_max + (h * sp * self.spacing).abs() + off.abs() * self.limp_var)
                * inv_scale
                * self.inv_spacing
                + self.jitter_max
                + 0.01;
            let fi = (ub + 1.0) * self.inv_spacing - 0.5;
            let (lo_f, hi_f) = (fi - slack, fi + slack);
            let window = !(hi_f.is_nan() || hi_f < 0.0 || lo_f > n_max);
            b.ok[n] = near & inside & window;
            b.lo[n] = lo_f;
            b.hi[n] = hi_f;
            b.scale[n] = scale;
            b.common[n] = common;
        }
    }

    /// The first part of [`PreparedBristle::prologue`] for eight pixels at a time: each
    /// pixel's two samples are loaded as vectors and interpolated with the same
    /// operations per field as [`Sample::lerp`], and an 8×8 transpose turns the eight
    /// pixels' samples into the block's per-field arrays. The same bits as the scalar
    /// loop. The path must have at least two samples.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    #[inline]
    fn tables_avx2(&self, b: &mut Block) {
        use std::arch::x86_64::*;
        const _: () = assert!(std::mem::size_of::<Sample>() == 32);
        let last = self.samples.len() - 1;
        assert!(last > 0 && b.lanes() <= BLOCK);
        let base = self.samples.as_ptr().cast::<f32>();
        for n0 in (0..b.lanes()).step_by(8) {
            // Each lane's table position, as the scalar loop computes it: `f` (a NaN
            // becomes 0, as with `f32::max`), the sample `j = min(⌊f⌋, last - 1)`
            // (clamping `f` first gives the same `j` and keeps the conversion in range),
            // and `fr = f - j` clamped to `[0, 1]` by comparisons, as `f32::clamp` does.
            // Lanes past `n` hold stale positions from earlier pixels (or zeros), which
            // index the table like any other; their values are never used.
            // SAFETY: `n0 + 8 <= lanes() <= BLOCK`.
            let s = unsafe { _mm256_loadu_ps(b.s.as_ptr().add(n0)) };
            let f = _mm256_max_ps(
                _mm256_mul_ps(s, _mm256_set1_ps(self.inv_ds)),
                _mm256_setzero_ps(),
            );
            let top = _mm256_set1_ps((last - 1) as f32);
            let j = _mm256_cvttps_epi32(_mm256_min_ps(f, top));
            let x = _mm256_sub_ps(f, _mm256_cvtepi32_ps(j));
            let (zero, one) = (_mm256_setzero_ps(), _mm256_set1_ps(1.0));
            let x = _mm256_blendv_ps(x, zero, _mm256_cmp_ps::<_CMP_LT_OQ>(x, zero));
            let fr = _mm256_blendv_ps(x, one, _mm256_cmp_ps::<_CMP_GT_OQ>(x, one));
            let (mut js, mut frs) = ([0i32; 8], [0.0f32; 8]);
            // SAFETY: both arrays hold eight lanes.
            unsafe {
                _mm256_storeu_si256(js.as_mut_ptr().cast(), j);
                _mm256_storeu_ps(frs.as_mut_ptr(), fr);
            }
            let mut r = [_mm256_setzero_ps(); 8];
            for (l, r) in r.iter_mut().enumerate() {
                let j = js[l] as usize;
                // SAFETY: `0 <= j <= last - 1`, so both samples, eight `f32`s each, are
                // in the table.
                let (a, c) = unsafe {
                    (
                        _mm256_loadu_ps(base.add(8 * j)),
                        _mm256_loadu_ps(base.add(8 * j + 8)),
                    )
                };
                *r = _mm256_add_ps(
                    a,
                    _mm256_mul_ps(_mm256_sub_ps(c, a), _mm256_set1_ps(frs[l])),
                );
            }
            // Fields k and k + 4 of pixels 0-3 (`u`) and 4-7 (`v`).
            let u = transpose_halves([r[0], r[1], r[2], r[3]]);
            let v = transpose_halves([r[4], r[5], r[6], r[7]]);
            let fields: [&mut [f32; BLOCK]; 8] = [
                &mut b.p,
                &mut b.h,
                &mut b.sp,
                &mut b.off,
                &mut b.toff,
                &mut b.tilt,
                &mut b.cum,
                &mut b.pile,
            ];
            for (k, dst) in fields.into_iter().enumerate() {
                let col = if k < 4 {
                    _mm256_permute2f128_ps::<0x20>(u[k], v[k])
                } else {
                    _mm256_permute2f128_ps::<0x31>(u[k - 4], v[k - 4])
                };
                // SAFETY: `n0 + 8 <= lanes() <= BLOCK`.
                unsafe { _mm256_storeu_ps(dst.as_mut_ptr().add(n0), col) };
            }
        }
    }

    /// Phase 3: the bristles in each accepted pixel's window, four at a time as
    /// `f32x4` lanes, branch-free; their contact, volume, load-weighted profile and
    /// profile sums. First each pixel's window becomes a range of whole hair groups
    /// (pixels whose window is empty are dropped); then the sums run per pixel, or, in
    /// the AVX2 build, for two pixels at once in the two halves of 8-lane registers
    /// ([`PreparedBristle::hair_pair_avx2`]), with the same arithmetic per lane, so the
    /// same bits.
    #[inline(always)]
    fn hairs<const AVX2: bool>(&self, b: &mut Block) {
        let mut act = 0;
        for n in 0..b.n {
            if !b.ok[n] {
                continue;
            }
            // The hairs with an index in `[lo_f, hi_f]`; both are finite or `±∞` here, and
            // non-negative after the clamp, so truncation is the floor.
            let lo = ceil_with::<AVX2>(b.lo[n].clamp(0.0, 1.0e6)) as i32 as usize;
            let hi = (b.hi[n].min(1.0e6) as i32 as usize).min(self.n_hairs - 1);
            // Unit tests can widen the window to every hair, to check it misses none.
            #[cfg(test)]
            let (lo, hi) = if tests::FULL_WINDOW.with(|f| f.get()) {
                (0, self.n_hairs - 1)
            } else {
                (lo, hi)
            };
            if lo > hi {
                // No hair can reach: zero sums, which the epilogue rejects (`a <= 0`).
                // Written as sums rather than to `ok`, whose bytes the epilogue reads as
                // a vector: a byte store there would stall that load.
                Self::put_sums::<AVX2>(b, n, [0.0; 4]);
                continue;
            }
            // Whole groups of hairs around the window; padding hairs never touch.
            b.g0[n] = (lo / LANES) as u32;
            b.g1[n] = (hi / LANES + 1) as u32;
            b.act[act] = n as u8;
            act += 1;
        }
        let mut k = 0;
        #[cfg(target_arch = "x86_64")]
        if AVX2 {
            while k + 1 < act {
                // SAFETY: `AVX2` is true only in the AVX2 build of the paint, which runs
                // only where the CPU has AVX2 (see `PreparedStroke::paint`).
                unsafe { self.hair_pair_avx2(b, b.act[k] as usize, b.act[k + 1] as usize) };
                k += 2;
            }
        }
        for k in k..act {
            let n = b.act[k] as usize;
            let sums = self.hair_sums(b, n);
            Self::put_sums::<AVX2>(b, n, sums);
        }
        #[cfg(target_arch = "x86_64")]
        if AVX2 {
            // SAFETY: as above.
            unsafe { Self::sums_to_fields_avx2(b) };
        }
    }

    /// Stores pixel `n`'s hair sums `[a, vsum, lw, pw]`: in the AVX2 build as one
    /// 16-byte row of `sums` (turned into the per-field arrays by
    /// [`PreparedBristle::sums_to_fields_avx2`]), otherwise straight into those arrays.
    #[inline(always)]
    fn put_sums<const AVX2: bool>(b: &mut Block, n: usize, sums: [f32; 4]) {
        if AVX2 {
            b.sums[n] = sums;
        } else {
            (b.a[n], b.vsum[n], b.lw[n], b.pw[n]) = (sums[0], sums[1], sums[2], sums[3]);
        }
    }

    /// The block's `sums` rows, eight pixels at a time, transposed into `a`, `vsum`,
    /// `lw` and `pw` with whole-vector stores. The hair sums are stored per pixel; read
    /// back as eight-lane vectors by the epilogue, those scalar stores could not be
    /// forwarded and stalled it. Moves bits only.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    #[inline]
    fn sums_to_fields_avx2(b: &mut Block) {
        use std::arch::x86_64::*;
        assert!(b.lanes() <= BLOCK);
        for n0 in (0..b.lanes()).step_by(8) {
            // SAFETY: `n0 + 8 <= lanes() <= BLOCK`, so every row read and every field
            // lane written is in the block.
            unsafe {
                let row = |l: usize| _mm_loadu_ps(b.sums[n0 + l].as_ptr());
                let m = |l: usize| _mm256_set_m128(row(l + 4), row(l));
                // Pixels 0-3 in the low halves, 4-7 in the high halves.
                let [a, vsum, lw, pw] = transpose_halves([m(0), m(1), m(2), m(3)]);
                let put = |dst: &mut [f32; BLOCK], v: __m256| {
                    _mm256_storeu_ps(dst.as_mut_ptr().add(n0), v)
                };
                put(&mut b.a, a);
                put(&mut b.vsum, vsum);
                put(&mut b.lw, lw);
                put(&mut b.pw, pw);
            }
        }
    }

    /// The per-pixel values the hair sums of pixel `n` use, in the order
    /// `[h², h·sp, h, off, toff, cum, tilt, t, beyond², contact]`.
    #[inline(always)]
    fn hair_inputs(b: &Block, n: usize) -> [f32; 10] {
        let (h, sp) = (b.h[n], b.sp[n]);
        let c = 0.15 + 0.85 * b.p[n];
        let b2 = b.beyond[n] * b.beyond[n];
        [
            h * h,
            h * sp,
            h,
            b.off[n],
            b.toff[n],
            b.cum[n],
            b.tilt[n],
            b.t[n],
            b2,
            c,
        ]
    }

    /// The hair sums `[a, vsum, lw, pw]` of pixel `n`, over its groups `g0..g1`, as
    /// `f32x4` lanes.
    #[inline(always)]
    fn hair_sums(&self, b: &Block, n: usize) -> [f32; 4] {
        let (zero, one, r2px) = (f32x4::ZERO, f32x4::ONE, f32x4::splat(PIXEL_R2));
        let flow = f32x4::splat(self.flow);
        let [hh, hsp, hv, off, toff, cum, tilt, t, b2, cv] =
            Self::hair_inputs(b, n).map(f32x4::splat);
        let (mut a4, mut v4, mut lw4, mut pw4) = (zero, zero, zero, zero);
        for g in &self.lanes[b.g0[n] as usize..b.g1[n] as usize] {
            let ti = hv * g.u + hsp * g.u2 + off * g.limp + toff;
            let dt = t - ti;
            let rho_sq = g.r2 * hh;
            let rho2 = rho_sq + r2px;
            let d2 = dt * dt + b2;
            let load = g.load - g.dep * cum;
            let touch = d2.cmp_lt(rho2) & load.cmp_gt(zero);
            let inv = one / rho2;
            // Prefiltered bump: widened by the pixel, amplitude kept to the bristle's
            // share of the widened area.
            let qd = one - d2 * inv;
            let prof = touch.blend(qd * qd * (rho_sq * inv).sqrt(), zero);
            let load = touch.blend(load, zero);
            // `fast_max`/`fast_min` are `max`/`min` whenever the second operand is not
            // NaN (here a constant), without the NaN blend.
            let side = (one + tilt * g.side).fast_max(zero);
            let k = prof * cv * g.weight * side;
            a4 += k * (flow * load).fast_min(one);
            v4 += k * load;
            lw4 += prof * load;
            pw4 += prof;
        }
        // The four lane sums at once: transposed, then added in lane order, which is
        // `reduce_add`'s order, so the same bits.
        let [c0, c1, c2, c3] = f32x4::transpose([a4, v4, lw4, pw4]);
        (((c0 + c1) + c2) + c3).to_array()
    }

    /// [`PreparedBristle::hair_sums`] for pixels `na` and `nb` at once: `na` in the low
    /// four lanes of 8-lane AVX registers, `nb` in the high four. The shorter window is
    /// padded with [`NULL_GROUP`], whose terms are exact zeros added to non-negative
    /// sums, so each pixel gets the bits [`PreparedBristle::hair_sums`] gives it: every
    /// lane runs the same IEEE operations in the same order (`max`/`min` against a
    /// constant, a mask `and` for the blend to zero).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    #[inline]
    fn hair_pair_avx2(&self, b: &mut Block, na: usize, nb: usize) {
        use std::arch::x86_64::*;
        let (pa, pb) = (Self::hair_inputs(b, na), Self::hair_inputs(b, nb));
        let pair = |i: usize| _mm256_set_m128(_mm_set1_ps(pb[i]), _mm_set1_ps(pa[i]));
        let (hh, hsp, hv, off, toff) = (pair(0), pair(1), pair(2), pair(3), pair(4));
        let (cum, tilt, t, b2, cv) = (pair(5), pair(6), pair(7), pair(8), pair(9));
        let (zero, one) = (_mm256_setzero_ps(), _mm256_set1_ps(1.0));
        let (r2px, flow) = (_mm256_set1_ps(PIXEL_R2), _mm256_set1_ps(self.flow));
        let (a0, a1) = (b.g0[na] as usize, b.g1[na] as usize);
        let (b0, b1) = (b.g0[nb] as usize, b.g1[nb] as usize);
        let null = self.lanes.len() - 1;
        let (mut a8, mut v8, mut lw8, mut pw8) = (zero, zero, zero, zero);
        for k in 0..(a1 - a0).max(b1 - b0) {
            let ga = &self.lanes[if a0 + k < a1 { a0 + k } else { null }];
            let gb = &self.lanes[if b0 + k < b1 { b0 + k } else { null }];
            // SAFETY: each pointer is to a whole `f32x4`, four `f32`s.
            let ld = |x: &f32x4, y: &f32x4| unsafe {
                _mm256_set_m128(
                    _mm_loadu_ps(y.as_array_ref().as_ptr()),
                    _mm_loadu_ps(x.as_array_ref().as_ptr()),
                )
            };
            let (u, u2, limp, r2) = (
                ld(&ga.u, &gb.u),
                ld(&ga.u2, &gb.u2),
                ld(&ga.limp, &gb.limp),
                ld(&ga.r2, &gb.r2),
            );
            let (gload, dep) = (ld(&ga.load, &gb.load), ld(&ga.dep, &gb.dep));
            let (weight, gside) = (ld(&ga.weight, &gb.weight), ld(&ga.side, &gb.side));
            let ti = _mm256_add_ps(
                _mm256_add_ps(
                    _mm256_add_ps(_mm256_mul_ps(hv, u), _mm256_mul_ps(hsp, u2)),
                    _mm256_mul_ps(off, limp),
                ),
                toff,
            );
            let dt = _mm256_sub_ps(t, ti);
            let rho_sq = _mm256_mul_ps(r2, hh);
            let rho2 = _mm256_add_ps(rho_sq, r2px);
            let d2 = _mm256_add_ps(_mm256_mul_ps(dt, dt), b2);
            let load = _mm256_sub_ps(gload, _mm256_mul_ps(dep, cum));
            let touch = _mm256_and_ps(
                _mm256_cmp_ps::<_CMP_LT_OQ>(d2, rho2),
                _mm256_cmp_ps::<_CMP_GT_OQ>(load, zero),
            );
            let inv = _mm256_div_ps(one, rho2);
            let qd = _mm256_sub_ps(one, _mm256_mul_ps(d2, inv));
            let bump = _mm256_mul_ps(
                _mm256_mul_ps(qd, qd),
                _mm256_sqrt_ps(_mm256_mul_ps(rho_sq, inv)),
            );
            let prof = _mm256_and_ps(touch, bump);
            let load = _mm256_and_ps(touch, load);
            let side = _mm256_max_ps(_mm256_add_ps(one, _mm256_mul_ps(tilt, gside)), zero);
            let kk = _mm256_mul_ps(_mm256_mul_ps(_mm256_mul_ps(prof, cv), weight), side);
            a8 = _mm256_add_ps(
                a8,
                _mm256_mul_ps(kk, _mm256_min_ps(_mm256_mul_ps(flow, load), one)),
            );
            v8 = _mm256_add_ps(v8, _mm256_mul_ps(kk, load));
            lw8 = _mm256_add_ps(lw8, _mm256_mul_ps(prof, load));
            pw8 = _mm256_add_ps(pw8, prof);
        }
        // The 4×4 transpose within each half, then the adds in lane order.
        let [c0, c1, c2, c3] = transpose_halves([a8, v8, lw8, pw8]);
        let sum = _mm256_add_ps(_mm256_add_ps(_mm256_add_ps(c0, c1), c2), c3);
        // SAFETY: each row of `sums` holds four `f32`s.
        unsafe {
            _mm_storeu_ps(b.sums[na].as_mut_ptr(), _mm256_castps256_ps128(sum));
            _mm_storeu_ps(b.sums[nb].as_mut_ptr(), _mm256_extractf128_ps::<1>(sum));
        }
    }

    /// Phase 4: grain gating, wet edge and the film volume, branch-free over the block;
    /// pixels the brush leaves bare get `ok = false`.
    #[inline(always)]
    fn epilogue(&self, b: &mut Block) {
        for n in 0..b.lanes() {
            let (a, vsum, lw, pw) = (b.a[n], b.vsum[n], b.lw[n], b.pw[n]);
            let p = b.p[n];
            let c = 0.15 + 0.85 * p;
            let lmean = lw / pw;
            // How deep into the tooth the brush reaches, and how deep this pixel lies.
            let reach_depth =
                self.grain_fill * (0.2 + 0.8 * p) * (0.25 + 0.75 * (1.5 * lmean).min(1.0));
            let valley = (1.0 - b.grain[n]) * self.grain_response;
            let e = ((valley - reach_depth + 0.04) * 12.5).clamp(0.0, 1.0);
            let gf = 1.0 - e * e * (3.0 - 2.0 * e);
            b.ok[n] &= !(a.is_nan() || a <= 0.0) & (gf > 0.0);
            b.alpha[n] = a.min(1.0) * gf * self.opacity;
            let flat = pw.min(1.0) * c * lmean;
            let film = flat + (vsum - flat) * self.ridges;
            b.volume[n] = self.thickness
                * gf
                * self.opacity
                * (film + b.pile[n] * lmean.min(1.0) * pw.min(1.0));
        }
        if self.wet_edge > 0.0 {
            for n in 0..b.lanes() {
                let e = ((b.t[n] - b.common[n]).abs().max(b.beyond[n])) / b.scale[n];
                let edge = smoothstep(0.55, 0.9, e) * (1.0 - smoothstep(0.9, 1.15, e));
                b.alpha[n] = (b.alpha[n] * (1.0 + self.wet_edge * edge)).min(1.0);
            }
        }
    }

    /// Evaluates the block's pixels and lays their paint; empties the block.
    #[inline(always)]
    fn flush<const AVX2: bool>(
        &self,
        b: &mut Block,
        px: &mut crate::canvas::CanvasFields,
        lay: &Lay,
    ) {
        if b.n == 0 {
            return;
        }
        self.prologue::<AVX2>(b);
        self.hairs::<AVX2>(b);
        self.epilogue(b);
        for n in 0..b.n {
            if b.ok[n] {
                px.lay(
                    b.idx[n] as usize,
                    &Lay {
                        coverage: b.alpha[n],
                        volume: b.volume[n],
                        ..*lay
                    },
                );
            }
        }
        b.n = 0;
    }
}

/// The 4×4 transpose within each 128-bit half of four 8-lane vectors: lane `i` of
/// output `k` in a half is lane `k` of input `i` in that half. Moves bits only.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
fn transpose_halves(m: [std::arch::x86_64::__m256; 4]) -> [std::arch::x86_64::__m256; 4] {
    use std::arch::x86_64::*;
    let (t0, t1) = (
        _mm256_unpacklo_ps(m[0], m[1]),
        _mm256_unpackhi_ps(m[0], m[1]),
    );
    let (t2, t3) = (
        _mm256_unpacklo_ps(m[2], m[3]),
        _mm256_unpackhi_ps(m[2], m[3]),
    );
    [
        _mm256_shuffle_ps::<0x44>(t0, t2),
        _mm256_shuffle_ps::<0xEE>(t0, t2),
        _mm256_shuffle_ps::<0x44>(t1, t3),
        _mm256_shuffle_ps::<0xEE>(t1, t3),
    ]
}

/// Pixels of a row [`PreparedBristle::gather_avx2`] takes at once.
const GATHER: usize = 8;

/// For each 8-bit mask, the lanes whose bit is set, in order, one byte each, then
/// zeros: the permutation that packs the kept lanes of a vector to its front.
static PACK: [u64; 256] = {
    let mut t = [0u64; 256];
    let mut m = 0;
    while m < 256 {
        let (mut v, mut k, mut l) = (0u64, 0, 0);
        while l < 8 {
            if m & (1 << l) != 0 {
                v |= (l as u64) << (8 * k);
                k += 1;
            }
            l += 1;
        }
        t[m] = v;
        m += 1;
    }
    t
};

impl PreparedBristle {
    /// The scalar gather of [`PreparedBristle::paint_body`] for the [`GATHER`] pixels
    /// of `row` from `k` at once: the kept ones (within reach of their nearest segment,
    /// and in the row) are packed, in order, to the block's next slots. The same pixels,
    /// in the same order, with the same values; only the block's fill differs. The
    /// block must have [`GATHER`] free slots.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    #[inline]
    fn gather_avx2(
        &self,
        row: &RowNearest,
        k: usize,
        base: usize,
        grain: &[f32],
        reach2: f32,
        block: &mut Block,
    ) {
        use std::arch::x86_64::*;
        let valid = (row.len - k).min(GATHER);
        let n = block.n;
        assert!(n + GATHER <= BLOCK && k + GATHER <= row.s.len().min(row.t.len()));
        assert!(k + GATHER <= row.beyond.len().min(row.d2.len()).min(row.seg.len()));
        assert!(base + valid <= grain.len() && !self.seg_cut2.is_empty());
        // SAFETY: every load reads `GATHER` lanes inside the row's padded arrays, or,
        // for the grain, only the `valid` lanes the mask enables; the cuts are read at
        // indices clamped to the table; every store writes `GATHER` slots from `n`,
        // inside the block (all checked above).
        unsafe {
            let lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
            let in_row = _mm256_cmpgt_epi32(_mm256_set1_epi32(valid as i32), lanes);
            // Kept: `!(d2 > reach²) & !(d2 >= cut)`, as in the scalar gather (a NaN
            // distance is kept there too, and the brush rejects it later).
            let d2 = _mm256_loadu_ps(row.d2.as_ptr().add(k));
            let seg = _mm256_loadu_si256(row.seg.as_ptr().add(k).cast());
            let last = _mm256_set1_epi32((self.seg_cut2.len() - 1) as i32);
            let cut = _mm256_i32gather_ps::<4>(self.seg_cut2.as_ptr(), _mm256_min_epu32(seg, last));
            let kept = _mm256_and_ps(
                _mm256_and_ps(
                    _mm256_cmp_ps::<_CMP_NGT_UQ>(d2, _mm256_set1_ps(reach2)),
                    _mm256_cmp_ps::<_CMP_NGE_UQ>(d2, cut),
                ),
                _mm256_castsi256_ps(in_row),
            );
            let keep = _mm256_movemask_ps(kept) as u32;
            let perm = _mm256_cvtepu8_epi32(_mm_cvtsi64_si128(PACK[keep as usize] as i64));
            let pack = |src: *const f32, dst: *mut f32| {
                let v = _mm256_loadu_ps(src);
                _mm256_storeu_ps(dst, _mm256_permutevar8x32_ps(v, perm));
            };
            pack(row.s.as_ptr().add(k), block.s.as_mut_ptr().add(n));
            pack(row.t.as_ptr().add(k), block.t.as_mut_ptr().add(n));
            pack(row.beyond.as_ptr().add(k), block.beyond.as_mut_ptr().add(n));
            let g = _mm256_maskload_ps(grain.as_ptr().add(base + k), in_row);
            _mm256_storeu_ps(
                block.grain.as_mut_ptr().add(n),
                _mm256_permutevar8x32_ps(g, perm),
            );
            let idx = _mm256_add_epi32(_mm256_set1_epi32((base + k) as i32), lanes);
            _mm256_storeu_si256(
                block.idx.as_mut_ptr().add(n).cast(),
                _mm256_permutevar8x32_epi32(idx, perm),
            );
            block.n = n + keep.count_ones() as usize;
        }
    }
}

/// Pixels evaluated together (see [`Block`]).
const BLOCK: usize = 64;

/// Up to [`BLOCK`] candidate pixels of one row, structure-of-arrays, evaluated in
/// phases ([`PreparedBristle::prologue`], [`PreparedBristle::hairs`],
/// [`PreparedBristle::epilogue`]) so that the per-pixel scalar work vectorises across
/// pixels while the bristle sums vectorise across hairs. Every pixel's arithmetic is its
/// own; which pixels share a block changes nothing. Every array is a multiple of 64
/// bytes and laid out in order from a 64-byte boundary (`n` comes last), so the eight-lane
/// loads and stores at multiples of eight pixels never span two cache lines.
#[repr(C, align(64))]
struct Block {
    idx: [u32; BLOCK],
    s: [f32; BLOCK],
    t: [f32; BLOCK],
    beyond: [f32; BLOCK],
    grain: [f32; BLOCK],
    p: [f32; BLOCK],
    h: [f32; BLOCK],
    sp: [f32; BLOCK],
    off: [f32; BLOCK],
    toff: [f32; BLOCK],
    tilt: [f32; BLOCK],
    cum: [f32; BLOCK],
    pile: [f32; BLOCK],
    ok: [bool; BLOCK],
    lo: [f32; BLOCK],
    hi: [f32; BLOCK],
    /// First hair group of the window.
    g0: [u32; BLOCK],
    /// One past the last hair group of the window.
    g1: [u32; BLOCK],
    /// The pixels with a non-empty window, by index.
    act: [u8; BLOCK],
    scale: [f32; BLOCK],
    common: [f32; BLOCK],
    /// Hair sums `[a, vsum, lw, pw]` per pixel, as the AVX2 build stores them.
    sums: [[f32; 4]; BLOCK],
    a: [f32; BLOCK],
    vsum: [f32; BLOCK],
    lw: [f32; BLOCK],
    pw: [f32; BLOCK],
    alpha: [f32; BLOCK],
    volume: [f32; BLOCK],
    n: usize,
}

impl Block {
    /// The pixels the vectorised phases run over: `n` rounded up to a multiple of 8
    /// (the lanes past `n` hold stale values that are computed and never used).
    fn lanes(&self) -> usize {
        (self.n + 7) & !7
    }

    fn new() -> Block {
        let z = [0.0; BLOCK];
        Block {
            n: 0,
            idx: [0; BLOCK],
            s: z,
            t: z,
            beyond: z,
            grain: z,
            p: z,
            h: z,
            sp: z,
            off: z,
            toff: z,
            tilt: z,
            cum: z,
            pile: z,
            ok: [false; BLOCK],
            lo: z,
            hi: z,
            g0: [0; BLOCK],
            g1: [0; BLOCK],
            act: [0; BLOCK],
            scale: z,
            common: z,
            sums: [[0.0; 4]; BLOCK],
            a: z,
            vsum: z,
            lw: z,
            pw: z,
            alpha: z,
            volume: z,
        }
    }
}

impl PreparedStroke for PreparedBristle {
    fn bounds(&self) -> (i32, i32, i32, i32) {
        self.bounds
    }

    fn paint(&self, canvas: &mut Canvas) {
        #[cfg(target_arch = "x86_64")]
        if crate::simd::use_avx2() {
            // SAFETY: `use_avx2` checked that the CPU has AVX2, the only requirement.
            unsafe { self.paint_avx2(canvas) };
            return;
        }
        self.paint_body::<false>(canvas)
    }
}

impl PreparedBristle {
    /// [`PreparedBristle::paint_body`] compiled for AVX2 (see [`crate::simd`]): the same
    /// bits, more lanes.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn paint_avx2(&self, canvas: &mut Canvas) {
        self.paint_body::<true>(canvas)
    }

    #[inline(always)]
    fn paint_body<const AVX2: bool>(&self, canvas: &mut Canvas) {
        if self.opacity <= 0.0 {
            return;
        }
        let (bx0, by0, bx1, by1) = self.bounds;
        let (cx0, cy0, cx1, cy1) = canvas.bounds();
        let (x0, y0, x1, y1) = (bx0.max(cx0), by0.max(cy0), bx1.min(cx1), by1.min(cy1));
        if x0 >= x1 || y0 >= y1 {
            return;
        }
        // Only the rows where the path comes near these columns can hold a span that
        // meets them (a stroke's bounds are a box; a tile often holds only its corner).
        let Some((ry0, ry1)) =
            self.frame
                .rows_near_columns(x0 as f32 + 0.5, x1 as f32 - 0.5, self.span_reach)
        else {
            return;
        };
        // Rows whose centre `y + 0.5` lies in `[ry0, ry1]`, widened by a row.
        let y0 = y0.max(floor_with::<AVX2>(ry0.max(-1.0e9) - 0.5) as i32);
        let y1 = y1.min(ceil_with::<AVX2>(ry1.min(1.0e9) - 0.5) as i32 + 1);
        if y0 >= y1 {
            return;
        }
        let (canvas_x0, canvas_y0) = (canvas.x0, canvas.y0);
        let mut px = canvas.fields();
        let lay = Lay {
            ks: &self.ks,
            coverage: 0.0,
            volume: 0.0,
            pickup: self.pickup,
            lift: self.lift,
            wetness: self.wetness,
            depth: self.depth,
        };
        // Taken out of the thread-local rather than borrowed in a closure: a closure would
        // be compiled without the AVX2 build's target features.
        let mut scratch = SCRATCH.take().unwrap_or_else(Scratch::new);
        {
            let Scratch { spans, row, block } = &mut *scratch;
            block.n = 0;
            let reach2 = 2.0 * self.reach * self.reach;
            for y in y0..y1 {
                let yc = y as f32 + 0.5;
                self.frame.row_spans::<AVX2>(yc, self.span_reach, spans);
                if spans.is_empty() {
                    continue;
                }
                let Some((rx0, rx1)) = span_columns::<AVX2>(spans, x0, x1) else {
                    continue;
                };
                self.frame.nearest_row::<AVX2>(yc, spans, rx0, rx1, row);
                let base = (y - canvas_y0) as usize * px.width + (rx0 - canvas_x0) as usize;
                #[cfg(target_arch = "x86_64")]
                if AVX2 {
                    let mut k = 0;
                    while k < row.len {
                        if block.n > BLOCK - GATHER {
                            self.flush::<AVX2>(block, &mut px, &lay);
                        }
                        // SAFETY: `AVX2` is true only in the AVX2 build of the paint,
                        // which runs only where the CPU has AVX2.
                        unsafe { self.gather_avx2(row, k, base, px.grain, reach2, block) };
                        k += GATHER;
                    }
                    continue;
                }
                for k in 0..row.len {
                    // Branch-free gather: every pixel is written to the next slot, and
                    // the slot is kept only if the pixel is within reach of its nearest
                    // segment (a pixel no span holds has an infinite distance and the
                    // `-∞` cut).
                    let sg = row.seg[k];
                    let d2 = row.d2[k];
                    let cut = self.seg_cut2[(sg as usize).min(self.seg_cut2.len() - 1)];
                    let keep = !(d2 > reach2) & !(d2 >= cut);
                    let i = base + k;
                    let n = block.n;
                    block.idx[n] = i as u32;
                    block.s[n] = row.s[k];
                    block.t[n] = row.t[k];
                    block.beyond[n] = row.beyond[k];
                    block.grain[n] = px.grain[i];
                    block.n += keep as usize;
                    if block.n == BLOCK {
                        self.flush::<AVX2>(block, &mut px, &lay);
                    }
                }
            }
            self.flush::<AVX2>(block, &mut px, &lay);
        }
        SCRATCH.set(Some(scratch));
    }
}

/// Per-thread working memory of [`PreparedBristle::paint`]: a stroke is painted once per
/// tile it touches, and allocating (and zeroing) these each time costs more than a
/// small stroke's paint. Nothing carries over from one call to the next: `block` starts
/// empty, and the row buffers are overwritten before they are read.
struct Scratch {
    spans: Vec<RowSpan>,
    row: RowNearest,
    block: Block,
}

impl Scratch {
    fn new() -> Box<Scratch> {
        Box::new(Scratch {
            spans: Vec::new(),
            row: RowNearest::default(),
            block: Block::new(),
        })
    }
}

thread_local! {
    static SCRATCH: std::cell::Cell<Option<Box<Scratch>>> = const { std::cell::Cell::new(None) };
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brush::params::PARAMS;
    use proptest::prelude::*;

    thread_local! {
        /// Evaluate every hair for every pixel instead of the window (this thread only).
        pub(super) static FULL_WINDOW: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
    }

    /// Every canvas field of `canvas`, as bits.
    fn bits(c: &Canvas) -> Vec<u32> {
        let mut v: Vec<u32> = c.pigment.iter().map(|x| x.to_bits()).collect();
        for f in [&c.volume, &c.wetness, &c.height, &c.coverage, &c.depth] {
            v.extend(f.iter().map(|x| x.to_bits()));
        }
        v
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// The hair window is conservative: with any parameters in their ranges and any
        /// path, painting with it gives exactly the bits of evaluating every hair.
        #[test]
        fn hair_window_misses_no_hair(
            shares in proptest::collection::vec(0.0f32..=1.0, PARAMS.len()),
            pts in proptest::collection::vec((0.0f32..48.0, 0.0f32..48.0, 0.0f32..=1.0, -1.0f32..=1.0), 2..7),
            width in 1.0f32..30.0, seed in any::<u64>(),
        ) {
            let params = crate::brush::params::params_at_shares(&shares);
            let stroke = Stroke {
                id: 1,
                points: pts
                    .iter()
                    .map(|&(x, y, p, t)| StrokePoint { pos: Vec2::new(x, y), pressure: p, tilt: t })
                    .collect(),
                width,
                color: [0.2, 0.5, 0.8],
                opacity: 1.0,
                depth: 1.0,
                brush: 0,
                seed,
            };
            let prepared = Bristle.prepare(&stroke, &params);
            let cfg = crate::canvas::CanvasConfig::default();
            let mut windowed = Canvas::new(&cfg, 48, 48);
            prepared.paint(&mut windowed);
            FULL_WINDOW.with(|f| f.set(true));
            let mut full = Canvas::new(&cfg, 48, 48);
            prepared.paint(&mut full);
            FULL_WINDOW.with(|f| f.set(false));
            prop_assert!(bits(&windowed) == bits(&full), "window changed the paint");
        }
    }
}
