//! `impasto export-painter` and `impasto replay` (under construction).

use clap::Args;

use super::CmdResult;

/// Arguments of `impasto export-painter`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// The scene file.
    pub scene: std::path::PathBuf,
}

/// Arguments of `impasto replay`.
#[derive(Debug, Args)]
pub struct ReplayArgs {
    /// The recording.
    pub script: std::path::PathBuf,
}

/// Runs `export-painter`.
pub fn run_export(_a: ExportArgs) -> CmdResult {
    Ok(())
}

/// Runs `replay`.
pub fn run_replay(_a: ReplayArgs) -> CmdResult {
    Ok(())
}
