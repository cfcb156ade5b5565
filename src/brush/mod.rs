//! Brush models and presets.
//!
//! A brush model turns one projected [`Stroke`] into paint on a [`Canvas`]. Models sit
//! behind the [`BrushModel`] trait so that new ones can be added and benchmarked against
//! the others: register a model in [`MODELS`] and the renderer, the preset validator and
//! the benchmarks all see it.
//!
//! Painting happens in two steps, so that the parallel compositor can prepare each stroke
//! once and then paint it into every tile it touches:
//!
//! 1. [`BrushModel::prepare`] does all per-stroke work (bristle trajectories, loads along
//!    the path) and must not look at the canvas.
//! 2. [`PreparedStroke::paint`] paints into a canvas rectangle. Every pixel's result may
//!    depend only on the prepared stroke and that pixel's own prior state, never on which
//!    other pixels the rectangle holds: that is what makes tiled output bit-identical to
//!    the single-canvas reference.

pub mod bristle;
pub mod geometry;
pub mod params;
pub mod preset;
pub mod stamp;

pub use params::{BrushParams, ParamSpec, PARAMS};
pub use preset::{BrushPreset, PainterVariant, PresetError, PresetLibrary};

use crate::canvas::Canvas;
use crate::strokes::Stroke;

/// A stroke after per-stroke preparation, ready to paint into any canvas rectangle.
pub trait PreparedStroke: Send + Sync {
    /// Conservative absolute pixel bounds `(x0, y0, x1, y1)` (exclusive high end) of every
    /// pixel `paint` may change.
    fn bounds(&self) -> (i32, i32, i32, i32);

    /// Paints the part of the stroke that falls inside `canvas`'s rectangle.
    fn paint(&self, canvas: &mut Canvas);
}

/// A way of turning strokes into paint.
pub trait BrushModel: Send + Sync {
    /// The model's name, as presets write it in `model = "…"`.
    fn name(&self) -> &'static str;

    /// One line on what the model simulates.
    fn description(&self) -> &'static str;

    /// Per-stroke preparation. Must be deterministic in `stroke` (including its seed) and
    /// `params`, and must not depend on any canvas.
    fn prepare(&self, stroke: &Stroke, params: &BrushParams) -> Box<dyn PreparedStroke>;

    /// The bytes [`BrushModel::prepare`] keeps for a stroke of `points` points, `width`
    /// pixels wide and `length` pixels long (an estimate for the resource budget; it
    /// allocates nothing).
    fn prepared_bytes(&self, params: &BrushParams, points: usize, width: f32, length: f32)
        -> usize;
}

/// Every registered brush model.
pub static MODELS: &[&dyn BrushModel] = &[&stamp::Stamp, &bristle::Bristle];

/// The model called `name`.
pub fn model_by_name(name: &str) -> Option<&'static dyn BrushModel> {
    MODELS.iter().copied().find(|m| m.name() == name)
}

/// Names of all registered models.
pub fn model_names() -> Vec<&'static str> {
    MODELS.iter().map(|m| m.name()).collect()
}
