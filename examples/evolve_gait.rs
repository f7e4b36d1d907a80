//! CMA-ES over the triangle's gait genes (frequency, stroke asymmetry, two amplitudes, two
//! phases) for forward swimming in the default reduced environment; the best gait against the paper's
//! hand-designed synchronous gait (0.5 m, in phase, 14.32 Hz sine), both re-measured in the
//! 20 m tank, where a gait that only wins in the reduced environment would show as an artefact.
//!
//! `cargo run --release --example evolve_gait -- --generations 30 --population 10 --duration 5 --seed 1 --out out/evolve_gait`

#[path = "evolve/common.rs"]
mod common;
#[path = "evolve/specs.rs"]
mod specs;

use clap::Parser;
use shoal::env::SwimmerSpec;
use shoal::swimmers::triangle::TriangleSwimmerDef;
use shoal::swimmers::{EdgeDrive, Oscillators, Rhythm, SoftController, SoftSwimmerDef};

/// Evolves the triangle's gait for speed in the default reduced environment, then re-measures it in the 20 m tank.
#[derive(Parser)]
struct Cli {
    #[command(flatten)]
    common: common::Common,
}

fn main() {
    let cli = Cli::parse();
    let args = cli.common.resolve("evolve_gait", 30, 10, 5.0);
    let evaluation = specs::gait(args.duration, args.seed);
    let def = common::cma_run(evaluation.clone(), 0.25, &args);
    let state = common::run(&def, &args);
    let best = common::best_swimmer(&state);
    let paper = SwimmerSpec::SoftBody {
        body: SoftSwimmerDef::triangle(&TriangleSwimmerDef::default(), 2.0),
        controller: SoftController::Oscillators(Oscillators {
            rhythm: Rhythm::default(),
            edges: vec![
                EdgeDrive {
                    amplitude: 0.5,
                    phase: 0.0,
                };
                2
            ],
        }),
    };
    let rows = common::against_tank(
        &[("evolved", &best), ("paper synchronous", &paper)],
        &evaluation,
        args.threads,
        "speed (m/s), net displacement / duration,",
    );
    let (_, ec, et) = &rows[0];
    let (_, pc, pt) = &rows[1];
    if ec.fitness > pc.fitness && et.fitness <= pt.fitness {
        println!("the evolved gait wins only in the reduced environment: an artefact of the reduced environment");
    }
}
