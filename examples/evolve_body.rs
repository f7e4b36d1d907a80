//! Co-evolution of a body (its vertices placed in a box and triangulated, each edge's actuation
//! and spring) and its oscillators (frequency, an amplitude and a phase per actuated edge) for
//! forward swimming in the default reduced environment (`OpenWater`), with CMA-ES. Genomes whose bodies are invalid score
//! as failed (see `docs/evolution.md`).
//!
//! The best body is then re-measured in the 20 m tank.
//!
//! `cargo run --release --example evolve_body -- --generations 30 --population 12 --duration 5 --seed 1 --out out/evolve_body --vertices 5`

#[path = "evolve/common.rs"]
mod common;
#[path = "evolve/specs.rs"]
mod specs;

use clap::Parser;

/// Co-evolves a body and its oscillators for distance in the default reduced environment, then re-measures it in the 20 m tank.
#[derive(Parser)]
struct Cli {
    #[command(flatten)]
    common: common::Common,
    /// Vertices of the body, 4 to 12.
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u64).range(4..=12))]
    vertices: u64,
}

fn main() {
    let cli = Cli::parse();
    let args = cli.common.resolve("evolve_body", 30, 12, 5.0);
    let vertices = cli.vertices as usize;
    let evaluation = specs::body(vertices, args.duration, args.seed);
    let def = common::cma_run(evaluation.clone(), 0.2, &args);
    let state = common::run(&def, &args);
    let best = common::best_swimmer(&state);
    if let shoal::env::SwimmerSpec::SoftBody { body, .. } = &best {
        println!(
            "best body: {} vertices, {} triangles, {} of {} edges actuated",
            body.vertices.len(),
            body.triangles.len(),
            body.actuated_count(),
            body.edges.len()
        );
    }
    // A body that only wins in the reduced environment is an artefact of it: the tank says.
    let rows = common::against_tank(
        &[("evolved body", &best)],
        &evaluation,
        args.threads,
        "distance (m), net displacement,",
    );
    let (_, reduced, tank) = &rows[0];
    if tank.fitness < 0.5 * reduced.fitness {
        println!(
            "the evolved body goes less than half as far in the tank: its reduced-environment fitness is mostly an artefact"
        );
    }
}
