//! The preview's fast raster for the `stamp` model: the same strokes, a cheaper
//! footprint, a lighter paint film.
//!
//! The production stamp lays paint into a full [`crate::canvas::Canvas`]: eight
//! Kubelka–Munk bands, volume, wetness, height, coverage and depth per pixel, measured
//! against each stroke's full path. The look-development loop only shows colour and
//! only needs each stroke in its place, so this raster keeps five numbers per pixel
//! (colour as three `K/S` values, the paint volume and its wetness) and paints every
//! stroke of the stream, in the stream's order, with an approximate footprint:
//!
//! - **Where and how much**: a [`Ribbon`], the stroke's path simplified to a few tapered
//!   segments (within a third of a pixel of the stamp's path and half-width), measured
//!   by the stamp's own footprint engine and coverage rule (edge ramp, pressure, taper,
//!   hardness and opacity). Edges can move by a fraction of a pixel against the
//!   production stamp; no stroke is added or dropped.
//! - **How much of the new paint shows** is the production rule: the share of the new
//!   film over the wet paint under it, `a·(v + f) / (v + V·w + f)` (coverage `a`, the
//!   new volume `v`, the volume `V` and wetness `w` already there), with the same volume
//!   and wetness updates as [`crate::canvas::CanvasFields::lay`].
//! - **The colour mix** is subtractive, as Kubelka–Munk `K/S` (`k + (load − k)·share`),
//!   but per RGB channel instead of over the eight spectral bands of [`crate::pigment`].
//!   A single film reads the same; mixes of two paints differ a little.
//!
//! The difference to the production stamp on the bench scene is measured by a test
//! (`tests/preview_raster.rs`) with documented bounds. There is no height, so no impasto
//! lighting, and no depth or coverage pass; a preview file is the unshaded picture.
//! Tiles are kept between frames and cleared as they are painted, and so are the
//! strokes' ribbons, rebuilt in place ([`Ribbon::renew_in`]); strokes are binned into
//! tiles in painting order and tiles paint in parallel. A stroke's rows are cut to its
//! capsules eight at a time ([`Ribbon::clip_rows`]) and then painted row by row, in
//! whole lane chunks from each row's first reachable column ([`Ribbon::row_with`],
//! [`Ribbon::chunk_with`]). Each tile is read out as window pixels as soon as it is
//! painted, while it is in cache. Each pixel's value depends only on the strokes over
//! it, in order, and each stroke's coverage only on the pixel's position, so the picture
//! and its window pixels are bit-identical for any tile size and thread count (tested).
//!
//! A lane chunk is [`LANES`] = 16 pixels, two eight-lane vectors. The whole tile loop
//! (clear, paint every stroke of the bin, read out) is one [`crate::simd`] kernel,
//! written once over the seam's lanes and run with the process's token: AVX2 where the
//! CPU has it (an AVX-512 CPU runs it with AVX2 lanes too), else the portable lanes. The
//! tokens give the same bits (tested, and pinned by `tests/canvas_hashes.rs`).

use ndarray::{Array2, Array3};
use rayon::prelude::*;

use crate::output::FramePasses;
use crate::pigment::{ks_of_reflectance, reflectance_of_ks, rgb_of_ks, Pigment, R_MIN};
use crate::stream::StrokeStream;
use crate::strokes::Stroke;

use super::ribbon::{Ribbon, RibbonRow, RibbonScratch, HALVES, LANES, ROW_BLOCK};
use super::PreviewError;
use crate::color::Srgb8;
use crate::simd::{self, F32x8, I32x8, Kernel, Portable, Simd};

/// The volume term that keeps the film share finite on a dry or bare pixel; must equal
/// the canvas's own mixing film (`canvas::MIX_FILM`) for the share to match production.
const MIX_FILM: f32 = 0.05;

