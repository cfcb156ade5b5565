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
//!   segments (within a third of a pixel of the stamp's path and half-width), with the
//!   stamp's own edge ramp, pressure, taper, hardness and opacity. Edges can move by a
//!   fraction of a pixel against the production stamp; no stroke is added or dropped.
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
//! Tiles are kept between frames and cleared as they are painted; strokes are binned
//! into tiles in painting order and tiles paint in parallel. A stroke's rows are cut to
//! its capsules ([`Ribbon::row_block`]) and its lane chunks listed before any is painted,
//! so the branchy row geometry stays out of the chunks' arithmetic. Each tile is read
//! out as window pixels as soon as it is painted, while it is in cache. Each pixel's
//! value depends only on the strokes over it, in order, and each stroke's coverage only
//! on the pixel's position, so the picture and its window pixels are bit-identical for
//! any tile size and thread count (tested).
//!
//! The lane chunks are 16 pixels: one AVX-512 register. Where the CPU has AVX-512F the
//! chunk kernels are hand-written intrinsics (stable since Rust 1.89, the crate's
//! `rust-version`); elsewhere the same arithmetic runs as portable lane
//! loops, compiled for AVX2 where available. Both give the same bits (tested).

use ndarray::{Array2, Array3};
use rayon::prelude::*;

use crate::output::FramePasses;
use crate::pigment::{ks_of_reflectance, reflectance_of_ks, rgb_of_ks, Pigment, R_MIN};
use crate::stream::StrokeStream;

use super::ribbon::{Ribbon, RibbonScratch, LANES, ROW_BLOCK};
use super::PreviewError;
use crate::color::Srgb8;

/// The volume term that keeps the film share finite on a dry or bare pixel; must equal
/// the canvas's own mixing film (`canvas::MIX_FILM`) for the share to match production.
const MIX_FILM: f32 = 0.05;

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
    /// Scratch: the lane chunks `(x, y)` of the stroke being painted.
    chunks: Vec<(i32, i32)>,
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
    /// columns (bare ground exactly the ground colour), then encoded.
    #[inline(always)]
    fn read_out<const SIMD: bool>(&mut self, ground: &Ground) {
        let lut = Srgb8::get();
        let (w, s) = (self.w, self.stride);
        self.words.resize(w * self.h, 0);
        for v in &mut self.rgb {
            v.resize(w, 0.0);
        }
        for r in 0..self.h {
            let i = r * FIELDS * s;
            let ks: [&[f32]; 3] = std::array::from_fn(|f| &self.px[i + f * s..][..w]);
            let [lr, lg, lb] = &mut self.rgb;
            for c in 0..w {
                let k = [ks[0][c], ks[1][c], ks[2][c]];
                let [x, y, z] = ground.colour(k);
                (lr[c], lg[c], lb[c]) = (x, y, z);
            }
            let row = &mut self.words[r * w..][..w];
            #[cfg(target_arch = "x86_64")]
            if SIMD {
                // SAFETY: `SIMD` is only set by `paint_bin_avx512`, which runs only where
                // the CPU has AVX-512F.
                unsafe { lut.pack_row_avx512(lr, lg, lb, row) };
                continue;
            }
            lut.pack_row(lr, lg, lb, row);
        }
    }

    /// The per-channel `K/S` at column `c` of row `r`.
    #[inline(always)]
    fn ks(&self, r: usize, c: usize) -> [f32; 3] {
        let i = r * FIELDS * self.stride + c;
        let s = self.stride;
        [self.px[i], self.px[i + s], self.px[i + 2 * s]]
    }

    /// Paints one stroke; with `SIMD` through the AVX-512 kernels (only from a function
    /// compiled for AVX-512), else through the portable lane loops. Both give the same
    /// bits.
    #[inline(always)]
    fn paint<const SIMD: bool>(&mut self, s: &FastStroke) {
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
        };
        // First the rows' reachable columns, as a list of lane chunks; then the chunks,
        // one after another. Kept apart, the branchy row geometry does not stall the
        // long arithmetic of the chunks, which the processor can then overlap.
        let mut chunks = std::mem::take(&mut self.chunks);
        chunks.clear();
        for yb in (y0..y1).step_by(ROW_BLOCK) {
            let spans = sh.row_block(yb, self.x0, tx1);
            for (y, &(rx0, rx1)) in (yb..y1).zip(&spans) {
                // Whole chunks from the row's first reachable column; lanes past its last
                // get coverage 0 from the geometry itself and are left exactly as they
                // were.
                for x in (rx0..rx1).step_by(LANES) {
                    chunks.push((x, y));
                }
            }
        }
        for &(x, y) in &chunks {
            let s = self.stride;
            let (row, c) = ((y - self.y0) as usize, (x - self.x0) as usize);
            let fields = &mut self.px[row * FIELDS * s..][..FIELDS * s];
            let (r, rest) = fields.split_at_mut(s);
            let (g, rest) = rest.split_at_mut(s);
            let (b, rest) = rest.split_at_mut(s);
            let (vol, wet) = rest.split_at_mut(s);
            let px = Px {
                vol: (&mut vol[c..c + LANES]).try_into().expect("chunk"),
                wet: (&mut wet[c..c + LANES]).try_into().expect("chunk"),
                r: (&mut r[c..c + LANES]).try_into().expect("chunk"),
                g: (&mut g[c..c + LANES]).try_into().expect("chunk"),
                b: (&mut b[c..c + LANES]).try_into().expect("chunk"),
            };
            #[cfg(target_arch = "x86_64")]
            if SIMD {
                // SAFETY: `SIMD` is only set by `paint_bin_avx512`, which runs only
                // where the CPU has AVX-512F.
                unsafe { lay_avx512(sh.chunk_avx512(x, y), &film, px) };
                continue;
            }
            lay(&sh.chunk(x, y), &film, px);
        }
        self.chunks = chunks;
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
#[allow(clippy::needless_range_loop)] // six arrays in step, as lanes
fn lay(cov: &[f32; LANES], film: &Film, px: Px) {
    if cov.iter().fold(0u32, |m, c| m | c.to_bits()) == 0 {
        return;
    }
    let [lr, lg, lb] = film.ks;
    let lw = film.wetness;
    for l in 0..LANES {
        let a = cov[l].min(1.0);
        let v = (a * film.thickness).min(1e6);
        let (v0, w0) = (px.vol[l], px.wet[l]);
        px.wet[l] = w0 + (lw - w0) * a;
        let share = a * (v + MIX_FILM) / (v + v0 * w0 + MIX_FILM);
        px.vol[l] = v0 + v;
        px.r[l] += (lr - px.r[l]) * share;
        px.g[l] += (lg - px.g[l]) * share;
        px.b[l] += (lb - px.b[l]) * share;
    }
}

