//! What the `evolve_*` examples share: their command line, running the evolution, and the
//! comparison of a swimmer with the best genome on the same starts.

// Each example uses part of this module.
#![allow(dead_code)]

use shoal::env::SwimmerSpec;
use shoal::evolve::{evaluate_swimmer, Checkpoint, Evaluation, EvaluationSpec, Optimiser, RunDef};
use std::path::PathBuf;

/// `--generations N --population P --duration SECONDS --seed S --out DIR [--threads T]`.
pub struct Args {
    pub generations: u64,
    pub population: usize,
    pub duration: f64,
    pub seed: u64,
    pub out: PathBuf,
    pub threads: usize,
    pub extra: Vec<(String, String)>,
}

impl Args {
    /// Parses the command line over the example's defaults; exits with a message on a bad one.
    pub fn parse(name: &str, generations: u64, population: usize, duration: f64) -> Args {
        let mut a = Args {
            generations,
            population,
            duration,
            seed: 1,
            out: PathBuf::from("out").join(name),
            threads: std::thread::available_parallelism().map_or(1, |n| n.get()),
            extra: vec![],
        };
        let argv: Vec<String> = std::env::args().skip(1).collect();
        let fail = |m: String| -> ! {
            eprintln!(
                "{name}: {m}\nusage: {name} [--generations N] [--population P] [--duration SECONDS] [--seed S] [--out DIR] [--threads T]"
            );
            std::process::exit(2)
        };
        let mut i = 0;
        while i < argv.len() {
            let key = argv[i].trim_start_matches("--").to_string();
            let value = argv
                .get(i + 1)
                .cloned()
                .unwrap_or_else(|| fail(format!("--{key} needs a value")));
            match key.as_str() {
                "generations" => a.generations = parsed(name, &key, &value),
                "population" => a.population = parsed(name, &key, &value),
                "duration" => a.duration = parsed(name, &key, &value),
                "seed" => a.seed = parsed(name, &key, &value),
                "threads" => a.threads = parsed(name, &key, &value),
                "out" => a.out = PathBuf::from(&value),
                _ => a.extra.push((key, value)),
            }
            i += 2;
        }
        if a.population < 2 || a.generations == 0 || a.duration.is_nan() || a.duration <= 0.7 {
            fail(
                "need --population >= 2, --generations >= 1 and --duration > 0.7 (the warm-up)"
                    .into(),
            );
        }
        a
    }

    /// An extra option's value, parsed, or `default`.
    pub fn get<T: std::str::FromStr>(&self, key: &str, default: T) -> T {
        self.extra
            .iter()
            .find(|(k, _)| k == key)
            .and_then(|(_, v)| v.parse().ok())
            .unwrap_or(default)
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

fn parsed<T: std::str::FromStr>(name: &str, key: &str, value: &str) -> T {
    value.parse().unwrap_or_else(|_| {
        eprintln!("{name}: --{key} {value}: not a valid value");
        std::process::exit(2)
    })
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
