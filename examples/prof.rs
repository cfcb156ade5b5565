#[path = "../benches/common/workload.rs"]
mod workload;
use std::time::Instant;
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let preset = a.get(1).map(|s| s.as_str()).unwrap_or("round-oil");
    let what = a.get(2).map(|s| s.as_str()).unwrap_or("ref");
    let reps: usize = a.get(3).and_then(|s| s.parse().ok()).unwrap_or(1);
    let n: usize = std::env::var("N")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(20_000);
    let s = workload::workload(preset, n, 1920, 1080);
    for _ in 0..reps {
        let t = Instant::now();
        let c0 = cpu();
        let c = match what {
            "ref" => impasto::composite::paint_reference(&s).unwrap(),
            _ => impasto::composite::paint(&s, &Default::default()).unwrap(),
        };
        let sum: f64 = c.height.iter().map(|&v| v as f64).sum::<f64>()
            + c.pigment.iter().map(|&v| v as f64).sum::<f64>();
        let dc = cpu() - c0;
        eprintln!(
            "{what} {preset}: {:.3}s wall {dc:.3}s cpu checksum {sum:.6}",
            t.elapsed().as_secs_f64()
        );
    }
}

fn cpu() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap();
    let rest = &s[s.rfind(')').unwrap() + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    (f[11].parse::<f64>().unwrap() + f[12].parse::<f64>().unwrap()) / 100.0
}
