//! The brush anatomy figures: single strokes replayed from small Painter recordings and
//! measured the way a painter would judge them, in CIELAB with CIEDE2000.
//!
//! Every figure comes from [`recording::replay`], which paints exactly what
//! `impasto replay` writes by default (8-bit sRGB, default lighting, relief and grain),
//! on a mid-grey ground, one straight stroke at pressure 1 whose `max_size_slider` is
//! its width `W` in pixels:
//!
//! - **core colour**: the median L*, a*, b* of the core (the central half of the width,
//!   from 15% to 50% of the length), and its CIEDE2000 distance to the requested colour;
//! - **opacity**: the share of core pixels within ΔE 10 of the requested colour;
//! - **shape**: the painted share of each corner square (`W/4` on a side) of the
//!   stroke's painted box, largest of the four (a rectangle gives 1);
//! - **streaks**: the standard deviation of L* across the width (row means of the core)
//!   and along it (column means), and their ratio;
//! - **edges**: the 90th percentile of the a*b* distance from the line joining the
//!   ground's and the paint's colours, over the outer band (`W/4 < |t| ≤ W/2 + 1`);
//! - **pickup**: a blue stroke dragged across a wet yellow one: ΔE of its core to blue,
//!   three widths after the crossing;
//! - **relief**: the share of a stroke's thick-paint pixels whose surface slope runs
//!   across the stroke, so that its ridges lie along it ([`relief`]), for straight
//!   strokes at 24 and 64 px, level and at 30°;
//! - **media**: dry-brush's broken coverage, sumi's tapered ends and how little
//!   pigment the blender adds ([`media`]);
//! - **real recordings**: the share of the recorded points of real Painter recordings
//!   whose pixel (or a neighbour) is painted.
//!
//! This module measures; it must not change how anything paints.

pub mod lab;
pub mod media;
pub mod recording;
pub mod relief;

use lab::{delta_e2000, Lab};
use recording::{
    line, painted, replay, replay_canvas, script_text, straight, Image, ScriptedStroke, GROUND,
};

/// The presets the anatomy figures cover, as Painter variants the built-in brush map
/// sends to them.
pub const PRESETS: &[(&str, (&str, &str))] = &[
    ("round-oil", ("Oils", "Round Camelhair")),
    ("flat-oil", ("Acrylics", "Opaque Acrylic")),
    ("impasto", ("Impasto", "Opaque Round")),
];

/// The colours of the core-colour figures: saturated primaries and secondaries,
/// near-black, near-white and mid-tones.
pub const COLOURS: &[(&str, [u8; 3])] = &[
    ("red", [255, 1, 1]),
    ("green", [1, 200, 1]),
    ("blue", [0, 0, 255]),
    ("yellow", [250, 220, 0]),
    ("near-black", [20, 20, 20]),
    ("near-white", [240, 240, 240]),
    ("ochre", [170, 120, 50]),
    ("slate", [90, 120, 160]),
];

/// The widths of the opacity figures, pixels.
pub const WIDTHS: &[f32] = &[8.0, 24.0, 64.0, 128.0];

/// One measured stroke.
#[derive(Clone, Debug, serde::Serialize)]
pub struct StrokeFigures {
    /// Preset.
    pub preset: String,
    /// Colour name.
    pub colour: String,
    /// Width, pixels.
    pub width: f32,
    /// ΔE2000 of the core's median colour to the requested colour.
    pub core_delta_e: f64,
    /// Share of core pixels within ΔE 10 of the requested colour.
    pub opacity: f64,
    /// Largest painted share of a corner square.
    pub corner: f64,
    /// Std of L* across the width.
    pub streak_across: f64,
    /// Std of L* along the stroke.
    pub streak_along: f64,
    /// 90th percentile a*b* distance from the ground–paint line, outer band.
    pub edge_p90: f64,
}

/// One stroke's relief figure.
#[derive(Clone, Debug, serde::Serialize)]
pub struct ReliefFigure {
    /// Preset.
    pub preset: String,
    /// Width, pixels.
    pub width: f32,
    /// Direction of travel, degrees from the x axis (y down).
    pub angle: f32,
    /// Share of thick-paint pixels whose slope runs across the stroke (within 30° of
    /// perpendicular to it).
    pub across: f64,
    /// Thick-paint pixels measured.
    pub pixels: usize,
}

