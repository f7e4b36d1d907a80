//! Where a coupled step's time goes: the fluid's stages, and everything outside the fluid
//! (controller, environment upkeep, rigid narrow phase and solve).
//!
//! `cargo bench --bench stages` (about a minute). Swimmer B after its warm-up in the 20 m tank
//! and in the particle cloud, one thread. Each stage is a criterion benchmark of its own: the
//! step runs whole, with `ParticleSystem::set_profiling` on, and criterion is given that
//! stage's accumulated time, so a regression is reported against the stage that has it.
//! Stages under 2 % of the step are left to the printed split. What the other benches already
//! cover is not repeated here: the particle-only tank step and the neighbour search
//! (`cargo bench -p shoal-particles --bench fluid`), the rigid solver on its own, the swimmer
//! rig included (`cargo bench -p shoal-rigid --bench solver`).

#[path = "common/mod.rs"]
mod common;

use common::{load_note, pool, warmed_swimmer_b};
use criterion::Criterion;
use shoal::env::{Environment, ParticleCloud, ParticleCloudDef, Simulation, Tank, TankDef};
use shoal::particles::StageTimes;
use std::time::{Duration, Instant};

/// Steps of the pre-run that measures each stage's share (to size criterion's budgets, which
/// count only the stage's time).
const SHARE_STEPS: u64 = 100;

/// Stage names and how to read them from the profile; "outside_fluid" is the step minus them.
/// Reads one stage's seconds from the profile.
type Read = fn(&StageTimes) -> f64;

const STAGES: [(&str, Read); 6] = [
    ("sort", |t| t.sort),
    ("contacts", |t| t.contacts),
    ("weight", |t| t.weight),
    ("pressure", |t| t.pressure),
    ("damping", |t| t.damping),
    ("collision_integrate", |t| t.collision),
];

/// Runs `steps` profiled steps; returns the wall time and the stage times.
fn profiled(sim: &mut Simulation, steps: u64) -> (f64, StageTimes) {
    sim.set_profiling(true);
    let t = Instant::now();
    sim.run(steps).expect("step");
    let wall = t.elapsed().as_secs_f64();
    let times = sim.environment().fluid().and_then(|f| f.stage_times());
    (wall, times.expect("profile"))
}

/// Seconds of stage `name` (or of everything outside the fluid) in a profiled run.
fn stage_seconds(name: &str, wall: f64, times: &StageTimes) -> f64 {
    match STAGES.iter().find(|(n, _)| *n == name) {
        Some((_, read)) => read(times),
        None => wall - STAGES.iter().map(|(_, read)| read(times)).sum::<f64>(),
    }
}

fn main() {
    let mut c = Criterion::default().sample_size(10).configure_from_args();
    let pool = pool(1);
    type Build = fn() -> Box<dyn Environment>;
    let environments: [(&str, Build); 2] = [
        ("tank_20m", || {
            Box::new(Tank::new(TankDef::default()).expect("tank"))
        }),
        ("cloud", || {
            Box::new(ParticleCloud::new(ParticleCloudDef::default()).expect("cloud"))
        }),
    ];
    let mut splits = Vec::new();
    for (env, build) in environments {
        let mut sim = pool.install(|| warmed_swimmer_b(build()));
        let (wall, times) = pool.install(|| profiled(&mut sim, SHARE_STEPS));
        let names = STAGES.iter().map(|(n, _)| *n).chain(["outside_fluid"]);
        let shares: Vec<(&str, f64)> = names
            .map(|n| (n, stage_seconds(n, wall, &times) / wall))
            .collect();
        let mut g = c.benchmark_group(format!("stages/{env}"));
        for &(name, share) in shares.iter().filter(|(_, s)| *s >= 0.02) {
            // Criterion's budgets count the stage's time only: scale them by its share so
            // the real time spent stays about 2.5 s per stage.
            g.warm_up_time(Duration::from_secs_f64(0.4 * share));
            g.measurement_time(Duration::from_secs_f64(2.0 * share));
            g.bench_function(name, |b| {
                b.iter_custom(|iters| {
                    pool.install(|| {
                        let (wall, times) = profiled(&mut sim, iters);
                        Duration::from_secs_f64(stage_seconds(name, wall, &times).max(0.0))
                    })
                })
            });
        }
        g.finish();
        splits.push((env, wall / SHARE_STEPS as f64, shares));
    }
    c.final_summary();
    println!(
        "\nShare of a step by stage, {SHARE_STEPS} profiled steps after the warm-up ({}):",
        load_note()
    );
    for (env, per_step, shares) in splits {
        let parts: Vec<String> = shares
            .iter()
            .map(|(n, s)| format!("{n} {:.1} %", 100.0 * s))
            .collect();
        println!(
            "- {env} ({:.3} ms/step): {}",
            per_step * 1e3,
            parts.join(", ")
        );
    }
}
