//! CMA-ES over the triangle's gait genes (frequency, stroke asymmetry, two amplitudes, two
//! phases) for forward swimming in the default reduced environment; the best gait against the paper's
//! hand-designed synchronous gait (0.5 m, in phase, 14.32 Hz sine), both re-measured in the
//! 20 m tank, where a gait that only wins in the reduced environment would show as an artefact.
//!
//! `cargo run --release --example evolve_gait -- --generations 30 --population 10 --duration 5 --seed 1 --out out/evolve_gait`

#[path = "evolve/common.rs"]
mod common;

use shoal::env::{EnvironmentDef, Start, Starts, SwimmerSpec, TankDef};
use shoal::evolve::{Encoding, EvaluationSpec, Fitness, GaitEncoding};
use shoal::swimmers::triangle::TriangleSwimmerDef;
use shoal::swimmers::{EdgeDrive, Oscillators, Rhythm, SoftController, SoftSwimmerDef};

fn main() {
    let args = common::Args::parse("evolve_gait", 30, 10, 5.0);
    let evaluation = EvaluationSpec {
        encoding: Encoding::Gait(GaitEncoding::default()),
        environment: EnvironmentDef::reduced_default(),
        source: glam::Vec2::ZERO,
        starts: Starts::List(vec![Start {
            center: glam::Vec2::ZERO,
            heading: 0.0,
        }]),
        duration: args.duration,
        step: Default::default(),
        fitness: Fitness::Speed,
        seed: args.seed,
        walls: Default::default(),
    };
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
    // The tank: 20 m, swimmer starting 5 m behind the centre so it has room ahead.
    let mut tank = evaluation.clone();
    tank.environment = EnvironmentDef::Tank(TankDef {
        side: 20.0,
        ..TankDef::default()
    });
    tank.starts = Starts::List(vec![Start {
        center: glam::Vec2::new(-5.0, 0.0),
        heading: 0.0,
    }]);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads)
        .build()
        .unwrap();
    let rows = pool.install(|| {
        [("evolved", &best), ("paper synchronous", &paper)].map(|(name, s)| {
            let (c, t) = rayon::join(|| common::score(s, &evaluation), || common::score(s, &tank));
            (name, c, t)
        })
    });
    println!(
        "speed over {} s (m/s), net displacement / duration:",
        args.duration
    );
    println!("{:<20} {:>12} {:>12}", "gait", "reduced", "20 m tank");
    for (name, c, t) in &rows {
        println!("{name:<20} {:>12.4} {:>12.4}", c.fitness, t.fitness);
    }
    let (_, ec, et) = &rows[0];
    let (_, pc, pt) = &rows[1];
    if ec.fitness > pc.fitness && et.fitness <= pt.fitness {
        println!("the evolved gait wins only in the reduced environment: an artefact of the reduced environment");
    }
}
