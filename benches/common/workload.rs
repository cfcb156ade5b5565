//! The benchmark workload shared by the paint and frame benches: `n` random strokes on a
//! `w × h` canvas, mean width 12 px, mean length 40 px, 8 path points each, one preset.
//! It is `impasto bench`'s own workload generator, so both report on the same strokes.

use impasto::bench::{stream, Workload};
use impasto::brush::PresetLibrary;
use impasto::stream::StrokeStream;

/// `n` strokes of `preset` on a `w × h` canvas (seeded, so every run paints the same).
pub fn workload(preset: &str, n: usize, w: u32, h: u32) -> StrokeStream {
    let lib = PresetLibrary::builtin();
    let wl = Workload {
        strokes: n,
        width: w,
        height: h,
        stroke_width: 12.0,
        threads: 1,
    };
    stream(&wl, lib.get(preset).expect("preset"))
}
