//! `impasto bench --quick` runs every registered brush model and writes its table, CSV
//! and chart.

mod common;

use common::impasto;

#[test]
fn quick_bench_covers_every_model() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("b.csv");
    let png = dir.path().join("b.png");
    let (code, out, err) = impasto(&[
        "bench",
        "--quick",
        "--runs",
        "1",
        "--csv",
        csv.to_str().unwrap(),
        "--chart",
        png.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("model"), "{out}");
    let rows = std::fs::read_to_string(&csv).unwrap();
    for m in impasto::brush::MODELS {
        let n = rows
            .lines()
            .filter(|l| l.starts_with(&format!("{},", m.name())))
            .count();
        assert!(n >= 2, "model {} has {n} rows:\n{rows}", m.name());
        assert!(out.lines().any(|l| l.starts_with(m.name())), "{out}");
    }
    for line in rows.lines().skip(1) {
        let cols: Vec<&str> = line.split(',').collect();
        assert_eq!(cols.len(), 11, "{line}");
        let ms: f64 = cols[7].parse().unwrap();
        let sps: f64 = cols[8].parse().unwrap();
        assert!(ms > 0.0 && sps > 0.0, "{line}");
        let strokes: f64 = cols[2].parse().unwrap();
        assert!(
            (strokes / (ms / 1e3) - sps).abs() / sps < 1e-3,
            "strokes/s must be strokes over time: {line}"
        );
    }
    let img = image::open(&png).unwrap();
    assert!(img.width() >= 640);
    let (code, _, err) = impasto(&["bench", "--quick", "--model", "nope"]);
    assert_eq!(code, 2);
    assert!(err.contains("unknown brush model `nope`"), "{err}");
}
