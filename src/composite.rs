//! Compositing: painting a [`StrokeStream`] into a canvas, far to near.
//!
//! Two paths produce the same bytes:
//!
//! - [`paint_reference`], the plain painter's algorithm: one canvas, every stroke in order,
//!   one thread. It is kept as the definition of the right answer.
//! - [`paint`], the production path. Every stroke is prepared once, in parallel
//!   ([`BrushModel::prepare`](crate::brush::BrushModel::prepare): bristle trajectories,
//!   loads along the path). The canvas is cut into square tiles; each stroke is binned into
//!   every tile its conservative bounds touch, in global order. Tiles then paint their
//!   strokes in that order, in parallel on rayon, and are copied into the frame canvas.
//!
//! The two agree bit for bit because a brush's pixel result depends only on the prepared
//! stroke and that pixel's own prior state (see [`crate::brush`]), and the canvas grain is
//! a function of absolute pixel coordinates. Nothing here may introduce state that flows
//! from one pixel to the next.
//!
//! The grain is evaluated once per frame and cut into the tiles. The frame is split into
//! bands one tile high, which own disjoint rows of the frame canvas, and each band cuts
//! its rows into the pieces of its tiles: a tile is painted and at once copied into its
//! pieces, so tiles and bands run in parallel without a lock or a serial assembly pass.
//! Memory is the frame canvas, the grain, about one tile per thread, the prepared
//! strokes, and the bins, whose size is the number of (stroke, tile) overlaps. A
//! finished tile's canvas goes back to a pool for the next tile to reset and reuse, so
//! tiles do not map and zero fresh pages (see `TilePool`).
//!
//! A [`Compositor`] does the same and keeps state between frames: the grain, recomputed
//! only when its settings or the frame size change, and the memory of a finished canvas
//! handed back with [`Compositor::recycle`], so a batch render does not map a fresh
//! frame canvas every frame. Every value of a recycled canvas is overwritten, so the
//! result is the same bytes as [`paint`] (tested).

use ndarray::{s, Array2, Array3};
use rayon::prelude::*;

use crate::brush::{model_by_name, PreparedStroke};
use crate::canvas::{grain_field, Canvas, GrainConfig};
use crate::error::{Error, Result};
use crate::pigment::BANDS;
use crate::stream::StrokeStream;

/// Settings of the tiled compositor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CompositeOptions {
    /// Tile side, pixels, 1–4096. Default 64. Output does not depend on it.
    pub tile_size: u32,
}

impl Default for CompositeOptions {
    fn default() -> Self {
        CompositeOptions { tile_size: 64 }
    }
}

/// Prepares every stroke of `stream` with its preset's model, in parallel, keeping order.
pub fn prepare(stream: &StrokeStream) -> Result<Vec<Box<dyn PreparedStroke>>> {
    let models = stream
        .brushes
        .iter()
        .map(|p| {
            model_by_name(&p.model).ok_or_else(|| {
                Error::Invalid(format!(
                    "brush preset `{}` names unknown model `{}`",
                    p.name, p.model
                ))
            })
        })
        .collect::<Result<Vec<_>>>()?;
    stream
        .strokes
        .par_iter()
        .map(|s| {
            let model = models.get(s.brush).ok_or_else(|| stream.unknown_brush(s))?;
            Ok(model.prepare(s, &stream.brushes[s.brush].params))
        })
        .collect()
}

/// Bins strokes into square tiles of side `tile` over a `width × height` canvas: for each
/// tile (row-major), the indices of the strokes whose conservative `bounds` (absolute
/// pixels, exclusive high end) touch it, in stroke order. Strokes entirely off the canvas
/// are in no bin.
pub fn bin_strokes(
    bounds: impl Iterator<Item = (i32, i32, i32, i32)>,
    width: u32,
    height: u32,
    tile: u32,
) -> Vec<Vec<u32>> {
    let (w, h, ts) = (width as i32, height as i32, tile.max(1) as i32);
    let (tx, ty) = ((w + ts - 1) / ts, (h + ts - 1) / ts);
    let mut bins: Vec<Vec<u32>> = vec![Vec::new(); (tx * ty).max(0) as usize];
    for (i, (x0, y0, x1, y1)) in bounds.enumerate() {
        let (x0, y0, x1, y1) = (x0.max(0), y0.max(0), x1.min(w), y1.min(h));
        if x0 >= x1 || y0 >= y1 {
            continue;
        }
        for j in y0 / ts..=(y1 - 1) / ts {
            for k in x0 / ts..=(x1 - 1) / ts {
                bins[(j * tx + k) as usize].push(i as u32);
            }
        }
    }
    bins
}

