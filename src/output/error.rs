//! Errors of frame output. Every message names the file it concerns.

use std::path::{Path, PathBuf};

/// A frame could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The encoder's buffers for a frame could not be allocated.
    #[error("{0}")]
    Memory(#[from] crate::memory::MemoryError),
    /// The frame or the request is inconsistent (bad pass shapes, bad shading settings,
    /// a path whose extension contradicts `--format`).
    #[error("{}: {message}", path.display())]
    Invalid {
        /// The output path concerned.
        path: PathBuf,
        /// What was wrong and what was expected.
        message: String,
    },
    /// The path asks for something impasto cannot write.
    #[error("{}: unsupported output: {message}", path.display())]
    Unsupported {
        /// The output path concerned.
        path: PathBuf,
        /// What was asked for and what is supported.
        message: String,
    },
    /// Creating, writing or renaming a file failed.
    #[error("{}: cannot write frame: {source}", path.display())]
    Io {
        /// The file being written (the final name, not the temporary one).
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
}

impl OutputError {
    pub(crate) fn invalid(path: &Path, message: impl Into<String>) -> Self {
        OutputError::Invalid {
            path: path.to_path_buf(),
            message: message.into(),
        }
    }

    pub(crate) fn unsupported(path: &Path, message: impl Into<String>) -> Self {
        OutputError::Unsupported {
            path: path.to_path_buf(),
            message: message.into(),
        }
    }

    pub(crate) fn io(path: &Path, source: std::io::Error) -> Self {
        OutputError::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}