/// One recording's figure.
#[derive(Clone, Debug, serde::Serialize)]
pub struct RecordingFigure {
    /// File name.
    pub name: String,
    /// Share of its recorded points painted.
    pub painted: Option<f64>,
    /// Why it could not be replayed.
    pub error: Option<String>,
}

/// Everything `impasto brushes anatomy` reports.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Report {
    /// Core colour, opacity, shape, streaks and edges per preset, colour and width.
    pub strokes: Vec<StrokeFigures>,
    /// Per preset, ΔE2000 to blue of a blue stroke three widths after crossing wet
    /// yellow.
    pub pickup: Vec<(String, f64)>,
    /// Per preset, width and direction: how much of the relief runs along the stroke.
    pub relief: Vec<ReliefFigure>,
    /// Whether dry-brush, sumi and blender read as their media.
    pub media: media::MediaFigures,
    /// Per recording: its file name and the share of its points painted, or why it
    /// could not be replayed (as `impasto replay` would say).
    pub recordings: Vec<RecordingFigure>,
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

/// The per-channel median of `labs`.
pub(crate) fn median_lab(labs: &[Lab]) -> Lab {
    let channel = |f: fn(&Lab) -> f64| median(&mut labs.iter().map(f).collect::<Vec<_>>());
    Lab {
        l: channel(|c| c.l),
        a: channel(|c| c.a),
        b: channel(|c| c.b),
    }
}

