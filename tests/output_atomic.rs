//! Atomic writes: an injected failure at any point leaves no file under the final name
//! and no temporary file; an existing complete frame survives a failed overwrite.
//! Also: which files a path and `--format` stand for.

#![allow(clippy::needless_range_loop)] // pixel loops index several arrays at once

use std::path::{Path, PathBuf};

use impasto::output::{
    self, targets, FileKind, FramePasses, OutputError, OutputFormat, OutputOptions,
};
use ndarray::{Array2, Array3};

fn passes() -> FramePasses {
    let (h, w) = (48, 64);
    FramePasses {
        x0: 0,
        y0: 0,
        full_width: w as u32,
        full_height: h as u32,
        rgb: Array3::from_shape_fn((h, w, 3), |(r, c, k)| {
            ((r * 31 + c * 17 + k * 7) % 97) as f32 / 96.0
        }),
        alpha: Array2::from_shape_fn((h, w), |(r, c)| ((r + c) % 3) as f32 / 2.0),
        depth: Array2::from_elem((h, w), 2.0),
        height: Array2::from_shape_fn((h, w), |(r, c)| (r * c) as f32 * 0.01),
        normal: Array3::from_shape_fn((h, w, 3), |(_, _, k)| (k == 2) as u8 as f32),
        motion: None,
        objects: Default::default(),
        png_rgb: None,
    }
}

fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn full_size(format: OutputFormat) -> u64 {
    let dir = tempfile::tempdir().unwrap();
    let opts = OutputOptions {
        format: Some(format),
        ..OutputOptions::default()
    };
    let written = output::write_passes(&passes(), &dir.path().join("probe"), &opts).unwrap();
    written
        .iter()
        .map(|p| std::fs::metadata(p).unwrap().len())
        .max()
        .unwrap()
}

#[test]
fn injected_failure_leaves_no_final_and_no_temporary_file() {
    for format in [OutputFormat::Png, OutputFormat::Exr, OutputFormat::Both] {
        let size = full_size(format);
        assert!(size > 1000);
        // Fail at the first byte, in the header, mid-pixels and one byte short.
        for limit in [0, 10, size / 2, size - 1] {
            let dir = tempfile::tempdir().unwrap();
            let path = dir.path().join("frame_0001");
            let opts = OutputOptions {
                format: Some(format),
                fail_after_bytes: Some(limit),
                ..OutputOptions::default()
            };
            let err = output::write_passes(&passes(), &path, &opts).unwrap_err();
            let msg = err.to_string();
            assert!(
                matches!(err, OutputError::Io { .. }),
                "{format:?} at {limit}: {msg}"
            );
            assert!(
                msg.contains("frame_0001.") && msg.contains("injected write failure"),
                "{msg}"
            );
            assert!(!msg.contains(".tmp-"), "errors name the final file: {msg}");
            assert_eq!(
                listing(dir.path()),
                Vec::<String>::new(),
                "{format:?} failing after {limit} bytes"
            );
        }
    }
}

#[test]
fn a_complete_frame_survives_a_failed_overwrite() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("f.exr");
    output::write_passes(&passes(), &path, &OutputOptions::default()).unwrap();
    let before = std::fs::read(&path).unwrap();
    let mut other = passes();
    other.rgb.fill(0.9);
    let opts = OutputOptions {
        fail_after_bytes: Some(100),
        ..OutputOptions::default()
    };
    assert!(output::write_passes(&other, &path, &opts).is_err());
    assert_eq!(std::fs::read(&path).unwrap(), before);
    assert_eq!(listing(dir.path()), ["f.exr"]);
    // A successful overwrite replaces it and leaves no temporary.
    output::write_passes(&other, &path, &OutputOptions::default()).unwrap();
    assert_ne!(std::fs::read(&path).unwrap(), before);
    assert_eq!(listing(dir.path()), ["f.exr"]);
}

#[test]
fn unwritable_folder_is_an_io_error_naming_the_path() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("missing").join("f.png");
    let err = output::write_passes(&passes(), &path, &OutputOptions::default()).unwrap_err();
    assert!(matches!(err, OutputError::Io { .. }));
    assert!(err.to_string().contains("missing/f.png"), "{err}");
}

fn t(p: &str, f: Option<OutputFormat>) -> Result<Vec<(PathBuf, FileKind)>, String> {
    targets(Path::new(p), f).map_err(|e| e.to_string())
}

#[test]
fn format_comes_from_the_flag_or_the_extension() {
    use FileKind::{Exr, Png};
    assert_eq!(
        t("o/f.0001.png", None),
        Ok(vec![("o/f.0001.png".into(), Png)])
    );
    assert_eq!(
        t("o/f.0001.EXR", None),
        Ok(vec![("o/f.0001.EXR".into(), Exr)])
    );
    assert_eq!(
        t("o/f.png", Some(OutputFormat::Png)),
        Ok(vec![("o/f.png".into(), Png)])
    );
    assert_eq!(
        t("o/f.0001", Some(OutputFormat::Exr)),
        Ok(vec![("o/f.0001.exr".into(), Exr)])
    );
    let both = Ok(vec![("o/f.png".into(), Png), ("o/f.exr".into(), Exr)]);
    assert_eq!(t("o/f.exr", Some(OutputFormat::Both)), both);
    assert_eq!(t("o/f.png", Some(OutputFormat::Both)), both);
    assert_eq!(t("o/f", Some(OutputFormat::Both)), both);
    let err = t("o/f.tif", None).unwrap_err();
    assert!(
        err.starts_with("o/f.tif: unsupported output") && err.contains("expected .png or .exr"),
        "{err}"
    );
    let err = t("o/f.png", Some(OutputFormat::Exr)).unwrap_err();
    assert!(
        err.starts_with("o/f.png:") && err.contains("expected a .exr path"),
        "{err}"
    );
}

#[test]
fn both_writes_a_png_and_an_exr() {
    let dir = tempfile::tempdir().unwrap();
    let opts = OutputOptions {
        format: Some(OutputFormat::Both),
        ..OutputOptions::default()
    };
    let written = output::write_passes(&passes(), &dir.path().join("frame.png"), &opts).unwrap();
    assert_eq!(written.len(), 2);
    assert_eq!(listing(dir.path()), ["frame.exr", "frame.png"]);
    assert_eq!(
        &std::fs::read(dir.path().join("frame.png")).unwrap()[..4],
        b"\x89PNG"
    );
    assert_eq!(
        &std::fs::read(dir.path().join("frame.exr")).unwrap()[..4],
        &[0x76, 0x2f, 0x31, 0x01]
    );
}
