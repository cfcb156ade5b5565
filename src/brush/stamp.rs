//! The `stamp` model: an anti-aliased tapered ribbon.
//!
//! The fast preview brush. Each pixel near the path gets a coverage from its distance to
//! the path against a half-width that follows pressure and tapers at both ends, with an
//! edge softness from `hardness`. It lays a flat, even film: no bristles, no depletion,
//! no grain, no pickup. It exists to be fast and to show exactly where strokes land.

use super::geometry::{
    finite_or, point_bounds, sanitized_points, span_columns, PathFrame, RowFoot, RowSpan, Taper,
};
use super::{BrushModel, BrushParams, PreparedStroke};
use crate::canvas::{Canvas, Lay};
use crate::pigment::{Pigment, BANDS};
use crate::simd::{Kernel, Simd};
use crate::strokes::Stroke;

/// The stamp model.
pub struct Stamp;

/// The stamp's footprint of one stroke: where it lands and with what coverage, and the
/// film it lays. The preview's fast raster approximates it (`crate::preview::ribbon`)
/// with the same width, pressure, taper, feather and opacity rules on a simplified path.
#[derive(Clone, Debug)]
pub struct StampShape {
    /// The stroke path in stroke space.
    pub frame: PathFrame,
    /// Conservative absolute pixel bounds `(x0, y0, x1, y1)`, high end exclusive.
    pub bounds: (i32, i32, i32, i32),
    /// Distance from the path beyond which coverage is exactly 0, pixels.
    pub reach: f32,
    /// Half the brush width at full pressure, pixels (at least 0.5).
    pub half_width: f32,
    /// Width of the edge ramp, pixels.
    pub feather: f32,
    /// The pressure taper at the ends.
    pub taper: Taper,
    /// How much pressure narrows the stroke, `[0, 1]`.
    pub spread: f32,
    /// Peak coverage, `[0, 1]`.
    pub opacity: f32,
    /// Paint volume per unit coverage, height units.
    pub thickness: f32,
    /// Wetness of the laid film, `[0, 1]`.
    pub wetness: f32,
}

/// Scratch buffers for [`StampShape::row_coverage`], reused from row to row.
#[derive(Clone, Debug, Default)]
pub struct StampRow {
    spans: Vec<RowSpan>,
    foot: RowFoot,
    cov: Vec<f32>,
}

impl StampShape {
    /// The footprint of `stroke` under `params`.
    pub fn new(stroke: &Stroke, params: &BrushParams) -> StampShape {
        let points = sanitized_points(stroke);
        let w = finite_or(stroke.width, 0.0);
        let width = (w * params.width_scale).clamp(0.0, 4096.0);
        let half_width = (width * 0.5).max(0.5);
        // Feather: at hardness 1 a one-pixel anti-aliasing ramp; at 0 half the width.
        let feather = 1.0 + (1.0 - params.hardness) * half_width;
        // Coverage is exactly 0 beyond the widest half-width plus half the feather; the
        // pressure is linear along each segment, so its largest value is at a point.
        let spread = params.pressure_spread;
        let p_max = points
            .iter()
            .map(|p| p.pressure)
            .fold(0.0f32, f32::max)
            .clamp(0.0, 1.0);
        let w_max = half_width * (1.0 - spread + spread * p_max).max(1.0 - spread);
        let reach = w_max + 0.5 * feather + 0.01;
        let op = finite_or(stroke.opacity, 0.0);
        let frame = PathFrame::new(&points);
        StampShape {
            taper: Taper::new(frame.length, params.taper),
            frame,
            bounds: point_bounds(&points, reach),
            reach,
            half_width,
            feather,
            spread: params.pressure_spread,
            opacity: (params.opacity * op).clamp(0.0, 1.0),
            thickness: params.thickness,
            wetness: params.wetness,
        }
    }

