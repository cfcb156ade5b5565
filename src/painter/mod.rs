//! Corel Painter scripts: writing them from a stroke stream, and reading real recordings
//! back so impasto's own simulator can paint them.
//!
//! Painter records a session as a text script (see `docs/painter.md` and the observed
//! grammar next to the test recordings). This module is a second consumer of the
//! [`StrokeStream`](crate::stream::StrokeStream), beside the raster compositor:
//!
//! - [`lexer`] splits a script into tokens; newlines and spaces are alike between tokens,
//!   CR, LF and CRLF all end a line, and every token keeps its line and column.
//! - [`mod@parse`] turns tokens into a [`Script`]: the canvas, the strokes, and the brush
//!   state (`variant`, `max_size_slider`, `color`, …) in force at each stroke. Commands
//!   impasto does not simulate are skipped and listed; a malformed known command is an
//!   error at its line and column unless the parse is lenient.
//! - [`export`] writes a stream as a script Painter can play back.
//! - [`variants`] maps Painter variants to impasto presets (a built-in table plus an
//!   optional user TOML file).
//! - [`replay`] turns a [`Script`] into a stroke stream for the compositor.
//! - [`tilt`] converts between Painter's tilt/bearing and impasto's sideways tilt.
//!
//! Nothing here paints, and nothing here may panic, loop without end, or allocate in
//! proportion to a number read from a file: every size comes from counted tokens, and
//! canvas sizes are checked against [`MAX_CANVAS_SIDE`] and [`MAX_CANVAS_PIXELS`].

pub mod export;
pub mod lexer;
pub mod parse;
pub mod replay;
pub mod script;
pub mod tilt;
pub mod variants;

pub use export::{write_script, ExportOptions};
pub use parse::{parse, ParseOptions};
pub use replay::{to_stream, ReplayOptions, ReplayReport};
pub use script::{BrushState, New3, Pnt, Script, ScriptStroke, Skipped, VariantName, Warning};
pub use variants::BrushMap;

/// Largest canvas side a script may ask for, in pixels. (Provisional: to be unified with
/// the renderer's own canvas limit.)
pub const MAX_CANVAS_SIDE: u32 = 16_384;

/// Largest canvas area a script may ask for, in pixels (2^28). (Provisional, as above.)
pub const MAX_CANVAS_PIXELS: u64 = 1 << 28;

/// Largest script file impasto reads, in bytes (256 MiB).
pub const MAX_SCRIPT_BYTES: u64 = 256 << 20;

/// Largest coordinate magnitude accepted in a `pnt`, in pixels.
pub const MAX_COORDINATE: f32 = 1.0e7;

/// Largest brush size accepted from `max_size_slider`, in pixels.
pub const MAX_BRUSH_SIZE: f32 = 4096.0;

/// Errors of the Painter-script area.
#[derive(Debug, thiserror::Error)]
pub enum PainterError {
    /// A malformed token or command, at a 1-based line and column.
    #[error("line {line}, column {col}: {message}")]
    Syntax {
        /// 1-based line.
        line: u32,
        /// 1-based column (bytes from the line start).
        col: u32,
        /// What was expected and what was found.
        message: String,
    },
    /// The recording cannot be replayed as a whole (no canvas, and so on).
    #[error("{0}")]
    Replay(String),
    /// A variant maps to a preset the library does not hold.
    #[error("{0}")]
    MissingPreset(Box<MissingPreset>),
    /// A brush-map file is unreadable or invalid.
    #[error("{path}: invalid brush map: {message}")]
    BrushMap {
        /// The file.
        path: String,
        /// What was wrong.
        message: String,
    },
    /// A stream cannot be written as a script.
    #[error("cannot export Painter script: {0}")]
    Export(String),
    /// Writing the script failed.
    #[error("cannot write Painter script: {0}")]
    Io(#[from] std::io::Error),
}

/// The details of [`PainterError::MissingPreset`].
#[derive(Debug, thiserror::Error)]
#[error(
    "variant \"{category}\" \"{variant}\" (first used at line {line}) maps to brush preset \
     `{preset}` ({rule}), which is not in the preset library (available: {available}); \
     choose another with --brush-map (a `[categories]`/`[variants]` entry, or `missing = \"…\"`)"
)]
pub struct MissingPreset {
    /// Painter category.
    pub category: String,
    /// Painter variant.
    pub variant: String,
    /// Line of the `variant` command (or stroke) that needed it.
    pub line: u32,
    /// The preset the mapping chose.
    pub preset: String,
    /// Which mapping rule chose it.
    pub rule: String,
    /// Comma-separated preset names the library holds.
    pub available: String,
}
