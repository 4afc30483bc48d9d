//! `plt render`: load, render, write the image atomically, print the statistics.

use crate::SceneArgs;
use anyhow::{bail, Context};
use indicatif::{ProgressBar, ProgressStyle};
use plt_render::films::FilmKind;
use plt_render::integrators::IntegratorSettings;
use plt_render::{RenderOptions, Scene};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct RenderArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Output image: `.exr` (linear float RGB) or `.png` (sRGB 8-bit). Default: the scene's name with
    /// `.exr` (`.png` for an ldrfilm), next to the scene.
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: Option<PathBuf>,
    /// Samples per pixel (overrides the sampler's sampleCount).
    #[arg(long, value_name = "N")]
    pub spp: Option<u32>,
    /// Worker threads (default: one per core). The image does not depend on it.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub threads: usize,
    /// Random seed (overrides the sampler's seed).
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// Hero wavelengths per camera sample.
    #[arg(long, value_name = "N", default_value_t = plt_spectrum::DEFAULT_N)]
    pub wavelengths: usize,
    /// bdpt only: also write, as EXR layers `sStT` (MIS-weighted) and `sStT.unweighted`, every
    /// strategy (s light and t camera vertices) of paths of at most K segments.
    #[arg(long, value_name = "K", default_value_t = 0)]
    pub strategies: u32,
}

/// Deepest `--strategies` (each depth d adds 2(d + 1) layers, d = 1 adds 2).
const MAX_STRATEGY_DEPTH: u32 = 10;

fn strategy_layer_count(k: u32) -> u32 {
    2 * (1..=k).map(|d| if d == 1 { 1 } else { d + 1 }).sum::<u32>()
}

enum Format {
    Exr,
    Png,
}

fn output_path(args: &RenderArgs, scene: &Scene) -> anyhow::Result<(PathBuf, Format)> {
    let path = match &args.output {
        Some(p) => p.clone(),
        None => {
            let ext = match scene.film.kind {
                FilmKind::Ldr(_) => "png",
                FilmKind::Hdr => "exr",
            };
            args.scene.scene.with_extension(ext)
        }
    };
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let format = match ext.as_str() {
        "exr" => Format::Exr,
        "png" => Format::Png,
        _ => bail!(
            "output {}: expected a file name ending in .exr or .png",
            path.display()
        ),
    };
    Ok((path, format))
}

pub fn run(args: &RenderArgs) -> anyhow::Result<ExitCode> {
    if !plt_render::SUPPORTED_WAVELENGTHS.contains(&args.wavelengths) {
        bail!(
            "--wavelengths {}: expected one of {:?}",
            args.wavelengths,
            plt_render::SUPPORTED_WAVELENGTHS
        );
    }
    let scene = crate::check::load(&args.scene)?;
    let (out, format) = output_path(args, &scene)?;
    check_parent(&out)?;
    if args.strategies > 0 {
        if !matches!(scene.integrator, IntegratorSettings::Bdpt(_)) {
            bail!("--strategies: the scene's integrator is not bdpt (only bdpt has strategies)");
        }
        if !matches!(format, Format::Exr) {
            bail!(
                "--strategies: the strategy layers need an EXR output, not {}",
                out.display()
            );
        }
        if args.strategies > MAX_STRATEGY_DEPTH {
            bail!(
                "--strategies {}: at most {MAX_STRATEGY_DEPTH} (that is already {} layers)",
                args.strategies,
                strategy_layer_count(MAX_STRATEGY_DEPTH)
            );
        }
    }
    let opts = RenderOptions {
        spp_override: args.spp,
        seed: args.seed,
        threads: args.threads,
        wavelengths: args.wavelengths,
        strategy_layers: args.strategies,
        ..RenderOptions::default()
    };
    let bar = if std::io::stderr().is_terminal() {
        let bar = ProgressBar::new(0);
        bar.set_style(
            ProgressStyle::with_template(
                "{spinner} rendering [{bar:40}] {pos}/{len} tiles, {elapsed} (eta {eta})",
            )
            .expect("static template")
            .progress_chars("=> "),
        );
        Some(bar)
    } else {
        None
    };
    let result = plt_render::render(&scene, &opts, &|p| {
        if let Some(bar) = &bar {
            bar.set_length(p.tiles_total as u64);
            bar.set_position(p.tiles_done as u64);
        }
    })?;
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    let mut image = result.image;
    match format {
        Format::Exr => plt_image::write_exr_layers(&out, &image, &result.layers),
        Format::Png => {
            if let FilmKind::Ldr(ldr) = scene.film.kind {
                let channels = image.channels;
                ldr.apply(&mut image.data, channels);
            }
            plt_image::write_png(&out, &image)
        }
    }
    .with_context(|| format!("cannot write {}", out.display()))?;
    let s = &result.stats;
    eprintln!(
        "{}: {}x{}, {} spp, {} threads, {:.2} s, {:.3} Msamples/s, {:.3} Mrays/s{}",
        out.display(),
        image.width,
        image.height,
        s.spp,
        s.threads,
        s.wall_time.as_secs_f64(),
        s.samples_per_sec / 1e6,
        s.rays_per_sec / 1e6,
        if s.nonfinite_samples > 0 {
            format!(", {} non-finite samples dropped", s.nonfinite_samples)
        } else {
            String::new()
        }
    );
    Ok(ExitCode::SUCCESS)
}

/// Fails before rendering when the output cannot be written (a missing directory), so a long render
/// is not lost at the end.
fn check_parent(out: &Path) -> anyhow::Result<()> {
    let parent = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if !parent.is_dir() {
        bail!(
            "output {}: the directory {} does not exist",
            out.display(),
            parent.display()
        );
    }
    Ok(())
}
