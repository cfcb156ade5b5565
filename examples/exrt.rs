use impasto::canvas::{Canvas, CanvasConfig};
use impasto::output::{exr::encode_exr, ExrCompression, FramePasses, OutputOptions};
use impasto::shade::ShadeConfig;
use ndarray::Array2;
use std::io::Cursor;
use std::path::Path;
use std::time::Instant;
fn main() {
    let (w, h) = (1920usize, 1080usize);
    let mut c = Canvas::new(&CanvasConfig::default(), w as u32, h as u32);
    c.height = Array2::from_shape_fn((h, w), |(r, x)| {
        let (x, r) = (x as f32, r as f32);
        (0.5 + 0.5 * (x * 0.21).sin() * (r * 0.13).cos()).max(0.0) * ((x + r) * 0.01).sin().abs()
    });
    c.coverage = Array2::from_shape_fn(
        (h, w),
        |(r, x)| if (r / 40 + x / 40) % 3 == 0 { 0.0 } else { 1.0 },
    );
    let passes = FramePasses::from_canvas(&c, &ShadeConfig::default()).unwrap();
    let comps: Vec<ExrCompression> = std::env::args()
        .skip(1)
        .map(|a| match a.as_str() {
            "none" => ExrCompression::None,
            "rle" => ExrCompression::Rle,
            "zip" => ExrCompression::Zip,
            "piz" => ExrCompression::Piz,
            other => serde_json::from_str(&format!("\"{other}\"")).unwrap(),
        })
        .collect();
    for comp in comps {
        let opts = OutputOptions {
            exr_compression: comp,
            ..Default::default()
        };
        for _ in 0..2 {
            let t = Instant::now();
            let mut buf = Cursor::new(Vec::new());
            encode_exr(&passes, &opts, &mut buf, Path::new("x.exr")).unwrap();
            let b = buf.into_inner();
            eprintln!(
                "{comp:?}: {:.3}s {} bytes",
                t.elapsed().as_secs_f64(),
                b.len()
            );
            std::fs::write(format!("/tmp/t-{comp:?}.exr"), &b).unwrap();
        }
    }
}
