//! The preview's error enum: bad options, a scene that fails to render, a window or
//! watcher that cannot start. Messages say what was expected.

/// Anything the preview can fail with.
#[derive(Debug, thiserror::Error)]
pub enum PreviewError {
    /// The scene could not be loaded or rendered.
    #[error(transparent)]
    Render(#[from] crate::Error),
    /// `--scale` out of range.
    #[error("preview scale {0} is outside (0, 4]; expected e.g. 0.5 for half size")]
    Scale(f32),
    /// Unknown brush model.
    #[error("unknown brush model `{name}`; expected one of: {available}")]
    Model {
        /// The name given.
        name: String,
        /// The registered models.
        available: String,
    },
    /// Tile size out of range.
    #[error("tile size {0} is outside 1–4096 pixels")]
    TileSize(u32),
    /// The preview window could not be opened or updated.
    #[error("preview window: {0} (is DISPLAY set to a running X server?)")]
    Window(String),
    /// The file watcher could not start or failed.
    #[error("watch: {0}")]
    Watch(String),
}
