//! The canvas: per-pixel paint state.
//!
//! A [`Canvas`] is a rectangle of the full frame canvas: the whole frame for the
//! single-threaded reference path, or one tile for the parallel compositor. Every field
//! is an `ndarray` indexed `[row, column]` in the rectangle's local coordinates; brushes
//! address pixels by absolute canvas coordinates through [`Canvas::index`], so a brush
//! paints the same values whichever tile it lands in. The grain is a procedural function
//! of absolute coordinates ([`grain`]), so it too agrees between tiles.
//!
//! Pigment is stored as Kubelka–Munk `K/S` per spectral band (see [`crate::pigment`]),
//! so that mixing is a linear interpolation per band. [`Canvas::lay`] is the one place
//! paint meets paint: the brush's paint is first contaminated by the wet paint under it
//! (pickup), then mixed into the wet paint it reaches in proportion to the volumes
//! (pigment mixing: blue into wet yellow greens), and the film then covers the pixel by
//! its coverage with an optical blend that follows the CIELAB line from what was there
//! to the paint. Dry paint and bare ground are only covered, never mixed; a thin film
//! covers rather than mixes.
//!
//! The canvas does not know about strokes or brushes. It stores paint and mixes it; it
//! must never read a pixel outside its own rectangle, and a pixel's update depends only
//! on that pixel's prior state and the values handed in.

pub mod grain;
pub mod plate;

use ndarray::{s, Array2, Array3};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

pub use grain::{grain_at, GrainConfig, GrainKind};
pub use plate::{Plate, PlateImage};

use crate::pigment::{blend_optical, rgb_of_ks, Pigment, BANDS};

/// Volume (height units) that stands in for the brush's own paint when weighing it
/// against wet paint, so that thin films still mix a little into wet paint.
const MIX_FILM: f32 = 0.05;

/// The [`Canvas::stroke`] value of a pixel no stroke has painted (a stroke's id, a
/// [`crate::strokes::StrokeId`], is never this: it would be layer tag `0xffff`, which
/// no layer has, or object and particle `u32::MAX`).
pub const NO_STROKE: u64 = u64::MAX;

/// Canvas appearance before any paint lands.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CanvasConfig {
    /// Ground colour as linear RGB reflectance in `[0, 1]`. Default: a warm off-white
    /// primer `[0.80, 0.76, 0.68]`.
    pub ground: [f32; 3],
    /// The canvas or paper grain. Default: a 4 px weave of strength 0.6.
    pub grain: GrainConfig,
    /// Objects to keep a matte for ([`Canvas::mattes`]): strokes of object `k <
    /// mattes` add to matte `k`. Set by the renderer for `--passes mattes`, never read
    /// from a file. Default: 0 (no mattes, no memory).
    #[serde(skip)]
    pub mattes: usize,
    /// Keep each pixel's stroke id ([`Canvas::stroke`]) for the `id` passes. Set by the
    /// renderer for `--passes id`, never read from a file. Default: `false` (the field
    /// is empty and costs no memory or time).
    #[serde(skip)]
    pub stroke_ids: bool,
    /// A background plate under the paint (`[background]`), replacing `ground` pixel by
    /// pixel. Set by the renderer, never read from a file. Default: none.
    #[serde(skip)]
    pub plate: Option<std::sync::Arc<Plate>>,
}

impl CanvasConfig {
    /// The shape of [`Canvas::stroke`] for a `shape` canvas: the same, or `[0, 0]` when
    /// no stroke ids are kept.
    pub fn stroke_shape(&self, shape: (usize, usize)) -> (usize, usize) {
        if self.stroke_ids {
            shape
        } else {
            (0, 0)
        }
    }
}

impl Default for CanvasConfig {
    fn default() -> Self {
        CanvasConfig {
            ground: [0.80, 0.76, 0.68],
            grain: GrainConfig::default(),
            mattes: 0,
            stroke_ids: false,
            plate: None,
        }
    }
}

