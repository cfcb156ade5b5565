//! Projected brush strokes.
//!
//! A [`Stroke`] is what every paint back end consumes, gathered per frame in a
//! [`StrokeStream`](crate::stream::StrokeStream) in painting order (far to near). A
//! stroke is pure 2D data in canvas pixels, plus the depth it came from, a stable
//! identity and the index of its brush in the stream's brush table. It knows nothing
//! about meshes or cameras, nor about brushes beyond that index, and nothing here
//! paints: that is the brush's job.
//!
//! Coordinates are canvas pixels with the origin at the top-left corner and y pointing
//! down, pixel centres at half-integers (the pixel `(0, 0)` covers `[0,1)×[0,1)`).
//!
//! These types are all a back end sees. Building them needs the 3D side, and lives in
//! this module's parts, which [`crate::render`] calls once per frame:
//!
//! - `build` turns one particle on its frame's mesh into a stroke: it orients and bends
//!   the path in the surface's tangent plane ([`surface_direction`]), projects it, and
//!   culls or fades it by view, facing and depth;
//! - `trace` walks a `follow_surface` stroke's path over the mesh, across triangle edges,
//!   so that the path bends with the surface;
//! - `lighting` colours it: ambient, Lambert and Blinn–Phong per particle, rounded to
//!   8-bit sRGB ([`quantize`]) so that every back end sees the same colour;
//! - `motion` gives the screen-space motion of the surface under each pixel to the next
//!   frame (the EXR motion pass), from the same surface points and projection.
//!
//! - `background` lays the painted background's strokes (`[background.paint]`) in
//!   canvas space, on a plane at infinity, keyed per stroke.
//!
//! Ordering ([`sort_in_layers`]) is here too, so that a frame's strokes are in painting
//! order before any back end sees them.

mod background;
mod build;
mod direction;
mod lighting;
mod motion;
mod trace;

pub(crate) use background::background_strokes;
pub(crate) use build::{Cull, StrokeContext};
pub use direction::surface_direction;
pub use lighting::quantize;
pub(crate) use lighting::Lighting;
pub(crate) use motion::motion_field;
pub use trace::{trace, TraceSpec};

use glam::Vec2;
use rayon::slice::ParallelSliceMut;

/// A stable stroke identity: the layer tag in the top 16 bits (0 for an object without
/// layers), the object index in the next 16, the particle index within the object's
/// layer in the low 32 bits. It never depends on scheduling.
pub type StrokeId = u64;

/// Builds the [`StrokeId`] of particle `particle` of object `object` (an object without
/// layers).
pub fn stroke_id(object: u32, particle: u32) -> StrokeId {
    ((object as u64) << 32) | particle as u64
}

/// Builds the [`StrokeId`] of particle `particle` of the layer with tag `layer`
/// ([`crate::scene::layer_tag`] of its name; 0 for an object without layers, which gives
/// [`stroke_id`]) of object `object` (below 2¹⁶).
pub fn stroke_id_in_layer(object: u32, layer: u16, particle: u32) -> StrokeId {
    ((layer as u64) << 48) | (((object & 0xffff) as u64) << 32) | particle as u64
}

/// The object index of stroke `id`.
pub fn id_object(id: StrokeId) -> u32 {
    ((id >> 32) & 0xffff) as u32
}

/// The layer tag of stroke `id` (0 for an object without layers).
pub fn id_layer(id: StrokeId) -> u16 {
    (id >> 48) as u16
}

/// One point of a stroke's path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StrokePoint {
    /// Position in canvas pixels (origin top-left, y down).
    pub pos: Vec2,
    /// Brush pressure, 0 (barely touching) to 1 (full pressure).
    pub pressure: f32,
    /// Sideways tilt of the brush, -1 (full tilt to the stroke's left) to 1 (right).
    /// 0 is upright.
    pub tilt: f32,
}

/// A projected brush stroke, ready to paint.
#[derive(Clone, Debug, PartialEq)]
pub struct Stroke {
    /// Stable identity (see [`stroke_id`]); also breaks depth ties.
    pub id: StrokeId,
    /// The path, at least one point. Consecutive points may coincide.
    pub points: Vec<StrokePoint>,
    /// Full brush width at pressure 1, in canvas pixels.
    pub width: f32,
    /// Paint colour as linear-light RGB reflectance in `[0, 1]`, after per-particle lighting.
    pub color: [f32; 3],
    /// Opacity multiplier in `[0, 1]`, used to fade strokes in and out.
    pub opacity: f32,
    /// Camera-space depth of the stroke's anchor point, in scene units (larger is farther).
    pub depth: f32,
    /// Index of the brush preset in the frame's brush table.
    pub brush: usize,
    /// Seed for the brush's own random variation (bristle loads and so on).
    pub seed: u64,
}

