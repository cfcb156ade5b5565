//! Behaviour of the brush models: pressure, depletion, mixing, height, determinism and
//! tile independence.

use glam::Vec2;
use impasto::brush::{model_by_name, BrushPreset, PreparedStroke, PresetLibrary};
use impasto::canvas::{Canvas, CanvasConfig};
use impasto::composite::{paint_reference, prepare};
use impasto::gallery;
use impasto::pigment::hue_degrees;
use impasto::stream::StrokeStream;
use impasto::strokes::{Stroke, StrokePoint};

fn preset(name: &str) -> BrushPreset {
    PresetLibrary::builtin().get(name).unwrap().clone()
}

fn line(id: u64, a: Vec2, b: Vec2, n: usize, pressure: f32, width: f32, color: [f32; 3]) -> Stroke {
    Stroke {
        id,
        points: (0..n)
            .map(|i| StrokePoint {
                pos: a + (b - a) * (i as f32 / (n - 1) as f32),
                pressure,
                tilt: 0.0,
            })
            .collect(),
        width,
        color,
        opacity: 1.0,
        depth: 5.0,
        brush: 0,
        seed: 7 + id,
    }
}

fn stream(w: u32, h: u32, brushes: Vec<BrushPreset>, strokes: Vec<Stroke>) -> StrokeStream {
    StrokeStream {
        frame: 0,
        width: w,
        height: h,
        seed: 1,
        canvas: CanvasConfig::default(),
        brushes,
        strokes,
    }
}

fn painted_rows_at(c: &Canvas, x: usize) -> usize {
    (0..c.height_px())
        .filter(|&r| c.coverage[[r, x]] > 0.05)
        .count()
}

#[test]
fn width_grows_with_pressure() {
    for name in ["round-oil", "sumi", "stamp"] {
        let mut widths = Vec::new();
        for p in [0.1, 0.5, 1.0] {
            let s = line(
                1,
                Vec2::new(10.0, 40.0),
                Vec2::new(190.0, 40.0),
                8,
                p,
                30.0,
                [0.1, 0.1, 0.5],
            );
            let c = paint_reference(&stream(200, 80, vec![preset(name)], vec![s])).unwrap();
            // Median of the painted height over the middle of the stroke.
            let mut ws: Vec<usize> = (80..120).map(|x| painted_rows_at(&c, x)).collect();
            ws.sort();
            widths.push(ws[ws.len() / 2]);
        }
        assert!(
            widths[0] + 2 <= widths[1] && widths[1] + 2 <= widths[2],
            "{name}: widths at pressure 0.1/0.5/1.0 = {widths:?}"
        );
    }
}

#[test]
fn small_load_depletes_along_the_stroke_and_breaks_up_at_the_end() {
    let mut p = preset("round-oil");
    p.params.load = 0.35;
    p.params.depletion = 0.002;
    p.params.taper = 0.0;
    // Strassmann's linear depletion, which runs dry.
    p.params.reserve = 0.0;
    let s = line(
        1,
        Vec2::new(10.0, 30.0),
        Vec2::new(610.0, 30.0),
        8,
        1.0,
        20.0,
        [0.4, 0.1, 0.1],
    );
    let c = paint_reference(&stream(620, 60, vec![p], vec![s])).unwrap();
    // Deposited volume per 50-px bin along the stroke.
    let bins: Vec<f32> = (0..12)
        .map(|b| {
            let xs = 10 + b * 50..10 + (b + 1) * 50;
            xs.flat_map(|x| (0..60).map(move |r| (r, x)))
                .map(|(r, x)| c.volume[[r, x]])
                .sum()
        })
        .collect();
    assert!(bins[0] > 0.0);
    for w in bins.windows(2) {
        assert!(
            w[1] <= w[0] * 1.02 + 1e-3,
            "volume rises along the stroke: {bins:?}"
        );
    }
    assert!(bins[11] < 0.5 * bins[0], "not depleted: {bins:?}");
    // Gaps: share of unpainted pixels inside the nominal footprint (rows 24..36).
    let gap_share = |x0: usize, x1: usize| {
        let cells: Vec<f32> = (x0..x1)
            .flat_map(|x| (24..36).map(move |r| (r, x)))
            .map(|(r, x)| c.coverage[[r, x]])
            .collect();
        cells.iter().filter(|&&a| a < 0.05).count() as f32 / cells.len() as f32
    };
    let start = gap_share(30, 130);
    let end = gap_share(490, 600);
    assert!(start < 0.12, "start already broken up: {start}");
    assert!(
        end > 0.3 && end > 3.0 * start,
        "end has too few gaps: {end} (start {start})"
    );
}