/// One paint deposit at one pixel, as a brush model hands it to the canvas.
#[derive(Clone, Copy, Debug)]
pub struct Deposit {
    /// Paint colour.
    pub pigment: Pigment,
    /// Opacity of the deposited film at this pixel, `[0, 1]`.
    pub coverage: f32,
    /// Paint volume added, in height units (1.0 is a thick impasto ridge).
    pub volume: f32,
    /// Camera depth of the stroke, for the Z pass.
    pub depth: f32,
}

/// A full description of what a brush does to one pixel; see [`Canvas::lay`].
#[derive(Clone, Copy, Debug)]
pub struct Lay<'a> {
    /// `K/S` of the paint the brush carries (its load colour).
    pub ks: &'a [f32; BANDS],
    /// Coverage (opacity) of the brush's contact at this pixel, `[0, 1]`.
    pub coverage: f32,
    /// Paint volume added, in height units.
    pub volume: f32,
    /// Share of the wet paint under the brush that contaminates the brush's paint before
    /// it is laid, `[0, 1]` (scaled by the pixel's wetness).
    pub pickup: f32,
    /// Share of the wet paint volume under the brush that the brush lifts away, `[0, 1]`
    /// (scaled by pickup, wetness and coverage).
    pub lift: f32,
    /// Wetness of the freshly laid paint, `[0, 1]`.
    pub wetness: f32,
    /// Share of the brush's own colour in the paint it lays, `[0, 1]`: below 1, the
    /// paint at the pixel stands in for the rest, as if picked up whatever its
    /// wetness (a blender). 1 for every brush that lays its own colour.
    pub tint: f32,
    /// Camera depth of the stroke.
    pub depth: f32,
    /// The laying stroke's [`crate::strokes::StrokeId`], for the id passes;
    /// [`NO_STROKE`] for paint of no stroke (a bare [`Deposit`]).
    pub stroke: u64,
}

/// A laid film's colour before its optical blend (see [`CanvasFields::lay_film`]).
#[derive(Clone, Copy, Debug)]
pub struct Film {
    /// `K/S` of the pixel before the film.
    pub under: [f32; BANDS],
    /// `K/S` of the film's paint after mixing into the wet paint there.
    pub mixed: [f32; BANDS],
    /// The film's coverage, `(0, 1]`.
    pub coverage: f32,
}

/// Bytes a canvas holds per pixel with `mattes` object mattes: the pigment bands and
/// six scalar fields (volume, wetness, height, grain, coverage, depth), `f32` each, the
/// `u64` stroke id and the mattes, `f32` each.
pub const fn bytes_per_pixel(mattes: usize) -> usize {
    4 * (BANDS + 6) + 8 + 4 * mattes
}

/// The grain of the rectangle `(x0, y0, w, h)` at absolute coordinates, rows in parallel
/// (each value is [`grain_at`] of its pixel, so the result does not depend on threads).
pub fn grain_field(cfg: &GrainConfig, (x0, y0, w, h): (i32, i32, usize, usize)) -> Array2<f32> {
    let mut g = Array2::zeros((h, w));
    if let Some(flat) = g.as_slice_mut() {
        flat.par_chunks_mut(w.max(1))
            .enumerate()
            .for_each(|(r, row)| {
                grain::grain_row(cfg, x0, y0 + r as i32, row);
            });
    }
    g
}

/// Flat slices of a [`Canvas`]'s fields (see [`Canvas::fields`]), so that a brush's
/// inner loop checks the layout once per stroke rather than once per pixel. Pixel `i` is
/// local `(i / width, i % width)`.
pub struct CanvasFields<'a> {
    /// Rectangle width in pixels.
    pub width: usize,
    /// Grain height per pixel.
    pub grain: &'a [f32],
    /// `K/S` per band, `BANDS` values per pixel.
    pub pigment: &'a mut [f32],
    /// Paint volume.
    pub volume: &'a mut [f32],
    /// Wetness.
    pub wetness: &'a mut [f32],
    /// Paint height.
    pub height: &'a mut [f32],
    /// Coverage.
    pub coverage: &'a mut [f32],
    /// Depth.
    pub depth: &'a mut [f32],
    /// Stroke ids; empty when the canvas keeps none.
    pub stroke: &'a mut [u64],
    /// Mattes, `objects` values per pixel.
    pub mattes: &'a mut [f32],
    /// Mattes per pixel (0: none kept).
    pub objects: usize,
}

