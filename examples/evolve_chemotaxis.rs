//! A CTRNN controller for the paper's triangle (4 neurons; inputs: the two back-node sensors and
//! a 14.32 Hz clock) evolved with CMA-ES to approach the gradient source from random starts in
//! the default reduced environment (fitness: minus the mean distance to the source), compared with the
//! paper's Swimmer B on the same starts.
//!
//! `cargo run --release --example evolve_chemotaxis -- --generations 30 --population 10 --duration 20 --seed 1 --out out/evolve_chemotaxis --starts 4`

#[path = "evolve/common.rs"]
mod common;
#[path = "evolve/specs.rs"]
mod specs;

use clap::Parser;
use shoal::env::SwimmerSpec;
use shoal::swimmers::triangle::TriangleSwimmerDef;
use shoal::swimmers::{Chemotaxis, Modulated, SoftController, SoftSwimmerDef};

/// Evolves a CTRNN controller for the triangle to approach the source, against Swimmer B on the same starts.
#[derive(Parser)]
struct Cli {
    #[command(flatten)]
    common: common::Common,
    /// Random starts each genome is scored on (at least 1).
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u64).range(1..))]
    starts: u64,
}

fn main() {
    let cli = Cli::parse();
    let args = cli.common.resolve("evolve_chemotaxis", 30, 10, 20.0);
    let starts = cli.starts as usize;
    let evaluation = specs::chemotaxis(starts, args.duration, args.seed);
    let mut def = common::cma_run(evaluation.clone(), 0.1, &args);
    // From a network that already strokes (the centre of the bounds barely moves the body).
    def.initial = Some(specs::stroking_ctrnn(&evaluation));
    let state = common::run(&def, &args);
    let best = common::best_swimmer(&state);
    let b = SwimmerSpec::SoftBody {
        body: SoftSwimmerDef::triangle(&TriangleSwimmerDef::default(), 2.0),
        controller: SoftController::Modulated(Modulated::swimmer(Chemotaxis::SwimmerB)),
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads)
        .build()
        .unwrap();
    let (e, s) = pool.install(|| {
        rayon::join(
            || common::score(&best, &evaluation),
            || common::score(&b, &evaluation),
        )
    });
    println!("on the same {} starts, {} s each:", starts, args.duration);
    println!(
        "{:<12} {:>22} {:>22}",
        "controller", "mean distance (m)", "final distance (m)"
    );
    for (name, ev) in [("CTRNN", &e), ("Swimmer B", &s)] {
        let n = ev.measures.len().max(1) as f64;
        let mean: f64 = ev
            .measures
            .iter()
            .map(|m| m.mean_source_distance)
            .sum::<f64>()
            / n;
        let fin: f64 = ev
            .measures
            .iter()
            .map(|m| m.final_source_distance)
            .sum::<f64>()
            / n;
        println!("{name:<12} {mean:>22.3} {fin:>22.3}");
    }
}
