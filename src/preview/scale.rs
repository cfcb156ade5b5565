//! Shrinking a stroke stream to the preview raster.
//!
//! Projection is linear in the canvas size: a camera with a canvas `s` times as large
//! (same field of view) puts every point at `s` times its pixel coordinates and makes
//! every projected width `s` times as wide. So instead of building the strokes again with
//! a smaller camera, which would change the depth buffer's resolution and with it a few
//! borderline visibility decisions, the preview builds them at the scene's size and
//! scales the 2D result. This keeps the set of strokes independent of the scale.

use crate::stream::StrokeStream;

/// `width × height` scaled by `scale`, rounded, at least one pixel each way.
pub fn scaled_size(width: u32, height: u32, scale: f32) -> (u32, u32) {
    let f = |v: u32| ((v as f64 * scale as f64).round() as u32).max(1);
    (f(width), f(height))
}

/// Scales the stream's canvas, every point and every width by `scale` (1 leaves it as is).
pub fn scale_stream(stream: &mut StrokeStream, scale: f32) {
    if scale == 1.0 {
        return;
    }
    (stream.width, stream.height) = scaled_size(stream.width, stream.height, scale);
    for s in &mut stream.strokes {
        s.width *= scale;
        for p in &mut s.points {
            p.pos *= scale;
        }
    }
}
