//! A `Compositor` that reuses the previous frame's canvas gives the same bytes as a fresh
//! `composite::paint`, across streams of different content, sizes and grain settings.

use impasto::canvas::{Canvas, GrainKind};
use impasto::composite::{paint, CompositeOptions, Compositor};

#[path = "../benches/common/workload.rs"]
mod workload;
use workload::workload;

fn same(a: &Canvas, b: &Canvas, what: &str) {
    assert_eq!(a.bounds(), b.bounds(), "{what}: bounds");
    let bits = |c: &Canvas| -> Vec<u32> {
        c.pigment
            .iter()
            .chain(c.volume.iter())
            .chain(c.wetness.iter())
            .chain(c.height.iter())
            .chain(c.grain.iter())
            .chain(c.coverage.iter())
            .chain(c.depth.iter())
            .map(|v| v.to_bits())
            .collect()
    };
    assert!(
        bits(a) == bits(b),
        "{what}: a reused canvas differs from a fresh one"
    );
}

#[test]
fn reused_canvases_paint_the_same_bytes_as_fresh_ones() {
    let opts = CompositeOptions { tile_size: 37 };
    let mut comp = Compositor::new(opts);
    let mut paper = workload("dry-brush", 300, 200, 120);
    paper.canvas.grain.kind = GrainKind::Paper;
    let streams = [
        ("round-oil 200x120", workload("round-oil", 400, 200, 120)),
        ("impasto 200x120", workload("impasto", 300, 200, 120)),
        ("paper grain 200x120", paper),
        ("round-oil 160x90", workload("round-oil", 200, 160, 90)),
        (
            "round-oil 200x120 again",
            workload("round-oil", 400, 200, 120),
        ),
    ];
    for (what, s) in &streams {
        let reused = comp.paint(s).expect("paint");
        let fresh = paint(s, &opts).expect("paint");
        same(&reused, &fresh, what);
        comp.recycle(reused);
    }
}