impl CanvasFields<'_> {
    /// [`Canvas::lay`] at flat pixel index `i`. Always inlined, so a brush's AVX2 build
    /// of its paint loop (see [`crate::simd`]) mixes the bands with its wider lanes.
    #[inline(always)]
    pub fn lay(&mut self, i: usize, l: &Lay) {
        if let Some(film) = self.lay_film(i, l) {
            let ks = if film.coverage < 1.0 {
                blend_optical(&film.under, &film.mixed, film.coverage)
            } else {
                film.mixed
            };
            self.set_pigment(i, &ks);
        }
    }

    /// Sets the `K/S` of flat pixel `i`.
    #[inline(always)]
    pub fn set_pigment(&mut self, i: usize, ks: &[f32; BANDS]) {
        self.pigment[i * BANDS..i * BANDS + BANDS].copy_from_slice(ks);
    }

    /// Every part of [`CanvasFields::lay`] but the last: the volume, height, wetness,
    /// coverage and depth are updated, and the pixel's new colour is returned as the
    /// film's parts, for the caller to blend ([`blend_optical`] where the coverage is
    /// below 1, else the mixed paint) and store with [`CanvasFields::set_pigment`]
    /// (a brush blends eight pixels at once). `None`, and nothing changed, where the
    /// coverage is not positive.
    #[inline(always)]
    pub fn lay_film(&mut self, i: usize, l: &Lay) -> Option<Film> {
        let a = if l.coverage > 0.0 {
            l.coverage.min(1.0)
        } else {
            return None;
        };
        let v = if l.volume > 0.0 {
            l.volume.min(1e6)
        } else {
            0.0
        };
        let wet = self.wetness[i];
        self.wetness[i] = wet + (l.wetness.clamp(0.0, 1.0) - wet) * a;
        let vol = self.volume[i];
        let pk = l.pickup.clamp(0.0, 1.0) * wet;
        // The brush's paint mixes into the wet paint under it by volume (pigment
        // mixing, in `K/S`); the film then covers the pixel by its coverage `a`, an
        // optical blend in CIELAB terms, so thin paint moves along the line between the
        // two colours and never swings to a third hue.
        // Only the wet paint a brush stroke's own film can reach mixes (at most as much
        // as the new volume), and only as much as the film is opaque: a thin, broken
        // film (coverage `a` < 1) covers rather than mixes, so its edge does not turn
        // the paint under it a third hue.
        let reach = (vol * wet).min(v);
        let share = 1.0 - (1.0 - (v + MIX_FILM) / (v + reach + MIX_FILM)) * a;
        let lifted = vol * l.lift.clamp(0.0, 1.0) * pk * a;
        self.volume[i] = (vol - lifted).max(0.0) + v;
        self.height[i] = (self.height[i] - lifted).max(0.0) + v;
        let under: [f32; BANDS] = self.pigment[i * BANDS..i * BANDS + BANDS]
            .try_into()
            .expect("BANDS values per pixel");
        // What of the pixel's paint the brush's paint takes on before it is laid: the
        // wet paint it picks up and, below a full `tint`, the rest.
        let pk = if l.tint < 1.0 {
            1.0 - (1.0 - pk) * l.tint.clamp(0.0, 1.0)
        } else {
            pk
        };
        // Mixed on copies, so that the compiler sees no aliasing between the brush's
        // load and the cell and mixes the bands as one vector; the same operations per
        // band.
        let load = *l.ks;
        let mut mix = under;
        if pk == 0.0 {
            // No pickup (the stamp, or a dry pixel): `carried` is exactly `load`.
            for (px, &load) in mix.iter_mut().zip(&load) {
                let under = *px;
                *px = under + (load - under) * share;
            }
        } else {
            for (px, &load) in mix.iter_mut().zip(&load) {
                let under = *px;
                let carried = load + (under - load) * pk;
                *px = under + (carried - under) * share;
            }
        }
        let cov = self.coverage[i];
        self.coverage[i] = cov + (1.0 - cov) * a;
        if self.objects > 0 {
            // Each object's share of the alpha: the film covers every share by `a` and
            // adds `a` to its own object's, as coverage accumulates.
            let m = &mut self.mattes[i * self.objects..(i + 1) * self.objects];
            for v in m.iter_mut() {
                *v *= 1.0 - a;
            }
            if let Some(v) = m.get_mut(crate::strokes::id_object(l.stroke) as usize) {
                *v += a;
            }
        }
        let depth = &mut self.depth[i];
        if (a >= 0.5 || *depth == f32::INFINITY) && l.depth.is_finite() {
            *depth = l.depth;
            if let Some(s) = self.stroke.get_mut(i) {
                *s = l.stroke;
            }
        }
        Some(Film {
            under,
            mixed: mix,
            coverage: a,
        })
    }
}