/// The largest per-channel `K/S` that takes part in a wet mix: that of a reflectance of
/// 0.01.
const MIX_KS_CAP: f32 = (1.0 - 0.01) * (1.0 - 0.01) / (2.0 * 0.01);

/// Per-channel `K/S` of a linear RGB colour (the mixing space of the raster).
#[inline]
fn ks3(rgb: [f32; 3]) -> [f32; 3] {
    rgb.map(|c| ks_of_reflectance(R_MIN + (1.0 - R_MIN) * c.clamp(0.0, 1.0)))
}

/// Linear RGB of per-channel `K/S` (the inverse of [`ks3`], clamped to `[0, 1]`).
#[inline]
fn rgb3(ks: [f32; 3]) -> [f32; 3] {
    ks.map(|k| ((reflectance_of_ks(k) - R_MIN) / (1.0 - R_MIN)).clamp(0.0, 1.0))
}

/// One stroke ready for the raster.
struct FastStroke {
    shape: Ribbon,
    /// Per-channel `K/S` of the stroke's paint as the canvas would show it.
    ks: [f32; 3],
}

/// The fields of a tile row, in their order within [`Tile::px`]: per-channel `K/S` of
/// red, green and blue, the paint volume, its wetness.
const FIELDS: usize = 5;

/// One tile: `h` rows of [`FIELDS`] planar field rows of `stride` floats each, one buffer
/// (`stride` is `w` plus one lane chunk, so that a chunk may start at any column; the
/// columns past `w` are scratch). A chunk's five fields lie a row pitch apart in one
/// allocation, not at the same offset of five page-aligned ones, where every load would
/// alias the store before it in the processor's 4 KiB address check.
#[derive(Default)]
struct Tile {
    x0: i32,
    y0: i32,
    w: usize,
    h: usize,
    stride: usize,
    px: Vec<f32>,
    /// The tile as `0x00RRGGBB` sRGB words, `w × h` row-major, from [`Tile::read_out`].
    words: Vec<u32>,
    /// Scratch: linear RGB of one row, planar.
    rgb: [Vec<f32>; 3],
    /// Scratch: the footprint of the row being painted.
    row: RibbonRow,
}

impl Tile {
    #[inline(always)]
    fn clear(&mut self, ground: [f32; 3]) {
        let s = self.stride;
        self.px.resize(FIELDS * s * self.h, 0.0);
        for row in self.px.chunks_exact_mut(FIELDS * s) {
            let (ks, rest) = row.split_at_mut(3 * s);
            for (f, plane) in ks.chunks_exact_mut(s).enumerate() {
                plane.fill(ground[f]);
            }
            rest.fill(0.0);
        }
    }

    /// Converts the painted tile into [`Tile::words`]: each row's colour across its
    /// columns (bare ground exactly the ground colour), then encoded with lanes of `s`.
    #[inline(always)]
    fn read_out<S: Simd>(&mut self, s: S, ground: &Ground) {
        let lut = Srgb8::get();
        let (w, st) = (self.w, self.stride);
        self.words.resize(w * self.h, 0);
        for v in &mut self.rgb {
            v.resize(w, 0.0);
        }
        for r in 0..self.h {
            let i = r * FIELDS * st;
            let ks: [&[f32]; 3] = std::array::from_fn(|f| &self.px[i + f * st..][..w]);
            let [lr, lg, lb] = &mut self.rgb;
            for c in 0..w {
                let k = [ks[0][c], ks[1][c], ks[2][c]];
                let [x, y, z] = ground.colour(k);
                (lr[c], lg[c], lb[c]) = (x, y, z);
            }
            lut.pack_row_with(s, lr, lg, lb, &mut self.words[r * w..][..w]);
        }
    }

    /// The per-channel `K/S` at column `c` of row `r`.
    #[inline(always)]
    fn ks(&self, r: usize, c: usize) -> [f32; 3] {
        let i = r * FIELDS * self.stride + c;
        let s = self.stride;
        [self.px[i], self.px[i + s], self.px[i + 2 * s]]
    }