/// The single-threaded painter's-algorithm reference: every stroke, in order, on one canvas.
pub fn paint_reference(stream: &StrokeStream) -> Result<Canvas> {
    let mut canvas = Canvas::new(&stream.canvas, stream.width, stream.height);
    for s in &stream.strokes {
        let preset = stream.preset_of(s)?;
        let model = model_by_name(&preset.model).ok_or_else(|| {
            Error::Invalid(format!(
                "brush preset `{}` names unknown model `{}`",
                preset.name, preset.model
            ))
        })?;
        model.prepare(s, &preset.params).paint(&mut canvas);
    }
    Ok(canvas)
}

/// The tiled, parallel compositor. Bit-identical to [`paint_reference`] for any tile size
/// and thread count.
pub fn paint(stream: &StrokeStream, opts: &CompositeOptions) -> Result<Canvas> {
    Compositor::new(*opts).paint(stream)
}

/// The tiled compositor with the frame canvas kept between frames (see the module docs).
#[derive(Debug, Default)]
pub struct Compositor {
    /// Tiling settings.
    pub opts: CompositeOptions,
    /// A finished canvas handed back; only its memory is reused.
    spare: Option<Canvas>,
    /// The last frame's grain, with the settings and size it was computed for.
    grain: Option<(GrainConfig, (usize, usize), Array2<f32>)>,
}

/// Tile canvases whose painting is done, kept for the next tiles. A tile is 64 bytes a
/// pixel (262 KB at 64×64; its pigment array alone, 128 KiB, reaches glibc's default
/// threshold for mapping fresh pages), so a tile allocated anew would cost page faults
/// and zeroing in the kernel, more than resetting a kept one does. The pool holds at
/// most the tiles that are alive at once (about one per thread) and lives for one frame.
#[derive(Debug, Default)]
struct TilePool {
    spare: std::sync::Mutex<Vec<Canvas>>,
}

impl TilePool {
    /// A tile canvas to reset and paint: a kept one, or an empty one.
    fn take(&self) -> Canvas {
        self.spare
            .lock()
            .ok()
            .and_then(|mut v| v.pop())
            .unwrap_or_else(Canvas::empty)
    }

    /// Keeps `tile`'s memory for a later [`TilePool::take`].
    fn give(&self, tile: Canvas) {
        if let Ok(mut v) = self.spare.lock() {
            v.push(tile);
        }
    }
}

impl Compositor {
    /// A compositor with nothing kept yet.
    pub fn new(opts: CompositeOptions) -> Compositor {
        Compositor {
            opts,
            spare: None,
            grain: None,
        }
    }

    /// Hands back a whole-frame canvas so that the next frame of the same size reuses its
    /// memory. Its values do not matter: every one is overwritten.
    pub fn recycle(&mut self, canvas: Canvas) {
        self.spare = Some(canvas);
    }

    /// Paints `stream`: the same bytes as [`paint`], reusing a recycled canvas of the same
    /// size and the grain of the last frame when its settings are the same.
    pub fn paint(&mut self, stream: &StrokeStream) -> Result<Canvas> {
        let size = (stream.height as usize, stream.width as usize);
        let cfg = stream.canvas.grain;
        let cached = matches!(&self.grain, Some((c, s, _)) if *c == cfg && *s == size);
        if !cached {
            self.grain = None;
            crate::memory::reserve::<f32>("canvas grain", size.0 * size.1)?;
            let g = grain_field(&cfg, (0, 0, size.1, size.0));
            self.grain = Some((cfg, size, g));
        }
        let grain = &self.grain.as_ref().expect("grain was just cached").2;
        let spare = self.spare.take().filter(|c| c.paint_has_shape(size));
        paint_into(stream, &self.opts, grain, spare)
    }
}

