pub fn run(_: &ConvergeArgs) -> anyhow::Result<std::process::ExitCode> {
    todo!()
}
#[derive(clap::Args)]
pub struct ConvergeArgs {}
