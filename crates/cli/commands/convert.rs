//! `trimetric convert`: change format, keep geometry and vertex attributes.

use anyhow::Result;

use crate::cli::ConvertArgs;
use crate::output;
use crate::progress::Steps;

pub fn run(args: ConvertArgs, mut steps: Steps) -> Result<()> {
    trimetric::io::atomic::refuse_overwrite(&args.out.output, &[&args.input])?;
    let (mesh, attributes, _) = super::read(&args.input, &mut steps)?;
    super::write(&args.out, &[&args.input], &mesh, &attributes, &mut steps)?;
    drop(steps);
    output::print(&format!(
        "wrote {} ({} vertices, {} faces)\n",
        args.out.output.display(),
        mesh.vertex_count(),
        mesh.face_count()
    ))
}
