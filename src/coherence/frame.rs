//! One frame's buffers for coherence measurement, and reading them from an EXR.
//!
//! Channels are found by name, so half or float storage both work: `R,G,B` (linear
//! colour, as stored), `A` (coverage; 1 when absent), `Z` (depth, larger is farther),
//! `motion.x`, `motion.y` (pixels to frame t+1, x right, y down) and optional `motion.z`
//! (depth change to frame t+1, in `Z`'s unit). This file only holds and reads data.

use std::path::Path;

use super::CoherenceError;
use crate::compare::exr::ExrChannels;

/// The buffers of one frame, each `width * height` long, row-major from the top left.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionFrame {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Linear RGB.
    pub rgb: Vec<[f32; 3]>,
    /// Coverage in `[0, 1]`.
    pub alpha: Vec<f32>,
    /// Depth of the visible surface (non-finite where nothing is painted).
    pub depth: Vec<f32>,
    /// Screen-space motion to the next frame in pixels, `[x right, y down]`.
    pub motion: Vec<[f32; 2]>,
    /// Depth change to the next frame, when the renderer wrote `motion.z`.
    pub motion_z: Option<Vec<f32>>,
}

impl MotionFrame {
    /// A frame of `width × height` with black colour, full coverage, depth 1 and zero
    /// motion (a starting point for synthetic tests).
    pub fn new(width: usize, height: usize) -> MotionFrame {
        let n = width * height;
        MotionFrame {
            width,
            height,
            rgb: vec![[0.0; 3]; n],
            alpha: vec![1.0; n],
            depth: vec![1.0; n],
            motion: vec![[0.0; 2]; n],
            motion_z: None,
        }
    }

    /// Checks every buffer has `width * height` entries.
    pub fn validate(&self) -> Result<(), CoherenceError> {
        let expected = self.width * self.height;
        let lens = [
            ("rgb", self.rgb.len()),
            ("alpha", self.alpha.len()),
            ("depth", self.depth.len()),
            ("motion", self.motion.len()),
            (
                "motion_z",
                self.motion_z.as_ref().map_or(expected, Vec::len),
            ),
        ];
        for (buffer, len) in lens {
            if len != expected {
                return Err(CoherenceError::BufferLength {
                    buffer,
                    len,
                    expected,
                });
            }
        }
        Ok(())
    }

    /// Reads a frame's channels from an OpenEXR file.
    pub fn read_exr(path: &Path) -> Result<MotionFrame, CoherenceError> {
        let ch = ExrChannels::read(path).map_err(|message| CoherenceError::Read {
            path: path.into(),
            message,
        })?;
        let need = |name: &str| {
            ch.get(name).ok_or_else(|| CoherenceError::MissingChannel {
                path: path.into(),
                channel: name.to_string(),
                found: ch.names(),
            })
        };
        let (r, g, b) = (need("R")?, need("G")?, need("B")?);
        let (z, mx, my) = (need("Z")?, need("motion.x")?, need("motion.y")?);
        let n = ch.width * ch.height;
        let frame = MotionFrame {
            width: ch.width,
            height: ch.height,
            rgb: (0..n).map(|i| [r[i], g[i], b[i]]).collect(),
            alpha: ch.get("A").map_or_else(|| vec![1.0; n], <[f32]>::to_vec),
            depth: z.to_vec(),
            motion: (0..n).map(|i| [mx[i], my[i]]).collect(),
            motion_z: ch.get("motion.z").map(<[f32]>::to_vec),
        };
        frame.validate().map_err(|e| CoherenceError::Read {
            path: path.into(),
            message: e.to_string(),
        })?;
        Ok(frame)
    }
}
