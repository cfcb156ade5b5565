//! Temporal coherence, measured: the motion-compensated warping error between
//! consecutive painted frames, and the share of pixels that "pop".
//!
//! Frame t's EXR carries colour `R,G,B` (linear), coverage `A`, depth `Z` and the
//! screen-space motion `motion.x`, `motion.y` of each painted pixel's surface point from
//! frame t to t+1, in pixels (x to the right, y down the image rows), optionally with the
//! depth change `motion.z`. For every painted, non-occluded pixel p the warping error
//! compares O_t(p) with O_{t+1}(p + m(p)), bilinearly sampled ([`warp`]); a pixel pops
//! when that compensated change exceeds a threshold in any channel. Low error means the
//! strokes move with the surface; [`sequence`] runs this over a frame range.
//!
//! This module only measures. It must not render, and it must not judge which
//! numbers are good enough (targets belong to tests and docs).

pub mod frame;
pub mod popmap;
pub mod sequence;
pub mod warp;

use std::path::PathBuf;

pub use frame::MotionFrame;
pub use popmap::pop_map_image;
pub use sequence::{evaluate_sequence, evaluate_sequence_with_maps, PairReport, SequenceReport};
pub use warp::{warping_error, warping_error_with_map, PairStats, PixelClass, WarpConfig};

/// Everything that can go wrong while measuring coherence.
#[derive(Debug, thiserror::Error)]
pub enum CoherenceError {
    /// A frame file could not be read or decoded.
    #[error("{}: {message}", path.display())]
    Read {
        /// The frame file.
        path: PathBuf,
        /// What failed.
        message: String,
    },
    /// A frame lacks a required channel.
    #[error("{}: no `{channel}` channel (expected R,G,B,Z,motion.x,motion.y, optional A and motion.z; found {found})", path.display())]
    MissingChannel {
        /// The frame file.
        path: PathBuf,
        /// The channel that is missing.
        channel: String,
        /// The channels present.
        found: String,
    },
    /// Two frames of a pair differ in size.
    #[error("frame size mismatch: {first} is {}×{}, {second} is {}×{} (expected equal sizes)", first_size.0, first_size.1, second_size.0, second_size.1)]
    SizeMismatch {
        /// The first frame's name.
        first: String,
        /// Its width, height.
        first_size: (usize, usize),
        /// The second frame's name.
        second: String,
        /// Its width, height.
        second_size: (usize, usize),
    },
    /// A frame's buffers do not have `width * height` entries.
    #[error("frame buffer `{buffer}` has {len} entries; expected {expected} (width × height)")]
    BufferLength {
        /// Which buffer.
        buffer: &'static str,
        /// Its length.
        len: usize,
        /// `width * height`.
        expected: usize,
    },
    /// The frame list holds no two consecutive frames.
    #[error(
        "frames {frames}: no consecutive pair (t, t+1) to compare; expected a range such as 1-48"
    )]
    NoPairs {
        /// The frames, as given.
        frames: String,
    },
    /// The pattern has no frame placeholder.
    #[error("pattern `{0}` has no frame placeholder; expected `####` or `{{frame:04}}`")]
    NoPlaceholder(String),
    /// A pop map could not be written.
    #[error("{}: cannot write the pop map: {message}", path.display())]
    Write {
        /// The pop map file.
        path: PathBuf,
        /// What failed.
        message: String,
    },
    /// Frame files that do not exist.
    #[error("missing frame files: {}", .0.join(", "))]
    MissingFrames(Vec<String>),
}
