//! The fast stamp raster: bit-identical for any tile size, thread count and CPU build;
//! paints every stroke where the production stamp paints it (same strokes, edges within a
//! pixel or two, footprint differences bounded); and its colour differs from the
//! production stamp (Kubelka–Munk canvas) by no more than the documented amount on the
//! bench scene.

use impasto::preview::{Preview, PreviewOptions, StampRaster};
use impasto::scene::Scene;
use impasto::stream::StrokeStream;

/// The bench scene (`benches/preview.rs`): the demo at `w × h` with six times the
/// densities and strokes √6 times smaller.
fn bench_scene(dir: &std::path::Path, w: u32, h: u32) -> Scene {
    let opts = impasto::demo::DemoOptions {
        width: w,
        height: h,
        ..Default::default()
    };
    let path = impasto::demo::write_demo(dir, &opts).unwrap();
    let mut v: toml::Table = toml::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    for o in v["objects"].clone().as_array().unwrap().iter().enumerate() {
        let (i, o) = o;
        let d = o["density"]
            .as_float()
            .or(o["density"].as_integer().map(|i| i as f64))
            .unwrap();
        let t = v.get_mut("objects").unwrap().as_array_mut().unwrap()[i]
            .as_table_mut()
            .unwrap();
        t.insert("density".into(), (d * 6.0).into());
        for key in ["width", "length"] {
            for (_, x) in t.get_mut(key).unwrap().as_table_mut().unwrap().iter_mut() {
                if let Some(f) = x.as_float() {
                    *x = (f / 6f64.sqrt()).into();
                }
            }
        }
    }
    std::fs::write(&path, toml::to_string(&v).unwrap()).unwrap();
    Scene::load(&path).unwrap()
}

fn stream(scene: Scene, frame: i64) -> StrokeStream {
    let p = Preview::new(scene, PreviewOptions::default()).unwrap();
    p.stream(frame, None, None).unwrap().0
}

/// The picture's linear RGB as bits, then its window pixels (read out as the tiles are
/// painted), which must be exactly the 8-bit sRGB encoding of that linear picture.
fn bits(r: &StampRaster) -> Vec<u32> {
    let rgb = r.to_linear_rgb();
    let mut words = Vec::new();
    r.write_rgb32(&mut words);
    assert_eq!(words.len(), rgb.len());
    for (w, p) in words.iter().zip(&rgb) {
        let [a, b, c] = p.map(impasto::color::linear_to_srgb8);
        assert_eq!(*w, (a as u32) << 16 | (b as u32) << 8 | c as u32, "{p:?}");
    }
    rgb.iter()
        .flat_map(|p| p.map(f32::to_bits))
        .chain(words)
        .collect()
}

#[test]
fn same_bits_for_any_tile_size_thread_count_and_cpu_build() {
    let dir = tempfile::tempdir().unwrap();
    let s = stream(bench_scene(dir.path(), 320, 180), 3);
    assert!(s.strokes.len() > 1000, "{}", s.strokes.len());
    let mut reference = StampRaster::new(128);
    reference.paint(&s).unwrap();
    let want = bits(&reference);
    for tile in [1, 7, 64, 4096] {
        let mut r = StampRaster::new(tile);
        r.paint(&s).unwrap();
        assert!(bits(&r) == want, "tile {tile}");
    }
    let mut portable = StampRaster::new(50).portable();
    portable.paint(&s).unwrap();
    assert!(bits(&portable) == want, "portable build");
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let one = pool.install(|| {
        let mut r = StampRaster::new(33);
        r.paint(&s).unwrap();
        bits(&r)
    });
    assert!(one == want, "one thread");
    // A reused raster paints a second frame as a fresh one does.
    let s2 = stream(bench_scene(dir.path(), 320, 180), 6);
    reference.paint(&s2).unwrap();
    let mut fresh = StampRaster::new(128);
    fresh.paint(&s2).unwrap();
    assert!(bits(&reference) == bits(&fresh), "reused tiles are cleared");
    assert!(bits(&reference) != want, "frames differ");
}

