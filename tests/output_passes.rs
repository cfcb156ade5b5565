//! Compositing passes: EXR object and stroke ids, per-object mattes, the chromaticities
//! attribute, and RGBA PNGs with straight alpha (`impasto render --passes id,mattes`,
//! `--alpha`).
//!
//! The OpenImageIO check needs `oiiotool` (Debian package `openimageio-tools`): when it
//! is missing that test FAILS if `CI=true` and is skipped with a note otherwise.

mod common;

use std::collections::HashMap;
use std::fs::File;
use std::path::Path;
use std::process::Command;

use common::*;
use exr::prelude::*;
use impasto::canvas::{Canvas, CanvasConfig, Deposit, NO_STROKE};
use impasto::composite::{paint, paint_reference, CompositeOptions};
use impasto::output::ids::pass_stroke_id;
use impasto::output::{FramePasses, ObjectPasses};
use impasto::pigment::Pigment;
use impasto::render::{RenderOptions, Renderer};
use impasto::scene::Scene;
use impasto::shade::{Light, ShadeConfig};
use impasto::strokes::StrokeId;

/// Two squares side by side (`left`, `right`), the right one moving right on frame 2.
fn scene(dir: &Path) -> std::path::PathBuf {
    write(dir, "left.obj", &square_obj(-0.75, 0.0, 0.0, 0.9, 4));
    write(dir, "right.obj", &square_obj(0.75, 0.0, 0.0, 0.9, 4));
    let toml = header(320, 192, (1, 2))
        + &object("left", "left.obj", 120.0, "")
        + &object(
            "right",
            "right.obj",
            120.0,
            "transform = { keys = [{ frame = 1 }, { frame = 2, translate = [0.1, 0, 0] }] }",
        );
    write(dir, "scene.toml", &toml)
}

struct Exr {
    width: usize,
    floats: HashMap<String, Vec<f32>>,
    uints: HashMap<String, Vec<u32>>,
    attrs: exr::meta::header::LayerAttributes,
    chromaticities: Option<exr::meta::attribute::Chromaticities>,
}

fn read_exr(path: &Path) -> Exr {
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .all_layers()
        .all_attributes()
        .from_file(path)
        .unwrap();
    let layer = &image.layer_data[0];
    let (mut floats, mut uints) = (HashMap::new(), HashMap::new());
    for ch in &layer.channel_data.list {
        let name = ch.name.to_string();
        match &ch.sample_data {
            FlatSamples::U32(v) => {
                uints.insert(name, v.clone());
            }
            s => {
                floats.insert(name, s.values_as_f32().collect());
            }
        }
    }
    Exr {
        width: layer.size.0,
        floats,
        uints,
        attrs: layer.attributes.clone(),
        chromaticities: image.attributes.chromaticities,
    }
}

fn render(args: &[&str]) {
    let (code, _, err) = impasto(args);
    assert_eq!(code, 0, "impasto {args:?}: {err}");
}