fn percentile(v: &mut [f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    v[((v.len() - 1) as f64 * q).round() as usize]
}

fn std(v: &[f64]) -> f64 {
    if v.len() < 2 {
        return 0.0;
    }
    let m = v.iter().sum::<f64>() / v.len() as f64;
    (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
}

/// The geometry of a measured stroke: from `x0` to `x1` along `y = cy`, width `w`.
struct Layout {
    x0: f32,
    x1: f32,
    cy: f32,
    w: f32,
    canvas: (u32, u32),
}

impl Layout {
    fn new(w: f32) -> Layout {
        let len = (3.0 * w).max(160.0);
        let margin = (w + 32.0).round();
        Layout {
            x0: margin,
            x1: margin + len,
            cy: (w * 1.5 + 32.0).round() + 0.5,
            w,
            canvas: ((2.0 * margin + len) as u32, (3.0 * w + 64.0) as u32),
        }
    }

    /// The core's pixels: central half of the width, 15% to 50% of the length.
    fn core(&self) -> impl Iterator<Item = (i64, i64)> + '_ {
        let len = self.x1 - self.x0;
        let (xa, xb) = (self.x0 + 0.15 * len, self.x0 + 0.5 * len);
        let (ya, yb) = (self.cy - self.w / 4.0, self.cy + self.w / 4.0);
        let ys = (ya.ceil() as i64)..(yb.floor() as i64).max(ya.ceil() as i64 + 1);
        ys.flat_map(move |y| ((xa.ceil() as i64)..(xb.floor() as i64)).map(move |x| (x, y)))
    }
}

/// Measures one straight stroke of `preset` (with `variant`) in `colour` at width `w`.
fn measure_stroke(
    preset: &str,
    variant: (&'static str, &'static str),
    (name, colour): (&str, [u8; 3]),
    w: f32,
) -> crate::Result<StrokeFigures> {
    let lay = Layout::new(w);
    let stroke = ScriptedStroke {
        variant,
        color: colour,
        width: w,
        points: straight(lay.x0, lay.x1, lay.cy, |_| 1.0),
    };
    let img = replay(&script_text(lay.canvas.0, lay.canvas.1, &[stroke]))?;
    let want = Lab::from_srgb8(colour);
    let ground = Lab::from_srgb8(GROUND);
    let core: Vec<(i64, i64)> = lay.core().collect();
    let labs: Vec<Lab> = core
        .iter()
        .filter_map(|&(x, y)| img.at(x, y))
        .map(Lab::from_srgb8)
        .collect();
    let med = median_lab(&labs);
    let near = labs
        .iter()
        .filter(|c| delta_e2000(**c, want) <= 10.0)
        .count();
    let (rows, cols) = profiles(&img, &core);
    Ok(StrokeFigures {
        preset: preset.to_string(),
        colour: name.to_string(),
        width: w,
        core_delta_e: delta_e2000(med, want),
        opacity: near as f64 / labs.len().max(1) as f64,
        corner: corner_share(&img, w),
        streak_across: std(&rows),
        streak_along: std(&cols),
        edge_p90: edge_p90(&img, &lay, ground, want),
    })
}

/// The relief figure of one straight stroke of `preset` at width `w`, travelling at
/// `angle` degrees from the x axis (y down), in the slate of [`COLOURS`].
fn measure_relief(
    preset: &str,
    variant: (&'static str, &'static str),
    w: f32,
    angle: f32,
) -> crate::Result<ReliefFigure> {
    let lay = Layout::new(w);
    let len = lay.x1 - lay.x0;
    let (c, s) = (angle.to_radians().cos(), angle.to_radians().sin());
    let mid = (0.5 * (lay.x0 + lay.x1), lay.cy);
    let from = (mid.0 - 0.5 * len * c, mid.1 - 0.5 * len * s);
    let to = (mid.0 + 0.5 * len * c, mid.1 + 0.5 * len * s);
    let side = (lay.canvas.0 as f32).max(len * s.abs() + 3.0 * w + 64.0);
    let (cw, ch) = (lay.canvas.0, (side as u32).max(lay.canvas.1));
    let (from, to) = {
        let dy = 0.5 * (ch as f32 - lay.canvas.1 as f32);
        ((from.0, from.1 + dy), (to.0, to.1 + dy))
    };
    let stroke = ScriptedStroke {
        variant,
        color: COLOURS[7].1,
        width: w,
        points: line(from, to),
    };
    let canvas = replay_canvas(&script_text(cw, ch, &[stroke]))?;
    let body = relief::Body { from, to, width: w };
    let (across, pixels) =
        relief::across_share(&canvas, &crate::shade::ShadeConfig::default(), &body);
    Ok(ReliefFigure {
        preset: preset.to_string(),
        width: w,
        angle,
        across,
        pixels,
    })
}

/// Mean L* of each core row (across the width) and of each core column (along it).
fn profiles(img: &Image, core: &[(i64, i64)]) -> (Vec<f64>, Vec<f64>) {
    use std::collections::BTreeMap;
    let (mut rows, mut cols) = (BTreeMap::new(), BTreeMap::new());
    for &(x, y) in core {
        if let Some(c) = img.at(x, y) {
            let l = Lab::from_srgb8(c).l;
            let r: &mut (f64, usize) = rows.entry(y).or_default();
            *r = (r.0 + l, r.1 + 1);
            let k: &mut (f64, usize) = cols.entry(x).or_default();
            *k = (k.0 + l, k.1 + 1);
        }
    }
    let mean = |m: BTreeMap<i64, (f64, usize)>| m.values().map(|(s, n)| s / *n as f64).collect();
    (mean(rows), mean(cols))
}

/// The largest painted share of the four `w/4` corner squares of the painted box.
fn corner_share(img: &Image, w: f32) -> f64 {
    let (mut x0, mut y0, mut x1, mut y1) = (i64::MAX, i64::MAX, i64::MIN, i64::MIN);
    for y in 0..img.height as i64 {
        for x in 0..img.width as i64 {
            if img.at(x, y).is_some_and(|c| painted(c, GROUND)) {
                (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x), y1.max(y));
            }
        }
    }
    if x0 > x1 {
        return 0.0;
    }
    let side = ((w / 4.0).round() as i64).max(1);
    let corners = [
        (x0, y0),
        (x1 - side + 1, y0),
        (x0, y1 - side + 1),
        (x1 - side + 1, y1 - side + 1),
    ];
    corners
        .iter()
        .map(|&(cx, cy)| {
            let mut n = 0;
            for y in cy..cy + side {
                for x in cx..cx + side {
                    n += img.at(x, y).is_some_and(|c| painted(c, GROUND)) as usize;
                }
            }
            n as f64 / (side * side) as f64
        })
        .fold(0.0, f64::max)
}

/// The 90th percentile of the a*b* distance of the outer band's painted pixels from the
/// line through `ground` and `paint`.
fn edge_p90(img: &Image, lay: &Layout, ground: Lab, paint: Lab) -> f64 {
    let (dx, dy) = (paint.a - ground.a, paint.b - ground.b);
    let n = dx.hypot(dy);
    let len = lay.x1 - lay.x0;
    let mut d = Vec::new();
    for y in 0..img.height as i64 {
        let t = (y as f32 + 0.5 - lay.cy).abs();
        if !(t > lay.w / 4.0 && t <= lay.w / 2.0 + 1.0) {
            continue;
        }
        let (xa, xb) = (lay.x0 + 0.15 * len, lay.x1 - 0.15 * len);
        for x in xa as i64..xb as i64 {
            let Some(c) = img.at(x, y).filter(|c| painted(*c, GROUND)) else {
                continue;
            };
            let p = Lab::from_srgb8(c);
            let (px, py) = (p.a - ground.a, p.b - ground.b);
            d.push(if n < 1e-9 {
                px.hypot(py)
            } else {
                (px * dy - py * dx).abs() / n
            });
        }
    }
    percentile(&mut d, 0.9)
}

