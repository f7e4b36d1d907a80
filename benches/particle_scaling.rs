//! Time per step of the particle-only tank against its particle count, with the fitted
//! power-law exponent.
//!
//! `cargo bench --bench particle_scaling` (about a minute). liquidfun's reference (tests/data/liquidfun/README.md) tank scene
//! (`shoal_particles::scenes::tank`: two overlapping groups of the paper's water inside
//! static walls, dt = 1 ms, no gravity) with sides 5, 10, 20 and 40 m, fast mode, one thread,
//! after 200 warm-up steps. `crates/shoal-particles/benches/fluid.rs` (group `scaling`)
//! times the same scenes at 1 and 2 threads; this bench adds the particle counts and the
//! least-squares exponent of time per step against particle count on log-log axes (1 is
//! linear scaling).

#[path = "common/mod.rs"]
mod common;

use common::{load_note, pool, power_law, quick_criterion, Tally};
use shoal::particles::{scenes, SolverMode};
use std::time::Instant;

const SIDES: [f32; 4] = [5.0, 10.0, 20.0, 40.0];
const DT: f32 = 0.001;
const WARMUP_STEPS: usize = 200;

fn main() {
    let tally = Tally::default();
    let mut c = quick_criterion(3);
    let pool = pool(1);
    let mut counts = Vec::new();
    {
        let mut g = c.benchmark_group("particle_scaling");
        for side in SIDES {
            let (mut system, mut walls) =
                scenes::tank(side, 2, SolverMode::Parallel).expect("tank");
            pool.install(|| {
                for _ in 0..WARMUP_STEPS {
                    system.step(DT, &mut walls).expect("step");
                }
            });
            counts.push(system.live_count());
            let name = format!("side{side}");
            g.bench_function(&name, |b| {
                b.iter_custom(|iters| {
                    pool.install(|| {
                        let t = Instant::now();
                        for _ in 0..iters {
                            system.step(DT, &mut walls).expect("step");
                        }
                        let e = t.elapsed();
                        tally.add(&name, e.as_secs_f64(), iters);
                        e
                    })
                })
            });
        }
        g.finish();
    }
    c.final_summary();
    let mut points = Vec::new();
    println!(
        "\nParticle-only tank, fast mode, one thread ({}):",
        load_note()
    );
    println!("| side (m) | particles | ms/step | ns per particle-step |");
    println!("|---|---|---|---|");
    for (side, &n) in SIDES.iter().zip(&counts) {
        if let Some(t) = tally.mean(&format!("side{side}")) {
            println!(
                "| {side} | {n} | {:.3} | {:.1} |",
                t * 1e3,
                t * 1e9 / n as f64
            );
            points.push((n as f64, t));
        }
    }
    if points.len() >= 2 {
        let (exponent, _) = power_law(&points);
        println!("fitted time per step ∝ particles^{exponent:.3} (least squares on log-log)");
    }
}
