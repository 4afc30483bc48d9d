//! `plt render`: load, render (in passes, within a time budget, with checkpoints, continuing one),
//! write the image atomically, print the statistics.

use crate::progress::Bar;
use crate::SceneArgs;
use anyhow::{bail, Context};
use plt_render::checkpoint::{self, Settings};
use plt_render::films::FilmKind;
use plt_render::integrators::IntegratorSettings;
use plt_render::{Accumulation, RenderOptions, RenderResult, Scene};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

#[derive(clap::Args, Clone)]
pub struct RenderArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Output image: `.exr` (linear float RGB, with the sums that `--resume` and `plt merge` read)
    /// or `.png` (sRGB 8-bit). Default: the scene's name with `.exr` (`.png` for an ldrfilm), next
    /// to the scene.
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: Option<PathBuf>,
    /// Samples per pixel (overrides the sampler's sampleCount); with --time, the most to render.
    #[arg(long, value_name = "N")]
    pub spp: Option<u32>,
    /// Worker threads (default: one per core). The image does not depend on it.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub threads: usize,
    /// Random seed (overrides the sampler's seed).
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// Hero wavelengths per camera sample, one of 1, 2, 4, 8, 16 (default: a bdpt_plt scene's
    /// `spectralSamples`, else 4); given, it overrides `spectralSamples`.
    #[arg(long, value_name = "N")]
    pub wavelengths: Option<usize>,
    /// bdpt only: also write, as EXR layers `sStT` (MIS-weighted) and `sStT.unweighted`, every
    /// strategy (s light and t camera vertices) of paths of at most K segments.
    #[arg(long, value_name = "K", default_value_t = 0)]
    pub strategies: u32,
    /// bdpt_plt only: also write the image-frame Stokes vector as EXR layers `S0`…`S3` (x̂ = image
    /// right, ŷ = image up; S1 = I(0°) − I(90°), S2 = I(45°) − I(135°), S3 > 0 turning from x̂ to ŷ),
    /// after the sensor's analyser.
    #[arg(long)]
    pub stokes: bool,
    /// bdpt_plt only: also write a degree-of-polarisation preview PNG to FILE, grey level =
    /// √(S1² + S2² + S3²)/S0 of the luminance of the Stokes layers (black: unpolarised or no light,
    /// white: fully polarised). An EXR output then also holds the Stokes layers.
    #[arg(long, value_name = "FILE")]
    pub dop: Option<PathBuf>,
    /// Render whole passes of 1 spp until SECONDS are spent (at most --spp when given); prints the
    /// spp reached.
    #[arg(long, value_name = "SECONDS", value_parser = parse_seconds)]
    pub time: Option<f64>,
    /// Write the running sums every SECONDS (after the pass that crosses it) to --checkpoint-file.
    #[arg(long, value_name = "SECONDS", value_parser = parse_seconds)]
    pub checkpoint: Option<f64>,
    /// Where checkpoints go (default: the output's name with `.checkpoint.exr`).
    #[arg(long, value_name = "FILE")]
    pub checkpoint_file: Option<PathBuf>,
    /// Continue the render stored in FILE (a checkpoint or an EXR output of the same scene and
    /// settings) with its seed and the next sample indices, up to --spp (or the time budget).
    #[arg(long, value_name = "FILE")]
    pub resume: Option<PathBuf>,
    /// No progress bar (the summary line is still printed).
    #[arg(long, short = 'q')]
    pub quiet: bool,
}

fn parse_seconds(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!("expected a number of seconds ≥ 0, got \"{s}\"")),
    }
}

/// Deepest `--strategies` (each depth d adds 2(d + 1) layers, d = 1 adds 2).
const MAX_STRATEGY_DEPTH: u32 = 10;

fn strategy_layer_count(k: u32) -> u32 {
    2 * (1..=k).map(|d| if d == 1 { 1 } else { d + 1 }).sum::<u32>()
}

#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Format {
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

/// A render as `plt render` and `plt converge` do it: loaded, checked, rendered; nothing written.
pub struct Prepared {
    pub scene: Scene,
    pub settings: Settings,
    pub opts: RenderOptions,
    pub resume: Option<Accumulation>,
}