/// Per-pixel colour difference in 8-bit sRGB over the pixels `keep` selects, the largest
/// of the three channels: (mean, 95th percentile, max).
fn difference(a: &image::RgbImage, b: &image::RgbImage, keep: &[bool]) -> (f64, u8, u8) {
    let mut d: Vec<u8> = a
        .pixels()
        .zip(b.pixels())
        .zip(keep)
        .filter(|(_, &k)| k)
        .map(|((p, q), _)| (0..3).map(|c| p[c].abs_diff(q[c])).max().unwrap())
        .collect();
    let mean = d.iter().map(|&v| v as f64).sum::<f64>() / d.len() as f64;
    d.sort_unstable();
    (mean, d[d.len() * 95 / 100], d[d.len() - 1])
}

/// Measured on the bench scene at 1280×720 (19,516 strokes, about 9 layers), frame 3,
/// over the pixels both paint: mean 3.90, 95th percentile 12, max 125 codes. The
/// difference is the colour model, not the footprint: production covers with a thin
/// film by an optical blend along the CIELAB line and mixes over eight spectral bands;
/// the raster weighs a thin film into the pixel's three-channel `K/S` and caps the
/// absorption where paints mix, so blue and yellow never go black. (Following
/// production's optical blend in the raster measured mean 2.27, p95 10, but painted
/// 2.7 times slower; before the colour-fidelity change the figures were mean 2.29,
/// p95 5, max 91.) See `docs/preview.md`. The bounds leave a small margin over the
/// measurement so that a change in either model shows up here.
const MEAN_BOUND: f64 = 4.2;
const P95_BOUND: u8 = 13;
/// Whether any pixel within one pixel (8-neighbourhood) of `i` is set in `mask`.
fn near(mask: &[bool], w: usize, h: usize, i: usize) -> bool {
    near_by(mask, w, h, i, 1)
}

/// Share of the painted pixels (painted by either) that only one of the two paints
/// (measured 0.023 %).
const FOOTPRINT_BOUND: f64 = 0.001;

/// Whether any pixel within `r` pixels (a `2r + 1` square) of `i` is set in `mask`.
fn near_by(mask: &[bool], w: usize, h: usize, i: usize, r: i64) -> bool {
    let (x, y) = ((i % w) as i64, (i / w) as i64);
    (-r..=r).any(|dy| {
        (-r..=r).any(|dx| {
            let (u, v) = (x + dx, y + dy);
            u >= 0
                && v >= 0
                && (u as usize) < w
                && (v as usize) < h
                && mask[v as usize * w + u as usize]
        })
    })
}

#[test]
fn picture_is_close_to_the_production_stamp_on_the_bench_scene() {
    let dir = tempfile::tempdir().unwrap();
    let s = stream(bench_scene(dir.path(), 1280, 720), 3);
    assert!(s.strokes.len() > 19_000, "{}", s.strokes.len());
    let mut fast = StampRaster::new(128);
    fast.paint(&s).unwrap();
    let ours = fast.to_rgb8();
    let canvas = impasto::composite::paint(&s, &Default::default()).unwrap();
    let theirs = canvas.to_srgb8();
    let (w, h) = (s.width as usize, s.height as usize);
    // Footprint: the pixels either paints agree but for a thin seam along the edges of
    // the painted area, and every disagreeing pixel touches one the other painted.
    let prod: Vec<bool> = canvas.coverage.iter().map(|&c| c > 0.0).collect();
    let mine = fast.painted_mask();
    let ground = theirs.get_pixel(0, 0).0;
    let (mut only_ours, mut only_theirs, mut union, mut stray) = (0usize, 0usize, 0usize, 0);
    for i in 0..w * h {
        union += (mine[i] || prod[i]) as usize;
        if mine[i] && !prod[i] {
            only_ours += 1;
            stray += !near(&prod, w, h, i) as usize;
        } else if prod[i] && !mine[i] {
            only_theirs += 1;
            stray += !near(&mine, w, h, i) as usize;
        } else if !prod[i] {
            assert_eq!(
                ours.get_pixel((i % w) as u32, (i / w) as u32).0,
                ground,
                "bare {i}"
            );
        }
    }
    let both: Vec<bool> = (0..w * h).map(|i| mine[i] && prod[i]).collect();
    let (mean, p95, max) = difference(&ours, &theirs, &both);
    let seam = (only_ours + only_theirs) as f64 / union as f64;
    eprintln!(
        "fast raster vs production stamp: of {union} painted pixels, {only_ours} only in the \
         raster, {only_theirs} only in production ({:.3} %; {stray} not next to the other's \
         paint); over the {} painted by both: mean {mean:.2}, p95 {p95}, max {max} codes",
        100.0 * seam,
        both.iter().filter(|&&b| b).count()
    );
    assert_eq!(stray, 0, "footprint pixels away from the other's paint");
    assert!(
        seam <= FOOTPRINT_BOUND,
        "footprint seam {seam:.4} > {FOOTPRINT_BOUND}"
    );
    assert!(
        mean <= MEAN_BOUND,
        "mean difference {mean:.2} > {MEAN_BOUND}"
    );
    assert!(p95 <= P95_BOUND, "95th percentile {p95} > {P95_BOUND}");
    // The bounds are meaningful: a blank canvas is far from the painting.
    let blank = image::RgbImage::from_pixel(ours.width(), ours.height(), image::Rgb(ground));
    let (blank_mean, _, _) = difference(&blank, &theirs, &both);
    assert!(
        blank_mean > 4.0 * MEAN_BOUND,
        "blank canvas differs by only {blank_mean:.2}"
    );
}

