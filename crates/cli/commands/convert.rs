//! `trimetric convert`: change format, keep geometry and vertex attributes.

use anyhow::Result;

use super::Output;
use crate::cli::ConvertArgs;
use crate::output;
use crate::progress::Steps;

pub fn run(args: ConvertArgs, mut steps: Steps) -> Result<()> {
    super::check_outputs(&[Output::mesh("-o", &args.out.output)], &[&args.input])?;
    let (mesh, attributes, _) = super::read(&args.input, &mut steps)?;
    super::write(&args.out, &mesh, &attributes, &mut steps)?;
    drop(steps);
    output::print(&super::wrote(&args.out.output, &mesh))
}
