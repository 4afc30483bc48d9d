//! `plt convert IN -o OUT [--exposure EV]`: an image (EXR, PNG, JPEG) to EXR or sRGB PNG, scaled
//! by 2^EV first; for viewing renders (ours and other renderers') in a browser.

use anyhow::Context;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct ConvertArgs {
    /// The image to convert (its first layer for an EXR).
    pub input: PathBuf,
    /// `.png` (sRGB 8-bit, clamped) or `.exr` (linear float).
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: PathBuf,
    /// Multiply by 2^EV before writing.
    #[arg(
        long,
        value_name = "EV",
        default_value_t = 0.0,
        allow_hyphen_values = true
    )]
    pub exposure: f64,
}

pub fn run(args: &ConvertArgs) -> anyhow::Result<ExitCode> {
    let mut img = plt_image::read_image(&args.input)
        .with_context(|| format!("cannot read {}", args.input.display()))?;
    crate::render::check_parent(&args.output)?;
    let k = 2f64.powf(args.exposure) as f32;
    if k != 1.0 {
        let channels = img.channels;
        for (i, v) in img.data.iter_mut().enumerate() {
            if i % channels < 3 {
                *v *= k;
            }
        }
    }
    plt_image::write_image(&args.output, &img)
        .with_context(|| format!("cannot write {}", args.output.display()))?;
    Ok(ExitCode::SUCCESS)
}