#[test]
fn cli_id_passes_are_zero_off_paint_and_name_the_objects() {
    let dir = tempfile::tempdir().unwrap();
    let s = scene(dir.path());
    let out = dir.path().join("f.####.exr");
    let (s, out) = (s.to_str().unwrap(), out.to_str().unwrap());
    render(&[
        "render",
        s,
        "--frames",
        "1",
        "--out",
        out,
        "--passes",
        "id,mattes",
        "-q",
    ]);
    let e = read_exr(&dir.path().join("f.0001.exr"));
    let table = e.attrs.other.get(&Text::from("impasto/objects"));
    match table {
        Some(exr::meta::attribute::AttributeValue::Text(t)) => {
            assert_eq!(t.to_string(), "1=left;2=right")
        }
        other => panic!("impasto/objects attribute: {other:?}"),
    }
    let (obj, st, a) = (&e.uints["id.object"], &e.uints["id.stroke"], &e.floats["A"]);
    let (mut bare, mut painted) = (0, 0);
    for i in 0..a.len() {
        assert_eq!(
            obj[i] == 0,
            st[i] == 0,
            "pixel {i}: object and stroke id disagree"
        );
        if obj[i] == 0 {
            assert_eq!(a[i], 0.0, "pixel {i}: no stroke id on paint");
            bare += 1;
        } else {
            painted += 1;
            // The squares are far apart: the left one's paint is on the left half.
            let x = i % e.width;
            let expected = if x < e.width / 2 { 1 } else { 2 };
            assert_eq!(obj[i], expected, "pixel ({x}, {}) object id", i / e.width);
        }
    }
    assert!(
        bare > 1000 && painted > 1000,
        "bare {bare}, painted {painted}"
    );
    let (ml, mr) = (&e.floats["matte.left"], &e.floats["matte.right"]);
    for i in 0..a.len() {
        assert!(
            (ml[i] + mr[i] - a[i]).abs() <= 4e-3,
            "pixel {i}: mattes {} + {} vs A {}",
            ml[i],
            mr[i],
            a[i]
        );
        if obj[i] == 1 && a[i] > 0.99 {
            assert!(ml[i] > 0.99 && mr[i] < 0.01, "pixel {i}");
        }
    }
    let c = e.chromaticities.expect("chromaticities attribute");
    assert_eq!((c.red.0, c.red.1), (0.64, 0.33));
    assert_eq!((c.green.0, c.green.1), (0.30, 0.60));
    assert_eq!((c.blue.0, c.blue.1), (0.15, 0.06));
    assert_eq!((c.white.0, c.white.1), (0.3127, 0.3290));
    // Without --passes: no id or matte channel, and still the chromaticities.
    render(&["render", s, "--frames", "1", "--out", out, "-q"]);
    let e = read_exr(&dir.path().join("f.0001.exr"));
    assert!(e.uints.is_empty(), "{:?}", e.uints.keys());
    assert!(!e.floats.keys().any(|k| k.starts_with("matte.")));
    assert!(e.chromaticities.is_some());
    assert!(!e.attrs.other.contains_key(&Text::from("impasto/objects")));
}