    /// Paints one stroke, with lanes of `s`.
    #[inline(always)]
    fn paint<S: Simd>(&mut self, simd: S, s: &FastStroke) {
        let sh = &s.shape;
        let (bx0, by0, bx1, by1) = sh.bounds;
        let (tx1, ty1) = (self.x0 + self.w as i32, self.y0 + self.h as i32);
        let (y0, y1) = (by0.max(self.y0), by1.min(ty1));
        if sh.opacity <= 0.0 || bx0.max(self.x0) >= bx1.min(tx1) || y0 >= y1 {
            return;
        }
        let film = Film {
            ks: s.ks,
            thickness: sh.thickness,
            wetness: sh.wetness.clamp(0.0, 1.0),
            tint: sh.tint,
        };
        let Some((y0, y1)) = sh.rows_near(simd, (self.x0, tx1), (y0, y1)) else {
            return;
        };
        let mut row = std::mem::take(&mut self.row);
        let st = self.stride;
        for y in y0..y1 {
            if (y - y0) % ROW_BLOCK as i32 == 0 {
                sh.clip_rows(simd, y, &mut row);
            }
            // The row's reachable columns, measured once; then its lane chunks, whole
            // from the first of them: lanes past the last get coverage 0 and are left
            // exactly as they were.
            let Some((rx0, rx1)) = sh.row_with(y, self.x0, tx1, &mut row) else {
                continue;
            };
            let r = (y - self.y0) as usize;
            let fields = &mut self.px[r * FIELDS * st..][..FIELDS * st];
            let (red, rest) = fields.split_at_mut(st);
            let (green, rest) = rest.split_at_mut(st);
            let (blue, rest) = rest.split_at_mut(st);
            let (vol, wet) = rest.split_at_mut(st);
            for x in (rx0..rx1).step_by(LANES) {
                let c = (x - self.x0) as usize;
                let px = Px {
                    vol: (&mut vol[c..c + LANES]).try_into().expect("chunk"),
                    wet: (&mut wet[c..c + LANES]).try_into().expect("chunk"),
                    r: (&mut red[c..c + LANES]).try_into().expect("chunk"),
                    g: (&mut green[c..c + LANES]).try_into().expect("chunk"),
                    b: (&mut blue[c..c + LANES]).try_into().expect("chunk"),
                };
                lay(simd, sh.chunk_with(simd, &row, x), &film, px);
            }
        }
        self.row = row;
    }
}

/// The bare canvas: its per-channel `K/S` (what a cleared tile holds) and its linear
/// RGB (what bare pixels read out as, exactly).
#[derive(Clone, Copy, Default)]
struct Ground {
    ks: [f32; 3],
    rgb: [f32; 3],
}

impl Ground {
    /// Linear RGB of a pixel holding `ks`: bare ground shows the ground colour exactly.
    #[inline(always)]
    fn colour(&self, ks: [f32; 3]) -> [f32; 3] {
        if ks == self.ks {
            self.rgb
        } else {
            rgb3(ks)
        }
    }
}

/// The film one stroke lays: per-channel `K/S`, volume per unit coverage, wetness.
struct Film {
    ks: [f32; 3],
    thickness: f32,
    wetness: f32,
    /// Share of the brush's own colour in what it lays (production's `Lay::tint`).
    tint: f32,
}

/// One lane chunk of a tile's fields.
struct Px<'a> {
    vol: &'a mut [f32; LANES],
    wet: &'a mut [f32; LANES],
    r: &'a mut [f32; LANES],
    g: &'a mut [f32; LANES],
    b: &'a mut [f32; LANES],
}