/// Sets every pixel of `pigment` (`BANDS` values per pixel, rows of `cols` pixels from
/// absolute `(x0, y0)` of a `full` canvas) to the ground colour of `config`: its plate's
/// colour there, or the flat ground.
fn fill_ground(
    config: &CanvasConfig,
    (x0, y0, cols): (i32, i32, usize),
    full: (u32, u32),
    pigment: &mut [f32],
) {
    if let Some(plate) = &config.plate {
        for (i, cell) in pigment.chunks_exact_mut(BANDS).enumerate() {
            let x = x0 as f32 + (i % cols.max(1)) as f32 + 0.5;
            let y = y0 as f32 + (i / cols.max(1)) as f32 + 0.5;
            let c = plate.color_at(x, y, full.0, full.1);
            cell.copy_from_slice(Pigment::from_linear_rgb(c).ks());
        }
        return;
    }
    let ground = *Pigment::from_linear_rgb(config.ground).ks();
    for cell in pigment.chunks_exact_mut(BANDS) {
        cell.copy_from_slice(&ground);
    }
}

/// A rectangle of paint state.
#[derive(Clone, Debug)]
pub struct Canvas {
    /// Absolute x of the rectangle's left column.
    pub x0: i32,
    /// Absolute y of the rectangle's top row.
    pub y0: i32,
    /// Full frame canvas width in pixels (not the rectangle's).
    pub full_width: u32,
    /// Full frame canvas height in pixels.
    pub full_height: u32,
    /// Wet paint colour per pixel as Kubelka–Munk `K/S` per spectral band, shape
    /// `[h, w, BANDS]` (standard layout). Use [`Canvas::pigment_at`] to read a colour.
    pub pigment: Array3<f32>,
    /// Paint volume per pixel (height units).
    pub volume: Array2<f32>,
    /// Workable fraction of the paint, `[0, 1]`.
    pub wetness: Array2<f32>,
    /// Paint height, for impasto lighting (height units, without the grain).
    pub height: Array2<f32>,
    /// Canvas grain height in `[0, 1]`, peaks at 1 (see [`grain`]).
    pub grain: Array2<f32>,
    /// Paint coverage (alpha), `[0, 1]`.
    pub coverage: Array2<f32>,
    /// Camera depth of the last paint laid at each pixel; `f32::INFINITY` where bare.
    pub depth: Array2<f32>,
    /// The [`crate::strokes::StrokeId`] of the stroke whose depth `depth` holds (the
    /// last one to cover the pixel at least half, or the first to touch it);
    /// [`NO_STROKE`] where bare or painted by no stroke. Empty (shape `[0, 0]`) unless
    /// [`CanvasConfig::stroke_ids`] asks for it.
    pub stroke: Array2<u64>,
    /// Per object `k` (of [`CanvasConfig::mattes`]), the share of `coverage` its
    /// strokes' paint holds, shape `[h, w, mattes]`: a film of coverage `a` multiplies
    /// every share by `1 - a` and adds `a` to its object's, so the shares add up to the
    /// coverage. Paint of no stroke adds to none.
    pub mattes: Array3<f32>,
}

impl Canvas {
    /// A fresh rectangle `(x0, y0, w, h)` of a `full_width × full_height` canvas: the
    /// ground colour everywhere, the grain evaluated at absolute coordinates.
    pub fn new_region(
        config: &CanvasConfig,
        (x0, y0, w, h): (i32, i32, usize, usize),
        full_width: u32,
        full_height: u32,
    ) -> Canvas {
        let grain = grain_field(&config.grain, (x0, y0, w, h));
        Canvas::with_grain(config, (x0, y0), grain, full_width, full_height)
    }

