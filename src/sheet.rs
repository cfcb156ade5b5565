//! The anatomy sheet: `impasto brushes gallery`, one labelled row per preset showing
//! what a painter checks a brush by.
//!
//! Each row holds, left to right: the preset's name; one straight stroke at 8, 24 and
//! 96 px; a pressure ramp (from a touch to full pressure); a blue stroke dragged across
//! a wet yellow stripe and across a dry one (pickup and mixing against covering); and a
//! long wave whose load runs out (its depletion raised, with no reserve, so it runs
//! dry before the end). Columns are headed by their names. Strokes are painted with the
//! preset's own model through [`crate::composite`] and lit with the default impasto
//! light ([`crate::shade`]), as a render is.
//!
//! Labels are drawn with the DejaVu Sans font (Debian `fonts-dejavu-core`), as the
//! bench chart's are; without it the sheet has no text. Like [`crate::gallery`] this
//! module builds strokes and images and adds no painting of its own.

use glam::Vec2;
use plotters::prelude::*;

use crate::brush::{BrushParams, BrushPreset, PresetLibrary};
use crate::canvas::CanvasConfig;
use crate::composite;
use crate::error::{Error, Result};
use crate::output::png::png_samples;
use crate::output::{FramePasses, OutputOptions};
use crate::shade::ShadeConfig;
use crate::stream::StrokeStream;
use crate::strokes::{Stroke, StrokePoint};

/// Sheet width in pixels.
pub const SHEET_W: u32 = 1260;
/// Height of one preset's row in pixels.
pub const ROW_H: u32 = 150;
/// Height of the column headings in pixels.
pub const HEAD_H: u32 = 28;
/// The column headings and the x at which each column starts.
const COLUMNS: [(&str, f32); 7] = [
    ("8 px", 130.0),
    ("24 px", 215.0),
    ("96 px", 345.0),
    ("pressure ramp", 555.0),
    ("over wet", 775.0),
    ("over dry", 905.0),
    ("depletion", 1035.0),
];

const RED: [f32; 3] = [0.62, 0.06, 0.03];
const BLUE: [f32; 3] = [0.02, 0.05, 0.55];
const YELLOW: [f32; 3] = [0.85, 0.62, 0.02];
const GREEN: [f32; 3] = [0.03, 0.22, 0.12];

fn pt(x: f32, y: f32, pressure: f32) -> StrokePoint {
    StrokePoint {
        pos: Vec2::new(x, y),
        pressure,
        tilt: 0.0,
    }
}

/// `n + 1` points from `(x0, y)` to `(x1, y)`, pressure `p(f)` at share `f` of the way.
fn line(x0: f32, x1: f32, y: f32, n: usize, p: impl Fn(f32) -> f32) -> Vec<StrokePoint> {
    (0..=n)
        .map(|i| {
            let f = i as f32 / n as f32;
            pt(x0 + (x1 - x0) * f, y, p(f))
        })
        .collect()
}

/// A stamp brush that lays a stripe for a drag test: `thickness` height units, wet
/// (`wetness` 1) or dry (0). The gallery's golden rows use it too.
pub(crate) fn stripe_brush(name: &str, thickness: f32, wetness: f32) -> BrushPreset {
    BrushPreset {
        name: name.into(),
        description: "stripe under the drag test".into(),
        model: "stamp".into(),
        painter: Vec::new(),
        params: BrushParams {
            opacity: 1.0,
            hardness: 0.8,
            taper: 0.0,
            thickness,
            wetness,
            ..Default::default()
        },
    }
}