fn paint_into(
    stream: &StrokeStream,
    opts: &CompositeOptions,
    grain: &Array2<f32>,
    spare: Option<Canvas>,
) -> Result<Canvas> {
    if !(1..=4096).contains(&opts.tile_size) {
        return Err(Error::Invalid(format!(
            "tile size {} is outside 1–4096 pixels",
            opts.tile_size
        )));
    }
    let ts = opts.tile_size as usize;
    let tiles = (stream.width as usize).div_ceil(ts) * (stream.height as usize).div_ceil(ts);
    // The tile canvases alive at once (about one per thread, see `TilePool`) and the
    // bins are allocated as they are needed; they are reserved here first, so that a
    // tile size the memory cannot hold is an error, not an abort.
    crate::memory::reserve::<u8>(
        "compositor's tile canvases",
        rayon::current_num_threads().min(tiles)
            * (ts * ts).min(stream.width as usize * stream.height as usize)
            * crate::canvas::bytes_per_pixel(stream.canvas.mattes),
    )?;
    crate::memory::reserve::<Vec<u32>>("compositor's stroke bins", tiles)?;
    let prepared = prepare(stream)?;
    let bins = bin_strokes(
        prepared.iter().map(|p| p.bounds()),
        stream.width,
        stream.height,
        opts.tile_size,
    );
    let mut frame = frame_canvas(stream, grain, spare)?;
    // Tiles of finished bands are reused by later bands of this frame. The pool is the
    // frame's: kept across frames, its tiles would hold memory that the shading and the
    // encoders reuse otherwise, and a batch render's peak memory would creep up as the
    // work stealing happened to keep more tiles alive at once.
    let pool = TilePool::default();
    let ts = opts.tile_size as i32;
    Tiling {
        stream,
        grain,
        prepared: &prepared,
        bins: &bins,
        pool: &pool,
        ts,
        tx: (stream.width as i32 + ts - 1) / ts,
    }
    .paint_frame(&mut frame);
    // Dropped on the pool as well: a prepared stroke is a few small blocks, and freeing
    // a frame's worth of them on one thread would leave the others idle.
    prepared.into_par_iter().with_min_len(256).for_each(drop);
    Ok(frame)
}

/// The canvas `stream`'s frame is painted into, its grain set to `grain`. `spare`'s
/// memory is reused when there is one: its values need not be cleared, because the tiles
/// write every pixel of every field but the grain, which is copied in here. Without one,
/// a new frame starts as (lazily mapped) zeros, each field reserved first
/// ([`crate::memory::reserve`]), so a frame that does not fit is an error, not an abort.
fn frame_canvas(
    stream: &StrokeStream,
    grain: &Array2<f32>,
    spare: Option<Canvas>,
) -> Result<Canvas> {
    let (wu, hu) = (stream.width as usize, stream.height as usize);
    match spare {
        Some(mut c) => {
            c.x0 = 0;
            c.y0 = 0;
            c.full_width = stream.width;
            c.full_height = stream.height;
            if c.stroke.dim() != stream.canvas.stroke_shape((hu, wu)) {
                c.stroke = Array2::zeros((0, 0));
                c.stroke = stroke_ids(stream)?;
            }
            if c.mattes.dim() != (hu, wu, stream.canvas.mattes) {
                c.mattes = Array3::zeros((0, 0, 0));
                c.mattes = mattes(stream)?;
            }
            if c.grain.dim() == grain.dim() {
                // Row by row on the pool, so that copying a whole frame's grain does not
                // keep one thread busy while the others wait.
                match (c.grain.as_slice_mut(), grain.as_slice()) {
                    (Some(dst), Some(src)) => dst
                        .par_chunks_mut(wu.max(1))
                        .zip(src.par_chunks(wu.max(1)))
                        .for_each(|(d, s)| d.copy_from_slice(s)),
                    _ => c.grain.assign(grain),
                }
            } else {
                crate::memory::reserve::<f32>("frame canvas grain", grain.len())?;
                c.grain = grain.clone();
            }
            Ok(c)
        }
        None => {
            let field = |what: &'static str| -> Result<Array2<f32>> {
                crate::memory::reserve::<f32>(what, hu * wu)?;
                Ok(Array2::zeros((hu, wu)))
            };
            crate::memory::reserve::<f32>("frame canvas pigment", hu * wu * BANDS)?;
            let pigment = Array3::zeros((hu, wu, BANDS));
            Ok(Canvas {
                x0: 0,
                y0: 0,
                full_width: stream.width,
                full_height: stream.height,
                pigment,
                volume: field("frame canvas volume")?,
                wetness: field("frame canvas wetness")?,
                height: field("frame canvas height")?,
                grain: {
                    crate::memory::reserve::<f32>("frame canvas grain", grain.len())?;
                    grain.clone()
                },
                coverage: field("frame canvas coverage")?,
                depth: field("frame canvas depth")?,
                stroke: stroke_ids(stream)?,
                mattes: mattes(stream)?,
            })
        }
    }
}

