//! `impasto scene`: print (or write) an editable scene for a glTF file.

use std::path::PathBuf;

use anyhow::Context;

use super::{CmdResult, Failure};

/// Arguments of `impasto scene`.
#[derive(Debug, clap::Args)]
pub struct SceneArgs {
    /// The glTF 2.0 file (`.gltf` or `.glb`).
    pub gltf: PathBuf,
    /// Write the scene to FILE instead of printing it; paths in it are then relative to
    /// FILE's folder (otherwise absolute).
    #[arg(short = 'o', long = "out", value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// Runs `impasto scene`.
pub fn run(a: SceneArgs) -> CmdResult {
    let text = crate::shot::scene_for(&a.gltf, a.out.as_deref()).map_err(Failure::input)?;
    match &a.out {
        Some(p) => std::fs::write(p, text)
            .with_context(|| format!("{}: cannot write the scene", p.display()))
            .map_err(Failure::runtime),
        None => {
            print!("{text}");
            Ok(())
        }
    }
}
