//! `impasto demo` and `impasto render` (under construction).

use clap::Args;

use super::CmdResult;

/// Arguments of `impasto demo`.
#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Output folder.
    #[arg(long)]
    pub out: std::path::PathBuf,
}

/// Arguments of `impasto render`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// The scene file.
    pub scene: std::path::PathBuf,
}

/// Runs `demo`.
pub fn run_demo(_a: DemoArgs) -> CmdResult {
    Ok(())
}

/// Runs `render`.
pub fn run_render(_a: RenderArgs) -> CmdResult {
    Ok(())
}
