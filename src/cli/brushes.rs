//! `impasto brushes …` (under construction).

use clap::Subcommand;

use super::CmdResult;

/// Brush preset subcommands.
#[derive(Debug, Subcommand)]
pub enum BrushesCommand {
    /// List the presets.
    List,
}

/// Runs a brushes subcommand.
pub fn run(_cmd: BrushesCommand) -> CmdResult {
    Ok(())
}