/// A frame's stroke ids ([`Canvas::stroke`], empty unless kept), reserved first. Its
/// values do not matter: the tiles write every one.
fn stroke_ids(stream: &StrokeStream) -> Result<Array2<u64>> {
    let shape = stream
        .canvas
        .stroke_shape((stream.height as usize, stream.width as usize));
    crate::memory::reserve::<u64>("frame canvas stroke ids", shape.0 * shape.1)?;
    Ok(Array2::zeros(shape))
}

/// A frame's mattes ([`Canvas::mattes`]), zero, reserved first.
fn mattes(stream: &StrokeStream) -> Result<Array3<f32>> {
    let (h, w, k) = (
        stream.height as usize,
        stream.width as usize,
        stream.canvas.mattes,
    );
    crate::memory::reserve::<f32>("frame canvas mattes", h * w * k)?;
    Ok(Array3::zeros((h, w, k)))
}

/// The paint fields of a canvas or of a piece of one (all but the grain) as flat
/// slices: pigment (`BANDS` values a pixel), volume, wetness, height, coverage, depth;
/// the stroke ids (empty when none are kept); the mattes (`k` values a pixel, often
/// none).
type PaintFields<'a> = ([&'a mut [f32]; 6], &'a mut [u64], &'a mut [f32]);

/// Cuts `fields` (with `k` mattes a pixel) into consecutive pieces of `n` pixels each
/// (the last may be shorter), every field in step.
fn cut(fields: PaintFields<'_>, n: usize, k: usize) -> impl Iterator<Item = PaintFields<'_>> {
    let mut rest = Some(fields);
    std::iter::from_fn(move || {
        let (f, id, m) = rest.take()?;
        let take = n.max(1).min(f[5].len());
        if take == 0 {
            return None;
        }
        let ([p, v, wt, hg, c, d], (id, id1), (m, m1)) = (
            f,
            id.split_at_mut(take.min(id.len())),
            m.split_at_mut(take * k),
        );
        let (p, p1) = p.split_at_mut(take * BANDS);
        let (v, v1) = v.split_at_mut(take);
        let (wt, wt1) = wt.split_at_mut(take);
        let (hg, hg1) = hg.split_at_mut(take);
        let (c, c1) = c.split_at_mut(take);
        let (d, d1) = d.split_at_mut(take);
        rest = Some(([p1, v1, wt1, hg1, c1, d1], id1, m1));
        Some(([p, v, wt, hg, c, d], id, m))
    })
}

/// What every tile of one frame is painted from.
struct Tiling<'a> {
    stream: &'a StrokeStream,
    /// The whole frame's grain, which tiles cut their own from.
    grain: &'a Array2<f32>,
    prepared: &'a [Box<dyn PreparedStroke>],
    /// Per tile (row-major), the indices of its strokes in painting order.
    bins: &'a [Vec<u32>],
    pool: &'a TilePool,
    /// Tile side, pixels.
    ts: i32,
    /// Tiles per row.
    tx: i32,
}

