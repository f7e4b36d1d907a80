//! Batch evaluation in the default reduced environment (`OpenWater`): the cost of
//! `evaluate_batch` on two genomes (one per core) against two bare `Simulation::run`s of the
//! same swimmers on the same pool, and from it evaluations per hour of 30 s evaluations.
//!
//! `cargo bench --bench evaluate` (set `SHOAL_EVAL_SECONDS` to change the simulated time per
//! evaluation, 3 s by default; a 30 s evaluation costs ten times a 3 s one, as a step's cost
//! does not change along a run in the cloud, which keeps its particle count constant).

use criterion::{criterion_group, criterion_main, Criterion};
use shoal::env::{EnvironmentDef, Start, Starts};
use shoal::evolve::{evaluate_batch, Encoding, EvaluationSpec, Fitness, GaitEncoding};
use std::time::Duration;

fn spec(seconds: f64) -> EvaluationSpec {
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

fn bench(c: &mut Criterion) {
    let seconds: f64 = std::env::var("SHOAL_EVAL_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(3.0);
    let spec = spec(seconds);
    let center = spec.encoding.center();
    let mut other = center.clone();
    other[2] = 0.3;
    let genomes = vec![center, other];
    let swimmers: Vec<_> = genomes
        .iter()
        .map(|g| spec.encoding.decode(g).unwrap())
        .collect();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let mut g = c.benchmark_group("evaluate");
    g.sample_size(10).measurement_time(Duration::from_secs(60));
    g.bench_function(format!("evaluate_batch_2x{seconds}s"), |b| {
        b.iter(|| pool.install(|| evaluate_batch(&genomes, &spec)))
    });
    g.bench_function(format!("bare_run_2x{seconds}s"), |b| {
        b.iter(|| {
            pool.install(|| {
                let run = |k: usize| {
                    let s = spec.scenario(swimmers[k].clone(), 0);
                    let mut sim = s.simulation(0).unwrap();
                    sim.run(s.steps()).unwrap();
                    sim.pose()
                };
                rayon::join(|| run(0), || run(1))
            })
        })
    });
    g.finish();
    // Evaluations per hour on 2 cores, from one timed batch.
    let t = std::time::Instant::now();
    pool.install(|| evaluate_batch(&genomes, &spec));
    let per_batch = t.elapsed().as_secs_f64();
    let per_30s_eval = per_batch * (30.0 / seconds) / 2.0;
    println!(
        "one batch of 2 x {seconds} s: {per_batch:.2} s wall; evaluations/hour of 30 s evaluations on 2 threads: {:.0}",
        3600.0 / per_30s_eval
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