/// [`lay`] in AVX-512 registers, operation for operation the same arithmetic.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
#[inline]
fn lay_avx512(cov: std::arch::x86_64::__m512, film: &Film, px: Px) {
    use std::arch::x86_64::*;
    let zero = _mm512_setzero_ps();
    if _mm512_cmp_ps_mask::<_CMP_NEQ_UQ>(cov, zero) == 0 {
        return;
    }
    // SAFETY (all loads and stores): each pointer is to an array of `LANES` = 16 floats.
    let load = |p: &[f32; LANES]| unsafe { _mm512_loadu_ps(p.as_ptr()) };
    let a = _mm512_min_ps(cov, _mm512_set1_ps(1.0));
    let v = _mm512_min_ps(
        _mm512_mul_ps(a, _mm512_set1_ps(film.thickness)),
        _mm512_set1_ps(1e6),
    );
    let (v0, w0) = (load(px.vol), load(px.wet));
    let wet = _mm512_add_ps(
        w0,
        _mm512_mul_ps(_mm512_sub_ps(_mm512_set1_ps(film.wetness), w0), a),
    );
    let f = _mm512_set1_ps(MIX_FILM);
    let share = _mm512_div_ps(
        _mm512_mul_ps(a, _mm512_add_ps(v, f)),
        _mm512_add_ps(_mm512_add_ps(v, _mm512_mul_ps(v0, w0)), f),
    );
    let mix = |p: &mut [f32; LANES], k: f32| {
        let old = load(p);
        let new = _mm512_add_ps(
            old,
            _mm512_mul_ps(_mm512_sub_ps(_mm512_set1_ps(k), old), share),
        );
        unsafe { _mm512_storeu_ps(p.as_mut_ptr(), new) };
    };
    unsafe {
        _mm512_storeu_ps(px.wet.as_mut_ptr(), wet);
        _mm512_storeu_ps(px.vol.as_mut_ptr(), _mm512_add_ps(v0, v));
    }
    mix(px.r, film.ks[0]);
    mix(px.g, film.ks[1]);
    mix(px.b, film.ks[2]);
}

