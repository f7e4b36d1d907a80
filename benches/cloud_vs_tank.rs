//! Swimmer B's step in each environment, and the speed-up over the 20 m tank.
//!
//! `cargo bench --bench cloud_vs_tank` (about a minute; `-- --quick` for a rough run).
//! Swimmer B from the same start (centre (−5.75, 0.67) m, heading −1.35 rad, source at the
//! origin), after its 0.7 s unactuated warm-up, in the 20 m tank (`TankDef::default()`, the
//! paper's), the default reduced environment (`EnvironmentDef::reduced_default()`, open
//! water), the particle cloud (`ParticleCloudDef::default()`), the mobile tank
//! (`MobileTankDef::default()`), drag and no fluid. Each criterion iteration is a block of 50
//! steps of one warmed-up simulation, which keeps swimming between iterations. After the
//! runs a table gives the mean time per step, the wall time per simulated second and the
//! speed-up over the tank, all on one thread (the paper: 16.5× for its cloud with liquidfun; target ≥ 20×).

#[path = "common/mod.rs"]
mod common;

use common::{load_note, pool, quick_criterion, time_blocks, warmed_swimmer_b, Tally};
use shoal::env::{
    DragDef, DragEnvironment, Environment, EnvironmentDef, MobileTank, MobileTankDef, NoFluid,
    ParticleCloud, ParticleCloudDef, Tank, TankDef,
};

/// Steps per criterion iteration.
const BLOCK: u64 = 50;

type Build = fn() -> Box<dyn Environment>;

const ENVIRONMENTS: [(&str, Build); 6] = [
    ("tank_20m", || {
        Box::new(Tank::new(TankDef::default()).expect("tank"))
    }),
    ("reduced_default", || {
        EnvironmentDef::reduced_default()
            .build()
            .expect("reduced default")
    }),
    ("cloud", || {
        Box::new(ParticleCloud::new(ParticleCloudDef::default()).expect("cloud"))
    }),
    ("mobile_tank", || {
        Box::new(MobileTank::new(MobileTankDef::default()).expect("mobile tank"))
    }),
    ("drag", || {
        Box::new(DragEnvironment::new(DragDef::default()))
    }),
    ("no_fluid", || Box::new(NoFluid)),
];

fn main() {
    let tally = Tally::default();
    let mut c = quick_criterion(3);
    let mut particles = Vec::new();
    {
        // One thread, as the paper's single-core figures.
        let pool = pool(1);
        let mut g = c.benchmark_group("cloud_vs_tank");
        for (name, build) in ENVIRONMENTS {
            let mut sim = pool.install(|| warmed_swimmer_b(build()));
            particles.push(sim.environment().fluid().map_or(0, |f| f.live_count()));
            g.bench_function(format!("{name}/{BLOCK}_steps"), |b| {
                b.iter_custom(|iters| {
                    pool.install(|| time_blocks(&mut sim, iters, BLOCK, &tally, name))
                })
            });
        }
        g.finish();
    }
    c.final_summary();
    print_table(&tally, &particles);
}

fn print_table(tally: &Tally, particles: &[usize]) {
    let Some(tank) = tally.mean("tank_20m") else {
        return; // filtered out
    };
    println!(
        "\nSwimmer B after its warm-up, mean over every timed block ({}):",
        load_note()
    );
    println!(
        "| environment | particles | ms/step | wall s per simulated s | speed-up over the tank |"
    );
    println!("|---|---|---|---|---|");
    for ((name, _), n) in ENVIRONMENTS.iter().zip(particles) {
        if let Some(t) = tally.mean(name) {
            // 1 ms steps: a simulated second is 1000 steps.
            println!(
                "| {name} | {n} | {:.4} | {:.3} | {:.1}× |",
                t * 1e3,
                t * 1e3,
                tank / t
            );
        }
    }
    println!(
        "(paper, liquidfun: the cloud 16.5× faster than the 20 m tank; target for the default reduced environment ≥ 30×)"
    );
}
