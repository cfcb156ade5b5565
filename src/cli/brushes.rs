//! `impasto brushes list | show NAME | gallery -o FILE | params | anatomy`: inspect the
//! brush presets.
//!
//! Argument parsing and printing only; the presets and their documented TOML form come
//! from [`crate::brush`], the anatomy sheet from [`crate::sheet`].

use std::path::PathBuf;

use clap::{Args, Subcommand};

use super::{CmdResult, Failure};
use crate::brush::{model_by_name, params, PresetLibrary, PARAMS};
use crate::gallery;

/// Brush preset subcommands.
#[derive(Debug, Subcommand)]
pub enum BrushesCommand {
    /// List the presets (in gallery row order) with their models and descriptions.
    List(LibArgs),
    /// Print one preset as TOML, every parameter annotated from the parameter table.
    Show(ShowArgs),
    /// Render the anatomy sheet, one labelled row per preset (strokes at 8, 24 and 96 px, pressure ramp, over wet and dry paint, depletion), as a PNG.
    Gallery(GalleryArgs),
    /// Print the brush parameter table (Markdown), as in `docs/brushes.md`.
    Params,
    /// Measure single replayed strokes (core colour, opacity, shape, streaks, edges,
    /// pickup) and real recordings (points painted) in CIELAB / CIEDE2000.
    Anatomy(AnatomyArgs),
}

/// Arguments of `brushes anatomy`.
#[derive(Debug, Args)]
pub struct AnatomyArgs {
    /// Print the figures as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// A folder of real Painter recordings (`*.txt`) to replay and count painted points
    /// of, e.g. `../shared/data/painter-scripts`.
    #[arg(long)]
    pub recordings: Option<PathBuf>,
}

/// Where presets come from.
#[derive(Debug, Args)]
pub struct LibArgs {
    /// A folder of extra preset `*.toml` files, added on top of the built-ins.
    #[arg(long)]
    pub presets: Option<PathBuf>,
}

/// Arguments of `brushes show`.
#[derive(Debug, Args)]
pub struct ShowArgs {
    /// The preset name.
    pub name: String,
    /// Presets source.
    #[command(flatten)]
    pub lib: LibArgs,
}

/// Arguments of `brushes gallery`.
#[derive(Debug, Args)]
pub struct GalleryArgs {
    /// Output PNG file.
    #[arg(short, long)]
    pub out: PathBuf,
    /// Presets source.
    #[command(flatten)]
    pub lib: LibArgs,
}

fn library(a: &LibArgs) -> Result<PresetLibrary, Failure> {
    let mut lib = PresetLibrary::builtin();
    if let Some(dir) = &a.presets {
        lib.load_dir(dir).map_err(Failure::input)?;
    }
    Ok(lib)
}

/// Runs a brushes subcommand.
pub fn run(cmd: BrushesCommand) -> CmdResult {
    match cmd {
        BrushesCommand::List(a) => {
            let lib = library(&a)?;
            for (i, p) in lib.iter().enumerate() {
                let painter = p
                    .painter
                    .first()
                    .map(|v| format!("  [Painter: {} / {}]", v.category, v.variant))
                    .unwrap_or_default();
                println!(
                    "{:>2}  {:<12} {:<8} {}{}",
                    i + 1,
                    p.name,
                    p.model,
                    p.description,
                    painter
                );
            }
            Ok(())
        }
        BrushesCommand::Show(a) => {
            let lib = library(&a.lib)?;
            let p = lib.get(&a.name).map_err(Failure::input)?;
            let model = model_by_name(&p.model)
                .map(|m| m.description())
                .unwrap_or("unknown");
            println!("# model `{}`: {model}", p.model);
            println!("# {} parameters; see `docs/brushes.md`.", PARAMS.len());
            print!("{}", p.to_documented_toml());
            Ok(())
        }
        BrushesCommand::Anatomy(a) => {
            let r = crate::anatomy::run(a.recordings.as_deref()).map_err(Failure::input)?;
            if a.json {
                let text = serde_json::to_string_pretty(&r).map_err(Failure::runtime)?;
                println!("{text}");
            } else {
                print!("{}", crate::anatomy::table(&r));
            }
            Ok(())
        }
        BrushesCommand::Params => {
            print!("{}", params::markdown_table());
            Ok(())
        }
        BrushesCommand::Gallery(a) => {
            let lib = library(&a.lib)?;
            let img = crate::sheet::render_sheet(&lib).map_err(Failure::runtime)?;
            gallery::write_png(&img, &a.out).map_err(Failure::runtime)?;
            for (i, p) in lib.iter().enumerate() {
                println!("row {:>2}: {}", i + 1, p.name);
            }
            println!("wrote {}", a.out.display());
            Ok(())
        }
    }
}