/// Loads the scene and checks the options (and the checkpoint to resume) before anything renders.
pub fn prepare(args: &RenderArgs) -> anyhow::Result<Prepared> {
    if let Some(n) = args.wavelengths {
        check_wavelengths(n, "--wavelengths")?;
    }
    if let Some(dop) = &args.dop {
        if !dop
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("png"))
        {
            bail!(
                "--dop {}: expected a file name ending in .png",
                dop.display()
            );
        }
        check_parent(dop)?;
    }
    let stokes = args.stokes || args.dop.is_some();
    let (scene, tree) =
        crate::check::load_with_tree(&args.scene, plt_render::BuildOptions { stokes })?;
    let wavelengths = wavelengths_for(&scene, args.wavelengths)?;
    if args.strategies > 0 {
        if !matches!(
            scene.integrator,
            IntegratorSettings::Bdpt(_) | IntegratorSettings::BdptPlt(_)
        ) {
            bail!("--strategies: the scene's integrator is not bdpt or bdpt_plt (only they have strategies)");
        }
        if args.strategies > MAX_STRATEGY_DEPTH {
            bail!(
                "--strategies {}: at most {MAX_STRATEGY_DEPTH} (that is already {} layers)",
                args.strategies,
                strategy_layer_count(MAX_STRATEGY_DEPTH)
            );
        }
    }
    if args.spp == Some(0) {
        bail!("--spp 0: expected at least 1 sample per pixel");
    }
    let passes = args.time.is_some() || args.checkpoint.is_some() || args.resume.is_some();
    let opts = RenderOptions {
        spp_override: args.spp,
        seed: args.seed,
        threads: args.threads,
        wavelengths,
        strategy_layers: args.strategies,
        // Passes of 1 spp: a time budget is kept to within one of them, a checkpoint loses at
        // most one, and a resumed render has the same passes as an uninterrupted one.
        pass_spp: passes.then_some(1),
        time_budget: args.time.map(Duration::from_secs_f64),
        ..RenderOptions::default()
    };
    let settings = Settings::new(&scene, &tree, &args.scene.scene, &args.scene.defines, &opts);
    let resume = match &args.resume {
        None => None,
        Some(file) => {
            let (acc, stored) = checkpoint::read(file, &scene.film.filter)?;
            let diff = stored.differences(&settings);
            if !diff.is_empty() {
                bail!(
                    "--resume {}: it was rendered with other settings than this render's:\n  {}",
                    file.display(),
                    diff.join("\n  ")
                );
            }
            let done = acc.spp();
            let target = args.spp.unwrap_or(scene.sampler.sample_count) as u64;
            if args.time.is_none() && done >= target {
                bail!(
                    "--resume {}: it already holds {done} spp, as many as the {target} requested; ask for more with --spp",
                    file.display()
                );
            }
            Some(acc)
        }
    };
    Ok(Prepared {
        scene,
        settings,
        opts,
        resume,
    })
}

pub fn run(args: &RenderArgs) -> anyhow::Result<ExitCode> {
    let p = prepare(args)?;
    let (out, format) = output_path(args, &p.scene)?;
    check_parent(&out)?;
    if args.stokes && format == Format::Png {
        bail!(
            "--stokes: the Stokes layers need an EXR output, not {}",
            out.display()
        );
    }
    if args.strategies > 0 && format == Format::Png {
        bail!(
            "--strategies: the strategy layers need an EXR output, not {}",
            out.display()
        );
    }
    let checkpoint_file = args
        .checkpoint_file
        .clone()
        .unwrap_or_else(|| out.with_extension("checkpoint.exr"));
    if args.checkpoint.is_some() {
        check_parent(&checkpoint_file)?;
    }
    let result = render_prepared(&p, args, args.checkpoint.map(|s| (s, checkpoint_file)))?;
    write_output(&out, format, &p, &result)?;
    if let Some(dop) = &args.dop {
        crate::dop::write(dop, &result)?;
    }
    let peak = plt_render::memory::peak_resident_bytes();
    eprintln!("{}", summary(&out, &result, peak));
    if let Some(choice) = &p.scene.wave_model {
        eprintln!("bdpt_plt model {choice}");
    }
    Ok(ExitCode::SUCCESS)
}

/// Renders a prepared scene with the progress bar; with `checkpoint` = (interval, file), writes the
/// running sums to the file whenever the interval has passed since the last write, and at the end.
pub fn render_prepared(
    p: &Prepared,
    args: &RenderArgs,
    checkpoint: Option<(f64, PathBuf)>,
) -> anyhow::Result<RenderResult> {
    let bar = Bar::new(args.quiet);
    let mut last_write = Instant::now();
    let settings = &p.settings;
    let output = &p.scene.film.output;
    let mut after_pass = |acc: &Accumulation, _: &plt_render::PassInfo| -> anyhow::Result<()> {
        if let Some((interval, file)) = &checkpoint {
            if last_write.elapsed().as_secs_f64() >= *interval {
                checkpoint::write(file, acc, settings, output)
                    .with_context(|| format!("cannot write the checkpoint {}", file.display()))?;
                last_write = Instant::now();
            }
        }
        Ok(())
    };
    let result = plt_render::render_resumable(
        &p.scene,
        &p.opts,
        p.resume.clone(),
        &|pr| bar.update(pr),
        &mut after_pass,
    );
    bar.finish();
    let result = result?;
    if let Some((_, file)) = &checkpoint {
        checkpoint::write(file, &result.accumulation, settings, output)
            .with_context(|| format!("cannot write the checkpoint {}", file.display()))?;
    }
    Ok(result)
}