impl Stroke {
    /// An empty stroke, only to fill a slot while strokes are being moved.
    fn placeholder() -> Stroke {
        Stroke {
            id: 0,
            points: Vec::new(),
            width: 0.0,
            color: [0.0; 3],
            opacity: 0.0,
            depth: 0.0,
            brush: 0,
            seed: 0,
        }
    }

    /// Total path length in pixels.
    pub fn length(&self) -> f32 {
        self.points
            .windows(2)
            .map(|w| w[0].pos.distance(w[1].pos))
            .sum()
    }

    /// Conservative pixel bounds `(x0, y0, x1, y1)` (inclusive-exclusive) of everything the
    /// stroke may touch, given a footprint radius of `reach` pixels around the path.
    pub fn bounds(&self, reach: f32) -> (i32, i32, i32, i32) {
        let mut lo = Vec2::splat(f32::INFINITY);
        let mut hi = Vec2::splat(f32::NEG_INFINITY);
        for p in &self.points {
            lo = lo.min(p.pos);
            hi = hi.max(p.pos);
        }
        (
            (lo.x - reach).floor() as i32,
            (lo.y - reach).floor() as i32,
            (hi.x + reach).ceil() as i32 + 1,
            (hi.y + reach).ceil() as i32 + 1,
        )
    }
}

/// Sorts strokes into painting order in global passes: every stroke whose `pass` is
/// lowest first, then the next pass, each pass sorted by [`sort_in_layers`]. With every
/// stroke in one pass this is [`sort_in_layers`].
pub fn sort_in_passes(strokes: &mut Vec<Stroke>, pass: impl Fn(&Stroke) -> i64, bucket: f32) {
    let first = strokes.first().map(&pass);
    if strokes.iter().all(|s| Some(pass(s)) == first) {
        sort_in_layers(strokes, bucket);
        return;
    }
    let mut passes: std::collections::BTreeMap<i64, Vec<Stroke>> = Default::default();
    for s in strokes.drain(..) {
        passes.entry(pass(&s)).or_default().push(s);
    }
    for (_, mut p) in passes {
        sort_in_layers(&mut p, bucket);
        strokes.append(&mut p);
    }
}

/// Sorts strokes into painting order: far to near, ties broken by id.
/// (A stable sort, on all cores: the order does not depend on the thread count.)
pub fn sort_far_to_near(strokes: &mut [Stroke]) {
    strokes.par_sort_by(|a, b| b.depth.total_cmp(&a.depth).then(a.id.cmp(&b.id)));
}

/// Sorts strokes far to near by depth plus a fixed per-stroke priority offset of up to
/// `bucket` scene units.
///
/// Exact depth sorting makes overlapping strokes whose depths are nearly equal (on a
/// surface that faces the camera) trade places whenever the camera moves a little: their
/// depth difference hovers around zero and keeps changing sign, and the strokes "pop".
/// Here a stroke's sort key is `depth + bucket · u`, with `u` in `[0, 1)` fixed per stroke
/// (from its seed, so constant over frames). Two strokes swap only when their depth
/// difference crosses `bucket · (u₁ − u₂)`, a threshold that is different for every pair
/// and rarely near zero, so small camera moves reorder far fewer overlapping pairs, while
/// surfaces more than `bucket` apart still occlude each other correctly. Ties break by id.
/// With `bucket = 0` this is [`sort_far_to_near`].
pub fn sort_in_layers(strokes: &mut [Stroke], bucket: f32) {
    if !(bucket > 0.0) {
        sort_far_to_near(strokes);
        return;
    }
    let key = |s: &Stroke| {
        let u = (s.seed >> 40) as f64 / (1u64 << 24) as f64;
        s.depth as f64 + bucket as f64 * u
    };
    // Each key once, and the strokes moved once: sort (key, id, index) triples, then
    // apply the permutation. The index breaks the last ties, so the order is the stable
    // sort's, whichever threads sort which part.
    let mut order: Vec<(f64, StrokeId, usize)> = strokes
        .iter()
        .enumerate()
        .map(|(i, s)| (key(s), s.id, i))
        .collect();
    order.par_sort_unstable_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    let mut taken: Vec<Option<Stroke>> = strokes
        .iter_mut()
        .map(|s| Some(std::mem::replace(s, Stroke::placeholder())))
        .collect();
    for (dst, &(_, _, i)) in strokes.iter_mut().zip(&order) {
        *dst = taken[i].take().expect("each index once");
    }
}