impl Tiling<'_> {
    /// Paints every tile into `frame`. The frame is split into bands one tile high, which
    /// own disjoint rows of the frame canvas; bands run in parallel, and so do the tiles
    /// of a band, so no lock is needed and about one tile per thread is alive besides the
    /// frame.
    fn paint_frame(&self, frame: &mut Canvas) {
        let (wu, hu) = (self.stream.width as usize, self.stream.height as usize);
        if wu == 0 || hu == 0 {
            return;
        }
        let f = frame.fields();
        let k = f.objects;
        let fields = (
            [
                f.pigment, f.volume, f.wetness, f.height, f.coverage, f.depth,
            ],
            f.stroke,
            f.mattes,
        );
        let bands = cut(fields, self.ts as usize * wu, k)
            .enumerate()
            .collect::<Vec<_>>();
        bands
            .into_par_iter()
            .for_each(|(j, band)| self.paint_band(j as i32, band));
    }

    /// Paints band `j` (the rows from `j · ts`), whose fields are `band`.
    fn paint_band(&self, j: i32, band: PaintFields<'_>) {
        let y0 = j * self.ts;
        let y1 = (y0 + self.ts).min(self.stream.height as i32);
        // Each tile's rows of the band, cut out before the tiles run, so that a tile
        // copies itself into the frame as soon as it is painted, while its fields are
        // still in cache, and its canvas goes straight back to the pool: per tile, per
        // row, the fields' pieces.
        let mut rows: Vec<Vec<PaintFields<'_>>> = (0..self.tx)
            .map(|_| Vec::with_capacity((y1 - y0) as usize))
            .collect();
        let m = self.stream.canvas.mattes;
        for row in cut(band, self.stream.width as usize, m) {
            for (k, piece) in cut(row, self.ts as usize, m).enumerate() {
                rows[k].push(piece);
            }
        }
        rows.into_par_iter()
            .enumerate()
            .for_each(|(k, mut rows)| self.paint_tile(j, k as i32, &mut rows));
    }

    /// Paints tile `k` of band `j` on a canvas from the pool and copies it into `rows`,
    /// its pieces of the frame's rows, top to bottom.
    fn paint_tile(&self, j: i32, k: i32, rows: &mut [PaintFields<'_>]) {
        let (w, h) = (self.stream.width as i32, self.stream.height as i32);
        let (y0, x0) = (j * self.ts, k * self.ts);
        let (y1, x1) = ((y0 + self.ts).min(h), (x0 + self.ts).min(w));
        let tile_grain = self
            .grain
            .slice(s![y0 as usize..y1 as usize, x0 as usize..x1 as usize]);
        let mut tile = self.pool.take();
        tile.reset_with_grain(
            &self.stream.canvas,
            (x0, y0),
            tile_grain,
            self.stream.width,
            self.stream.height,
        );
        for &i in &self.bins[(j * self.tx + k) as usize] {
            self.prepared[i as usize].paint(&mut tile);
        }
        let tw = tile.width();
        let t = tile.fields();
        let m = t.objects;
        for (r, ([p, v, wt, hg, c, d], id, mt)) in rows.iter_mut().enumerate() {
            let o = r * tw;
            p.copy_from_slice(&t.pigment[o * BANDS..(o + tw) * BANDS]);
            v.copy_from_slice(&t.volume[o..o + tw]);
            wt.copy_from_slice(&t.wetness[o..o + tw]);
            hg.copy_from_slice(&t.height[o..o + tw]);
            c.copy_from_slice(&t.coverage[o..o + tw]);
            d.copy_from_slice(&t.depth[o..o + tw]);
            if !id.is_empty() {
                id.copy_from_slice(&t.stroke[o..o + tw]);
            }
            mt.copy_from_slice(&t.mattes[o * m..(o + tw) * m]);
        }
        self.pool.give(tile);
    }
}
