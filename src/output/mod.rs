//! Frame output: PNG and OpenEXR files with render passes, written atomically.
//!
//! A painted [`Canvas`] is shaded ([`crate::shade`]) into [`FramePasses`], which are
//! encoded as an sRGB PNG of the canvas as seen ([`png`]) and/or a scene-linear EXR
//! carrying colour, alpha, depth, height, normals and optional motion ([`exr`]). Which
//! files a path stands for is decided by [`target`]; every file goes through
//! [`atomic`], so a frame never appears under its final name half-written.
//!
//! This module does not paint, shade or choose frame numbers; channel names, formats
//! and conventions are documented in `docs/output.md`.

pub mod atomic;
pub mod error;
pub mod exr;
pub mod ids;
pub mod options;
pub mod passes;
pub mod png;
pub mod target;

use std::path::{Path, PathBuf};

use crate::canvas::Canvas;
use crate::shade::ShadeConfig;

pub use error::OutputError;
pub use ids::ObjectPasses;
pub use options::{
    ExrColor, ExrCompression, ExrPrecision, OutputFormat, OutputOptions, Pass, PngDepth, Precision,
};
pub use passes::FramePasses;
pub use target::{targets, FileKind};

/// Writes `passes` to the file(s) `path` and `opts.format` stand for (see [`targets`])
/// and returns the paths written.
///
/// Every file is fully written to a temporary sibling first; only when all of them are
/// complete are they renamed into place. On error no temporary file remains and no file
/// appears under a final name.
pub fn write_passes(
    passes: &FramePasses,
    path: &Path,
    opts: &OutputOptions,
) -> Result<Vec<PathBuf>, OutputError> {
    passes.check(path)?;
    let files = targets(path, opts.format)?;
    let mut staged = Vec::with_capacity(files.len());
    for (file, kind) in &files {
        let s = atomic::stage(file, opts.fail_after_bytes, |sink| match kind {
            FileKind::Png => png::encode_png(passes, opts, sink, file),
            FileKind::Exr => exr::encode_exr(passes, opts, sink, file),
        })?;
        staged.push(s);
    }
    staged.into_iter().map(atomic::Staged::commit).collect()
}

/// Shades `canvas` with `shade` and writes it to `path` (see [`write_passes`]).
pub fn write_frame(
    canvas: &Canvas,
    shade: &ShadeConfig,
    path: &Path,
    opts: &OutputOptions,
) -> crate::Result<()> {
    let passes = FramePasses::from_canvas(canvas, shade)?;
    write_passes(&passes, path, opts)?;
    Ok(())
}