/// Share of the sampled strokes' footprints (the union of the pixels either paints) that
/// only one of the two paints: measured 1.67 % overall and 31 % on the worst stroke (a
/// blob of a few dozen pixels, where a one-pixel rim is a third of it).
const STROKES_SEAM_BOUND: f64 = 0.025;
const STROKE_SEAM_BOUND: f64 = 0.4;

#[test]
fn every_sampled_stroke_lands_where_the_production_stamp_puts_it() {
    let dir = tempfile::tempdir().unwrap();
    let s = stream(bench_scene(dir.path(), 1280, 720), 3);
    let (mut worst, mut total_seam, mut total_union, mut n) = (0.0f64, 0usize, 0usize, 0);
    for st in s.strokes.iter().step_by(37) {
        // The stroke alone, moved onto a small canvas around it.
        let lo = st
            .points
            .iter()
            .fold(glam::Vec2::splat(f32::MAX), |m, p| m.min(p.pos));
        let hi = st
            .points
            .iter()
            .fold(glam::Vec2::splat(f32::MIN), |m, p| m.max(p.pos));
        let pad = st.width + 4.0;
        let origin = (lo - glam::Vec2::splat(pad)).floor();
        let size = ((hi - origin) + glam::Vec2::splat(pad)).ceil();
        let mut one = st.clone();
        for p in &mut one.points {
            p.pos -= origin;
        }
        let alone = StrokeStream {
            width: size.x as u32,
            height: size.y as u32,
            strokes: vec![one],
            ..s.clone()
        };
        let mut fast = StampRaster::new(64);
        fast.paint(&alone).unwrap();
        let mine = fast.painted_mask();
        let canvas = impasto::composite::paint(&alone, &Default::default()).unwrap();
        let prod: Vec<bool> = canvas.coverage.iter().map(|&c| c > 0.0).collect();
        let (w, h) = (alone.width as usize, alone.height as usize);
        let union = (0..w * h).filter(|&i| mine[i] || prod[i]).count();
        let seam = (0..w * h).filter(|&i| mine[i] != prod[i]).count();
        assert!(union > 0, "stroke {} paints nothing", st.id);
        assert!(
            mine.iter().any(|&m| m) == prod.iter().any(|&p| p),
            "stroke {} painted by one only",
            st.id
        );
        // Edges may move, by up to two pixels on the faint rim of the tiniest blobs.
        for i in 0..w * h {
            if mine[i] != prod[i] {
                let other = if mine[i] { &prod } else { &mine };
                assert!(
                    near_by(other, w, h, i, 2),
                    "stroke {}: pixel {i} painted by one only, far from the other's paint",
                    st.id
                );
            }
        }
        worst = worst.max(seam as f64 / union as f64);
        total_seam += seam;
        total_union += union;
        n += 1;
    }
    eprintln!(
        "{n} strokes painted alone: footprints differ on {:.2} % of their pixels overall, \
         {:.1} % at worst",
        100.0 * total_seam as f64 / total_union as f64,
        100.0 * worst
    );
    assert!(n > 500, "{n}");
    let overall = total_seam as f64 / total_union as f64;
    assert!(overall <= STROKES_SEAM_BOUND, "seam {overall:.4}");
    assert!(worst <= STROKE_SEAM_BOUND, "worst stroke seam {worst:.3}");
}