/// With a reserve, the same small load thins along the stroke but does not run dry:
/// the last stretch keeps much of the first's paint, and has far fewer gaps than the
/// same stroke with Strassmann's linear depletion (no reserve).
#[test]
fn a_reserve_keeps_a_long_stroke_painting() {
    let paint = |reserve: f32| {
        let mut p = preset("round-oil");
        p.params.load = 0.35;
        p.params.depletion = 0.002;
        p.params.taper = 0.0;
        p.params.reserve = reserve;
        let s = line(
            1,
            Vec2::new(10.0, 30.0),
            Vec2::new(610.0, 30.0),
            8,
            1.0,
            20.0,
            [0.4, 0.1, 0.1],
        );
        paint_reference(&stream(620, 60, vec![p], vec![s])).unwrap()
    };
    let (kept, dry) = (paint(0.5), paint(0.0));
    let volume = |c: &impasto::canvas::Canvas, x0: usize| -> f32 {
        (x0..x0 + 50)
            .flat_map(|x| (0..60).map(move |r| (r, x)))
            .map(|(r, x)| c.volume[[r, x]])
            .sum()
    };
    let gaps = |c: &impasto::canvas::Canvas| {
        (540..590)
            .flat_map(|x| (24..36).map(move |r| (r, x)))
            .filter(|&(r, x)| c.coverage[[r, x]] < 0.05)
            .count() as f32
            / 600.0
    };
    let (first, last) = (volume(&kept, 60), volume(&kept, 540));
    assert!(last < first, "no depletion: {first} -> {last}");
    assert!(
        last > 0.3 * first,
        "ran dry despite the reserve: {first} -> {last}"
    );
    let (g_kept, g_dry) = (gaps(&kept), gaps(&dry));
    assert!(
        g_kept < 0.2 && g_kept < 0.5 * g_dry,
        "gaps at the end: {g_kept} with a reserve, {g_dry} without"
    );
}

#[test]
fn blue_over_wet_yellow_is_green() {
    // Green hue range (HSV hue): 80° to 160°. Pure blue paint alone stays in 200°–260°.
    let stripe = BrushPreset {
        model: "stamp".into(),
        ..preset("stamp")
    };
    let mut yellow = line(
        1,
        Vec2::new(60.0, 5.0),
        Vec2::new(60.0, 75.0),
        2,
        1.0,
        30.0,
        [0.85, 0.62, 0.02],
    );
    yellow.brush = 1;
    for name in ["round-oil", "flat-oil", "impasto"] {
        let mut stripe_p = stripe.clone();
        stripe_p.params.thickness = 0.5;
        stripe_p.params.wetness = 1.0;
        let blue = line(
            2,
            Vec2::new(10.0, 40.0),
            Vec2::new(110.0, 40.0),
            8,
            1.0,
            20.0,
            [0.02, 0.05, 0.55],
        );
        let c = paint_reference(&stream(
            120,
            80,
            vec![preset(name), stripe_p],
            vec![yellow.clone(), blue],
        ))
        .unwrap();
        let mixed = c.rgb_at(40, 60);
        let h = hue_degrees(mixed);
        assert!(
            (80.0..=160.0).contains(&h),
            "{name}: blue over wet yellow {mixed:?} hue {h}"
        );
        let pure = c.rgb_at(40, 20);
        let hb = hue_degrees(pure);
        assert!(
            (200.0..=260.0).contains(&hb),
            "{name}: blue alone {pure:?} hue {hb}"
        );
    }
}

