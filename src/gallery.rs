//! The brush gallery: a swatch sheet with one row per preset.
//!
//! Each row is [`ROW_W`] × [`ROW_H`] pixels in three panels, painted with the preset's
//! own model through [`composite::paint_reference`]:
//!
//! 1. an S-curve whose pressure ramps from almost nothing to full;
//! 2. a long wave that runs dry (its depletion is raised, if needed, so the load runs
//!    out before the end: `depletion ≥ 1.8 · load / length`);
//! 3. a blue stroke dragged across a wet yellow stripe laid just before it by a stamp
//!    brush, to show mixing, pickup and smear.
//!
//! Rows follow the library's order (sorted by name). The sheet uses a crude fixed-light
//! relief ([`relief_preview`]) so that paint thickness shows; real impasto lighting is
//! [`crate::shade`]'s job.
//!
//! The gallery is a consumer of the brushes, like the renderer: it builds stroke streams
//! and hands them to the compositor, so it sits beside [`crate::composite`] rather than
//! inside [`crate::brush`], which must not depend on its own consumer. This module builds
//! strokes and images; it adds no painting of its own.

use std::io::Write;
use std::path::Path;

use glam::Vec2;

use crate::brush::{BrushPreset, PresetLibrary};
use crate::canvas::{Canvas, CanvasConfig};
use crate::composite;
use crate::error::{Error, Result};
use crate::stream::StrokeStream;
use crate::strokes::{Stroke, StrokePoint};

/// Row width in pixels.
pub const ROW_W: u32 = 768;
/// Row height in pixels.
pub const ROW_H: u32 = 112;
/// Gap between rows in the sheet, in pixels (filled with the ground colour).
pub const ROW_GAP: u32 = 4;

const PANEL: f32 = ROW_W as f32 / 3.0;

fn stroke(id: u64, points: Vec<StrokePoint>, width: f32, color: [f32; 3], brush: usize) -> Stroke {
    Stroke {
        id,
        points,
        width,
        color,
        opacity: 1.0,
        depth: 10.0 - id as f32,
        brush,
        seed: 0x5eed_0000 + id,
    }
}

fn pt(x: f32, y: f32, pressure: f32) -> StrokePoint {
    StrokePoint {
        pos: Vec2::new(x, y),
        pressure,
        tilt: 0.0,
    }
}

/// The stroke stream of one gallery row for `preset`.
pub fn row_stream(preset: &BrushPreset) -> StrokeStream {
    let mid = ROW_H as f32 * 0.5;
    // 1. S-curve with a pressure ramp.
    let n = 16;
    let s_curve: Vec<StrokePoint> = (0..n)
        .map(|i| {
            let f = i as f32 / (n - 1) as f32;
            let x = 18.0 + f * (PANEL - 36.0);
            let y = mid - 26.0 * (f * std::f32::consts::TAU).sin();
            pt(x, y, 0.05 + 0.95 * f)
        })
        .collect();
    // 2. A long wave that runs dry: one and a half periods across the panel.
    let n = 24;
    let wave: Vec<StrokePoint> = (0..n)
        .map(|i| {
            let f = i as f32 / (n - 1) as f32;
            let x = PANEL + 14.0 + f * (PANEL - 28.0);
            let y = mid - 24.0 * (f * 3.0 * std::f32::consts::PI).sin();
            pt(x, y, 0.8)
        })
        .collect();
    let wave_len: f32 = wave.windows(2).map(|w| w[0].pos.distance(w[1].pos)).sum();
    let mut dry = preset.clone();
    dry.params.depletion = dry
        .params
        .depletion
        .max(1.8 * dry.params.load / wave_len)
        .min(1.0);
    // 3. A wet yellow stripe, then a blue drag across it.
    let sx = 2.0 * PANEL + PANEL * 0.5;
    let stripe = vec![pt(sx, 8.0, 1.0), pt(sx, ROW_H as f32 - 8.0, 1.0)];
    let drag: Vec<StrokePoint> = (0..8)
        .map(|i| {
            let f = i as f32 / 7.0;
            pt(
                2.0 * PANEL + 20.0 + f * (PANEL - 40.0),
                mid + 4.0 * (f * 3.0).sin(),
                0.85,
            )
        })
        .collect();
    let stripe_brush = crate::sheet::stripe_brush("gallery-stripe", 0.5, 1.0);
    StrokeStream {
        frame: 0,
        width: ROW_W,
        height: ROW_H,
        seed: 0,
        canvas: CanvasConfig::default(),
        brushes: vec![preset.clone(), dry, stripe_brush],
        strokes: vec![
            stroke(1, s_curve, 26.0, [0.55, 0.12, 0.05], 0),
            stroke(2, wave, 22.0, [0.03, 0.06, 0.45], 1),
            stroke(3, stripe, 40.0, [0.85, 0.62, 0.02], 2),
            stroke(4, drag, 24.0, [0.02, 0.05, 0.55], 0),
        ],
    }
}

