//! Shared set-up of the root benches: Swimmer B after its warm-up, a tally of measured time
//! per step for the tables printed after criterion's runs, thread pools.

#![allow(dead_code)] // each bench uses a part

use glam::Vec2;
use shoal::env::{Environment, Simulation, StepSettings, SwimmerSpec};
use shoal::swimmers::Chemotaxis;
use std::collections::BTreeMap;
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Swimmer B's start in every environment bench: centre, m; heading, rad (a start of the
/// 40-run set's kind, 5.8 m from the source at the origin).
pub const START: (Vec2, f32) = (Vec2::new(-5.75, 0.67), -1.35);

/// Steps of the unactuated start (0.7 s at 1 ms).
pub const WARMUP_STEPS: u64 = 700;

/// Swimmer B at [`START`] in `environment`, stepped through its 0.7 s warm-up.
pub fn warmed_swimmer_b(environment: Box<dyn Environment>) -> Simulation {
    let spec = SwimmerSpec::chemotaxis(Chemotaxis::SwimmerB);
    let mut sim = Simulation::new(
        &spec,
        START.0,
        START.1,
        environment,
        Vec2::ZERO,
        StepSettings::default(),
    )
    .expect("simulation");
    sim.run(WARMUP_STEPS).expect("warm-up");
    sim
}

/// The short criterion configuration of the root benches (10 samples, 0.5 s warm-up,
/// `measurement_s` of measurement), overridable from the command line.
pub fn quick_criterion(measurement_s: u64) -> criterion::Criterion {
    criterion::Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(measurement_s))
        .configure_from_args()
}

/// A rayon pool of `threads` workers.
pub fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool")
}

/// Wall time and work measured per benchmark, over every call criterion made (its warm-up
/// included), for the summary tables: criterion keeps its own estimates in target/criterion.
#[derive(Default)]
pub struct Tally(Mutex<BTreeMap<String, (f64, u64)>>);

impl Tally {
    /// Adds `seconds` spent on `units` units of work (steps, runs) to `name`.
    pub fn add(&self, name: &str, seconds: f64, units: u64) {
        let mut map = self.0.lock().expect("tally");
        let e = map.entry(name.to_string()).or_insert((0.0, 0));
        e.0 += seconds;
        e.1 += units;
    }

    /// Mean seconds per unit of `name`, if it ran.
    pub fn mean(&self, name: &str) -> Option<f64> {
        let map = self.0.lock().expect("tally");
        map.get(name)
            .filter(|e| e.1 > 0)
            .map(|&(s, n)| s / n as f64)
    }
}

/// Times `iters` blocks of `block` steps of `sim`, tallying them under `name`.
pub fn time_blocks(
    sim: &mut Simulation,
    iters: u64,
    block: u64,
    tally: &Tally,
    name: &str,
) -> Duration {
    let t = Instant::now();
    for _ in 0..iters {
        sim.run(block).expect("step");
    }
    let elapsed = t.elapsed();
    tally.add(name, elapsed.as_secs_f64(), iters * block);
    elapsed
}

/// Least-squares slope and intercept of `ln y` against `ln x`: `y ≈ e^b · x^a`.
pub fn power_law(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len() as f64;
    let (lx, ly): (Vec<f64>, Vec<f64>) = points.iter().map(|&(x, y)| (x.ln(), y.ln())).unzip();
    let mx = lx.iter().sum::<f64>() / n;
    let my = ly.iter().sum::<f64>() / n;
    let sxy: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = lx.iter().map(|x| (x - mx) * (x - mx)).sum();
    let a = sxy / sxx;
    (a, my - a * mx)
}

/// The `shoal` load average line, so the printed figures say what else ran.
pub fn load_note() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| {
            let f: Vec<&str> = s.split_whitespace().take(3).collect();
            format!("load average {}", f.join(" "))
        })
        .unwrap_or_else(|_| "load average unknown".into())
}