/// Lays `film` with coverage `cov` on one chunk: as `CanvasFields::lay` with the stamp's
/// lay (no pickup, no lift). A lane with coverage 0 is left exactly as it was.
#[inline(always)]
fn lay<S: Simd>(s: S, cov: [S::F; HALVES], film: &Film, px: Px) {
    // Nothing to do when every lane is +0 (all bits clear): a lane is nonzero where its
    // sign bit is set or its bits are a positive integer.
    let mut bits = 0;
    for c in cov {
        bits |= c.movemask() | c.to_bits().gt(s.splat_i(0)).movemask();
    }
    if bits == 0 {
        return;
    }
    let [lr, lg, lb] = [
        s.splat(film.ks[0]),
        s.splat(film.ks[1]),
        s.splat(film.ks[2]),
    ];
    let (lw, f) = (s.splat(film.wetness), s.splat(MIX_FILM));
    let one = s.splat(1.0);
    for (h, &cov) in cov.iter().enumerate() {
        let o = 8 * h;
        let a = cov.min(one);
        let v = (a * s.splat(film.thickness)).min(s.splat(1e6));
        let (v0, w0) = (s.load(&px.vol[o..]), s.load(&px.wet[o..]));
        (w0 + (lw - w0) * a).store(&mut px.wet[o..]);
        // The production rule (`CanvasFields::lay_film`) for what mixes: only the wet
        // paint the film reaches. The film's coverage then weighs the mix itself (in
        // `K/S`, as before the optical blend): production blends a thin film along the
        // CIELAB line instead, which costs the preview more than its budget.
        let reach = (v0 * w0).min(v);
        // Below a full tint, the paint already there stands in for the rest of the
        // brush's own colour (`× 1` leaves every other brush's share as it is).
        let share = a * (v + f) / (v + reach + f) * s.splat(film.tint);
        (v0 + v).store(&mut px.vol[o..]);
        // Three channels cannot hold the spectral overlap that keeps blue and yellow
        // green in the eight bands, so where paints mix (share below 1) each channel's
        // absorption is capped at `MIX_KS_CAP` first: such mixes go dark, never black.
        // A fully covering film (share 1) keeps its exact colour.
        let cap = s.splat(MIX_KS_CAP);
        for (p, k) in [(&mut *px.r, lr), (&mut *px.g, lg), (&mut *px.b, lb)] {
            let old = s.load(&p[o..]);
            let (o0, k0) = (old.min(cap), k.min(cap));
            let capped = o0 + (k0 - o0) * share;
            let exact = old + (k - old) * share;
            // A lane with no coverage (or no tint) has share 0 and keeps its bits.
            let mixes = share.lt(one) & share.gt(s.splat(0.0));
            mixes.select(capped, exact).store(&mut p[o..]);
        }
    }
}

/// Clears a tile, paints the strokes of its bin in order and reads the result out as
/// window pixels while it is still in cache.
struct PaintBin<'a> {
    tile: &'a mut Tile,
    bin: &'a [u32],
    strokes: &'a [FastStroke],
    ground: &'a Ground,
}

impl Kernel for PaintBin<'_> {
    type Output = ();

    #[inline(always)]
    fn run<S: Simd>(self, s: S) {
        let tile = self.tile;
        tile.clear(self.ground.ks);
        for &i in self.bin {
            tile.paint(s, &self.strokes[i as usize]);
        }
        tile.read_out(s, self.ground);
    }
}

/// Per-channel `K/S` of a stroke's paint as the canvas would show it.
fn stroke_ks(s: &Stroke) -> [f32; 3] {
    ks3(rgb_of_ks(Pigment::from_linear_rgb(s.color).ks()))
}

/// Reusable tiles of one raster size, painted with the stamp footprint in linear RGB.
pub struct StampRaster {
    tile: u32,
    width: u32,
    height: u32,
    tiles: Vec<Tile>,
    tiles_x: usize,
    ground: Ground,
    portable: bool,
    /// The strokes of the last frame painted, kept for their memory.
    strokes: Vec<FastStroke>,
}