    /// A fresh rectangle at `(x0, y0)` whose grain is `grain` (shape `[h, w]`), which
    /// must be what [`grain_field`] gives for that rectangle; for tiles cut from a grain
    /// computed once per frame.
    pub fn with_grain(
        config: &CanvasConfig,
        (x0, y0): (i32, i32),
        grain: Array2<f32>,
        full_width: u32,
        full_height: u32,
    ) -> Canvas {
        let (h, w) = grain.dim();
        let mut pigment = Array3::zeros((h, w, BANDS));
        if let Some(px) = pigment.as_slice_mut() {
            fill_ground(config, (x0, y0, w), (full_width, full_height), px);
        }
        Canvas {
            x0,
            y0,
            full_width,
            full_height,
            pigment,
            volume: Array2::zeros((h, w)),
            wetness: Array2::zeros((h, w)),
            height: Array2::zeros((h, w)),
            grain,
            coverage: Array2::zeros((h, w)),
            depth: Array2::from_elem((h, w), f32::INFINITY),
            stroke: Array2::from_elem(config.stroke_shape((h, w)), NO_STROKE),
            mattes: Array3::zeros((h, w, config.mattes)),
        }
    }

    /// A canvas of no pixels at the origin (a placeholder whose memory is none).
    pub fn empty() -> Canvas {
        Canvas {
            x0: 0,
            y0: 0,
            full_width: 0,
            full_height: 0,
            pigment: Array3::zeros((0, 0, BANDS)),
            volume: Array2::zeros((0, 0)),
            wetness: Array2::zeros((0, 0)),
            height: Array2::zeros((0, 0)),
            grain: Array2::zeros((0, 0)),
            coverage: Array2::zeros((0, 0)),
            depth: Array2::zeros((0, 0)),
            stroke: Array2::zeros((0, 0)),
            mattes: Array3::zeros((0, 0, 0)),
        }
    }

    /// Makes this canvas what [`Canvas::with_grain`] would give for `grain` at
    /// `(x0, y0)`, reusing its memory when the size matches (a tile of the last frame,
    /// say), so that no page is mapped and zeroed again. Every value is overwritten.
    pub fn reset_with_grain(
        &mut self,
        config: &CanvasConfig,
        (x0, y0): (i32, i32),
        grain: ndarray::ArrayView2<f32>,
        full_width: u32,
        full_height: u32,
    ) {
        let shape = grain.dim();
        let mattes = (shape.0, shape.1, config.mattes);
        if !(self.paint_has_shape(shape)
            && self.grain.dim() == shape
            && self.stroke.dim() == config.stroke_shape(shape)
            && self.mattes.dim() == mattes)
        {
            *self = Canvas::with_grain(config, (x0, y0), grain.to_owned(), full_width, full_height);
            return;
        }
        fill_ground(
            config,
            (x0, y0, shape.1),
            (full_width, full_height),
            self.pigment
                .as_slice_mut()
                .expect("canvas fields are in standard layout"),
        );
        self.volume.fill(0.0);
        self.wetness.fill(0.0);
        self.height.fill(0.0);
        self.coverage.fill(0.0);
        self.depth.fill(f32::INFINITY);
        self.stroke.fill(NO_STROKE);
        self.mattes.fill(0.0);
        self.grain.assign(&grain);
        (self.x0, self.y0) = (x0, y0);
        (self.full_width, self.full_height) = (full_width, full_height);
    }

    /// Whether every paint field (all but the grain and the optional stroke ids and
    /// mattes) has the shape `(rows, cols)`, so that a canvas of that size can reuse this
    /// one's memory.
    pub fn paint_has_shape(&self, shape: (usize, usize)) -> bool {
        self.pigment.dim() == (shape.0, shape.1, BANDS)
            && [
                &self.volume,
                &self.wetness,
                &self.height,
                &self.coverage,
                &self.depth,
            ]
            .iter()
            .all(|f| f.dim() == shape)
    }

