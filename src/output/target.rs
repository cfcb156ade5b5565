//! From an output path and an optional `--format` to the files to write.
//!
//! Rules (also in `docs/output.md`):
//! - no format: the extension decides, `.png` or `.exr` (case-insensitive); anything
//!   else is an error;
//! - `png` / `exr`: a path ending in the other known extension is an error; a path with
//!   no known extension gets `.png` / `.exr` appended (`f.0001` → `f.0001.png`);
//! - `both`: a trailing `.png` or `.exr` is dropped, then `name.png` and `name.exr`.

use std::path::{Path, PathBuf};

use super::error::OutputError;
use super::options::OutputFormat;

/// One concrete file encoding.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileKind {
    /// A PNG file.
    Png,
    /// An OpenEXR file.
    Exr,
}

impl FileKind {
    fn ext(self) -> &'static str {
        match self {
            FileKind::Png => "png",
            FileKind::Exr => "exr",
        }
    }
}

fn known_kind(path: &Path) -> Option<FileKind> {
    let ext = path.extension()?.to_str()?.to_ascii_lowercase();
    match ext.as_str() {
        "png" => Some(FileKind::Png),
        "exr" => Some(FileKind::Exr),
        _ => None,
    }
}

fn with_ext(path: &Path, kind: FileKind) -> PathBuf {
    let mut s = path.as_os_str().to_owned();
    s.push(".");
    s.push(kind.ext());
    PathBuf::from(s)
}

/// The files `path` with `format` stands for, in writing order.
pub fn targets(
    path: &Path,
    format: Option<OutputFormat>,
) -> Result<Vec<(PathBuf, FileKind)>, OutputError> {
    let known = known_kind(path);
    let single = |kind: FileKind| -> Result<Vec<(PathBuf, FileKind)>, OutputError> {
        match known {
            Some(k) if k == kind => Ok(vec![(path.to_path_buf(), kind)]),
            Some(k) => Err(OutputError::invalid(
                path,
                format!(
                    "the extension says .{} but the format is {}: expected a .{} path, one without an image extension, or --format both",
                    k.ext(),
                    kind.ext(),
                    kind.ext()
                ),
            )),
            None => Ok(vec![(with_ext(path, kind), kind)]),
        }
    };
    match format {
        None => match known {
            Some(k) => Ok(vec![(path.to_path_buf(), k)]),
            None => Err(OutputError::unsupported(
                path,
                "cannot tell the format from the extension: expected .png or .exr, or --format png|exr|both",
            )),
        },
        Some(OutputFormat::Png) => single(FileKind::Png),
        Some(OutputFormat::Exr) => single(FileKind::Exr),
        Some(OutputFormat::Both) => {
            let stem = if known.is_some() { path.with_extension("") } else { path.to_path_buf() };
            Ok(vec![
                (with_ext(&stem, FileKind::Png), FileKind::Png),
                (with_ext(&stem, FileKind::Exr), FileKind::Exr),
            ])
        }
    }
}
