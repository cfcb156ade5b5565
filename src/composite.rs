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
//! strokes, and the bins, whose size is the number of (stroke, tile) overlaps. A finished tile's canvas goes
//! back to a pool for the next tile to reset and reuse, so tiles do not map and zero
//! fresh pages (see `TilePool`).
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
            let model = models.get(s.brush).ok_or_else(|| {
                Error::Invalid(format!(
                    "stroke {} names brush #{} of {}",
                    s.id,
                    s.brush,
                    stream.brushes.len()
                ))
            })?;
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
        let preset = stream.brushes.get(s.brush).ok_or_else(|| {
            Error::Invalid(format!(
                "stroke {} names brush #{} of {}",
                s.id,
                s.brush,
                stream.brushes.len()
            ))
        })?;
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

/// Tile canvases whose painting is done, kept for the next tiles. A tile is 56 bytes a
/// pixel (229 KB at 64×64; its pigment array alone, 128 KiB, reaches glibc's default
/// threshold for mapping fresh pages), and allocating each tile anew cost page faults
/// and zeroing in the kernel, more than clearing a kept one: an empty 1080p frame took
/// about 0.064 s CPU that way and 0.034 s with the pool. The pool holds at most the
/// tiles that were alive at once (about one per thread) and lives for one frame.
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
    // Tiles of finished bands are reused by later bands of this frame. The pool is the
    // frame's: kept across frames, its tiles would hold memory that the shading and the
    // encoders reuse otherwise, and a batch render's peak memory would creep up as the
    // work stealing happened to keep more tiles alive at once.
    let pool = TilePool::default();
    if !(1..=4096).contains(&opts.tile_size) {
        return Err(Error::Invalid(format!(
            "tile size {} is outside 1–4096 pixels",
            opts.tile_size
        )));
    }
    let prepared = prepare(stream)?;
    let (w, h) = (stream.width as i32, stream.height as i32);
    let ts = opts.tile_size as i32;
    let tx = (w + ts - 1) / ts;
    let bins = bin_strokes(
        prepared.iter().map(|p| p.bounds()),
        stream.width,
        stream.height,
        opts.tile_size,
    );
    // The grain is computed once for the frame and cut into tiles. The frame is split
    // into bands one tile high; each band paints its tiles in parallel, and each tile is
    // copied into its own piece of the band's rows as soon as it is painted, so no lock
    // is needed and about one tile per thread is alive besides the frame.
    let (wu, hu) = (w as usize, h as usize);
    let mut frame = match spare {
        // Every value is overwritten below: the tiles write every pixel of every field
        // but the grain, which is copied in.
        Some(mut c) => {
            c.x0 = 0;
            c.y0 = 0;
            c.full_width = stream.width;
            c.full_height = stream.height;
            if c.grain.dim() == grain.dim() {
                // Row by row on the pool: a serial copy of 8 MB per 1080p frame held up
                // every thread.
                match (c.grain.as_slice_mut(), grain.as_slice()) {
                    (Some(dst), Some(src)) => dst
                        .par_chunks_mut(wu.max(1))
                        .zip(src.par_chunks(wu.max(1)))
                        .for_each(|(d, s)| d.copy_from_slice(s)),
                    _ => c.grain.assign(grain),
                }
            } else {
                c.grain = grain.clone();
            }
            c
        }
        // A new frame starts as (lazily mapped) zeros.
        None => Canvas {
            x0: 0,
            y0: 0,
            full_width: stream.width,
            full_height: stream.height,
            pigment: Array3::zeros((hu, wu, BANDS)),
            volume: Array2::zeros((hu, wu)),
            wetness: Array2::zeros((hu, wu)),
            height: Array2::zeros((hu, wu)),
            grain: grain.clone(),
            coverage: Array2::zeros((hu, wu)),
            depth: Array2::zeros((hu, wu)),
        },
    };
    if wu > 0 && hu > 0 {
        let f = frame.fields();
        let band = ts as usize * wu;
        let bands = f
            .pigment
            .chunks_mut(band * BANDS)
            .zip(f.volume.chunks_mut(band))
            .zip(f.wetness.chunks_mut(band))
            .zip(f.height.chunks_mut(band))
            .zip(f.coverage.chunks_mut(band))
            .zip(f.depth.chunks_mut(band))
            .enumerate()
            .collect::<Vec<_>>();
        bands
            .into_par_iter()
            .for_each(|(j, (((((pig, vol), wet), hgt), cov), dep))| {
                let y0 = j as i32 * ts;
                let y1 = (y0 + ts).min(h);
                // Each tile's rows of the band, cut out before the tiles run, so that a
                // tile copies itself into the frame as soon as it is painted, while its
                // fields are still in cache, and its canvas goes straight back to the
                // pool: per tile, per row, the six fields' pieces.
                let mut rows: Vec<Vec<[&mut [f32]; 6]>> = (0..tx)
                    .map(|_| Vec::with_capacity((y1 - y0) as usize))
                    .collect();
                let tsu = ts as usize;
                for (((((p, v), wt), hg), c), d) in pig
                    .chunks_mut(wu * BANDS)
                    .zip(vol.chunks_mut(wu))
                    .zip(wet.chunks_mut(wu))
                    .zip(hgt.chunks_mut(wu))
                    .zip(cov.chunks_mut(wu))
                    .zip(dep.chunks_mut(wu))
                {
                    let pieces = p
                        .chunks_mut(tsu * BANDS)
                        .zip(v.chunks_mut(tsu))
                        .zip(wt.chunks_mut(tsu))
                        .zip(hg.chunks_mut(tsu))
                        .zip(c.chunks_mut(tsu))
                        .zip(d.chunks_mut(tsu));
                    for (k, (((((p, v), wt), hg), c), d)) in pieces.enumerate() {
                        rows[k].push([p, v, wt, hg, c, d]);
                    }
                }
                rows.into_par_iter().enumerate().for_each(|(k, mut rows)| {
                    let k = k as i32;
                    let x0 = k * ts;
                    let x1 = (x0 + ts).min(w);
                    let tile_grain =
                        grain.slice(s![y0 as usize..y1 as usize, x0 as usize..x1 as usize]);
                    let mut tile = pool.take();
                    tile.reset_with_grain(
                        &stream.canvas,
                        (x0, y0),
                        tile_grain,
                        stream.width,
                        stream.height,
                    );
                    for &i in &bins[(j as i32 * tx + k) as usize] {
                        prepared[i as usize].paint(&mut tile);
                    }
                    let tw = tile.width();
                    let t = tile.fields();
                    for (r, [p, v, wt, hg, c, d]) in rows.iter_mut().enumerate() {
                        let o = r * tw;
                        p.copy_from_slice(&t.pigment[o * BANDS..(o + tw) * BANDS]);
                        v.copy_from_slice(&t.volume[o..o + tw]);
                        wt.copy_from_slice(&t.wetness[o..o + tw]);
                        hg.copy_from_slice(&t.height[o..o + tw]);
                        c.copy_from_slice(&t.coverage[o..o + tw]);
                        d.copy_from_slice(&t.depth[o..o + tw]);
                    }
                    pool.give(tile);
                });
            });
    }
    // Freed on the pool as well: a prepared stroke is a few small blocks, and freeing
    // those of 20,000 strokes took 13 ms on one thread while the other waited.
    prepared.into_par_iter().with_min_len(256).for_each(drop);
    Ok(frame)
}
