//! Times the heat method ([`trimetric::geodesic::heat::HeatSolver`]) for
//! `scripts/heat_vs_peers.py`, which runs the same measurement in libigl and potpourri3d.
//!
//! ```text
//! cargo run --release -p trimetric --example heat_timing -- \
//!     (--mesh IN.ply | --icosphere SUBDIVISIONS --write OUT.ply) \
//!     [--runs 5] [--sources 10] [--distances OUT.txt]
//! ```
//!
//! `--icosphere` builds a unit icosphere (40 962 vertices for 6 subdivisions) and writes it
//! so the peers load the very same mesh. The solver is built `--runs` times (median reported);
//! then distances are computed from `--sources` vertices `v = k · n / sources` one at a time
//! (median per source). The distances from vertex 0 go to `--distances`, one per line
//! (`inf` where unreachable). Prints one JSON object with the times in seconds.

use std::time::Instant;

use trimetric::geodesic::heat::{HeatOptions, HeatSolver};
use trimetric::io::{self, Encoding, VertexAttributes};
use trimetric::{SurfacePoint, TriMesh};

struct Args {
    mesh: TriMesh,
    runs: usize,
    sources: usize,
    distances: Option<String>,
}

fn parse_args() -> Result<Args, String> {
    let mut args = std::env::args().skip(1);
    let (mut mesh, mut write, mut runs, mut sources, mut distances) = (None, None, 5, 10, None);
    while let Some(flag) = args.next() {
        let mut value = || args.next().ok_or(format!("{flag} needs a value"));
        match flag.as_str() {
            "--mesh" => mesh = Some(io::read(value()?).map_err(|e| e.to_string())?),
            "--icosphere" => {
                let s = value()?.parse().map_err(|e| format!("--icosphere: {e}"))?;
                mesh = Some(trimetric::shapes::icosphere(1.0, s));
            }
            "--write" => write = Some(value()?),
            "--runs" => runs = value()?.parse().map_err(|e| format!("--runs: {e}"))?,
            "--sources" => sources = value()?.parse().map_err(|e| format!("--sources: {e}"))?,
            "--distances" => distances = Some(value()?),
            _ => return Err(format!("unknown argument {flag}")),
        }
    }
    let mesh = mesh.ok_or("give --mesh or --icosphere")?;
    if let Some(path) = write {
        io::write(&path, &mesh, &VertexAttributes::none(), Encoding::Binary)
            .map_err(|e| e.to_string())?;
    }
    Ok(Args {
        mesh,
        runs: runs.max(1),
        sources: sources.max(1),
        distances,
    })
}

fn median(mut times: Vec<f64>) -> f64 {
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}

fn run(args: Args) -> Result<(), String> {
    let options = HeatOptions::default();
    let mut build_times = Vec::new();
    let mut solver = None;
    for _ in 0..args.runs {
        let start = Instant::now();
        solver = Some(HeatSolver::new(&args.mesh, options).map_err(|e| e.to_string())?);
        build_times.push(start.elapsed().as_secs_f64());
    }
    let solver = solver.expect("at least one run");
    let n = args.mesh.vertex_count();
    let mut solve_times = Vec::new();
    for k in 0..args.sources {
        let source = SurfacePoint::Vertex((k * n / args.sources) as u32);
        let start = Instant::now();
        let field = solver.distances(&[source]);
        solve_times.push(start.elapsed().as_secs_f64());
        if let (0, Some(path)) = (k, &args.distances) {
            let lines: Vec<String> = field.as_slice().iter().map(f64::to_string).collect();
            std::fs::write(path, lines.join("\n")).map_err(|e| format!("{path}: {e}"))?;
        }
    }
    println!(
        "{{\"vertices\": {n}, \"faces\": {}, \"threads\": {}, \"precompute_s\": {:.6}, \
         \"solve_s\": {:.6}, \"t\": {:.6e}}}",
        args.mesh.face_count(),
        rayon::current_num_threads(),
        median(build_times),
        median(solve_times),
        solver.time()
    );
    Ok(())
}

fn main() -> std::process::ExitCode {
    match parse_args().and_then(run) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("heat_timing: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}
