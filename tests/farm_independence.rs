//! Frame independence: frame N's bytes do not depend on which other frames are rendered
//! in the same run, in what order, with how many threads or what tile size.

mod farm_support;

use farm_support::*;

const W: u32 = 160;
const H: u32 = 120;

#[test]
fn frames_5_to_7_are_identical_alone_in_a_range_and_shuffled() {
    let dir = tempfile::tempdir().unwrap();
    let scene = animated_scene(dir.path(), W, H, 120.0);
    let scene = scene.to_str().unwrap();
    let run = |name: &str, extra: &[&str]| {
        let out = dir.path().join(name);
        let pat = pattern(&out);
        let mut args = vec!["render", scene, "--out", &pat, "--quiet"];
        args.extend_from_slice(extra);
        render_ok(&args);
        files(&out)
    };
    let alone = run("alone", &["--frames", "5-7", "--threads", "1"]);
    let range = run(
        "range",
        &["--frames", "1-10", "--threads", "2", "--tile-size", "17"],
    );
    let listed = run("listed", &["--frames", "7,5,6", "--threads", "2"]);
    // One process per frame, last frame first.
    let out = dir.path().join("single");
    for f in ["7", "6", "5"] {
        let pat = pattern(&out);
        render_ok(&["render", scene, "--out", &pat, "--frames", f, "--quiet"]);
    }
    let single = files(&out);

    let names: Vec<String> = (5..=7).map(|f| format!("f.{f:04}.png")).collect();
    assert_eq!(alone.keys().cloned().collect::<Vec<_>>(), names);
    assert_eq!(range.len(), 10);
    for n in &names {
        assert_eq!(alone[n], range[n], "{n}: alone vs within 1-10");
        assert_eq!(alone[n], listed[n], "{n}: alone vs listed 7,5,6");
        assert_eq!(alone[n], single[n], "{n}: alone vs one process per frame");
    }
    // The frames really differ (the scene moves), so equality above is not trivial.
    assert_ne!(alone[&names[0]], alone[&names[1]]);
    assert_ne!(alone[&names[1]], alone[&names[2]]);
}

/// Within one process and one `Renderer`, rendering order changes nothing: frames
/// rendered 7, 5, 6 after 1–4 match frames rendered by fresh renderers.
#[test]
fn in_process_order_does_not_matter() {
    use impasto::output::{write_frame, OutputOptions};
    use impasto::render::{load, RenderOptions};
    let dir = tempfile::tempdir().unwrap();
    let scene = animated_scene(dir.path(), W, H, 120.0);
    let opts = RenderOptions::default();
    let shared = load(&scene).unwrap();
    let shade = shared.scene.file.impasto.clone();
    let out = dir.path().join("shuffled");
    std::fs::create_dir_all(&out).unwrap();
    for f in [3, 1, 4, 2, 7, 5, 6] {
        let (canvas, _, _) = shared.render(f, &opts).unwrap();
        let p = out.join(format!("f.{f:04}.png"));
        write_frame(&canvas, &shade, &p, &OutputOptions::default()).unwrap();
    }
    let shuffled = files(&out);
    let fresh_dir = dir.path().join("fresh");
    std::fs::create_dir_all(&fresh_dir).unwrap();
    for f in 5..=7 {
        let r = load(&scene).unwrap();
        let (canvas, _, stats) = r.render(f, &opts).unwrap();
        assert!(
            stats.painted > 100,
            "frame {f}: only {} strokes",
            stats.painted
        );
        let n = format!("f.{f:04}.png");
        write_frame(
            &canvas,
            &shade,
            &fresh_dir.join(&n),
            &OutputOptions::default(),
        )
        .unwrap();
        let fresh = std::fs::read(fresh_dir.join(&n)).unwrap();
        assert_eq!(shuffled[&n], fresh, "{n}");
    }
}

/// The library's frames are the CLI's frames, byte for byte.
#[test]
fn cli_and_library_agree() {
    use impasto::output::{write_frame, OutputOptions};
    let dir = tempfile::tempdir().unwrap();
    let scene = animated_scene(dir.path(), W, H, 60.0);
    let out = dir.path().join("cli");
    let pat = pattern(&out);
    render_ok(&[
        "render",
        scene.to_str().unwrap(),
        "--out",
        &pat,
        "--frames",
        "9",
        "-q",
    ]);
    let r = impasto::render::load(&scene).unwrap();
    let (canvas, _, _) = r.render(9, &Default::default()).unwrap();
    let p = dir.path().join("lib.png");
    write_frame(
        &canvas,
        &r.scene.file.impasto,
        &p,
        &OutputOptions::default(),
    )
    .unwrap();
    assert_eq!(std::fs::read(p).unwrap(), files(&out)["f.0009.png"]);
}
