//! Small Painter recordings written for the anatomy measurements, and their replay to
//! the pixels `impasto replay` writes by default (8-bit sRGB PNG samples, with the
//! default impasto lighting, relief and grain).

use crate::brush::PresetLibrary;
use crate::canvas::Canvas;
use crate::output::png::png_samples;
use crate::output::{FramePasses, OutputOptions};
use crate::painter::{self, BrushMap, ParseOptions, ReplayOptions};
use crate::shade::ShadeConfig;

/// The mid-grey ground every measurement paints on (`new_3 … paper_color`).
pub const GROUND: [u8; 3] = [128, 128, 128];

/// One stroke of a recording: a brush, a colour, a diameter at pressure 1, a path.
#[derive(Clone, Debug)]
pub struct ScriptedStroke {
    /// Painter category and variant; the built-in brush map picks the preset.
    pub variant: (&'static str, &'static str),
    /// sRGB colour.
    pub color: [u8; 3],
    /// `max_size_slider`, pixels.
    pub width: f32,
    /// Path points `(x, y, pressure)`.
    pub points: Vec<(f32, f32, f32)>,
}

/// A straight stroke from `(x0, y)` to `(x1, y)` at pressure `p`, a point every 2 px.
pub fn straight(x0: f32, x1: f32, y: f32, p: impl Fn(f32) -> f32) -> Vec<(f32, f32, f32)> {
    let n = (((x1 - x0).abs() / 2.0).ceil() as usize).max(1);
    (0..=n)
        .map(|i| {
            let f = i as f32 / n as f32;
            (x0 + (x1 - x0) * f, y, p(f))
        })
        .collect()
}

/// A straight stroke from `from` to `to` at pressure 1, a point every 2 px.
pub fn line(from: (f32, f32), to: (f32, f32)) -> Vec<(f32, f32, f32)> {
    let (dx, dy) = (to.0 - from.0, to.1 - from.1);
    let n = (((dx * dx + dy * dy).sqrt() / 2.0).ceil() as usize).max(1);
    (0..=n)
        .map(|i| {
            let f = i as f32 / n as f32;
            (from.0 + dx * f, from.1 + dy * f, 1.0)
        })
        .collect()
}

/// The recording's text: a header, the canvas, then each stroke with its brush state.
pub fn script_text(w: u32, h: u32, strokes: &[ScriptedStroke]) -> String {
    let mut s =
        String::from("script_version_number version 10\nartist_name \"\"\nstart_random 1 2\n");
    let g = GROUND;
    for (k, st) in strokes.iter().enumerate() {
        s += &format!(
            "variant \"Painter Brushes\" \"{}\" \"{}\"\nmax_size_slider {:.5}\ncolor red {} green {} blue {}\n",
            st.variant.0, st.variant.1, st.width, st.color[0], st.color[1], st.color[2]
        );
        if k == 0 {
            s += &format!(
                "new_3 \"anatomy\" width {w} height {h} resolution 72.00000 width_unit 1 height_unit 1 resolution_unit 1 paper_color red {} green {} blue {} movie 0 frames 1\n",
                g[0], g[1], g[2]
            );
        }
        s += "stroke_start\n";
        for (i, &(x, y, p)) in st.points.iter().enumerate() {
            s += &format!(
                "pnt x {x:.2} y {y:.2} time {} prs {p:.2} tlt 0.00 brg 0.00 whl 1.00 rot 0.00\n",
                1000 + 10 * i
            );
        }
        s += "stroke_end\n";
    }
    s
}

/// An 8-bit sRGB image, row-major.
#[derive(Clone, Debug)]
pub struct Image {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// `width × height` RGB triples.
    pub rgb: Vec<[u8; 3]>,
}

impl Image {
    /// The pixel at `(x, y)`, or `None` outside.
    pub fn at(&self, x: i64, y: i64) -> Option<[u8; 3]> {
        (x >= 0 && y >= 0 && (x as usize) < self.width && (y as usize) < self.height)
            .then(|| self.rgb[y as usize * self.width + x as usize])
    }
}

/// Replays `text` as `impasto replay` does with its defaults and returns the PNG's
/// pixels.
pub fn replay(text: &str) -> crate::Result<Image> {
    let canvas = replay_canvas(text)?;
    let passes = FramePasses::from_canvas(&canvas, &ShadeConfig::default())?;
    let out = OutputOptions::default();
    let bytes = png_samples(&passes, &out);
    let (width, height) = (passes.width(), passes.height_px());
    let ch = bytes.len() / (width * height).max(1);
    let rgb = bytes
        .chunks_exact(ch.max(1))
        .map(|p| [p[0], p[1], p[2]])
        .collect();
    Ok(Image { width, height, rgb })
}

/// Replays `text` as `impasto replay` does with its defaults and returns the painted
/// canvas, before shading.
pub fn replay_canvas(text: &str) -> crate::Result<Canvas> {
    let bad = |e: painter::PainterError| crate::Error::Invalid(e.to_string());
    let script = painter::parse(text, &ParseOptions::default()).map_err(bad)?;
    let lib = PresetLibrary::builtin();
    let opts = ReplayOptions { default_size: 20.0 };
    let (stream, _) =
        painter::to_stream(&script, &lib, &BrushMap::default(), &opts).map_err(bad)?;
    crate::composite::paint(&stream, &Default::default())
}

/// Whether `c` differs from `ground` by more than 0.06 in summed 0–1 RGB: "painted".
pub fn painted(c: [u8; 3], ground: [u8; 3]) -> bool {
    let d: u32 = (0..3).map(|k| c[k].abs_diff(ground[k]) as u32).sum();
    d as f32 / 255.0 > 0.06
}
