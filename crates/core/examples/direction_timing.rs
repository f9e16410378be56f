//! Times the direction method against our own edge Dijkstra, interleaved, for the ratio the
//! geodesic goal is stated in (`≤ 10×` at k = 2).
//!
//! ```text
//! cargo run --release -p trimetric --example direction_timing -- [MESH.ply] [--rounds 25]
//! ```
//!
//! Without a mesh it uses the unit icosphere with 40 962 vertices (as `benches/geodesic.rs`).
//! Each round runs one Dijkstra field and one direction field per ring order k = 1..3 from
//! vertex 0, so that a busy machine slows every method alike; the stencils are built once
//! beforehand. Prints the fastest and the median time of each and the ratios to Dijkstra.

use std::time::Instant;

use trimetric::geodesic::directions::{DirectionOptions, DirectionSolver};
use trimetric::geodesic::edge::{self, EdgeGraph};
use trimetric::{io, shapes, SurfacePoint};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let (mut path, mut rounds) = (None, 25usize);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--rounds" => rounds = args.next().ok_or("--rounds needs a number")?.parse()?,
            _ => path = Some(arg),
        }
    }
    let mesh = match &path {
        Some(p) => io::read(p)?,
        None => shapes::icosphere(1.0, 6),
    };
    mesh.connectivity();
    let graph = EdgeGraph::new(&mesh);
    let solvers: Vec<DirectionSolver> = (1..=3)
        .map(|rings| {
            let options = DirectionOptions {
                rings,
                directions_per_edge: None,
                ..Default::default()
            };
            DirectionSolver::new(&mesh, options)
        })
        .collect();
    let source = [SurfacePoint::Vertex(0)];
    let mut times = vec![Vec::with_capacity(rounds); 1 + solvers.len()];
    for _ in 0..rounds.max(1) {
        let start = Instant::now();
        std::hint::black_box(edge::dijkstra(&mesh, &graph, &source));
        times[0].push(start.elapsed().as_secs_f64());
        for (solver, t) in solvers.iter().zip(&mut times[1..]) {
            let start = Instant::now();
            std::hint::black_box(solver.distances(&source));
            t.push(start.elapsed().as_secs_f64());
        }
    }
    for t in &mut times {
        t.sort_by(f64::total_cmp);
    }
    let (fastest, median) = (|t: &[f64]| t[0], |t: &[f64]| t[t.len() / 2]);
    println!(
        "{} vertices, {} rounds; edge Dijkstra fastest {:.2} ms, median {:.2} ms",
        mesh.vertex_count(),
        rounds.max(1),
        fastest(&times[0]) * 1e3,
        median(&times[0]) * 1e3
    );
    for (k, t) in times.iter().enumerate().skip(1) {
        println!(
            "directions k = {k}: fastest {:.1} ms ({:.1}×), median {:.1} ms ({:.1}×)",
            fastest(t) * 1e3,
            fastest(t) / fastest(&times[0]),
            median(t) * 1e3,
            median(t) / median(&times[0])
        );
    }
    Ok(())
}