    /// The coverage (opacity included) of the pixels of row `y` within columns
    /// `x0..x1`: the first column of the part the stroke can reach and one value per
    /// pixel from there, 0 where it does not cover. `None` if it reaches none of them.
    /// Each value depends only on the pixel's own position.
    #[inline(always)]
    pub fn row_coverage<'a, S: Simd>(
        &self,
        s: S,
        y: i32,
        x0: i32,
        x1: i32,
        row: &'a mut StampRow,
    ) -> Option<(i32, &'a [f32])> {
        let yc = y as f32 + 0.5;
        self.frame.row_spans(s, yc, self.reach, &mut row.spans);
        if row.spans.is_empty() {
            return None;
        }
        let (rx0, rx1) = span_columns(s, &row.spans, x0, x1)?;
        self.frame
            .nearest_row_foot(s, yc, &row.spans, rx0, rx1, &mut row.foot);
        let inv_feather = 1.0 / self.feather;
        let half_feather = 0.5 * self.feather;
        let reach2 = self.reach * self.reach;
        let f = &row.foot;
        row.cov.clear();
        row.cov.resize(f.d2.len(), 0.0);
        let n = f.len;
        let (hw, spread, opacity, taper) = (self.half_width, self.spread, self.opacity, self.taper);
        let lane = |d2: f32, s: f32, p: f32| {
            let pressure = p.clamp(0.0, 1.0);
            let w = hw * (1.0 - spread + spread * pressure) * taper.at(s);
            let dist = d2.sqrt();
            let e = ((dist - w + half_feather) * inv_feather).clamp(0.0, 1.0);
            let cov = 1.0 - e * e * (3.0 - 2.0 * e);
            if (d2 <= reach2) & (cov > 1e-4) {
                cov * opacity
            } else {
                0.0
            }
        };
        // Fixed-size chunks on local arrays so that the lanes vectorise; the row's
        // arrays are padded to whole chunks, and lanes past the row are cut off below.
        const L: usize = 8;
        for c in (0..n).step_by(L) {
            let d: [f32; L] = f.d2[c..c + L].try_into().expect("chunk");
            let sv: [f32; L] = f.s[c..c + L].try_into().expect("chunk");
            let pv: [f32; L] = f.pressure[c..c + L].try_into().expect("chunk");
            let mut o = [0.0f32; L];
            for l in 0..L {
                o[l] = lane(d[l], sv[l], pv[l]);
            }
            row.cov[c..c + L].copy_from_slice(&o);
        }
        row.cov.truncate(n);
        Some((rx0, &row.cov))
    }
}

struct PreparedStamp {
    shape: StampShape,
    ks: [f32; BANDS],
    depth: f32,
    /// The stroke's id, for the canvas's id field.
    stroke: u64,
}

impl BrushModel for Stamp {
    fn name(&self) -> &'static str {
        "stamp"
    }

    fn description(&self) -> &'static str {
        "anti-aliased tapered ribbon; fast, for previews"
    }

    fn prepared_bytes(&self, _: &BrushParams, points: usize, _: f32, _: f32) -> usize {
        std::mem::size_of::<PreparedStamp>() + PathFrame::heap_bytes(points)
    }

    fn prepare(&self, stroke: &Stroke, params: &BrushParams) -> Box<dyn PreparedStroke> {
        Box::new(PreparedStamp {
            shape: StampShape::new(stroke, params),
            ks: *Pigment::from_linear_rgb(stroke.color).ks(),
            depth: finite_or(stroke.depth, f32::MAX),
            stroke: stroke.id,
        })
    }
}

impl PreparedStroke for PreparedStamp {
    fn bounds(&self) -> (i32, i32, i32, i32) {
        self.shape.bounds
    }

    fn paint(&self, canvas: &mut Canvas) {
        crate::simd::dispatch(StampPaint {
            stamp: self,
            canvas,
        })
    }
}

/// Paints one prepared stamp into a canvas, through [`crate::simd::dispatch`].
struct StampPaint<'a> {
    stamp: &'a PreparedStamp,
    canvas: &'a mut Canvas,
}

impl Kernel for StampPaint<'_> {
    type Output = ();

    #[inline(always)]
    fn run<S: Simd>(self, s: S) {
        let (stamp, canvas) = (self.stamp, self.canvas);
        let sh = &stamp.shape;
        let (bx0, by0, bx1, by1) = sh.bounds;
        let (cx0, cy0, cx1, cy1) = canvas.bounds();
        let (x0, y0, x1, y1) = (bx0.max(cx0), by0.max(cy0), bx1.min(cx1), by1.min(cy1));
        if sh.opacity <= 0.0 || x0 >= x1 || y0 >= y1 {
            return;
        }
        let (canvas_x0, canvas_y0) = (canvas.x0, canvas.y0);
        let mut px = canvas.fields();
        let lay = Lay {
            ks: &stamp.ks,
            coverage: 0.0,
            volume: 0.0,
            pickup: 0.0,
            lift: 0.0,
            wetness: sh.wetness,
            tint: 1.0,
            depth: stamp.depth,
            stroke: stamp.stroke,
        };
        let mut row = StampRow::default();
        for y in y0..y1 {
            let Some((rx0, cov)) = sh.row_coverage(s, y, x0, x1, &mut row) else {
                continue;
            };
            let base = (y - canvas_y0) as usize * px.width + (rx0 - canvas_x0) as usize;
            for (k, &c) in cov.iter().enumerate() {
                if c > 0.0 {
                    px.lay(
                        base + k,
                        &Lay {
                            coverage: c,
                            volume: c * sh.thickness,
                            ..lay
                        },
                    );
                }
            }
        }
    }
}