    /// The whole frame canvas.
    pub fn new(config: &CanvasConfig, width: u32, height: u32) -> Canvas {
        Canvas::new_region(
            config,
            (0, 0, width as usize, height as usize),
            width,
            height,
        )
    }

    /// Rectangle width in pixels.
    pub fn width(&self) -> usize {
        self.volume.ncols()
    }

    /// Rectangle height in pixels.
    pub fn height_px(&self) -> usize {
        self.volume.nrows()
    }

    /// Absolute pixel bounds `(x0, y0, x1, y1)`, exclusive at the high end.
    pub fn bounds(&self) -> (i32, i32, i32, i32) {
        (
            self.x0,
            self.y0,
            self.x0 + self.width() as i32,
            self.y0 + self.height_px() as i32,
        )
    }

    /// Local `[row, col]` of absolute pixel `(x, y)`, or `None` outside the rectangle.
    #[inline]
    pub fn index(&self, x: i32, y: i32) -> Option<(usize, usize)> {
        let (lx, ly) = (x as i64 - self.x0 as i64, y as i64 - self.y0 as i64);
        if lx < 0 || ly < 0 || lx as usize >= self.width() || ly as usize >= self.height_px() {
            None
        } else {
            Some((ly as usize, lx as usize))
        }
    }

    /// The `K/S` spectrum at local `(row, col)`.
    #[inline]
    pub fn ks_at(&self, r: usize, c: usize) -> [f32; BANDS] {
        let i = (r * self.width() + c) * BANDS;
        let px = self.pigment.as_slice().expect("standard layout");
        let mut out = [0.0; BANDS];
        out.copy_from_slice(&px[i..i + BANDS]);
        out
    }

    /// The paint colour at local `(row, col)`.
    pub fn pigment_at(&self, r: usize, c: usize) -> Pigment {
        Pigment::from_ks(self.ks_at(r, c))
    }

    /// Linear RGB of the paint (or ground) at local `(row, col)`.
    pub fn rgb_at(&self, r: usize, c: usize) -> [f32; 3] {
        rgb_of_ks(&self.ks_at(r, c))
    }

    /// Lays `d` onto absolute pixel `(x, y)` as fresh, fully wet paint with no pickup;
    /// ignored outside the rectangle.
    pub fn deposit(&mut self, x: i32, y: i32, d: &Deposit) {
        let Some((r, c)) = self.index(x, y) else {
            return;
        };
        self.lay(
            r,
            c,
            &Lay {
                ks: d.pigment.ks(),
                coverage: d.coverage,
                volume: d.volume,
                pickup: 0.0,
                lift: 0.0,
                wetness: 1.0,
                tint: 1.0,
                depth: d.depth,
                stroke: NO_STROKE,
            },
        );
    }

    /// The paint model for one pixel at local `(r, c)` (which must be inside):
    ///
    /// 1. pickup: the brush's paint becomes `load + (under - load) · k` with
    ///    `k = pickup · wetness`, or `1 - (1 - pickup · wetness) · tint` below a full
    ///    `tint`;
    /// 2. mix: the brush's paint mixes into the wet paint there by volume, in `K/S`,
    ///    with share `1 - (1 - (v + F) / (v + min(V·W, v) + F)) · a` (`v` new volume,
    ///    `V·W` wet volume there, `F` a thin-film constant, `a` the coverage): only the
    ///    wet paint the film can reach mixes, and a thin film covers rather than mixes;
    ///    then the film covers the pixel by its coverage `a` with an optical blend
    ///    ([`crate::pigment::blend_optical`]), along the CIELAB line between the two;
    /// 3. lift: the brush removes `lift · pickup · wetness · coverage` of the volume and
    ///    height there, then adds `v` to both;
    /// 4. wetness moves toward the new paint's wetness, coverage accumulates as
    ///    `a + (1 - a) · coverage`, and depth, with the stroke id, is replaced where
    ///    the new film is at least half opaque (or the pixel was bare).
    #[inline]
    pub fn lay(&mut self, r: usize, c: usize, l: &Lay) {
        let i = r * self.width() + c;
        self.fields().lay(i, l);
    }