impl StampRaster {
    /// A raster with square tiles of side `tile` pixels (1–4096).
    pub fn new(tile: u32) -> StampRaster {
        StampRaster {
            tile: tile.clamp(1, 4096),
            width: 0,
            height: 0,
            tiles: Vec::new(),
            tiles_x: 0,
            ground: Ground::default(),
            portable: false,
            strokes: Vec::new(),
        }
    }

    /// Paints with the [`Portable`] lanes whatever the CPU has (for the test that every
    /// token paints the same bits).
    pub fn portable(mut self) -> StampRaster {
        self.portable = true;
        self
    }

    /// Raster width, pixels (0 before the first frame).
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Raster height, pixels (0 before the first frame).
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Lays out tiles for the stream's raster size (kept if it did not change). The
    /// tiles' fields and the window pixels are reserved first
    /// ([`crate::memory::reserve`]): a raster that does not fit is an error, not an
    /// abort when the tiles fill in.
    fn layout(&mut self, stream: &StrokeStream) -> Result<(), PreviewError> {
        let rgb = rgb_of_ks(Pigment::from_linear_rgb(stream.canvas.ground).ks());
        self.ground = Ground { ks: ks3(rgb), rgb };
        if self.width == stream.width && self.height == stream.height && !self.tiles.is_empty() {
            return Ok(());
        }
        let (w, h, ts) = (stream.width as i32, stream.height as i32, self.tile as i32);
        let (tx, ty) = ((w + ts - 1) / ts, (h + ts - 1) / ts);
        let (wu, hu) = (w.max(0) as usize, h.max(0) as usize);
        // Per tile row: the fields over the tile's width plus a lane chunk; then the
        // packed words, the scratch rows and the window pixels, a value a pixel each.
        let values = FIELDS * (wu + tx.max(0) as usize * LANES) * hu + 3 * wu * hu;
        self.tiles = Vec::new();
        crate::memory::reserve::<f32>("preview raster", values).map_err(crate::Error::from)?;
        self.tiles = (0..tx * ty)
            .map(|t| {
                let (x0, y0) = ((t % tx) * ts, (t / tx) * ts);
                Tile {
                    x0,
                    y0,
                    w: ts.min(w - x0) as usize,
                    h: ts.min(h - y0) as usize,
                    stride: ts.min(w - x0) as usize + LANES,
                    ..Default::default()
                }
            })
            .collect();
        self.tiles_x = tx as usize;
        self.width = stream.width;
        self.height = stream.height;
        Ok(())
    }

    /// Paints `stream` (in its order) over bare ground. Every brush's parameters are
    /// used, but every stroke is painted with the stamp footprint whatever its model.
    pub fn paint(&mut self, stream: &StrokeStream) -> Result<(), PreviewError> {
        self.layout(stream)?;
        // The strokes of the last frame are made over into this frame's, so that their
        // memory is reused; any more are new.
        let strokes = &mut self.strokes;
        strokes.truncate(stream.strokes.len());
        let kept = strokes.len();
        strokes
            .par_iter_mut()
            .zip(stream.strokes[..kept].par_iter())
            .try_for_each_init(RibbonScratch::default, |scratch, (f, s)| {
                f.shape.renew_in(s, &stream.preset_of(s)?.params, scratch);
                f.ks = stroke_ks(s);
                Ok::<_, crate::Error>(())
            })?;
        let more: Vec<FastStroke> = stream.strokes[kept..]
            .par_iter()
            .map_init(RibbonScratch::default, |scratch, s| {
                Ok(FastStroke {
                    shape: Ribbon::new_in(s, &stream.preset_of(s)?.params, scratch),
                    ks: stroke_ks(s),
                })
            })
            .collect::<Result<_, crate::Error>>()?;
        strokes.extend(more);
        let strokes = &self.strokes;
        let bins = crate::composite::bin_strokes(
            strokes.iter().map(|s| s.shape.bounds),
            self.width,
            self.height,
            self.tile,
        );
        self.tiles
            .par_iter_mut()
            .zip(bins.par_iter())
            .for_each(|(tile, bin)| {
                let k = PaintBin {
                    tile,
                    bin,
                    strokes,
                    ground: &self.ground,
                };
                if self.portable {
                    k.run(Portable)
                } else {
                    simd::dispatch(k)
                }
            });
        Ok(())
    }

