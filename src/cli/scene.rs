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
    /// The camera to write, by node name (or `nodes[i]`) or camera name (or
    /// `cameras[i]`). Default: the file's first camera.
    #[arg(long, value_name = "NAME")]
    pub camera: Option<String>,
}

/// Runs `impasto scene`.
pub fn run(a: SceneArgs) -> CmdResult {
    let opts = crate::shot::ShotOptions {
        out: a.out.as_deref(),
        camera: a.camera.as_deref(),
    };
    let text = crate::shot::scene_text(&a.gltf, &opts).map_err(Failure::input)?;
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
