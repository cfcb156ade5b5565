//! The library's top-level error.
//!
//! Each pipeline area has its own error enum with messages that say what was expected;
//! [`Error`] wraps them so callers can use one `Result`. Every message names the file,
//! line or key at fault. Nothing in the library panics on bad input.

use crate::brush::PresetError;

/// Any error impasto's library can return.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A brush preset problem.
    #[error(transparent)]
    Preset(#[from] PresetError),
    /// A bad `[impasto]` shading setting.
    #[error(transparent)]
    Shade(#[from] crate::shade::ShadeError),
    /// A frame could not be written.
    #[error(transparent)]
    Output(#[from] crate::output::OutputError),
    /// Invalid input described by a message that names its source.
    #[error("{0}")]
    Invalid(String),
    /// A frame-sized field could not be allocated (see [`crate::memory`]).
    #[error("{0}")]
    Memory(#[from] crate::memory::MemoryError),
    /// An I/O failure on a named path.
    #[error("{path}: {source}")]
    Io {
        /// The file involved.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
}

/// `Result` with the library's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
