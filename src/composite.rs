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
//! The grain is evaluated once per frame and cut into the tiles. Each tile is copied into
//! the frame canvas as soon as it is painted (tiles are disjoint, so the order of the
//! copies does not matter), so memory is the frame canvas, the grain, at most one tile
//! per thread, the prepared strokes, and the bins, whose size is the number of
//! (stroke, tile) overlaps.

use std::sync::Mutex;

use ndarray::s;
use rayon::prelude::*;

use crate::brush::{model_by_name, PreparedStroke};
use crate::canvas::{grain_field, Canvas};
use crate::error::{Error, Result};
use crate::strokes::StrokeStream;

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
    if !(1..=4096).contains(&opts.tile_size) {
        return Err(Error::Invalid(format!(
            "tile size {} is outside 1–4096 pixels",
            opts.tile_size
        )));
    }
    let prepared = prepare(stream)?;
    let (w, h) = (stream.width as i32, stream.height as i32);
    let ts = opts.tile_size as i32;
    let (tx, ty) = ((w + ts - 1) / ts, (h + ts - 1) / ts);
    let mut bins: Vec<Vec<u32>> = vec![Vec::new(); (tx * ty) as usize];
    for (i, p) in prepared.iter().enumerate() {
        let (x0, y0, x1, y1) = p.bounds();
        let (x0, y0) = (x0.max(0), y0.max(0));
        let (x1, y1) = (x1.min(w), y1.min(h));
        if x0 >= x1 || y0 >= y1 {
            continue;
        }
        for j in y0 / ts..=(y1 - 1) / ts {
            for k in x0 / ts..=(x1 - 1) / ts {
                bins[(j * tx + k) as usize].push(i as u32);
            }
        }
    }
    // The grain is computed once for the frame and cut into tiles; each tile is copied
    // into the frame as soon as it is painted, so at most one tile per thread is alive.
    let grain = grain_field(&stream.canvas.grain, (0, 0, w as usize, h as usize));
    let frame = Mutex::new(Canvas::with_grain(
        &stream.canvas,
        (0, 0),
        grain.clone(),
        stream.width,
        stream.height,
    ));
    bins.into_par_iter().enumerate().for_each(|(t, bin)| {
        let (k, j) = (t as i32 % tx, t as i32 / tx);
        let (x0, y0) = (k * ts, j * ts);
        let (x1, y1) = ((x0 + ts).min(w), (y0 + ts).min(h));
        let tile_grain = grain
            .slice(s![y0 as usize..y1 as usize, x0 as usize..x1 as usize])
            .to_owned();
        let mut tile = Canvas::with_grain(
            &stream.canvas,
            (x0, y0),
            tile_grain,
            stream.width,
            stream.height,
        );
        for i in bin {
            prepared[i as usize].paint(&mut tile);
        }
        frame.lock().unwrap_or_else(|e| e.into_inner()).blit(&tile);
    });
    Ok(frame.into_inner().unwrap_or_else(|e| e.into_inner()))
}
