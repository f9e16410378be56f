//! Command-line arguments.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

/// Measure triangle surfaces: validation, repair and conversion of meshes (PLY, OBJ, STL,
/// OFF); geodesics, curvature, face landmarks and kriging are being added.
#[derive(Debug, Parser)]
#[command(name = "trimetric", version, about, max_term_width = 100)]
pub struct Cli {
    /// Show no progress indicators.
    #[arg(short, long, global = true)]
    pub quiet: bool,

    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Report counts, topology, size and problems of a mesh.
    Info(InfoArgs),
    /// Fix what can be fixed safely and write the result.
    Repair(RepairArgs),
    /// Convert between mesh formats (chosen by file extension), keeping vertex attributes.
    Convert(ConvertArgs),
    /// Run the main job on the bundled sample face scan.
    Demo(DemoArgs),
    /// Write an analytic test surface (sphere, plane, cylinder, torus, ...).
    Shape(ShapeArgs),
}

#[derive(Debug, Args)]
pub struct InfoArgs {
    /// Mesh file (.ply, .obj, .stl, .off).
    pub mesh: PathBuf,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Where and how to write a mesh.
#[derive(Debug, Args)]
pub struct OutputArgs {
    /// Output file; the format follows the extension (.ply, .obj, .stl, .off).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Write the text variant of the format (PLY, STL) instead of binary.
    #[arg(long)]
    pub ascii: bool,
}

#[derive(Debug, Args)]
pub struct RepairArgs {
    /// Mesh file to repair (it is never overwritten).
    pub mesh: PathBuf,
    #[command(flatten)]
    pub out: OutputArgs,
    /// Keep only the connected component with the most faces.
    #[arg(long)]
    pub largest_component: bool,
    /// Print the actions and the new report as JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct ConvertArgs {
    /// Input mesh file.
    pub input: PathBuf,
    #[command(flatten)]
    pub out: OutputArgs,
}

#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct ShapeArgs {
    /// Which surface.
    #[arg(value_enum)]
    pub kind: ShapeKind,
    /// Resolution: subdivisions for spheres and ellipsoids, segments (around) for the others.
    #[arg(long, default_value_t = 4)]
    pub resolution: u32,
    #[command(flatten)]
    pub out: OutputArgs,
}

#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum ShapeKind {
    Icosphere,
    Plane,
    Cylinder,
    Torus,
}
