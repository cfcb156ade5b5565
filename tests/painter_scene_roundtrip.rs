//! End to end through the CLI: a demo frame exported as a Painter script and replayed by
//! impasto's simulator is byte-identical to rendering the frame directly.

mod common;

use common::impasto;

#[test]
fn export_then_replay_equals_direct_render() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let p = |n: &str| d.join(n).to_str().unwrap().to_string();
    let (code, _, err) = impasto(&[
        "demo",
        "--out",
        &p("demo"),
        "--width",
        "320",
        "--height",
        "180",
        "--no-render",
        "-q",
    ]);
    assert_eq!(code, 0, "{err}");
    let scene = p("demo/scene.toml");
    let (code, _, err) = impasto(&[
        "render",
        &scene,
        "--frames",
        "3",
        "-o",
        &p("direct.png"),
        "-q",
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = impasto(&[
        "export-painter",
        &scene,
        "--frames",
        "3",
        "--out",
        &p("s.####.txt"),
    ]);
    assert_eq!(code, 0, "{err}");
    let script = std::fs::read_to_string(d.join("s.0003.txt")).unwrap();
    assert!(
        script.starts_with("script_version_number"),
        "{}",
        &script[..80]
    );
    assert!(script.matches("stroke_start").count() > 200);
    let (code, _, err) = impasto(&["replay", &p("s.0003.txt"), "-o", &p("replay.png")]);
    assert_eq!(code, 0, "{err}");
    let (a, b) = (
        std::fs::read(d.join("direct.png")).unwrap(),
        std::fs::read(d.join("replay.png")).unwrap(),
    );
    assert!(a == b, "replayed script differs from the direct render");
}
