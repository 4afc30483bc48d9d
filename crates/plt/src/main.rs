//! `plt`: render, check and compare Mitsuba 0.6 scenes; test BSDFs.
//!
//! ```text
//! plt render SCENE.xml [-o OUT] [-D name=value]... [--spp N] [--threads N] [--seed N] [--integrator TYPE]
//!                      [--time S] [--checkpoint S [--checkpoint-file F]] [--resume F] [--quiet]
//!                      [--wavelengths N] [--stokes] [--dop DOP.png]
//! plt merge A.exr B.exr... -o OUT.exr [--expect-spp N]
//! plt info FILE.exr
//! plt convert IN -o OUT.png|OUT.exr [--exposure EV]
//! plt converge SCENE.xml [--reference REF.exr | --own-reference] [--set key=v1,v2]... [--budgets 5,10,20,40 | --spp-budgets 8,16,32] [--clock wall|cpu]
//! plt check  SCENE.xml [-D name=value]... [--integrator TYPE]
//! plt compare A.exr REF.exr [--max-relmse X] [--diff OUT.png [--diff-scale S]]
//! plt chi2   BSDFS.xml [-D name=value]... [--samples N] [--seed N] [--wave] [-v]
//! ```
//! Every error is printed as one message naming the file, line and what was expected, and the process
//! exits non-zero; no image is ever left half-written at the output path.

mod check;
mod chi2;
mod compare;
mod converge;
mod convert;
mod cpu_time;
mod dop;
mod info;
mod merge;
mod plot;
mod progress;
mod render;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "plt",
    version,
    about = "Physical light transport renderer for Mitsuba 0.6 scenes"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// Options shared by `render` and `check`: how the scene is loaded.
#[derive(clap::Args, Clone, Debug)]
pub struct SceneArgs {
    /// The Mitsuba 0.5/0.6 XML scene file.
    pub scene: std::path::PathBuf,
    /// Set a scene parameter `$name` (beats the scene's `<default>`); may be repeated.
    #[arg(short = 'D', value_name = "NAME=VALUE", value_parser = parse_define)]
    pub defines: Vec<(String, String)>,
    /// Replace the scene's integrator by this one (keeping its maxDepth/rrDepth; one of the same type is kept whole): path, bdpt, ...
    #[arg(long, value_name = "TYPE")]
    pub integrator: Option<String>,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene to an EXR (linear) or PNG (sRGB) image.
    Render(render::RenderArgs),
    /// Load and validate a scene (files, meshes, plugins, properties) without rendering.
    Check(SceneArgs),
    /// Compare an EXR image with a reference: rmse, relmse, max_abs, mean_ratio over R, G, B.
    Compare(compare::CompareArgs),
    /// Test the sampling of every top-level BSDF in a file: χ² of sample against pdf, energy.
    Chi2(chi2::Chi2Args),
    /// Combine independent renders or checkpoints (distinct seeds) by their sums and weights.
    Merge(merge::MergeArgs),
    /// RMSE against a reference versus render time, per setting: a CSV, a log-log plot, summaries.
    Converge(converge::ConvergeArgs),
    /// Print what a render or checkpoint holds: spp, seeds, size, settings hash (one line).
    Info(info::InfoArgs),
    /// Convert an image (EXR, PNG, JPEG) to a PNG (sRGB) or EXR, with an optional exposure.
    Convert(convert::ConvertArgs),
}

fn parse_define(s: &str) -> Result<(String, String), String> {
    match s.split_once('=') {
        Some((name, value)) if !name.is_empty() => Ok((name.to_string(), value.to_string())),
        _ => Err(format!("expected NAME=VALUE, got \"{s}\"")),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Render(args) => render::run(&args),
        Command::Check(args) => check::run(&args),
        Command::Compare(args) => compare::run(&args),
        Command::Chi2(args) => chi2::run(&args),
        Command::Merge(args) => merge::run(&args),
        Command::Converge(args) => converge::run(&args),
        Command::Info(args) => info::run(&args),
        Command::Convert(args) => convert::run(&args),
    };
    match result {
        Ok(code) => code,
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::from(2)
        }
    }
}
