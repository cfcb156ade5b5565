//! Writing a stroke stream as a Painter script.
//!
//! The layout follows Painter 2017's own recordings: a header (`script_version_number`,
//! `artist_name`, `start_time`, `start_random` with the stream's seed, the first stroke's
//! `variant`, `max_size_slider` and `build`, `stroke_opacity`, `color`, then `new_3` with
//! the canvas size, resolution and paper colour), the strokes in painting order as
//! `stroke_start`, `pnt …` lines and `stroke_end`, and `end_time`. `variant`,
//! `max_size_slider` + `build`, `stroke_opacity` and `color` lines are written only where
//! the value changes between strokes.
//!
//! Exactness: coordinates, pressure, sizes and opacity are printed with the shortest
//! decimal text that reads back as the same `f32` (at least Painter's usual number of
//! decimals), so export → parse returns identical values. Colours are 8-bit sRGB, exact
//! when the stream's colours are. A stroke whose seed is not the previous seed plus one
//! gets its own `start_random` line (a command Painter knows), so replay gives each
//! stroke the seed it had; [`ExportOptions::carry_seeds`] turns that off. Tilt goes
//! through `tlt`/`brg` (see [`tilt`]) and comes back to within about 1e-5.
//!
//! Times are 1/60 s ticks: one tick per point and [`ExportOptions::stroke_gap`] ticks
//! between strokes, so they rise through the file. Nothing is written to `out` unless
//! the whole stream is valid.

use std::fmt::Write as _;
use std::io::Write;

use glam::Vec2;

use super::tilt;
use super::{PainterError, MAX_BRUSH_SIZE, MAX_CANVAS_PIXELS, MAX_CANVAS_SIDE, MAX_COORDINATE};
use crate::color::linear_to_srgb8;
use crate::stream::StrokeStream;

/// Export settings.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ExportOptions {
    /// `artist_name`. Default: empty.
    pub artist: String,
    /// Text after `start_time date` and `end_time date` (fixed, so output is
    /// deterministic). Default: `Thu, Jan 1, 1970 time 12:00 AM`.
    pub date: String,
    /// Brush library written in `variant` lines. Default: `Painter Brushes`.
    pub library: String,
    /// Document name in `new_3`. Default: `impasto`.
    pub document: String,
    /// Time of the first point, in 1/60 s ticks. Default: 0.
    pub start_tick: i64,
    /// Ticks between the last point of a stroke and the first of the next. Default: 30.
    pub stroke_gap: i64,
    /// Write `start_random` before strokes whose seed does not follow from the previous
    /// one. Default: true.
    pub carry_seeds: bool,
}

impl Default for ExportOptions {
    fn default() -> Self {
        ExportOptions {
            artist: String::new(),
            date: "Thu, Jan 1, 1970 time 12:00 AM".into(),
            library: "Painter Brushes".into(),
            document: "impasto".into(),
            start_tick: 0,
            stroke_gap: 30,
            carry_seeds: true,
        }
    }
}

/// `v` with the shortest text that reads back as the same `f32`, padded to at least
/// `min_decimals` decimals.
pub fn format_f32(v: f32, min_decimals: usize) -> String {
    let mut s = format!("{v}");
    if s == "-0" {
        s = "0".into();
    }
    let decimals = s.find('.').map(|d| s.len() - d - 1);
    match decimals {
        None if min_decimals > 0 => {
            s.push('.');
            s.push_str(&"0".repeat(min_decimals));
        }
        Some(d) if d < min_decimals => s.push_str(&"0".repeat(min_decimals - d)),
        _ => {}
    }
    s
}

fn quoted(s: &str, what: &str) -> Result<String, PainterError> {
    if s.contains(['"', '\r', '\n']) {
        return Err(PainterError::Export(format!(
            "{what} {s:?} holds a double quote or line break, which a Painter script cannot carry"
        )));
    }
    Ok(format!("\"{s}\""))
}

fn rgb8(c: [f32; 3]) -> [u8; 3] {
    c.map(linear_to_srgb8)
}

fn color_line(name: &str, c: [u8; 3]) -> String {
    format!("{name} red {} green {} blue {}\n", c[0], c[1], c[2])
}

fn seed_line(seed: u64) -> String {
    format!("start_random {} {}\n", seed >> 32, seed & 0xffff_ffff)
}

/// Checks `stream` and returns each stroke's `variant` line.
fn validate(stream: &StrokeStream, opts: &ExportOptions) -> Result<Vec<String>, PainterError> {
    let bad = |m: String| Err(PainterError::Export(m));
    let (w, h) = (stream.width, stream.height);
    if w == 0
        || h == 0
        || w > MAX_CANVAS_SIDE
        || h > MAX_CANVAS_SIDE
        || w as u64 * h as u64 > MAX_CANVAS_PIXELS
    {
        return bad(format!("canvas {w}×{h} is outside 1..={MAX_CANVAS_SIDE} pixels a side / {MAX_CANVAS_PIXELS} pixels"));
    }
    let library = quoted(&opts.library, "brush library")?;
    let mut variants = Vec::with_capacity(stream.strokes.len());
    for (i, s) in stream.strokes.iter().enumerate() {
        let Some(preset) = stream.brushes.get(s.brush) else {
            return bad(format!(
                "stroke #{i} (id {}) names brush #{} of {}",
                s.id,
                s.brush,
                stream.brushes.len()
            ));
        };
        let Some(pv) = preset.painter.first() else {
            return bad(format!("brush preset `{}` names no Painter variant; add a [[painter]] table with `category` and `variant` to it", preset.name));
        };
        variants.push(format!(
            "variant {library} {} {}\n",
            quoted(&pv.category, "Painter category")?,
            quoted(&pv.variant, "Painter variant")?
        ));
        if !(s.width > 0.0 && s.width <= MAX_BRUSH_SIZE) {
            return bad(format!("stroke #{i} (id {}) has width {}; expected above 0 and at most {MAX_BRUSH_SIZE} pixels", s.id, s.width));
        }
        if !(0.0..=1.0).contains(&s.opacity) {
            return bad(format!(
                "stroke #{i} (id {}) has opacity {}; expected 0 to 1",
                s.id, s.opacity
            ));
        }
        if s.points.is_empty() {
            return bad(format!("stroke #{i} (id {}) has no points", s.id));
        }
        for p in &s.points {
            if !(p.pos.x.abs() <= MAX_COORDINATE
                && p.pos.y.abs() <= MAX_COORDINATE
                && p.pressure.is_finite())
            {
                return bad(format!("stroke #{i} (id {}) has a point at ({}, {}) pressure {}; expected finite values within {MAX_COORDINATE} pixels", s.id, p.pos.x, p.pos.y, p.pressure));
            }
        }
    }
    Ok(variants)
}

