//! One and two threads: inside one run (the 20 m tank) and across runs (a set of short
//! cloud runs).
//!
//! `cargo bench --bench threads` (about a minute). Each configuration runs in its own rayon
//! pool (`pool.install`):
//! * `tank20/Nthr`: Swimmer B in the 20 m tank after its warm-up, blocks of 50 steps — the
//!   fluid's parallel stages (results are bit-identical for any thread count);
//! * `cloud_set/Nthr`: the first 8 runs of `scenarios/cloud_swimmer_b.ron`, 0.3 s each
//!   (set-up included), one run per task, as `shoal::runner::run_set` spreads a set (without
//!   its file output).
//!   On two cores, parallelism across runs should approach 2×; inside one cloud run there is
//!   too little work per parallel region.

#[path = "common/mod.rs"]
mod common;

use common::{load_note, pool, quick_criterion, time_blocks, warmed_swimmer_b, Tally};
use rayon::prelude::*;
use shoal::env::{Scenario, Tank, TankDef};
use std::time::Instant;

const BLOCK: u64 = 50;
const SET_RUNS: usize = 8;
const RUN_STEPS: u64 = 300;

fn main() {
    let tally = Tally::default();
    let mut c = quick_criterion(4);
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/cloud_swimmer_b.ron");
    let scenario = Scenario::load(path).expect("cloud scenario");
    {
        let mut g = c.benchmark_group("threads");
        for threads in [1, 2] {
            let pool = pool(threads);
            let name = format!("tank20/{threads}thr");
            let mut sim = pool.install(|| {
                warmed_swimmer_b(Box::new(Tank::new(TankDef::default()).expect("tank")))
            });
            g.bench_function(&name, |b| {
                b.iter_custom(|iters| {
                    pool.install(|| time_blocks(&mut sim, iters, BLOCK, &tally, &name))
                })
            });
        }
        for threads in [1, 2] {
            let pool = pool(threads);
            let name = format!("cloud_set/{threads}thr");
            g.bench_function(&name, |b| {
                b.iter_custom(|iters| {
                    let t = Instant::now();
                    for _ in 0..iters {
                        pool.install(|| {
                            (0..SET_RUNS).into_par_iter().for_each(|i| {
                                let mut sim = scenario.simulation(i).expect("run");
                                sim.run(RUN_STEPS).expect("step");
                            })
                        });
                    }
                    let e = t.elapsed();
                    tally.add(&name, e.as_secs_f64(), iters);
                    e
                })
            });
        }
        g.finish();
    }
    c.final_summary();
    println!("\nThreads ({}):", load_note());
    println!("| what | 1 thread | 2 threads | speed-up |");
    println!("|---|---|---|---|");
    let row = |what: &str, unit: &str, scale: f64| {
        let one = tally.mean(&format!("{what}/1thr"));
        let two = tally.mean(&format!("{what}/2thr"));
        if let (Some(a), Some(b)) = (one, two) {
            println!(
                "| {what} | {:.3} {unit} | {:.3} {unit} | {:.2}× |",
                a * scale,
                b * scale,
                a / b
            );
        }
    };
    row("tank20", "ms/step", 1e3);
    row("cloud_set", "s per set", 1.0);
}
