//! The scene file (under construction).

use std::path::Path;

use crate::error::{Error, Result};

/// A loaded, validated scene.
#[derive(Clone, Debug)]
pub struct Scene {}

impl Scene {
    /// Reads and validates a scene file.
    pub fn load(path: &Path) -> Result<Scene> {
        Err(Error::Invalid(format!(
            "{}: scene loading is not implemented yet",
            path.display()
        )))
    }
}