/// Paints one gallery row for `preset`.
pub fn render_row(preset: &BrushPreset) -> Result<Canvas> {
    composite::paint_reference(&row_stream(preset))
}

/// The whole sheet: one row per preset of `lib`, in the library's order.
pub fn render_gallery(lib: &PresetLibrary) -> Result<image::RgbImage> {
    let presets: Vec<&BrushPreset> = lib.iter().collect();
    let rows = presets.len() as u32;
    let height = rows * ROW_H + rows.saturating_sub(1) * ROW_GAP;
    let ground = CanvasConfig::default()
        .ground
        .map(crate::color::linear_to_srgb8);
    let mut img = image::RgbImage::from_pixel(ROW_W, height.max(1), image::Rgb(ground));
    for (i, p) in presets.iter().enumerate() {
        let row = relief_preview(&render_row(p)?);
        image::imageops::replace(&mut img, &row, 0, (i as u32 * (ROW_H + ROW_GAP)) as i64);
    }
    Ok(img)
}

/// A quick relief preview of `canvas`: the paint colour lit by a fixed light from the
/// top left over the paint height (plus a little of the grain), so thickness and ridges
/// show. A stand-in for [`crate::shade`], for swatches only.
pub fn relief_preview(canvas: &Canvas) -> image::RgbImage {
    let (w, h) = (canvas.width(), canvas.height_px());
    let z = |r: usize, c: usize| canvas.height[[r, c]] + 0.15 * canvas.grain[[r, c]];
    let light = glam::Vec3::new(-0.6, -0.6, 1.0).normalize();
    let mut img = image::RgbImage::new(w as u32, h as u32);
    for (x, y, px) in img.enumerate_pixels_mut() {
        let (r, c) = (y as usize, x as usize);
        let hx = z(r, (c + 1).min(w - 1)) - z(r, c.saturating_sub(1));
        let hy = z((r + 1).min(h - 1), c) - z(r.saturating_sub(1), c);
        let n = glam::Vec3::new(-hx, -hy, 1.0).normalize();
        let shade = (n.dot(light) / light.z).clamp(0.35, 1.6);
        let rgb = canvas.rgb_at(r, c);
        *px = image::Rgb(rgb.map(|v| crate::color::linear_to_srgb8(v * shade)));
    }
    img
}

/// Writes `img` as PNG to `path` atomically (a temporary file beside it, then a rename),
/// so a failure never leaves a half-written file.
pub fn write_png(img: &image::RgbImage, path: &Path) -> Result<()> {
    let io = |source| Error::Io {
        path: path.display().to_string(),
        source,
    };
    let mut bytes = Vec::new();
    img.write_to(
        &mut std::io::Cursor::new(&mut bytes),
        image::ImageFormat::Png,
    )
    .map_err(|e| Error::Invalid(format!("{}: cannot encode PNG: {e}", path.display())))?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out.png".into());
    let tmp = path.with_file_name(format!(".{name}.tmp{}", std::process::id()));
    let result = std::fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(&bytes).and_then(|_| f.sync_all()))
        .and_then(|_| std::fs::rename(&tmp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io)
}
