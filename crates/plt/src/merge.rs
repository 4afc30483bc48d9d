//! `plt merge A.exr B.exr … -o OUT.exr`: adds independent renders or checkpoints of the same scene
//! and settings (distinct seeds) by their sums and weights, so the result is what one render with
//! all their samples gives; refuses other sizes, scenes or settings, and repeated seeds (and, with
//! `--expect-spp N`, any input that does not hold exactly N spp).

use anyhow::{bail, Context};
use plt_render::checkpoint;
use plt_render::rfilters::{BoxFilter, RFilter};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct MergeArgs {
    /// EXR renders or checkpoints written by `plt render`.
    #[arg(required = true, num_args = 2..)]
    pub inputs: Vec<PathBuf>,
    /// The merged render (EXR; it can be merged again).
    #[arg(short = 'o', long = "output", value_name = "OUT.exr")]
    pub output: PathBuf,
    /// Refuse unless every input holds exactly N samples per pixel: a batch's merge step names
    /// the unfinished task (a checkpoint) or the stray file instead of merging it.
    #[arg(long, value_name = "N")]
    pub expect_spp: Option<u64>,
}

pub fn run(args: &MergeArgs) -> anyhow::Result<ExitCode> {
    if !args
        .output
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("exr"))
    {
        bail!(
            "output {}: expected a file name ending in .exr",
            args.output.display()
        );
    }
    crate::render::check_parent(&args.output)?;
    // Merging only adds splat sums; the filter matters only to splatting, so any filter will do.
    let filter = RFilter::Box(BoxFilter { radius: 0.5 });
    let expect = |file: &std::path::Path, spp: u64| -> anyhow::Result<()> {
        match args.expect_spp {
            Some(n) if spp != n => bail!(
                "{} holds {spp} spp, not the {n} of --expect-spp (an unfinished render or checkpoint, or another batch's)",
                file.display()
            ),
            _ => Ok(()),
        }
    };
    let (first, rest) = args.inputs.split_first().expect("clap requires 2 inputs");
    let checkpoint::Stored {
        mut acc,
        settings,
        output,
    } = checkpoint::read_stored(first, &filter)?;
    expect(first, acc.spp())?;
    for file in rest {
        let (other, s) = checkpoint::read(file, &filter)?;
        expect(file, other.spp())?;
        let diff = settings.differences(&s);
        if !diff.is_empty() {
            bail!(
                "{} and {} were rendered with different settings:\n  {}",
                first.display(),
                file.display(),
                diff.join("\n  ")
            );
        }
        acc.merge(&other)
            .with_context(|| format!("cannot merge {} into {}", file.display(), first.display()))?;
    }
    // The image is written as the first input's film wrote it.
    checkpoint::write(&args.output, &acc, &settings, &output)
        .with_context(|| format!("cannot write {}", args.output.display()))?;
    let seeds: Vec<String> = acc.ranges.iter().map(|r| r.seed.to_string()).collect();
    eprintln!(
        "{}: {} renders, {}x{}, {} spp (seeds {})",
        args.output.display(),
        args.inputs.len(),
        acc.width(),
        acc.height(),
        acc.spp(),
        seeds.join(", ")
    );
    Ok(ExitCode::SUCCESS)
}
