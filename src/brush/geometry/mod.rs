//! The footprint engine: where on the canvas a stroke's brush can reach, and where each
//! pixel lies in stroke space.
//!
//! One engine serves every consumer of a stroke's shape: the bristle model, the stamp
//! and the preview ribbon. [`PathFrame`] is the stroke's path with arc length and
//! pressure along it (`path`, built from the `segments` records); the row passes clip
//! each pixel row to the segments' capsules and find each pixel's nearest segment,
//! eight lanes at a time on the [`crate::simd`] seam (`rows`, and `foot` for the brushes
//! that need only the distance, arc length and pressure); [`Taper`] shapes the ends;
//! `bounds` sanitises the points and boxes the footprint.
//!
//! This module knows geometry only: it must not look at a canvas, a brush's parameters
//! or its random numbers.

mod bounds;
mod foot;
mod path;
mod rows;
mod segments;
mod taper;
#[cfg(test)]
mod tests;

pub use bounds::{finite_or, point_bounds, sanitized_point, sanitized_points};
pub use foot::{FootBlock, FootRow, Near, RowFoot, ROW_BLOCK};
pub use path::{PathFrame, PathPoint};
pub use rows::{clamp_foot, span_columns, RowNearest, RowSpan};
pub use taper::Taper;
