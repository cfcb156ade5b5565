//! A parsed recording as a stroke stream, so impasto's own compositor can paint it.
//!
//! How the script's state becomes [`Stroke`] fields:
//!
//! | stroke field | from |
//! |---|---|
//! | canvas size, ground | `new_3` width, height, `paper_color` (sRGB → linear) |
//! | `points[].pos` | `pnt` x, y (canvas pixels, origin top-left) |
//! | `points[].pressure` | `pnt` prs (1 when absent) |
//! | `points[].tilt` | `pnt` tlt and brg, see [`tilt`] |
//! | `width` | `max_size_slider` (pixel diameter), else [`ReplayOptions::default_size`] |
//! | `color` | the last `color` (8-bit sRGB → linear) |
//! | `opacity` | the last `stroke_opacity`, else 1 |
//! | `brush` | the last `variant` through the [`BrushMap`] rules |
//! | `id` | stroke index in the file |
//! | `depth` | `n − index`, so far-to-near order is file order |
//! | `seed` | the last `start_random` plus strokes started since it |
//!
//! `min_radius_fraction_slider f` (Painter's minimum size at zero pressure) sets the
//! preset's `pressure_spread` to `1 − f` for the strokes it covers, so the footprint is
//! `f + (1 − f)·pressure` of the full width, as in Painter; strokes without it keep the
//! preset's own value. Times are not used (so `dt = 0` changes nothing); repeated points
//! are kept, as the brush models accept them; strokes with no points are dropped and
//! listed in the report. This module builds data only; it does not paint.

use std::collections::BTreeMap;

use glam::Vec2;

use super::script::Script;
use super::tilt;
use super::variants::BrushMap;
use super::PainterError;
use crate::brush::{BrushPreset, PresetLibrary};
use crate::canvas::CanvasConfig;
use crate::color::srgb8_to_linear;
use crate::stream::StrokeStream;
use crate::strokes::{Stroke, StrokePoint};

/// Replay settings.
#[derive(Clone, Debug, PartialEq)]
pub struct ReplayOptions {
    /// Brush diameter in pixels for strokes before any `max_size_slider` (Painter takes it
    /// from the variant's saved settings, which the script does not hold). Default: 20.
    pub default_size: f32,
}

impl Default for ReplayOptions {
    fn default() -> Self {
        ReplayOptions { default_size: 20.0 }
    }
}

/// What a replay did, for `--verbose`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ReplayReport {
    /// Strokes in the stream.
    pub strokes: usize,
    /// Points in the stream.
    pub points: usize,
    /// Lines of `stroke_start`s with no points, which were dropped.
    pub empty_strokes: Vec<u32>,
    /// Each distinct `category / variant` with the preset chosen and the rule that chose it.
    pub mappings: Vec<(String, String, String)>,
}

fn to_rgb(c: [u8; 3]) -> [f32; 3] {
    srgb8_to_linear(c.map(f32::from))
}

/// Builds the stroke stream of `script`, painting with presets from `lib` chosen by `map`.
pub fn to_stream(
    script: &Script,
    lib: &PresetLibrary,
    map: &BrushMap,
    opts: &ReplayOptions,
) -> Result<(StrokeStream, ReplayReport), PainterError> {
    let canvas = script.canvas.as_ref().ok_or_else(|| {
        if let Some(w) = script.warnings.iter().find(|w| w.message.contains("new_3")) {
            return PainterError::Replay(format!(
                "the recording's `new_3` at line {} was skipped ({}), so the canvas size is unknown",
                w.line, w.message
            ));
        }
        PainterError::Replay(
            "the recording has no `new_3` command, so the canvas size is unknown".into(),
        )
    })?;
    if !(opts.default_size > 0.0 && opts.default_size.is_finite()) {
        return Err(PainterError::Replay(format!(
            "default brush size {} must be a positive number of pixels",
            opts.default_size
        )));
    }
    let mut report = ReplayReport::default();
    let mut resolved: BTreeMap<(String, String), String> = BTreeMap::new();
    let mut table: BTreeMap<(String, Option<u32>), usize> = BTreeMap::new();
    let mut brushes: Vec<BrushPreset> = Vec::new();
    let painted: Vec<_> = script
        .strokes
        .iter()
        .filter(|s| {
            if s.points.is_empty() {
                report.empty_strokes.push(s.line);
            }
            !s.points.is_empty()
        })
        .collect();
    let n = painted.len();
    let mut strokes = Vec::with_capacity(n);
    for (i, s) in painted.into_iter().enumerate() {
        let (cat, var) = match &s.state.variant {
            Some((v, _)) => (v.category.clone(), v.variant.clone()),
            None => (String::new(), String::new()),
        };
        let key = (cat.clone(), var.clone());
        let preset_name = match resolved.get(&key) {
            Some(p) => p.clone(),
            None => {
                let line = s.state.variant.as_ref().map_or(s.line, |(_, l)| *l);
                let r = map.resolve(lib, &cat, &var, line)?;
                report
                    .mappings
                    .push((format!("{cat} / {var}"), r.preset.clone(), r.rule));
                resolved.insert(key, r.preset.clone());
                r.preset
            }
        };
        let fraction = s.state.min_radius_fraction;
        let bkey = (preset_name.clone(), fraction.map(f32::to_bits));
        let brush = match table.get(&bkey) {
            Some(&b) => b,
            None => {
                let mut preset = lib
                    .get(&preset_name)
                    .map_err(|e| PainterError::Replay(e.to_string()))?
                    .clone();
                if let Some(f) = fraction {
                    preset.params.pressure_spread = (1.0 - f).clamp(0.0, 1.0);
                }
                brushes.push(preset);
                table.insert(bkey, brushes.len() - 1);
                brushes.len() - 1
            }
        };
        let pos: Vec<Vec2> = s.points.iter().map(|p| Vec2::new(p.x, p.y)).collect();
        let dirs = tilt::directions(&pos);
        let points = s
            .points
            .iter()
            .zip(pos.iter().zip(&dirs))
            .map(|(p, (&pos, &dir))| StrokePoint {
                pos,
                pressure: p.prs,
                tilt: tilt::from_painter(p.tlt, p.brg, dir),
            })
            .collect::<Vec<_>>();
        report.points += points.len();
        strokes.push(Stroke {
            id: i as u64,
            points,
            width: s.state.max_size.unwrap_or(opts.default_size),
            color: to_rgb(s.state.color),
            opacity: s.state.opacity.unwrap_or(1.0),
            depth: (n - i) as f32,
            brush,
            seed: s.seed,
        });
    }
    report.strokes = strokes.len();
    // Written out in full so that a field added to CanvasConfig later takes its default.
    #[allow(clippy::needless_update)]
    let canvas_config = CanvasConfig {
        ground: to_rgb(canvas.paper),
        ..CanvasConfig::default()
    };
    Ok((
        StrokeStream {
            frame: 0,
            width: canvas.width,
            height: canvas.height,
            seed: script.start_random.unwrap_or(0),
            canvas: canvas_config,
            brushes,
            strokes,
        },
        report,
    ))
}
