//! The one error type of glTF input.
//!
//! Every message starts with the file and names the JSON path of the part at fault
//! (`meshes[2].primitives[0]`, `nodes[5]`, `buffers[0]`), so a problem in a 40 MB shot
//! can be found with a JSON viewer. This file only describes problems; it must not
//! decide what is a problem (the loader and evaluators do) and it never panics.

/// Errors from reading or evaluating a glTF file.
#[derive(Debug, thiserror::Error)]
pub enum GltfError {
    /// A file (the glTF itself, an external buffer or image) could not be read.
    #[error("{file}: {at}: cannot read {path}: {source}")]
    Io {
        /// The glTF file.
        file: String,
        /// The JSON path of the part that refers to it (`buffers[0]`), or `file`.
        at: String,
        /// The file that could not be read.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The file is not valid glTF 2.0, or holds values impasto cannot use (NaN,
    /// out-of-range indices, a node that is not there).
    #[error("{0}")]
    Invalid(String),
    /// Valid glTF that impasto does not support (a required extension, a primitive mode
    /// other than triangles).
    #[error("{0}")]
    Unsupported(String),
}