/// The stroke stream of one sheet row for `preset`.
pub fn row_stream(preset: &BrushPreset) -> StrokeStream {
    let mid = ROW_H as f32 * 0.5;
    let x = |k: usize| COLUMNS[k].1;
    let wave: Vec<StrokePoint> = (0..=40)
        .map(|i| {
            let f = i as f32 / 40.0;
            let y = mid - 30.0 * (f * 3.0 * std::f32::consts::PI).sin();
            pt(x(6) + f * 200.0, y, 0.9)
        })
        .collect();
    let wave_len: f32 = wave.windows(2).map(|w| w[0].pos.distance(w[1].pos)).sum();
    let mut dry = preset.clone();
    dry.params.reserve = 0.0;
    dry.params.depletion = dry
        .params
        .depletion
        .max(1.6 * dry.params.load / wave_len)
        .min(1.0);
    let strokes = vec![
        (line(x(0), x(0) + 70.0, mid, 20, |_| 1.0), 8.0, RED, 0),
        (line(x(1), x(1) + 110.0, mid, 30, |_| 1.0), 24.0, RED, 0),
        (
            line(x(2) + 10.0, x(2) + 180.0, mid, 40, |_| 1.0),
            96.0,
            RED,
            0,
        ),
        (
            line(x(3), x(3) + 200.0, mid, 40, |f| 0.05 + 0.95 * f),
            36.0,
            BLUE,
            0,
        ),
        (
            vec![
                pt(x(4) + 55.0, 10.0, 1.0),
                pt(x(4) + 55.0, ROW_H as f32 - 10.0, 1.0),
            ],
            36.0,
            YELLOW,
            2,
        ),
        (
            vec![
                pt(x(5) + 55.0, 10.0, 1.0),
                pt(x(5) + 55.0, ROW_H as f32 - 10.0, 1.0),
            ],
            36.0,
            YELLOW,
            3,
        ),
        (line(x(4), x(4) + 110.0, mid, 30, |_| 0.9), 24.0, BLUE, 0),
        (line(x(5), x(5) + 110.0, mid, 30, |_| 0.9), 24.0, BLUE, 0),
        (wave, 24.0, GREEN, 1),
    ];
    StrokeStream {
        frame: 0,
        width: SHEET_W,
        height: ROW_H,
        seed: 0,
        canvas: CanvasConfig::default(),
        brushes: vec![
            preset.clone(),
            dry,
            stripe_brush("sheet-wet-stripe", 0.4, 1.0),
            stripe_brush("sheet-dry-stripe", 0.4, 0.0),
        ],
        strokes: strokes
            .into_iter()
            .enumerate()
            .map(|(i, (points, width, color, brush))| Stroke {
                id: i as u64 + 1,
                points,
                width,
                color,
                opacity: 1.0,
                depth: 20.0 - i as f32,
                brush,
                seed: 0x5eed_0000 + i as u64,
            })
            .collect(),
    }
}

/// One row of the sheet for `preset`, lit, as 8-bit sRGB.
pub fn render_row(preset: &BrushPreset) -> Result<image::RgbImage> {
    let canvas = composite::paint_reference(&row_stream(preset))?;
    let passes = FramePasses::from_canvas(&canvas, &ShadeConfig::default())?;
    let bytes = png_samples(&passes, &OutputOptions::default());
    let (w, h) = (passes.width() as u32, passes.height_px() as u32);
    let ch = bytes.len() / (w as usize * h as usize).max(1);
    let rgb: Vec<u8> = bytes
        .chunks_exact(ch.max(1))
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    image::RgbImage::from_raw(w, h, rgb)
        .ok_or_else(|| Error::Invalid("sheet row: unexpected PNG sample layout".into()))
}

/// The whole sheet: column headings, then one labelled row per preset of `lib`, in
/// the library's order.
pub fn render_sheet(lib: &PresetLibrary) -> Result<image::RgbImage> {
    let presets: Vec<&BrushPreset> = lib.iter().collect();
    let height = HEAD_H + presets.len() as u32 * ROW_H;
    let ground = CanvasConfig::default()
        .ground
        .map(crate::color::linear_to_srgb8);
    let mut img = image::RgbImage::from_pixel(SHEET_W, height, image::Rgb(ground));
    for (i, p) in presets.iter().enumerate() {
        let row = render_row(p)?;
        image::imageops::replace(&mut img, &row, 0, (HEAD_H + i as u32 * ROW_H) as i64);
    }
    let names: Vec<&str> = presets.iter().map(|p| p.name.as_str()).collect();
    label(&mut img, &names)?;
    Ok(img)
}

/// Draws the column headings and each row's preset name onto the sheet.
fn label(img: &mut image::RgbImage, names: &[&str]) -> Result<()> {
    if !crate::bench::chart::load_font() {
        return Ok(());
    }
    let (w, h) = img.dimensions();
    let bad = |e: String| Error::Invalid(format!("anatomy sheet labels: {e}"));
    {
        let root = BitMapBackend::with_buffer(img.as_mut(), (w, h)).into_drawing_area();
        let head = ("sans-serif", 15).into_font().color(&RGBColor(40, 36, 30));
        let name = ("sans-serif", 17).into_font().color(&RGBColor(20, 18, 15));
        for (text, x) in COLUMNS {
            root.draw_text(text, &head, (x as i32, 6))
                .map_err(|e| bad(e.to_string()))?;
        }
        for (i, n) in names.iter().enumerate() {
            let y = (HEAD_H + i as u32 * ROW_H + ROW_H / 2 - 9) as i32;
            root.draw_text(n, &name, (10, y))
                .map_err(|e| bad(e.to_string()))?;
        }
        root.present().map_err(|e| bad(e.to_string()))?;
    }
    Ok(())
}