/// A yellow stroke down the canvas, then a blue stroke across it; the blue stroke's
/// core median ΔE to blue, three widths past the crossing.
fn pickup(variant: (&'static str, &'static str)) -> crate::Result<f64> {
    let w = 24.0;
    let (wd, ht) = (480u32, 160u32);
    let cross = 120.0;
    let yellow = ScriptedStroke {
        variant,
        color: [250, 220, 0],
        width: w,
        points: (0..=60)
            .map(|i| (cross, 10.0 + i as f32 * 2.3, 1.0))
            .collect(),
    };
    let cy = 80.5;
    let blue = ScriptedStroke {
        variant,
        color: [0, 0, 255],
        width: w,
        points: straight(40.0, 440.0, cy, |_| 1.0),
    };
    let img = replay(&script_text(wd, ht, &[yellow, blue]))?;
    let want = Lab::from_srgb8([0, 0, 255]);
    let x = cross + 3.0 * w;
    let mut labs = Vec::new();
    for y in (cy - w / 4.0).ceil() as i64..(cy + w / 4.0).floor() as i64 {
        for x in (x - w / 4.0) as i64..(x + w / 4.0) as i64 {
            if let Some(c) = img.at(x, y) {
                labs.push(Lab::from_srgb8(c));
            }
        }
    }
    let med = median_lab(&labs);
    Ok(delta_e2000(med, want))
}

/// The share of `text`'s recorded points whose pixel or a neighbour is painted, when
/// replayed with the defaults.
pub fn points_painted(text: &str) -> crate::Result<f64> {
    let bad = |e: crate::painter::PainterError| crate::Error::Invalid(e.to_string());
    let script = crate::painter::parse(text, &Default::default()).map_err(bad)?;
    let ground = script
        .canvas
        .as_ref()
        .map(|c| c.paper)
        .unwrap_or([255, 255, 255]);
    let img = replay(text)?;
    let (mut n, mut hit) = (0usize, 0usize);
    for s in &script.strokes {
        for p in &s.points {
            n += 1;
            let (x, y) = (p.x.floor() as i64, p.y.floor() as i64);
            let any = (-1..=1).any(|dy| {
                (-1..=1).any(|dx| img.at(x + dx, y + dy).is_some_and(|c| painted(c, ground)))
            });
            hit += any as usize;
        }
    }
    Ok(hit as f64 / n.max(1) as f64)
}

/// Measures every figure; `recordings` is a folder of real Painter recordings (every
/// `*.txt` in it that holds a stroke), if any.
pub fn run(recordings: Option<&std::path::Path>) -> crate::Result<Report> {
    // The folder is listed first, so a wrong path fails before a second of painting.
    let mut files: Vec<std::path::PathBuf> = match recordings {
        Some(dir) => std::fs::read_dir(dir)
            .map_err(|e| crate::Error::Invalid(format!("{}: {e}", dir.display())))?
            .flatten()
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|e| e == "txt"))
            .collect(),
        None => Vec::new(),
    };
    files.sort();
    let mut strokes = Vec::new();
    for &(preset, variant) in PRESETS {
        for &c in COLOURS {
            strokes.push(measure_stroke(preset, variant, c, 24.0)?);
        }
        for &w in WIDTHS.iter().filter(|&&w| w != 24.0) {
            strokes.push(measure_stroke(preset, variant, COLOURS[0], w)?);
            strokes.push(measure_stroke(preset, variant, COLOURS[2], w)?);
        }
    }
    let mut pick = Vec::new();
    for &(preset, variant) in PRESETS {
        pick.push((preset.to_string(), pickup(variant)?));
    }
    let mut relief = Vec::new();
    for &(preset, variant) in PRESETS {
        for w in [24.0, 64.0] {
            for angle in [0.0, 30.0] {
                relief.push(measure_relief(preset, variant, w, angle)?);
            }
        }
    }
    let mut recs = Vec::new();
    for f in files {
        let bytes = std::fs::read(&f)
            .map_err(|e| crate::Error::Invalid(format!("{}: {e}", f.display())))?;
        let text = String::from_utf8_lossy(&bytes);
        if !text.contains("stroke_start") {
            continue; // not a recording (a licence, a note)
        }
        let name = f
            .file_name()
            .unwrap_or_default()
            .to_string_lossy()
            .into_owned();
        let (painted, error) = match points_painted(&text) {
            Ok(v) => (Some(v), None),
            Err(e) => (None, Some(e.to_string())),
        };
        recs.push(RecordingFigure {
            name,
            painted,
            error,
        });
    }
    Ok(Report {
        strokes,
        pickup: pick,
        relief,
        media: media::measure()?,
        recordings: recs,
    })
}

