//! One module per subcommand, plus the pieces they share.

mod convert;
mod curvature;
mod demo;
mod face;
mod geodesic;
mod info;
mod krige;
mod landmarks;
mod measure;
mod regions;
mod repair;
mod shape;
mod symmetry;

use std::path::Path;

use anyhow::Result;
use trimetric::io::{self, Encoding, VertexAttributes};
use trimetric::TriMesh;

use crate::cli::{Cli, Command, OutputArgs};
use crate::progress::Steps;

/// Runs the chosen subcommand.
pub fn run(cli: Cli) -> Result<()> {
    let steps = Steps::new(cli.quiet);
    match cli.command {
        Command::Info(a) => info::run(a, steps),
        Command::Repair(a) => repair::run(a, steps),
        Command::Convert(a) => convert::run(a, steps),
        Command::Demo(a) => demo::run(a, steps),
        Command::Shape(a) => shape::run(a, steps),
        Command::Geodesic(a) => geodesic::run(a, steps),
        Command::Curvature(a) => curvature::run(a, steps),
        Command::Krige(a) => krige::run(a, steps),
        Command::Landmarks(a) => landmarks::run(a, steps),
        Command::Regions(a) => regions::run(a, steps),
        Command::Measure(a) => measure::run(a, steps),
        Command::Symmetry(a) => symmetry::run(a, steps),
    }
}

/// Reads a mesh with its attributes as one progress step; returns the read time too.
fn read(path: &Path, steps: &mut Steps) -> Result<(TriMesh, VertexAttributes, f64)> {
    let name = format!("reading {}", path.display());
    let (result, seconds) = steps.run(&name, || io::read_with_attributes(path));
    let (mesh, attributes) = result?;
    Ok((mesh, attributes, seconds))
}

/// Writes a mesh where `out` says, refusing to overwrite any of `inputs`.
fn write(
    out: &OutputArgs,
    inputs: &[&Path],
    mesh: &TriMesh,
    attributes: &VertexAttributes,
    steps: &mut Steps,
) -> Result<()> {
    io::atomic::refuse_overwrite(&out.output, inputs)?;
    let encoding = if out.ascii {
        Encoding::Ascii
    } else {
        Encoding::Binary
    };
    let name = format!("writing {}", out.output.display());
    steps
        .run(&name, || io::write(&out.output, mesh, attributes, encoding))
        .0?;
    Ok(())
}

/// The line that reports a written mesh.
fn wrote(path: &Path, mesh: &TriMesh) -> String {
    format!(
        "wrote {} ({} vertices, {} faces)\n",
        path.display(),
        mesh.vertex_count(),
        mesh.face_count()
    )
}