#[test]
fn height_rises_where_paint_lands_and_nowhere_else() {
    let lib = PresetLibrary::builtin();
    let mut maxes = std::collections::BTreeMap::new();
    for p in lib.iter() {
        let s = line(
            1,
            Vec2::new(20.0, 30.0),
            Vec2::new(150.0, 45.0),
            8,
            0.8,
            18.0,
            [0.5, 0.3, 0.1],
        );
        let c = paint_reference(&stream(170, 80, vec![p.clone()], vec![s])).unwrap();
        let mut landed = 0;
        for ((&h, &a), &v) in c.height.iter().zip(c.coverage.iter()).zip(c.volume.iter()) {
            assert_eq!(
                h > 0.0,
                a > 0.0,
                "{}: height {h} where coverage {a}",
                p.name
            );
            assert_eq!(
                h, v,
                "{}: height differs from volume on fresh canvas",
                p.name
            );
            landed += (a > 0.0) as usize;
        }
        assert!(landed > 500, "{}: only {landed} pixels painted", p.name);
        maxes.insert(
            p.name.clone(),
            c.height.iter().cloned().fold(0.0f32, f32::max),
        );
    }
    assert!(maxes["impasto"] > 3.0 * maxes["round-oil"], "{maxes:?}");
    assert!(maxes["round-oil"] > 3.0 * maxes["sumi"], "{maxes:?}");
}

#[test]
fn deterministic_for_a_seed_and_seed_matters() {
    let p = preset("round-oil");
    let a = gallery::render_row(&p).unwrap();
    let b = gallery::render_row(&p).unwrap();
    assert_eq!(a.pigment, b.pigment);
    assert_eq!(a.height, b.height);
    assert_eq!(a.coverage, b.coverage);
    let mut st = gallery::row_stream(&p);
    st.strokes[0].seed ^= 0xdead_beef;
    let c = paint_reference(&st).unwrap();
    assert_ne!(
        a.height, c.height,
        "the stroke seed does not change the bristles"
    );
}

#[test]
fn tiles_match_the_whole_canvas_bit_for_bit() {
    let lib = PresetLibrary::builtin();
    let brushes: Vec<BrushPreset> = lib.iter().cloned().collect();
    let mut strokes = Vec::new();
    for i in 0..40u64 {
        let f = i as f32;
        let a = Vec2::new((f * 37.0) % 190.0, (f * 23.0) % 140.0);
        let b = a + Vec2::new(60.0 * (f * 0.7).cos(), 50.0 * (f * 1.3).sin());
        let mut s = line(
            i,
            a,
            b,
            8,
            0.3 + 0.7 * ((f * 0.37) % 1.0),
            8.0 + (f * 3.0) % 20.0,
            [(f * 0.13) % 1.0, (f * 0.29) % 1.0, (f * 0.61) % 1.0],
        );
        s.brush = i as usize % brushes.len();
        s.points[3].pos = s.points[2].pos; // a zero-length segment
        strokes.push(s);
    }
    let st = stream(200, 150, brushes, strokes);
    let whole = paint_reference(&st).unwrap();
    let prepared: Vec<Box<dyn PreparedStroke>> = prepare(&st).unwrap();
    let mut tiled = Canvas::new(&st.canvas, st.width, st.height);
    for (tw, th) in [(64usize, 48usize), (37, 151), (1, 200)] {
        for ty in (0..150).step_by(th) {
            for tx in (0..200).step_by(tw) {
                let (w, h) = (tw.min(200 - tx), th.min(150 - ty));
                let mut tile =
                    Canvas::new_region(&st.canvas, (tx as i32, ty as i32, w, h), 200, 150);
                for p in &prepared {
                    p.paint(&mut tile);
                }
                tiled.blit(&tile);
            }
        }
        assert_eq!(whole.pigment, tiled.pigment, "pigment, tiles {tw}x{th}");
        assert_eq!(whole.volume, tiled.volume, "volume, tiles {tw}x{th}");
        assert_eq!(whole.wetness, tiled.wetness, "wetness, tiles {tw}x{th}");
        assert_eq!(whole.height, tiled.height, "height, tiles {tw}x{th}");
        assert_eq!(whole.grain, tiled.grain, "grain, tiles {tw}x{th}");
        assert_eq!(whole.coverage, tiled.coverage, "coverage, tiles {tw}x{th}");
        assert_eq!(whole.depth, tiled.depth, "depth, tiles {tw}x{th}");
    }
}

#[test]
fn every_model_is_registered_and_named() {
    assert!(model_by_name("bristle").is_some());
    assert!(model_by_name("stamp").is_some());
}