/// The script text for `stream`.
pub fn script_text(stream: &StrokeStream, opts: &ExportOptions) -> Result<String, PainterError> {
    let variants = validate(stream, opts)?;
    let mut o = String::new();
    o.push_str("script_version_number version 10\n");
    let _ = writeln!(o, "artist_name {}", quoted(&opts.artist, "artist name")?);
    let _ = writeln!(
        o,
        "start_time date {}",
        opts.date.replace(['\r', '\n'], " ")
    );
    o.push_str(&seed_line(stream.seed));
    let first = stream.strokes.first();
    let (mut variant, mut width, mut opacity, mut color) = (None, None, None, [0u8; 3]);
    if let Some(s) = first {
        o.push_str(&variants[0]);
        let _ = writeln!(o, "max_size_slider {:>11}\nbuild", format_f32(s.width, 5));
        let _ = writeln!(o, "stroke_opacity {}", format_f32(s.opacity, 5));
        color = rgb8(s.color);
        (variant, width, opacity) = (Some(&variants[0]), Some(s.width), Some(s.opacity));
    }
    o.push_str(&color_line("color", color));
    let paper = rgb8(stream.canvas.ground);
    let _ = writeln!(
        o,
        "new_3 {} width {} height {} resolution   72.00000 width_unit 1 height_unit 1 \
         resolution_unit 1 paper_color red {} green {} blue {} movie 0 frames 1",
        quoted(&opts.document, "document name")?,
        stream.width,
        stream.height,
        paper[0],
        paper[1],
        paper[2]
    );
    let (mut base, mut since) = (stream.seed, 0u64);
    let mut t = opts.start_tick;
    for (i, s) in stream.strokes.iter().enumerate() {
        if variant != Some(&variants[i]) {
            o.push_str(&variants[i]);
            variant = Some(&variants[i]);
        }
        if width != Some(s.width) {
            let _ = writeln!(o, "max_size_slider {:>11}\nbuild", format_f32(s.width, 5));
            width = Some(s.width);
        }
        if opacity != Some(s.opacity) {
            let _ = writeln!(o, "stroke_opacity {}", format_f32(s.opacity, 5));
            opacity = Some(s.opacity);
        }
        let c = rgb8(s.color);
        if c != color {
            o.push_str(&color_line("color", c));
            color = c;
        }
        if opts.carry_seeds && s.seed != base.wrapping_add(since) {
            o.push_str(&seed_line(s.seed));
            (base, since) = (s.seed, 0);
        }
        since = since.wrapping_add(1);
        o.push_str("stroke_start\n");
        let pos: Vec<Vec2> = s.points.iter().map(|p| p.pos).collect();
        for (p, dir) in s.points.iter().zip(tilt::directions(&pos)) {
            let (tlt, brg) = tilt::to_painter(p.tilt, dir);
            let _ = writeln!(
                o,
                "pnt x {:>7} y {:>7} time {t} prs {} tlt {} brg {} whl 1.00 rot 0.00",
                format_f32(p.pos.x, 2),
                format_f32(p.pos.y, 2),
                format_f32(p.pressure.clamp(0.0, 1.0), 2),
                format_f32(tlt, 2),
                format_f32(brg, 2),
            );
            t = t.saturating_add(1);
        }
        o.push_str("stroke_end\n");
        t = t.saturating_add(opts.stroke_gap.max(0));
    }
    let _ = writeln!(o, "end_time date {}", opts.date.replace(['\r', '\n'], " "));
    Ok(o)
}

/// Writes `stream` as a Painter script to `out` (nothing is written if it is invalid).
pub fn write_script(
    stream: &StrokeStream,
    opts: &ExportOptions,
    out: &mut impl Write,
) -> Result<(), PainterError> {
    let text = script_text(stream, opts)?;
    out.write_all(text.as_bytes())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shortest_round_trip_numbers() {
        assert_eq!(format_f32(824.0, 2), "824.00");
        assert_eq!(format_f32(14.0, 5), "14.00000");
        assert_eq!(format_f32(0.1, 2), "0.10");
        assert_eq!(format_f32(-0.0, 2), "0.00");
        for v in [0.1f32, 1.0 / 3.0, 1234.567, 1e-7, 16383.99] {
            assert_eq!(format_f32(v, 2).parse::<f32>().unwrap(), v);
        }
    }
}