#[test]
fn cli_rejects_passes_without_exr_and_alpha_without_png() {
    let dir = tempfile::tempdir().unwrap();
    let s = scene(dir.path());
    let s = s.to_str().unwrap();
    let png = dir.path().join("f.####.png");
    let (code, _, err) = impasto(&[
        "render",
        s,
        "--out",
        png.to_str().unwrap(),
        "--passes",
        "id",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--passes"), "{err}");
    let exr = dir.path().join("f.####.exr");
    let (code, _, err) = impasto(&["render", s, "--out", exr.to_str().unwrap(), "--alpha"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--alpha"), "{err}");
    let (code, _, err) = impasto(&[
        "render",
        s,
        "--out",
        exr.to_str().unwrap(),
        "--passes",
        "ids",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--passes"), "{err}");
}

/// Per `id.stroke` value, its pixel count and centroid.
fn centroids(ids: &ObjectPasses) -> HashMap<u32, (usize, f64, f64)> {
    let st = ids.stroke_id.as_ref().unwrap();
    let mut acc: HashMap<u32, (usize, f64, f64)> = HashMap::new();
    for ((r, c), &v) in st.indexed_iter() {
        if v != 0 {
            let e = acc.entry(v).or_default();
            *e = (e.0 + 1, e.1 + c as f64, e.2 + r as f64);
        }
    }
    for e in acc.values_mut() {
        *e = (e.0, e.1 / e.0 as f64, e.2 / e.0 as f64);
    }
    acc
}

#[test]
fn a_stroke_keeps_its_id_as_its_object_moves() {
    let dir = tempfile::tempdir().unwrap();
    let r = Renderer::new(Scene::load(&scene(dir.path())).unwrap()).unwrap();
    let (plain, _, _) = r.render(1, &RenderOptions::default()).unwrap();
    assert_eq!(
        plain.stroke.len(),
        0,
        "stroke ids kept without being asked for"
    );
    let opts = RenderOptions {
        ids: true,
        ..Default::default()
    };
    let mut frames = Vec::new();
    for f in [1, 2] {
        let (canvas, stream, _) = r.render(f, &opts).unwrap();
        for (cov, &id) in canvas.coverage.iter().zip(&canvas.stroke) {
            assert_eq!(
                *cov > 0.0,
                id != NO_STROKE,
                "frame {f}: paint without a stroke id"
            );
        }
        let mut ids = ObjectPasses::default();
        ids.set_ids(&canvas).unwrap();
        let hashes: HashMap<u32, StrokeId> = stream
            .strokes
            .iter()
            .map(|s| (pass_stroke_id(s.id, 0), s.id))
            .collect();
        for &v in ids.stroke_id.as_ref().unwrap().iter().filter(|&&v| v != 0) {
            assert!(hashes.contains_key(&v), "frame {f}: id {v} is no stroke's");
        }
        frames.push((centroids(&ids), hashes));
    }
    // The right square moves 0.1 units at depth 5: f · 0.1 / 5 pixels to the right.
    let dx = r.camera(1).focal_px() as f64 * 0.1 / 5.0;
    let (mut moved, mut still, mut off) = (0, 0, 0);
    for (v, &(n, x, y)) in &frames[0].0 {
        let Some(&(m, x2, y2)) = frames[1].0.get(v) else {
            continue;
        };
        if n < 8 || m < 8 {
            continue;
        }
        let object = frames[0].1[v] >> 32;
        let want = if object == 1 { dx } else { 0.0 };
        if ((x2 - x) - want).abs() < 1.5 && (y2 - y).abs() < 1.5 {
            if object == 1 {
                moved += 1
            } else {
                still += 1
            }
        } else {
            off += 1;
        }
    }
    eprintln!(
        "strokes in both frames: {moved} moved by {dx:.2} px, {still} still, {off} elsewhere"
    );
    assert!(
        moved >= 20 && still >= 20 && off * 10 <= moved + still,
        "strokes found where expected: {moved} moved, {still} still; {off} elsewhere"
    );
}

#[test]
fn ids_and_mattes_do_not_depend_on_tiles_or_threads() {
    let dir = tempfile::tempdir().unwrap();
    let r = Renderer::new(Scene::load(&scene(dir.path())).unwrap()).unwrap();
    let opts = RenderOptions {
        mattes: true,
        ids: true,
        ..Default::default()
    };
    let (stream, _) = r.stroke_stream(2, &opts).unwrap();
    assert_eq!(stream.canvas.mattes, 2);
    let reference = paint_reference(&stream).unwrap();
    assert!(reference.stroke.iter().any(|&s| s != NO_STROKE));
    for threads in [1, 3] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        for tile_size in [7, 64, 200] {
            let c = pool.install(|| paint(&stream, &CompositeOptions { tile_size }).unwrap());
            assert!(
                c.stroke == reference.stroke,
                "ids, {threads} threads, tile {tile_size}"
            );
            let bits = |c: &Canvas| c.mattes.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            assert!(
                bits(&c) == bits(&reference),
                "mattes, {threads} threads, tile {tile_size}"
            );
        }
    }
    for (m, cov) in reference
        .mattes
        .outer_iter()
        .zip(reference.coverage.outer_iter())
    {
        for (px, &a) in m.outer_iter().zip(cov.iter()) {
            assert!((px.sum() - a).abs() < 1e-5, "mattes {px} vs coverage {a}");
        }
    }
}

#[test]
fn oiiotool_lists_the_id_and_matte_layers_and_the_colour_space() {
    if !common::have_oiiotool() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let s = scene(dir.path());
    let out = dir.path().join("f.####.exr");
    render(&[
        "render",
        s.to_str().unwrap(),
        "--frames",
        "1",
        "--out",
        out.to_str().unwrap(),
        "--passes",
        "id,mattes",
        "-q",
    ]);
    let o = Command::new("oiiotool")
        .args(["--info", "-v"])
        .arg(dir.path().join("f.0001.exr"))
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(o.status.success(), "{text}");
    for want in [
        "id.object (uint)",
        "id.stroke (uint)",
        "matte.left (half)",
        "matte.right (half)",
        "impasto/objects: \"1=left;2=right\"",
        "chromaticities: 0.64, 0.33, 0.3, 0.6, 0.15, 0.06, 0.3127, 0.329",
    ] {
        assert!(text.contains(want), "no `{want}` in:\n{text}");
    }
}

#[test]
fn a_half_covered_pixel_keeps_the_paints_colour_in_an_rgba_png() {
    let red = [0.7, 0.08, 0.05];
    for enabled in [false, true] {
        let cfg = CanvasConfig::default();
        let mut canvas = Canvas::new(&cfg, 4, 1);
        for (x, coverage) in [(0, 1.0), (1, 0.5), (2, 0.25)] {
            let d = Deposit {
                pigment: Pigment::from_linear_rgb(red),
                coverage,
                volume: 0.0,
                depth: 1.0,
            };
            canvas.deposit(x, 0, &d);
        }
        let shade = ShadeConfig {
            enabled,
            ..Default::default()
        };
        let mut p = FramePasses::from_canvas(&canvas, &shade).unwrap();
        p.set_straight(&canvas, &shade, cfg.ground).unwrap();
        let straight = p.png_rgb.as_ref().unwrap();
        // The paint's albedo (the fully covered pixel's), lit as each pixel is lit.
        let paint = canvas.rgb_at(0, 0);
        let light = Light::new(&shade);
        for (x, a) in [(1, 0.5), (2, 0.25)] {
            let n = [
                p.normal[[0, x, 0]],
                p.normal[[0, x, 1]],
                p.normal[[0, x, 2]],
            ];
            let want = if enabled {
                light.shade(n, paint, a)
            } else {
                paint
            };
            for k in 0..3 {
                let (s, seen) = (straight[[0, x, k]], p.rgb[[0, x, k]]);
                assert!(
                    (s - want[k]).abs() < 2e-3,
                    "lit {enabled}, x {x}, channel {k}: straight {s}, paint {} (seen {seen})",
                    want[k]
                );
                assert!((seen - want[k]).abs() > 0.02, "the ground shows as seen");
            }
        }
        // Bare pixels keep their colour (alpha 0 anyway).
        assert_eq!(straight[[0, 3, 0]], p.rgb[[0, 3, 0]]);
    }
}

fn read_png(path: &Path) -> (png::ColorType, Vec<u8>) {
    let mut reader = png::Decoder::new(std::io::BufReader::new(File::open(path).unwrap()))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    (info.color_type, buf)
}

#[test]
fn cli_alpha_writes_rgba_pngs_with_straight_colour() {
    let dir = tempfile::tempdir().unwrap();
    let s = scene(dir.path());
    let s = s.to_str().unwrap();
    let (rgb, rgba) = (
        dir.path().join("rgb.####.png"),
        dir.path().join("a.####.png"),
    );
    render(&[
        "render",
        s,
        "--frames",
        "1",
        "--out",
        rgb.to_str().unwrap(),
        "-q",
    ]);
    render(&[
        "render",
        s,
        "--frames",
        "1",
        "--out",
        rgba.to_str().unwrap(),
        "--alpha",
        "-q",
    ]);
    let (t3, seen) = read_png(&dir.path().join("rgb.0001.png"));
    let (t4, straight) = read_png(&dir.path().join("a.0001.png"));
    assert_eq!((t3, t4), (png::ColorType::Rgb, png::ColorType::Rgba));
    let (w, h) = (320usize, 192usize);
    let (mut partial, mut closer) = (0, 0);
    let (mut seen_err, mut straight_err) = (0.0f64, 0.0f64);
    for y in 3..h - 3 {
        for x in 3..w - 3 {
            let a = straight[4 * (y * w + x) + 3];
            if !(90..=165).contains(&a) {
                continue;
            }
            // A fully covered pixel nearby shows the paint's colour.
            let Some((fx, fy)) = (y - 3..=y + 3)
                .flat_map(|j| (x - 3..=x + 3).map(move |i| (i, j)))
                .find(|&(i, j)| straight[4 * (j * w + i) + 3] == 255)
            else {
                continue;
            };
            let d = |px: &[u8], q: usize| -> f64 {
                (0..3)
                    .map(|k| (px[q + k] as f64 - straight[4 * (fy * w + fx) + k] as f64).abs())
                    .sum()
            };
            let (ds, dn) = (d(&straight, 4 * (y * w + x)), d(&seen, 3 * (y * w + x)));
            partial += 1;
            closer += (ds < dn) as usize;
            (straight_err, seen_err) = (straight_err + ds, seen_err + dn);
        }
    }
    assert!(partial > 50, "only {partial} half-covered pixels");
    eprintln!(
        "{closer} of {partial} half-covered pixels nearer the paint; mean distance {:.1} straight, {:.1} as seen",
        straight_err / partial as f64,
        seen_err / partial as f64
    );
    assert!(
        closer * 10 >= partial * 8 && straight_err < 0.5 * seen_err,
        "{closer} of {partial} half-covered pixels nearer the paint; mean distance to it {:.1} straight, {:.1} as seen",
        straight_err / partial as f64,
        seen_err / partial as f64
    );
}
