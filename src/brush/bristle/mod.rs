//! The `bristle` model: a hairy brush after Strassmann (1986) and Lee (1999).
//!
//! A brush is a row of bristles across its width. Each bristle has a rest lateral
//! position, a contact radius, a paint load, a depletion rate and a stiffness, all drawn
//! in `Bristle::prepare` from a `ChaCha8Rng` seeded by the stroke's seed.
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
//! evaluated four at a time, branch-free, for two pixels at once, one in each half of
//! an eight-lane [`crate::simd`] vector). Each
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
//!
//! The files follow the phases: `prepare` (bristles and arc-length tables), `kernel`
//! (rows, gather, the per-pixel prologue and epilogue, laying paint), `hairs` (the
//! bristle sums) and `block` (the block of candidate pixels they share). The kernels
//! are written once on [`crate::simd`] lanes.

mod block;
mod hairs;
mod kernel;
mod prepare;

use super::geometry::PathFrame;
use super::{BrushModel, BrushParams, PreparedStroke};
use crate::canvas::Canvas;
use crate::pigment::BANDS;
use crate::strokes::Stroke;

/// The bristle model.
pub struct Bristle;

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

/// Path-dependent quantities at one arc length, eight `f32`s in this order, so the
/// prologue loads a sample as one vector (aligned to 32 bytes, so that the load never
/// spans two cache lines):
///
/// 0. `p`: pressure after the taper, `[0, 1]`;
/// 1. `h`: footprint half-width in pixels;
/// 2. `sp`: splay factor;
/// 3. `off`: lateral offset of a fully limp bristle from lag in curves (pixels);
/// 4. `tilt_off`: lateral offset from tilt (pixels);
/// 5. `tilt`: tilt in `[-1, 1]`;
/// 6. `cum`: integral of contact from the start (pixels);
/// 7. `pile`: plow pile factor.
///
/// The prologue interpolates two samples field by field as `a + (b - a) · f`.
#[derive(Clone, Copy, Debug, Default)]
#[repr(C, align(32))]
struct Sample([f32; 8]);

impl Sample {
    fn h(&self) -> f32 {
        self.0[1]
    }
    fn sp(&self) -> f32 {
        self.0[2]
    }
    fn off(&self) -> f32 {
        self.0[3]
    }
    fn tilt_off(&self) -> f32 {
        self.0[4]
    }
}

/// Streak levels of a stroke with streaks (see `PreparedBristle::tone_ks`).
const TONE_LEVELS: usize = 33;

/// Hairs per [`HairLanes`] group.
const LANES: usize = 4;

/// [`LANES`] hairs, one field per array, so the per-pixel hair loop runs branch-free
/// over whole groups. Padding hairs sit far off the brush with no load.
#[derive(Clone, Copy, Debug)]
struct HairLanes {
    /// Rest position `u`.
    u: [f32; LANES],
    /// Splay coefficient `u + zeta · spacing`.
    u2: [f32; LANES],
    /// `1 - stiffness`.
    limp: [f32; LANES],
    /// Squared contact radius share `r²`.
    r2: [f32; LANES],
    /// Initial load.
    load: [f32; LANES],
    /// Depletion rate.
    dep: [f32; LANES],
    /// Contact weight.
    weight: [f32; LANES],
    /// Tilt side factor `0.5 · u`.
    side: [f32; LANES],
}

/// A group of padding hairs only: it touches no pixel, and every sum it adds to is an
/// exact `+0`. [`hair_lanes`] ends the table with one, past every window, so that the
/// hair sums can pad the shorter window of a pixel pair with it.
const NULL_GROUP: HairLanes = HairLanes {
    u: [1.0e6; LANES],
    u2: [0.0; LANES],
    limp: [0.0; LANES],
    r2: [0.0; LANES],
    load: [0.0; LANES],
    dep: [0.0; LANES],
    weight: [0.0; LANES],
    side: [0.0; LANES],
};

/// The hairs as [`HairLanes`] groups, then one [`NULL_GROUP`].
fn hair_lanes(hairs: &[Hair], spacing: f32) -> Vec<HairLanes> {
    hairs
        .chunks(LANES)
        .map(|c| {
            // One field of the group's hairs; padding lanes keep the null group's value.
            // Generic rather than a `fn` pointer, so that each field's loop is inlined.
            fn lane(c: &[Hair], pad: [f32; LANES], f: impl Fn(&Hair) -> f32) -> [f32; LANES] {
                let mut v = pad;
                for (v, h) in v.iter_mut().zip(c) {
                    *v = f(h);
                }
                v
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
    /// Per segment, a squared distance at or beyond which the brush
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
    /// Per bristle, its streak factor on the reflectance, `1 ± streaks`, then one more
    /// (the last bristle's again), so a lookup between two bristles never runs off.
    tones: Vec<f32>,
    /// The stroke's `K/S` with its reflectance scaled by each of [`TONE_LEVELS`] streak
    /// factors evenly spread over `1 ± streaks` (one level, the plain colour, without
    /// streaks): a pixel takes the level nearest its factor (steps of about 1% of
    /// reflectance, a fraction of a unit of L*), so no pixel converts a colour.
    tone_ks: Vec<[f32; BANDS]>,
    /// `1 - streaks`, the factor of level 0.
    tone_lo: f32,
    /// Levels per unit of streak factor.
    tone_inv_step: f32,
    opacity: f32,
    thickness: f32,
    ridges: f32,
    grain_fill: f32,
    grain_response: f32,
    flow: f32,
    pickup: f32,
    lift: f32,
    wetness: f32,
    tint: f32,
    wet_edge: f32,
    depth: f32,
    /// The stroke's id, for the canvas's id field.
    stroke: u64,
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

impl BrushModel for Bristle {
    fn name(&self) -> &'static str {
        "bristle"
    }

    fn description(&self) -> &'static str {
        "hairy brush: per-bristle load and depletion, pressure spread, lag and splay, grain"
    }

    fn prepare(&self, stroke: &Stroke, params: &BrushParams) -> Box<dyn PreparedStroke> {
        Box::new(prepare::prepare(stroke, params))
    }

    fn prepared_bytes(
        &self,
        params: &BrushParams,
        points: usize,
        width: f32,
        length: f32,
    ) -> usize {
        // The tables `prepare` keeps: the path, a cut per segment, the arc-length
        // samples, the hair groups, a tone per hair and the tone levels.
        let (samples, hairs) = prepare::table_sizes(params, width, length);
        std::mem::size_of::<PreparedBristle>()
            + crate::brush::geometry::PathFrame::heap_bytes(points)
            + (points + 1) * std::mem::size_of::<f32>()
            + samples * std::mem::size_of::<Sample>()
            + (hairs.div_ceil(LANES) + 1) * std::mem::size_of::<HairLanes>()
            + (hairs + 1) * std::mem::size_of::<f32>()
            + TONE_LEVELS * std::mem::size_of::<[f32; BANDS]>()
    }
}

impl PreparedStroke for PreparedBristle {
    fn bounds(&self) -> (i32, i32, i32, i32) {
        self.bounds
    }

    fn paint(&self, canvas: &mut Canvas) {
        crate::simd::dispatch(kernel::Paint {
            stroke: self,
            canvas,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brush::params::PARAMS;
    use proptest::prelude::*;

    use crate::strokes::StrokePoint;
    use glam::Vec2;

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
        v.extend(c.stroke.iter().map(|&x| x as u32));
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
