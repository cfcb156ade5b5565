//! One frame's stroke stream: the one stream of results every paint back end consumes.
//!
//! A [`StrokeStream`] is a frame's [`Stroke`]s in painting order together with everything
//! needed to paint them and nothing about where they came from: the canvas size and
//! ground, the brush table the strokes index into, the seed. The raster compositor
//! ([`crate::composite`]), the Painter-script writer ([`crate::painter`]) and the preview
//! ([`crate::preview`]) all read this same value, which is what lets a frame exported as a
//! script and replayed paint the same bytes as the frame rendered directly.
//!
//! It is plain data. Building it is the renderer's job ([`crate::render`], through
//! [`crate::strokes`]); painting it belongs to the back ends. The stroke types themselves
//! live in [`crate::strokes`] and know nothing of brushes; the stream is where strokes
//! meet the [`BrushPreset`]s that paint them, so that `strokes` and `brush` need not
//! name each other both ways.

use crate::brush::BrushPreset;
use crate::canvas::CanvasConfig;
use crate::strokes::Stroke;

/// One frame's strokes with everything a paint back end needs to paint them.
#[derive(Clone, Debug)]
pub struct StrokeStream {
    /// Frame number.
    pub frame: i64,
    /// Canvas width in pixels.
    pub width: u32,
    /// Canvas height in pixels.
    pub height: u32,
    /// The scene's global seed.
    pub seed: u64,
    /// The canvas ground and grain.
    pub canvas: CanvasConfig,
    /// Brush table; [`Stroke::brush`] indexes into it.
    pub brushes: Vec<BrushPreset>,
    /// Strokes in painting order (far to near).
    pub strokes: Vec<Stroke>,
}

impl StrokeStream {
    /// The preset stroke `s` names, or an error saying it names none of the table's.
    pub fn preset_of(&self, s: &Stroke) -> crate::Result<&BrushPreset> {
        self.brushes
            .get(s.brush)
            .ok_or_else(|| self.unknown_brush(s))
    }

    /// The error for a stroke whose brush index lies outside the brush table.
    pub fn unknown_brush(&self, s: &Stroke) -> crate::Error {
        crate::Error::Invalid(format!(
            "stroke {} names brush #{} of {}",
            s.id,
            s.brush,
            self.brushes.len()
        ))
    }
}
