//! `impasto compare` (under construction).

use clap::Args;

use super::CmdResult;

/// Arguments of `impasto compare`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// The reference image.
    pub reference: std::path::PathBuf,
    /// The candidate image.
    pub candidate: std::path::PathBuf,
}

/// Runs `compare`.
pub fn run(_a: CompareArgs) -> CmdResult {
    Ok(())
}
