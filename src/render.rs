//! One frame, end to end (under construction).

use crate::error::{Error, Result};
use crate::scene::Scene;
use crate::strokes::StrokeStream;

/// The frame's stroke stream, in painting order.
pub fn stroke_stream(_scene: &Scene, frame: i64) -> Result<StrokeStream> {
    Err(Error::Invalid(format!(
        "frame {frame}: not implemented yet"
    )))
}