/// Clears `tile`, paints the strokes of its bin in order and reads the result out as
/// window pixels while it is still in cache.
#[inline(always)]
fn paint_bin_body<const SIMD: bool>(
    tile: &mut Tile,
    bin: &[u32],
    strokes: &[FastStroke],
    ground: &Ground,
) {
    tile.clear(ground.ks);
    for &i in bin {
        tile.paint::<SIMD>(&strokes[i as usize]);
    }
    tile.read_out::<SIMD>(ground);
}

/// [`paint_bin_body`] compiled for AVX-512, with the hand-written kernels: a lane chunk
/// is one register. IEEE arithmetic gives the same bits in every build (Rust never
/// fuses a multiply and an add, and the kernels do the portable code's operations in its
/// order), which a test checks against the portable build.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn paint_bin_avx512(tile: &mut Tile, bin: &[u32], strokes: &[FastStroke], ground: &Ground) {
    paint_bin_body::<true>(tile, bin, strokes, ground)
}

/// [`paint_bin_body`] compiled for AVX2: two registers per lane chunk.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn paint_bin_avx2(tile: &mut Tile, bin: &[u32], strokes: &[FastStroke], ground: &Ground) {
    paint_bin_body::<false>(tile, bin, strokes, ground)
}

fn paint_bin(
    tile: &mut Tile,
    bin: &[u32],
    strokes: &[FastStroke],
    ground: &Ground,
    portable: bool,
) {
    #[cfg(target_arch = "x86_64")]
    if !portable && crate::simd::use_avx2() {
        if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: the CPU has AVX-512F, the only requirement of `paint_bin_avx512`.
            unsafe { paint_bin_avx512(tile, bin, strokes, ground) };
        } else {
            // SAFETY: `use_avx2` checked that the CPU has AVX2, the only requirement of
            // `paint_bin_avx2`.
            unsafe { paint_bin_avx2(tile, bin, strokes, ground) };
        }
        return;
    }
    let _ = portable;
    paint_bin_body::<false>(tile, bin, strokes, ground)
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
        }
    }

    /// Never uses the AVX2 build of the tile loop even where the CPU has it (for the test
    /// that both builds paint the same bits).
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

    /// Lays out tiles for the stream's raster size (kept if it did not change).
    fn layout(&mut self, stream: &StrokeStream) {
        let rgb = rgb_of_ks(Pigment::from_linear_rgb(stream.canvas.ground).ks());
        self.ground = Ground { ks: ks3(rgb), rgb };
        if self.width == stream.width && self.height == stream.height && !self.tiles.is_empty() {
            return;
        }
        let (w, h, ts) = (stream.width as i32, stream.height as i32, self.tile as i32);
        let (tx, ty) = ((w + ts - 1) / ts, (h + ts - 1) / ts);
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
    }

    /// Paints `stream` (in its order) over bare ground. Every brush's parameters are
    /// used, but every stroke is painted with the stamp footprint whatever its model.
    pub fn paint(&mut self, stream: &StrokeStream) -> Result<(), PreviewError> {
        self.layout(stream);
        let strokes: Vec<FastStroke> = stream
            .strokes
            .par_iter()
            .map_init(RibbonScratch::default, |scratch, s| {
                let preset = stream.brushes.get(s.brush).ok_or_else(|| {
                    crate::Error::Invalid(format!(
                        "stroke {} names brush #{} of {}",
                        s.id,
                        s.brush,
                        stream.brushes.len()
                    ))
                })?;
                Ok(FastStroke {
                    shape: Ribbon::new_in(s, &preset.params, scratch),
                    ks: ks3(rgb_of_ks(Pigment::from_linear_rgb(s.color).ks())),
                })
            })
            .collect::<Result<_, crate::Error>>()?;
        let bins = crate::composite::bin_strokes(
            strokes.iter().map(|s| s.shape.bounds),
            self.width,
            self.height,
            self.tile,
        );
        self.tiles
            .par_iter_mut()
            .zip(bins.par_iter())
            .for_each(|(tile, bin)| paint_bin(tile, bin, &strokes, &self.ground, self.portable));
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
    /// flat (no height, so no relief), with no depth.
    pub fn passes(&self) -> FramePasses {
        let (w, h) = (self.width.max(1) as usize, self.height.max(1) as usize);
        let rgb = self.to_linear_rgb();
        let mut flat = Array3::zeros((h, w, 3));
        for (i, px) in rgb.iter().enumerate() {
            for c in 0..3 {
                flat[[i / w, i % w, c]] = px[c];
            }
        }
        let mut normal = Array3::zeros((h, w, 3));
        normal.slice_mut(ndarray::s![.., .., 2]).fill(1.0);
        FramePasses {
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
        }
    }
}
