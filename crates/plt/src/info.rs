//! `plt info FILE.exr`: what a render or checkpoint written by `plt render` (or `plt merge`) holds,
//! as one line of `key=value` words that scripts read: `spp=… seeds=… size=WxH settings=HASH
//! wavelengths=N` (the hero wavelengths per path it was rendered with; `?` if not recorded).
//! Batch tasks use it to tell a finished task's output from a stray file and a complete checkpoint
//! from one to resume.

use plt_render::checkpoint;
use plt_render::rfilters::{BoxFilter, RFilter};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct InfoArgs {
    /// An EXR render or checkpoint written by `plt render` or `plt merge`.
    pub file: PathBuf,
}

pub fn run(args: &InfoArgs) -> anyhow::Result<ExitCode> {
    // The filter matters only to splatting, which `info` does not do.
    let filter = RFilter::Box(BoxFilter { radius: 0.5 });
    let stored = checkpoint::read_stored(&args.file, &filter)?;
    let acc = &stored.acc;
    let seeds: Vec<String> = acc.ranges.iter().map(|r| r.seed.to_string()).collect();
    println!(
        "spp={} seeds={} size={}x{} settings={:016x} wavelengths={}",
        acc.spp(),
        seeds.join(","),
        acc.width(),
        acc.height(),
        stored.settings.hash(),
        stored
            .settings
            .0
            .get("wavelengths")
            .map_or("?", String::as_str)
    );
    Ok(ExitCode::SUCCESS)
}
