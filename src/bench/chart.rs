//! The benchmark chart: strokes per second for each workload, one bar per model.

use std::path::Path;

use plotters::prelude::*;

use super::BenchResult;
use crate::error::{Error, Result};

const FONT_PATHS: &[&str] = &[
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
];

/// Registers a system sans-serif font for labels; false if none is installed.
pub(crate) fn load_font() -> bool {
    static LOADED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *LOADED.get_or_init(|| {
        for p in FONT_PATHS {
            if let Ok(bytes) = std::fs::read(p) {
                let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
                if plotters::style::register_font("sans-serif", FontStyle::Normal, bytes).is_ok() {
                    return true;
                }
            }
        }
        false
    })
}

/// The x-axis group a result belongs to, e.g. `20k 1080p 12px 2t`.
fn key(r: &BenchResult) -> String {
    let w = &r.workload;
    format!(
        "{}k {}p {}px {}t",
        w.strokes / 1000,
        w.height,
        w.stroke_width,
        w.threads
    )
}

/// Writes a PNG bar chart of strokes/s (log scale) per workload and model. Labels need
/// the DejaVu Sans font (Debian `fonts-dejavu-core`); without it the chart has bars only.
pub fn write_chart(results: &[BenchResult], path: &Path) -> Result<()> {
    let fail =
        |e: String| Error::Invalid(format!("{}: cannot draw the chart: {e}", path.display()));
    let labels = load_font();
    let mut models: Vec<String> = results.iter().map(|r| r.model.clone()).collect();
    models.dedup();
    models.sort();
    models.dedup();
    let mut keys: Vec<String> = Vec::new();
    for r in results {
        let k = key(r);
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    let width = (160 + keys.len() * 40 * models.len().max(1)).clamp(640, 8000) as u32;
    let root = BitMapBackend::new(path, (width, 520)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
    let max = results.iter().map(|r| r.strokes_per_s).fold(1.0, f64::max) * 2.0;
    let min = results
        .iter()
        .map(|r| r.strokes_per_s)
        .fold(max, f64::min)
        .max(1.0)
        / 2.0;
    let n = keys.len() as f64;
    let mut builder = ChartBuilder::on(&root);
    builder.margin(12);
    if labels {
        builder
            .caption("impasto bench: strokes per second", ("sans-serif", 22))
            .x_label_area_size(90)
            .y_label_area_size(70);
    }
    let mut chart = builder
        .build_cartesian_2d(0.0..n, (min..max).log_scale())
        .map_err(|e| fail(e.to_string()))?;
    if labels {
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(0)
            .y_desc("strokes / s")
            .draw()
            .map_err(|e| fail(e.to_string()))?;
        // One label per workload group, written up the group's left edge.
        let style = ("sans-serif", 12)
            .into_font()
            .transform(FontTransform::Rotate270)
            .color(&BLACK);
        chart
            .draw_series(
                keys.iter().enumerate().map(|(i, k)| {
                    Text::new(k.clone(), (i as f64 + 0.03, min * 1.15), style.clone())
                }),
            )
            .map_err(|e| fail(e.to_string()))?;
    }
    let m = models.len().max(1) as f64;
    for (mi, model) in models.iter().enumerate() {
        let color = Palette99::pick(mi).to_rgba();
        let bars = results
            .iter()
            .filter(|r| &r.model == model)
            .filter_map(|r| {
                let k = key(r);
                let x = keys.iter().position(|q| *q == k)? as f64;
                let x0 = x + 0.1 + 0.8 * mi as f64 / m;
                Some(Rectangle::new(
                    [(x0, min), (x0 + 0.8 / m, r.strokes_per_s)],
                    color.filled(),
                ))
            });
        let series = chart.draw_series(bars).map_err(|e| fail(e.to_string()))?;
        if labels {
            series.label(model.as_str()).legend(move |(x, y)| {
                Rectangle::new([(x, y - 5), (x + 10, y + 5)], color.filled())
            });
        }
    }
    if labels {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()
            .map_err(|e| fail(e.to_string()))?;
    }
    root.present().map_err(|e| fail(e.to_string()))?;
    Ok(())
}