/// Writes the image: an EXR with the developed image, the layers and the sums (see
/// [`plt_render::checkpoint`]), or a PNG.
pub fn write_output(
    out: &Path,
    format: Format,
    p: &Prepared,
    result: &RenderResult,
) -> anyhow::Result<()> {
    match format {
        Format::Exr => {
            checkpoint::write(out, &result.accumulation, &p.settings, &p.scene.film.output)
        }
        Format::Png => {
            let image = png_image(p, result);
            plt_image::write_png(out, &image)
        }
    }
    .with_context(|| format!("cannot write {}", out.display()))
}

/// The image a PNG gets: tonemapped by an ldrfilm; grey for the luminance formats; with the
/// coverage as a fourth channel for the alpha formats (of an ldrfilm or the first of an hdrfilm).
fn png_image(p: &Prepared, result: &RenderResult) -> plt_image::Image {
    use plt_render::films::PixelFormat;
    let mut image = result.image.clone();
    let format = p.scene.film.output.formats[0].0;
    if matches!(format, PixelFormat::Luminance | PixelFormat::LuminanceAlpha) {
        let xyz = result.accumulation.develop_xyz(0);
        for (px, v) in image.data.chunks_exact_mut(3).zip(&xyz) {
            px.fill(v[1]);
        }
    }
    if let FilmKind::Ldr(ldr) = p.scene.film.kind {
        let channels = image.channels;
        ldr.apply(&mut image.data, channels);
    }
    if format.has_alpha() {
        let alpha = result.accumulation.develop_alpha();
        let data = image
            .data
            .chunks_exact(3)
            .zip(&alpha)
            .flat_map(|(px, a)| [px[0], px[1], px[2], *a])
            .collect();
        image = plt_image::Image {
            channels: 4,
            data,
            ..image
        };
    }
    image
}

/// `OUT: WxH, N spp (P passes), T threads, S s, X Msamples/s, Y Mrays/s, peak RSS M MiB`, with
/// the process's peak resident memory `peak_rss` in bytes (`unknown` for `None`).
pub fn summary(out: &Path, result: &RenderResult, peak_rss: Option<u64>) -> String {
    let s = &result.stats;
    format!(
        "{}: {}x{}, {} spp ({} this run in {} pass{}), {} threads, {:.2} s, {:.3} Msamples/s, {:.3} Mrays/s, peak RSS {}{}",
        out.display(),
        result.image.width,
        result.image.height,
        s.spp,
        s.samples / (result.image.width * result.image.height).max(1) as u64,
        s.passes,
        if s.passes == 1 { "" } else { "es" },
        s.threads,
        s.wall_time.as_secs_f64(),
        s.samples_per_sec / 1e6,
        s.rays_per_sec / 1e6,
        plt_render::memory::format_peak(peak_rss),
        if s.nonfinite_samples > 0 {
            format!(", {} non-finite samples dropped", s.nonfinite_samples)
        } else {
            String::new()
        }
    )
}

fn check_wavelengths(n: usize, what: &str) -> anyhow::Result<()> {
    if !plt_render::SUPPORTED_WAVELENGTHS.contains(&n) {
        bail!(
            "{what} {n}: expected one of {:?}",
            plt_render::SUPPORTED_WAVELENGTHS
        );
    }
    Ok(())
}

/// The wavelengths per path: `--wavelengths` if given (saying so when it differs from a bdpt_plt
/// scene's `spectralSamples`), else the scene's `spectralSamples` for bdpt_plt (which must be
/// supported), else the default.
fn wavelengths_for(scene: &Scene, explicit: Option<usize>) -> anyhow::Result<usize> {
    let spectral = match &scene.integrator {
        IntegratorSettings::BdptPlt(p) => Some(p.spectral_samples),
        _ => None,
    };
    match (explicit, spectral) {
        (Some(n), Some(s)) => {
            if s != n as i64 {
                eprintln!(
                    "note: --wavelengths {n} overrides the integrator's spectralSamples = {s}"
                );
            }
            Ok(n)
        }
        (Some(n), None) => Ok(n),
        (None, Some(s)) => {
            let n = usize::try_from(s).unwrap_or(0);
            if !plt_render::SUPPORTED_WAVELENGTHS.contains(&n) {
                bail!(
                    "the integrator's spectralSamples = {s} is not supported: expected one of {:?} (or override it with --wavelengths)",
                    plt_render::SUPPORTED_WAVELENGTHS
                );
            }
            Ok(n)
        }
        (None, None) => Ok(plt_spectrum::DEFAULT_N),
    }
}

/// Fails before rendering when the output cannot be written (a missing directory), so a long render
/// is not lost at the end.
pub fn check_parent(out: &Path) -> anyhow::Result<()> {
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