    /// Which pixels hold paint (any stroke changed them from the bare ground), row-major
    /// `width × height`.
    pub fn painted_mask(&self) -> Vec<bool> {
        let w = self.width as usize;
        let mut out = vec![false; w * self.height as usize];
        for t in &self.tiles {
            for r in 0..t.h {
                let dst = (t.y0 as usize + r) * w + t.x0 as usize;
                for c in 0..t.w {
                    out[dst + c] = t.ks(r, c) != self.ground.ks;
                }
            }
        }
        out
    }

    /// The picture as linear RGB, row-major `width × height`.
    pub fn to_linear_rgb(&self) -> Vec<[f32; 3]> {
        let w = self.width as usize;
        let mut out = vec![[0.0; 3]; w * self.height as usize];
        for t in &self.tiles {
            for r in 0..t.h {
                let dst = (t.y0 as usize + r) * w + t.x0 as usize;
                for c in 0..t.w {
                    out[dst + c] = self.ground.colour(t.ks(r, c));
                }
            }
        }
        out
    }

    /// Writes the picture as `0x00RRGGBB` sRGB words (row-major, `width × height`), the
    /// format of a window's frame buffer; rows in parallel.
    pub fn write_rgb32(&self, out: &mut Vec<u32>) {
        let (w, h) = (self.width as usize, self.height as usize);
        out.resize(w * h, 0);
        if w == 0 {
            return;
        }
        let ts = self.tile as usize;
        out.par_chunks_mut(w * ts)
            .enumerate()
            .for_each(|(j, band)| {
                for t in &self.tiles[j * self.tiles_x..(j + 1) * self.tiles_x] {
                    for (r, src) in t.words.chunks_exact(t.w).enumerate() {
                        band[r * w + t.x0 as usize..][..t.w].copy_from_slice(src);
                    }
                }
            });
    }

    /// The picture as an 8-bit sRGB image.
    pub fn to_rgb8(&self) -> image::RgbImage {
        let mut buf = Vec::new();
        self.write_rgb32(&mut buf);
        super::srgb::image_of_words(self.width, self.height, &buf)
    }

    /// The picture as output passes for writing a file: the unshaded colour, opaque,
    /// flat (no height, so no relief), with no depth. Reserved first (twelve values a
    /// pixel, with the linear copy), so a picture too large for memory is an error.
    pub fn passes(&self) -> Result<FramePasses, PreviewError> {
        let (w, h) = (self.width.max(1) as usize, self.height.max(1) as usize);
        crate::memory::reserve::<f32>("preview output passes", 12 * w * h)
            .map_err(crate::Error::from)?;
        let rgb = self.to_linear_rgb();
        let mut flat = Array3::zeros((h, w, 3));
        for (i, px) in rgb.iter().enumerate() {
            for c in 0..3 {
                flat[[i / w, i % w, c]] = px[c];
            }
        }
        let mut normal = Array3::zeros((h, w, 3));
        normal.slice_mut(ndarray::s![.., .., 2]).fill(1.0);
        Ok(FramePasses {
            x0: 0,
            y0: 0,
            full_width: w as u32,
            full_height: h as u32,
            rgb: flat,
            alpha: Array2::ones((h, w)),
            depth: Array2::from_elem((h, w), f32::INFINITY),
            height: Array2::zeros((h, w)),
            normal,
            motion: None,
            objects: Default::default(),
            png_rgb: None,
        })
    }
}
