//! Batch evaluation in the default reduced environment (`OpenWater`) on a 2-thread pool:
//! evaluations per hour, and the overhead of `evaluate_batch` over bare `Simulation::run`s.
//!
//! `cargo bench --bench evaluate`. Each round times `evaluate_batch` on two gait genomes (one
//! per thread) and two bare `Simulation::run`s of the same swimmers from the same scenario
//! (set-up included in both), in alternating order, so that both halves of a round see the
//! same machine load; the overhead is the median over rounds of the ratio of the two. Then,
//! unless `SHOAL_EVAL_SWIMMER_B=0`, it times pairs of 90 s evaluations of Swimmer B
//! (chemotaxis from random starts, the paper's evaluation).
//!
//! Settings (environment variables): `SHOAL_EVAL_SECONDS` (simulated time of the gait
//! evaluations, 30 s), `SHOAL_EVAL_ROUNDS` (paired rounds, 11), `SHOAL_EVAL_B_ROUNDS` (Swimmer B
//! pairs, 2).

use shoal::env::{EnvironmentDef, Start, Starts, SwimmerSpec};
use shoal::evolve::{
    evaluate_batch, evaluate_swimmer, Encoding, EvaluationSpec, Fitness, GaitEncoding,
    SourceDistance,
};
use shoal::swimmers::Chemotaxis;
use std::time::Instant;

fn var<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

fn gait_spec(seconds: f64) -> EvaluationSpec {
    EvaluationSpec {
        encoding: Encoding::Gait(GaitEncoding::default()),
        environment: EnvironmentDef::reduced_default(),
        source: glam::Vec2::ZERO,
        starts: Starts::List(vec![Start {
            center: glam::Vec2::ZERO,
            heading: 0.0,
        }]),
        duration: seconds,
        step: Default::default(),
        fitness: Fitness::Speed,
        seed: 0,
        walls: Default::default(),
    }
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn timed<T>(f: impl FnOnce() -> T) -> (f64, T) {
    let t = Instant::now();
    let out = f();
    (t.elapsed().as_secs_f64(), out)
}

fn main() {
    let seconds: f64 = var("SHOAL_EVAL_SECONDS", 30.0);
    let rounds: usize = var("SHOAL_EVAL_ROUNDS", 11).max(1);
    let b_rounds: usize = var("SHOAL_EVAL_B_ROUNDS", 2);
    let swimmer_b = var("SHOAL_EVAL_SWIMMER_B", 1) != 0;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();

    let spec = gait_spec(seconds);
    let center = spec.encoding.center();
    let mut other = center.clone();
    other[2] = 0.3;
    let genomes = vec![center, other];
    let swimmers: Vec<SwimmerSpec> = genomes
        .iter()
        .map(|g| spec.encoding.decode(g).unwrap())
        .collect();
    let batch = || {
        pool.install(|| {
            let out = evaluate_batch(&genomes, &spec);
            assert!(out.iter().all(|e| !e.is_failed()), "{:?}", out[0].status);
            out
        })
    };
    let bare = || {
        pool.install(|| {
            let run = |k: usize| {
                let s = spec.scenario(swimmers[k].clone(), 0);
                let mut sim = s.simulation(0).unwrap();
                sim.run(s.steps()).unwrap();
                sim.pose()
            };
            rayon::join(|| run(0), || run(1))
        })
    };
    println!(
        "evaluate: {rounds} paired rounds of 2 x {seconds} s gait evaluations in {} on 2 threads",
        spec.environment.name()
    );
    let (mut t_batch, mut t_bare, mut ratio) = (vec![], vec![], vec![]);
    for round in 0..rounds {
        // Alternate which half goes first, so a load trend does not favour one.
        let (a, b) = if round % 2 == 0 {
            let a = timed(batch).0;
            (a, timed(bare).0)
        } else {
            let b = timed(bare).0;
            (timed(batch).0, b)
        };
        println!(
            "  round {round}: evaluate_batch {a:.2} s, bare runs {b:.2} s, ratio {:.4}",
            a / b
        );
        t_batch.push(a);
        t_bare.push(b);
        ratio.push(a / b);
    }
    let (mb, mr) = (median(&mut t_batch), median(&mut t_bare));
    let overhead = median(&mut ratio.clone()) - 1.0;
    let (lo, hi) = ratio
        .iter()
        .fold((f64::MAX, f64::MIN), |(l, h), &r| (l.min(r), h.max(r)));
    println!(
        "median batch of 2 x {seconds} s: {mb:.2} s wall (bare: {mr:.2} s); evaluations/hour of {seconds} s evaluations on 2 threads: {:.0}",
        2.0 * 3600.0 / mb
    );
    println!(
        "overhead of evaluate_batch over bare runs (median of the paired ratios): {:+.2} % (rounds from {:+.2} % to {:+.2} %)",
        100.0 * overhead,
        100.0 * (lo - 1.0),
        100.0 * (hi - 1.0)
    );

    if swimmer_b && b_rounds > 0 {
        // The paper's chemotaxis evaluation: Swimmer B for 90 s from a random start in a 16 m
        // square around the source, scored by its mean distance to it.
        let b_spec = EvaluationSpec {
            starts: Starts::Random {
                count: 1,
                side: 16.0,
                offset: glam::Vec2::ZERO,
                heading: None,
            },
            duration: 90.0,
            fitness: Fitness::Chemotaxis(SourceDistance::Mean),
            ..gait_spec(90.0)
        };
        let b = SwimmerSpec::chemotaxis(Chemotaxis::SwimmerB);
        let mut times = vec![];
        for round in 0..b_rounds {
            let seeds = [2 * round as u64, 2 * round as u64 + 1];
            let (t, out) = timed(|| {
                pool.install(|| {
                    rayon::join(
                        || evaluate_swimmer(&b, seeds[0], &b_spec),
                        || evaluate_swimmer(&b, seeds[1], &b_spec),
                    )
                })
            });
            assert!(!out.0.is_failed() && !out.1.is_failed());
            println!("  Swimmer B pair {round}: {t:.2} s wall");
            times.push(t);
        }
        let m = median(&mut times);
        println!(
            "median pair of 90 s Swimmer B evaluations: {m:.2} s wall; evaluations/hour on 2 threads: {:.0}",
            2.0 * 3600.0 / m
        );
    }
}
