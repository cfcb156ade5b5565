//! Compositing: painting a [`StrokeStream`] into a canvas, far to near.
//!
//! (Reference path only for now; the tiled parallel path comes with the compositing work.)

use crate::brush::{model_by_name, PreparedStroke};
use crate::canvas::Canvas;
use crate::error::{Error, Result};
use crate::strokes::StrokeStream;

/// Prepares every stroke of `stream` with its preset's model, in stream order.
pub fn prepare(stream: &StrokeStream) -> Result<Vec<Box<dyn PreparedStroke>>> {
    stream
        .strokes
        .iter()
        .map(|s| {
            let preset = stream.brushes.get(s.brush).ok_or_else(|| {
                Error::Invalid(format!(
                    "stroke {} names brush #{} of {}",
                    s.id,
                    s.brush,
                    stream.brushes.len()
                ))
            })?;
            let model = model_by_name(&preset.model)
                .ok_or_else(|| Error::Invalid(format!("unknown brush model `{}`", preset.model)))?;
            Ok(model.prepare(s, &preset.params))
        })
        .collect()
}

/// The single-threaded painter's-algorithm reference: every stroke, in order, on one canvas.
pub fn paint_reference(stream: &StrokeStream) -> Result<Canvas> {
    let mut canvas = Canvas::new(&stream.canvas, stream.width, stream.height);
    for p in prepare(stream)? {
        p.paint(&mut canvas);
    }
    Ok(canvas)
}