/// The report as a plain-text table.
pub fn table(r: &Report) -> String {
    let mut s = String::from(
        "preset     colour       W   coreΔE  opacity  corner  across  along  edge90\n",
    );
    for f in &r.strokes {
        s += &format!(
            "{:<10} {:<10} {:>5} {:>7.2} {:>8.2} {:>7.2} {:>7.2} {:>6.2} {:>7.2}\n",
            f.preset,
            f.colour,
            f.width,
            f.core_delta_e,
            f.opacity,
            f.corner,
            f.streak_across,
            f.streak_along,
            f.edge_p90
        );
    }
    for (p, d) in &r.pickup {
        s += &format!("pickup {p}: ΔE to blue 3 widths after wet yellow {d:.2}\n");
    }
    for f in &r.relief {
        s += &format!(
            "relief {} W {} at {}°: {:.1}% of {} thick-paint pixels slope across the stroke\n",
            f.preset,
            f.width,
            f.angle,
            100.0 * f.across,
            f.pixels
        );
    }
    let m = &r.media;
    s += &format!(
        "dry-brush: {:.1}% of the body painted, secondary autocorrelation peak {:.2}\n",
        100.0 * m.dry_coverage,
        m.dry_secondary_peak
    );
    s += &format!(
        "sumi: width 5% from the ends {:.2} of the middle's\n",
        m.sumi_end_ratio
    );
    s += &format!(
        "blender: {:.1}% of the way from the ground to its own colour\n",
        100.0 * m.blender_new_pigment
    );
    for f in &r.recordings {
        match (f.painted, &f.error) {
            (Some(v), _) => {
                s += &format!(
                    "recording {}: {:.1}% of points painted\n",
                    f.name,
                    100.0 * v
                )
            }
            (None, e) => {
                s += &format!(
                    "recording {}: not replayed: {}\n",
                    f.name,
                    e.as_deref().unwrap_or("?")
                )
            }
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_replayed_stroke_paints_its_points_and_measures() {
        let lay = Layout::new(16.0);
        let stroke = ScriptedStroke {
            variant: PRESETS[0].1,
            color: [200, 40, 30],
            width: 16.0,
            points: straight(lay.x0, lay.x1, lay.cy, |_| 1.0),
        };
        let text = script_text(lay.canvas.0, lay.canvas.1, &[stroke]);
        assert_eq!(points_painted(&text).unwrap(), 1.0);
        let f = measure_stroke("round-oil", PRESETS[0].1, ("red", [200, 40, 30]), 16.0).unwrap();
        assert!(
            f.core_delta_e.is_finite() && (0.0..=1.0).contains(&f.opacity),
            "{f:?}"
        );
        assert!((0.0..=1.0).contains(&f.corner), "{f:?}");
    }

    #[test]
    fn painted_means_more_than_0_06_summed() {
        let g = GROUND;
        assert!(!painted(g, g));
        // 15 codes are 0.0588, 16 are 0.0627 of summed 0–1 RGB.
        assert!(!painted([g[0] + 15, g[1], g[2]], g));
        assert!(painted([g[0] + 8, g[1] - 8, g[2]], g));
    }

    #[test]
    fn geometry_of_the_core() {
        let lay = Layout::new(24.0);
        let core: Vec<_> = lay.core().collect();
        assert!(!core.is_empty());
        let len = lay.x1 - lay.x0;
        for (x, y) in core {
            assert!((x as f32) >= lay.x0 + 0.15 * len && (x as f32) < lay.x0 + 0.5 * len);
            assert!(((y as f32) - lay.cy).abs() <= 6.0);
        }
    }
}
