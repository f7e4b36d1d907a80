//! What the `evolve_*` examples share: their command line, running the evolution, and the
//! comparison of a swimmer with the best genome on the same starts.

// Each example uses part of this module.
#![allow(dead_code)]

use shoal::env::{EnvironmentDef, Start, Starts, SwimmerSpec, TankDef};
use shoal::evolve::{evaluate_swimmer, Checkpoint, Evaluation, EvaluationSpec, Optimiser, RunDef};
use std::path::PathBuf;

/// The options every `evolve_*` example takes (flatten into the example's own parser); unset
/// ones take the example's defaults in [`Common::resolve`].
#[derive(clap::Args, Debug)]
pub struct Common {
    /// Generations to run.
    #[arg(long)]
    pub generations: Option<u64>,
    /// Genomes per generation (at least 2).
    #[arg(long)]
    pub population: Option<usize>,
    /// Simulated time of each evaluation, s (more than the 0.7 s warm-up).
    #[arg(long)]
    pub duration: Option<f64>,
    /// Seed of the optimiser and of the evaluations.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output folder (resumed if it holds the run's checkpoint) [default: out/NAME].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Worker threads [default: all cores].
    #[arg(long)]
    pub threads: Option<usize>,
}

/// The resolved common options.
pub struct Args {
    pub generations: u64,
    pub population: usize,
    pub duration: f64,
    pub seed: u64,
    pub out: PathBuf,
    pub threads: usize,
}

impl Common {
    /// The options over the example's defaults; exits with a message (status 2) on values no
    /// run can take.
    pub fn resolve(self, name: &str, generations: u64, population: usize, duration: f64) -> Args {
        let a = Args {
            generations: self.generations.unwrap_or(generations),
            population: self.population.unwrap_or(population),
            duration: self.duration.unwrap_or(duration),
            seed: self.seed,
            out: self.out.unwrap_or_else(|| PathBuf::from("out").join(name)),
            threads: self
                .threads
                .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get())),
        };
        if a.population < 2
            || a.generations == 0
            || a.threads == 0
            || a.duration.is_nan()
            || a.duration <= 0.7
        {
            eprintln!(
                "{name}: need --population >= 2, --generations >= 1, --threads >= 1 and --duration > 0.7 (the warm-up)"
            );
            std::process::exit(2);
        }
        a
    }
}

/// A CMA-ES run of `evaluation` with step size `sigma` (unit box) and the command line's
/// population, generations and seed.
pub fn cma_run(evaluation: EvaluationSpec, sigma: f64, args: &Args) -> RunDef {
    RunDef {
        evaluation,
        optimiser: Optimiser::CmaEs {
            sigma,
            population: Some(args.population),
        },
        generations: args.generations,
        seed: args.seed,
        initial: None,
        resample_starts: false,
    }
}

/// Writes `DIR/run.ron`, runs the evolution (resuming if `DIR` holds its checkpoint) and prints
/// the last generation.
pub fn run(def: &RunDef, args: &Args) -> Checkpoint {
    std::fs::create_dir_all(&args.out).expect("output folder");
    std::fs::write(args.out.join("run.ron"), def.to_ron()).expect("run.ron");
    let state =
        shoal::evolution::evolve_run(def, &args.out, args.threads, true).unwrap_or_else(|e| {
            eprintln!("error: {e}");
            std::process::exit(1)
        });
    if let Some(r) = state.rows.last() {
        println!(
            "{} generations, {} evaluations: last generation best {:.4}, mean {:.4}",
            state.generation, r.evaluations, r.best, r.mean
        );
    }
    println!(
        "{}, {}, {} and {} written",
        args.out.join("generations.csv").display(),
        args.out.join("best.ron").display(),
        args.out.join("fitness.png").display(),
        args.out.join("best/animation.gif").display()
    );
    state
}

/// The best genome's swimmer.
pub fn best_swimmer(state: &Checkpoint) -> SwimmerSpec {
    let (genome, _) = state.best.as_ref().expect("at least one generation ran");
    state
        .run
        .evaluation
        .encoding
        .decode(genome)
        .expect("the best genome decodes")
}

/// Evaluates `swimmer` under `spec` with the spec's seed on `threads` threads.
pub fn score(swimmer: &SwimmerSpec, spec: &EvaluationSpec) -> Evaluation {
    evaluate_swimmer(swimmer, spec.seed, spec)
}

/// `spec` moved to the 20 m tank, the swimmer starting 5 m behind the centre facing +x so it
/// has room ahead: the reference a reduced-environment fitness is checked against.
pub fn in_tank(spec: &EvaluationSpec) -> EvaluationSpec {
    let mut tank = spec.clone();
    tank.environment = Some(EnvironmentDef::Tank(TankDef {
        side: 20.0,
        ..TankDef::default()
    }));
    tank.starts = Starts::List(vec![Start {
        center: glam::Vec2::new(-5.0, 0.0),
        heading: 0.0,
    }]);
    tank
}

/// Scores each named swimmer under `spec` and in the 20 m tank ([`in_tank`]) in parallel on
/// `threads` threads, and prints the table; returns (name, reduced, tank) per swimmer.
pub fn against_tank<'a>(
    swimmers: &[(&'a str, &SwimmerSpec)],
    spec: &EvaluationSpec,
    threads: usize,
    measure: &str,
) -> Vec<(&'a str, Evaluation, Evaluation)> {
    let tank = in_tank(spec);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool");
    let rows: Vec<_> = pool.install(|| {
        swimmers
            .iter()
            .map(|&(name, s)| {
                let (c, t) = rayon::join(|| score(s, spec), || score(s, &tank));
                (name, c, t)
            })
            .collect()
    });
    println!("{measure} over {} s:", spec.duration);
    println!("{:<20} {:>12} {:>12}", "swimmer", "reduced", "20 m tank");
    for (name, c, t) in &rows {
        println!("{name:<20} {:>12.4} {:>12.4}", c.fitness, t.fitness);
    }
    rows
}
