//! `impasto bench`: run the standard workloads for every brush model.

use std::path::PathBuf;

use anyhow::anyhow;
use clap::Args;

use super::{CmdResult, Failure};
use crate::bench;
use crate::brush::{model_by_name, model_names, PresetLibrary, MODELS};

/// Arguments of `impasto bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Only this brush model (default: every registered model).
    #[arg(long)]
    pub model: Option<String>,
    /// A reduced matrix (2,000 and 20,000 strokes at 1280×720, 12 px) for CI.
    #[arg(long)]
    pub quick: bool,
    /// Runs per workload; the best is reported.
    #[arg(long, default_value_t = 3)]
    pub runs: usize,
    /// Write the results as CSV here.
    #[arg(long, default_value = "bench.csv")]
    pub csv: PathBuf,
    /// Write a PNG bar chart of strokes/s here.
    #[arg(long, default_value = "bench.png")]
    pub chart: PathBuf,
    /// Also write the results as JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// Runs `bench`.
pub fn run(a: BenchArgs) -> CmdResult {
    let models = match &a.model {
        Some(m) => vec![model_by_name(m).ok_or_else(|| {
            Failure::input(anyhow!(
                "unknown brush model `{m}`; expected one of: {}",
                model_names().join(", ")
            ))
        })?],
        None => MODELS.to_vec(),
    };
    let lib = PresetLibrary::builtin();
    let all = std::thread::available_parallelism().map_or(1, |n| n.get());
    let workloads = bench::standard_workloads(a.quick, all);
    let mut results = Vec::new();
    println!("{}", bench::table(&[]).trim_end());
    for model in models {
        let preset = bench::preset_for(model, &lib).map_err(Failure::runtime)?;
        for w in &workloads {
            let r = bench::run(model, &preset, w, a.runs).map_err(Failure::runtime)?;
            // Print each row as it lands: the full matrix takes a while.
            println!(
                "{}",
                bench::table(std::slice::from_ref(&r))
                    .lines()
                    .nth(1)
                    .unwrap_or_default()
            );
            results.push(r);
        }
    }
    let write = |p: &PathBuf, text: String| {
        std::fs::write(p, text).map_err(|e| Failure::runtime(anyhow!("{}: {e}", p.display())))
    };
    write(&a.csv, bench::csv(&results))?;
    if let Some(j) = &a.json {
        write(
            j,
            serde_json::to_string_pretty(&results).map_err(Failure::runtime)?,
        )?;
    }
    bench::write_chart(&results, &a.chart).map_err(Failure::runtime)?;
    eprintln!("wrote {} and {}", a.csv.display(), a.chart.display());
    Ok(())
}
