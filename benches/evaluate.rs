//! Batch evaluation in the default reduced environment (`OpenWater`) on a 2-thread pool:
//! evaluations per hour, and the overhead of `evaluate_batch` over bare `Simulation::run`s.
//!
//! `cargo bench --bench evaluate`. Each round times `evaluate_batch` on two gait genomes (one
//! per thread) and two bare `Simulation::run`s of the same swimmers from the same scenario
//! (set-up included in both), in alternating order, so that both halves of a round see the
//! same machine load; the overhead is the median over rounds of the ratio of the two, in wall
//! time and in the process's CPU time (which other sessions on a shared machine disturb far
//! less). Then,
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
use shoal::sets::median;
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
        environment: Some(EnvironmentDef::reduced_default()),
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

fn timed<T>(f: impl FnOnce() -> T) -> (f64, T) {
    let t = Instant::now();
    let out = f();
    (t.elapsed().as_secs_f64(), out)
}

/// CPU time of this process so far (user + system), s, from `/proc/self/stat` (Linux, in
/// clock ticks of 1/100 s); `None` elsewhere. Other sessions' load slows the wall clock of a
/// shared machine but hardly this process's CPU time.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name (which is in parentheses and may hold spaces).
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let (utime, stime): (f64, f64) = (f.get(11)?.parse().ok()?, f.get(12)?.parse().ok()?);
    Some((utime + stime) / 100.0)
}

/// Wall and CPU time of `f`, s.
fn timed_both<T>(f: impl FnOnce() -> T) -> (f64, Option<f64>) {
    let c = cpu_seconds();
    let (wall, _) = timed(f);
    (wall, c.zip(cpu_seconds()).map(|(a, b)| b - a))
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
        spec.environment_name()
    );
    let (mut t_batch, mut t_bare, mut ratio, mut cpu_ratio) = (vec![], vec![], vec![], vec![]);
    let mut cpu_batch = vec![];
    for round in 0..rounds {
        // Alternate which half goes first, so a load trend does not favour one.
        let (a, b) = if round % 2 == 0 {
            let a = timed_both(batch);
            (a, timed_both(bare))
        } else {
            let b = timed_both(bare);
            (timed_both(batch), b)
        };
        let cpu = a.1.zip(b.1);
        println!(
            "  round {round}: evaluate_batch {:.2} s, bare runs {:.2} s, ratio {:.4}{}",
            a.0,
            b.0,
            a.0 / b.0,
            cpu.map_or(String::new(), |(x, y)| format!(
                "; CPU {x:.2} s and {y:.2} s, ratio {:.4}",
                x / y
            ))
        );
        t_batch.push(a.0);
        t_bare.push(b.0);
        ratio.push(a.0 / b.0);
        if let Some((x, y)) = cpu {
            cpu_ratio.push(x / y);
            cpu_batch.push(x);
        }
    }
    let (mb, mr) = (median(t_batch.clone()), median(t_bare.clone()));
    let range = |v: &[f64]| {
        v.iter()
            .fold((f64::MAX, f64::MIN), |(l, h), &r| (l.min(r), h.max(r)))
    };
    println!(
        "median batch of 2 x {seconds} s: {mb:.2} s wall (bare: {mr:.2} s); evaluations/hour of {seconds} s evaluations on 2 threads: {:.0}",
        2.0 * 3600.0 / mb
    );
    let (lo, hi) = range(&ratio);
    println!(
        "overhead of evaluate_batch over bare runs, wall time (median of the paired ratios): {:+.2} % (rounds from {:+.2} % to {:+.2} %)",
        100.0 * (median(ratio.clone()) - 1.0),
        100.0 * (lo - 1.0),
        100.0 * (hi - 1.0)
    );
    if !cpu_ratio.is_empty() {
        let (lo, hi) = range(&cpu_ratio);
        println!(
            "overhead, CPU time (median of the paired ratios): {:+.2} % (rounds from {:+.2} % to {:+.2} %); CPU time per {seconds} s evaluation: {:.2} s",
            100.0 * (median(cpu_ratio.clone()) - 1.0),
            100.0 * (lo - 1.0),
            100.0 * (hi - 1.0),
            median(cpu_batch.clone()) / 2.0
        );
    }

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
        let (mut times, mut cpus) = (vec![], vec![]);
        for round in 0..b_rounds {
            let seeds = [2 * round as u64, 2 * round as u64 + 1];
            let (t, cpu) = timed_both(|| {
                let out = pool.install(|| {
                    rayon::join(
                        || evaluate_swimmer(&b, seeds[0], &b_spec),
                        || evaluate_swimmer(&b, seeds[1], &b_spec),
                    )
                });
                assert!(!out.0.is_failed() && !out.1.is_failed());
            });
            println!(
                "  Swimmer B pair {round}: {t:.2} s wall{}",
                cpu.map_or(String::new(), |c| format!(", {c:.2} s CPU"))
            );
            times.push(t);
            cpus.extend(cpu);
        }
        let m = median(times.clone());
        println!(
            "median pair of 90 s Swimmer B evaluations: {m:.2} s wall; evaluations/hour on 2 threads: {:.0}{}",
            2.0 * 3600.0 / m,
            if cpus.is_empty() {
                String::new()
            } else {
                format!(
                    "; CPU time per evaluation: {:.2} s",
                    median(cpus.clone()) / 2.0
                )
            }
        );
    }
}
