//! Co-evolution of a body (its vertices placed in a box and triangulated, each edge's actuation
//! and spring) and its oscillators (frequency, an amplitude and a phase per actuated edge) for
//! forward swimming in the default reduced environment (`OpenWater`), with CMA-ES. Genomes whose bodies are invalid score
//! as failed (see `docs/evolution.md`).
//!
//! `cargo run --release --example evolve_body -- --generations 30 --population 12 --duration 5 --seed 1 --out out/evolve_body --vertices 5`

#[path = "evolve/common.rs"]
mod common;

use shoal::env::{EnvironmentDef, Start, Starts};
use shoal::evolve::{BodyEncoding, BodyOscillatorEncoding, Encoding, EvaluationSpec, Fitness};

fn main() {
    let args = common::Args::parse("evolve_body", 30, 12, 5.0);
    let vertices: usize = args.get("vertices", 5);
    if !(4..=12).contains(&vertices) {
        eprintln!("--vertices must be 4 to 12");
        std::process::exit(2);
    }
    let encoding = Encoding::BodyAndOscillators(BodyOscillatorEncoding {
        body: BodyEncoding {
            vertices,
            ..BodyEncoding::default()
        },
        ..BodyOscillatorEncoding::default()
    });
    let evaluation = EvaluationSpec {
        encoding,
        environment: EnvironmentDef::reduced_default(),
        source: glam::Vec2::ZERO,
        starts: Starts::List(vec![Start {
            center: glam::Vec2::ZERO,
            heading: 0.0,
        }]),
        duration: args.duration,
        step: Default::default(),
        fitness: Fitness::Distance { direction: None },
        seed: args.seed,
        walls: Default::default(),
    };
    let def = common::cma_run(evaluation, 0.2, &args);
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
}
