//! `trimetric shape`: write an analytic test surface.

use anyhow::Result;
use trimetric::io::VertexAttributes;
use trimetric::shapes;

use crate::cli::{ShapeArgs, ShapeKind};
use crate::output;
use crate::progress::Steps;

pub fn run(args: ShapeArgs, mut steps: Steps) -> Result<()> {
    let n = args.resolution.max(3);
    let (mesh, _) = steps.run("generating", || match args.kind {
        ShapeKind::Icosphere => shapes::icosphere(1.0, args.resolution),
        ShapeKind::Plane => shapes::plane_grid(n as usize, n as usize, 1.0, 1.0),
        ShapeKind::Cylinder => shapes::cylinder(1.0, 2.0, n as usize, n as usize),
        ShapeKind::Torus => shapes::torus(1.0, 0.25, n as usize, (n / 2).max(3) as usize),
    });
    super::write(&args.out, &[], &mesh, &VertexAttributes::none(), &mut steps)?;
    drop(steps);
    output::print(&super::wrote(&args.out.output, &mesh))
}