    /// Flat views of every field, for a brush's inner loop: index `r * width + c`.
    pub fn fields(&mut self) -> CanvasFields<'_> {
        let width = self.width();
        let flat = "canvas fields are in standard layout";
        CanvasFields {
            width,
            grain: self.grain.as_slice().expect(flat),
            pigment: self.pigment.as_slice_mut().expect(flat),
            volume: self.volume.as_slice_mut().expect(flat),
            wetness: self.wetness.as_slice_mut().expect(flat),
            height: self.height.as_slice_mut().expect(flat),
            coverage: self.coverage.as_slice_mut().expect(flat),
            depth: self.depth.as_slice_mut().expect(flat),
            stroke: self.stroke.as_slice_mut().expect(flat),
            objects: self.mattes.dim().2,
            mattes: self.mattes.as_slice_mut().expect(flat),
        }
    }

    /// Copies `tile`'s pixels into this canvas at the tile's position (the overlap only).
    pub fn blit(&mut self, tile: &Canvas) {
        let (ax0, ay0, ax1, ay1) = self.bounds();
        let (bx0, by0, bx1, by1) = tile.bounds();
        let (x0, y0, x1, y1) = (ax0.max(bx0), ay0.max(by0), ax1.min(bx1), ay1.min(by1));
        if x0 >= x1 || y0 >= y1 {
            return;
        }
        let dst = s![
            (y0 - ay0) as usize..(y1 - ay0) as usize,
            (x0 - ax0) as usize..(x1 - ax0) as usize
        ];
        let src = s![
            (y0 - by0) as usize..(y1 - by0) as usize,
            (x0 - bx0) as usize..(x1 - bx0) as usize
        ];
        self.volume.slice_mut(dst).assign(&tile.volume.slice(src));
        self.wetness.slice_mut(dst).assign(&tile.wetness.slice(src));
        self.height.slice_mut(dst).assign(&tile.height.slice(src));
        self.grain.slice_mut(dst).assign(&tile.grain.slice(src));
        self.coverage
            .slice_mut(dst)
            .assign(&tile.coverage.slice(src));
        self.depth.slice_mut(dst).assign(&tile.depth.slice(src));
        if self.stroke.dim() == self.depth.dim() && tile.stroke.dim() == tile.depth.dim() {
            self.stroke.slice_mut(dst).assign(&tile.stroke.slice(src));
        }
        let dst3 = s![
            (y0 - ay0) as usize..(y1 - ay0) as usize,
            (x0 - ax0) as usize..(x1 - ax0) as usize,
            ..
        ];
        let src3 = s![
            (y0 - by0) as usize..(y1 - by0) as usize,
            (x0 - bx0) as usize..(x1 - bx0) as usize,
            ..
        ];
        self.pigment
            .slice_mut(dst3)
            .assign(&tile.pigment.slice(src3));
        if self.mattes.dim().2 == tile.mattes.dim().2 {
            self.mattes.slice_mut(dst3).assign(&tile.mattes.slice(src3));
        }
    }

    /// The unshaded paint colour as an 8-bit sRGB image (a preview; impasto lighting
    /// lives in [`crate::shade`]).
    pub fn to_srgb8(&self) -> image::RgbImage {
        let (w, h) = (self.width(), self.height_px());
        let mut img = image::RgbImage::new(w as u32, h as u32);
        for (x, y, px) in img.enumerate_pixels_mut() {
            let rgb = self.rgb_at(y as usize, x as usize);
            *px = image::Rgb(rgb.map(crate::color::linear_to_srgb8));
        }
        img
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ground_and_grain_agree_between_region_and_whole() {
        let cfg = CanvasConfig::default();
        let whole = Canvas::new(&cfg, 40, 30);
        let tile = Canvas::new_region(&cfg, (13, 7, 10, 9), 40, 30);
        for r in 0..9 {
            for c in 0..10 {
                assert_eq!(tile.grain[[r, c]], whole.grain[[r + 7, c + 13]]);
            }
        }
        let g = whole.rgb_at(3, 3);
        assert!(
            g.iter().zip(cfg.ground).all(|(a, b)| (a - b).abs() < 1e-3),
            "{g:?}"
        );
    }

    #[test]
    fn tint_zero_keeps_the_colour_and_tint_one_is_the_loaded_colour() {
        let mut cv = Canvas::new(&CanvasConfig::default(), 2, 1);
        let ground = cv.ks_at(0, 0);
        let red = Pigment::from_linear_rgb([0.8, 0.01, 0.01]);
        for (c, tint) in [(0, 0.0), (1, 1.0)] {
            cv.lay(
                0,
                c,
                &Lay {
                    ks: red.ks(),
                    coverage: 1.0,
                    volume: 0.5,
                    pickup: 0.0,
                    lift: 0.0,
                    wetness: 1.0,
                    tint,
                    depth: 1.0,
                    stroke: 7,
                },
            );
        }
        let (kept, laid) = (cv.ks_at(0, 0), cv.ks_at(0, 1));
        for b in 0..BANDS {
            assert!(
                (kept[b] - ground[b]).abs() <= 1e-5 * ground[b].max(1.0),
                "{kept:?} {ground:?}"
            );
        }
        assert_eq!(laid, *red.ks());
        assert!(cv.volume[[0, 0]] > 0.0, "a tint-0 brush still lays volume");
    }

    #[test]
    fn wet_paint_mixes_dry_paint_is_covered() {
        let cfg = CanvasConfig {
            stroke_ids: true,
            ..CanvasConfig::default()
        };
        let mut cv = Canvas::new(&cfg, 2, 1);
        let yellow = Pigment::from_linear_rgb([0.8, 0.65, 0.02]);
        let blue = Pigment::from_linear_rgb([0.02, 0.05, 0.6]);
        for c in 0..2 {
            cv.lay(
                0,
                c,
                &Lay {
                    ks: yellow.ks(),
                    coverage: 1.0,
                    volume: 0.5,
                    pickup: 0.0,
                    lift: 0.0,
                    wetness: 1.0,
                    tint: 1.0,
                    depth: 1.0,
                    stroke: 7,
                },
            );
        }
        cv.wetness[[0, 1]] = 0.0;
        for c in 0..2 {
            cv.lay(
                0,
                c,
                &Lay {
                    ks: blue.ks(),
                    coverage: 1.0,
                    volume: 0.5,
                    pickup: 0.0,
                    lift: 0.0,
                    wetness: 1.0,
                    tint: 1.0,
                    depth: 0.5,
                    stroke: 7,
                },
            );
        }
        let wet = cv.rgb_at(0, 0);
        let dry = cv.rgb_at(0, 1);
        let h = crate::pigment::hue_degrees(wet);
        assert!((80.0..=160.0).contains(&h), "wet mix {wet:?} hue {h}");
        let b = blue.to_linear_rgb();
        assert!(
            dry.iter().zip(b).all(|(a, b)| (a - b).abs() < 1e-3),
            "{dry:?}"
        );
        assert_eq!(cv.volume[[0, 0]], 1.0);
        assert_eq!(cv.depth[[0, 0]], 0.5);
        assert_eq!(cv.stroke[[0, 0]], 7);
    }

    #[test]
    fn stroke_ids_are_kept_only_when_asked_for() {
        let paint = Pigment::from_linear_rgb([0.5, 0.2, 0.1]);
        let lay = Lay {
            ks: paint.ks(),
            coverage: 1.0,
            volume: 0.5,
            pickup: 0.0,
            lift: 0.0,
            wetness: 1.0,
            tint: 1.0,
            depth: 0.5,
            stroke: 7,
        };
        let mut plain = Canvas::new(&CanvasConfig::default(), 2, 1);
        plain.lay(0, 0, &lay);
        assert_eq!(plain.stroke.len(), 0);
        let cfg = CanvasConfig {
            stroke_ids: true,
            ..CanvasConfig::default()
        };
        let mut kept = Canvas::new(&cfg, 2, 1);
        kept.lay(0, 0, &lay);
        assert_eq!(kept.stroke.as_slice().unwrap(), &[7, NO_STROKE]);
        // Everything but the ids is the same either way.
        assert_eq!(plain.pigment, kept.pigment);
        assert_eq!(plain.depth, kept.depth);
        assert_eq!(plain.coverage, kept.coverage);
    }
}
