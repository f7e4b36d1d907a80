//! The main job's scene: Swimmer B in the paper's 20 m tank, in the default reduced
//! environment (open water) and in the paper's particle cloud, on 1 and 2 threads.
//!
//! `cargo bench --bench swimmer` (about a minute; `-- --quick` for a rough run). Swimmer B
//! from the common start (centre (−5.75, 0.67) m, heading −1.35 rad, source at the origin),
//! after its 0.7 s unactuated warm-up; each criterion iteration is a block of 50 steps of one
//! warmed-up simulation, which keeps swimming between iterations. Each configuration runs in
//! its own rayon pool. After the runs a table gives the mean time per step and what a 90 s
//! evaluation (90,000 steps) costs at that rate. The contact-search path is the CPU's best
//! unless `SHOAL_SEARCH_PATH` says otherwise (results are the same on every path).

#[path = "common/mod.rs"]
mod common;

use common::{load_note, pool, quick_criterion, time_blocks, warmed_swimmer_b, Tally};
use shoal::env::{
    Environment, OpenWater, OpenWaterDef, ParticleCloud, ParticleCloudDef, Tank, TankDef,
};

/// Steps per criterion iteration.
const BLOCK: u64 = 50;
/// Steps of a 90 s evaluation at 1 ms.
const EVALUATION_STEPS: f64 = 90_000.0;

type Build = fn() -> Box<dyn Environment>;

const SCENES: [(&str, Build); 3] = [
    ("tank_20m", || {
        Box::new(Tank::new(TankDef::default()).expect("tank"))
    }),
    ("open_water", || {
        Box::new(OpenWater::new(OpenWaterDef::default()).expect("open water"))
    }),
    ("cloud", || {
        Box::new(ParticleCloud::new(ParticleCloudDef::default()).expect("cloud"))
    }),
];

const THREADS: [usize; 2] = [1, 2];

fn main() {
    let tally = Tally::default();
    let mut c = quick_criterion(4);
    let mut particles = Vec::new();
    {
        let mut g = c.benchmark_group("swimmer");
        for (scene, build) in SCENES {
            for threads in THREADS {
                let pool = pool(threads);
                let mut sim = pool.install(|| warmed_swimmer_b(build()));
                let name = format!("{scene}/{threads}thr");
                particles.push(sim.environment().fluid().map_or(0, |f| f.live_count()));
                g.bench_function(format!("{name}/{BLOCK}_steps"), |b| {
                    b.iter_custom(|iters| {
                        pool.install(|| time_blocks(&mut sim, iters, BLOCK, &tally, &name))
                    })
                });
            }
        }
        g.finish();
    }
    c.final_summary();
    println!(
        "\nSwimmer B after its warm-up, mean over every timed block ({}, search path {}):",
        load_note(),
        shoal::particles::SearchPath::Auto.resolve()
    );
    println!("| scene | threads | particles | ms/step | s per 90 s evaluation |");
    println!("|---|---|---|---|---|");
    let names = SCENES
        .iter()
        .flat_map(|(scene, _)| THREADS.iter().map(move |t| (*scene, *t)));
    for ((scene, threads), n) in names.zip(&particles) {
        if let Some(t) = tally.mean(&format!("{scene}/{threads}thr")) {
            println!(
                "| {scene} | {threads} | {n} | {:.4} | {:.1} |",
                t * 1e3,
                t * EVALUATION_STEPS
            );
        }
    }
}
