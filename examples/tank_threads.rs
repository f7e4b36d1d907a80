//! Where the 20 m tank swimmer step loses time on two threads: Swimmer B in the tank against
//! the water alone (the same tank without a swimmer or rigid world), on one and two threads,
//! side by side in one process. After 700 warm-up steps each, blocks of every scene run in
//! turn for `ROUNDS` rounds, with `ParticleSystem::set_profiling` on (unless the third argument
//! is `noprof`); the table gives medians over rounds of ms/step, of each stage and of what lies
//! outside the fluid's stages (the rigid step, coupling, guard), then the median ratios per
//! round: two threads against one, the swimmer against the water alone.
//!
//! `cargo run --release --example tank_threads -- [ROUNDS=5] [BLOCK_STEPS=200] [noprof]`

use glam::Vec2;
use shoal::env::{Simulation, StepSettings, SwimmerSpec, Tank, TankDef};
use shoal::particles::{scenes, FluidBodies, ParticleSystem, SolverMode, StageTimes};
use shoal::swimmers::Chemotaxis;
use std::time::Instant;

enum Scene {
    Swim(Box<Simulation>),
    Water(Box<(ParticleSystem, FluidBodies)>),
}

impl Scene {
    fn run(&mut self, steps: u64) {
        match self {
            Scene::Swim(s) => s.run(steps).unwrap(),
            Scene::Water(w) => {
                let (p, b) = &mut **w;
                for _ in 0..steps {
                    p.step(0.001, b).unwrap()
                }
            }
        }
    }
    fn prof(&mut self, on: bool) {
        match self {
            Scene::Swim(s) => s.set_profiling(on),
            Scene::Water(w) => w.0.set_profiling(on),
        }
    }
    fn times(&self) -> StageTimes {
        match self {
            Scene::Swim(s) => s.environment().fluid().unwrap().stage_times().unwrap(),
            Scene::Water(w) => w.0.stage_times().unwrap(),
        }
    }
}

/// Clock ticks per second of `/proc/stat` and `/proc/self/stat` (`USER_HZ`, 100 on Linux).
const TICKS_PER_S: f64 = 100.0;

/// CPU ticks the machine spent busy, less this process's own, so far (Linux only).
fn others_busy() -> Option<i64> {
    let stat = std::fs::read_to_string("/proc/stat").ok()?;
    let cpu: Vec<i64> = stat
        .lines()
        .next()?
        .split_whitespace()
        .skip(1)
        .filter_map(|x| x.parse().ok())
        .collect();
    // user nice system idle iowait irq softirq steal: busy is all but idle and iowait.
    let busy = cpu.get(..8)?.iter().sum::<i64>() - cpu[3] - cpu[4];
    let own = std::fs::read_to_string("/proc/self/stat").ok()?;
    // After the command name (which may hold spaces) come fields 3, 4, ..: utime and stime
    // are fields 14 and 15.
    let mut f = own.rsplit_once(')')?.1.split_whitespace().skip(11);
    let utime: i64 = f.next()?.parse().ok()?;
    let stime: i64 = f.next()?.parse().ok()?;
    Some(busy - utime - stime)
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Positional argument `i` as a whole number of at least 1, else `default`.
fn count(args: &[String], i: usize, name: &str, default: u64) -> Result<u64, String> {
    match args.get(i) {
        None => Ok(default),
        Some(s) => match s.parse::<u64>() {
            Ok(n) if n >= 1 => Ok(n),
            _ => Err(format!("{name} must be a whole number >= 1, got {s:?}")),
        },
    }
}

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().collect();
    let rounds = count(&args, 1, "ROUNDS", 5)? as usize;
    let block = count(&args, 2, "BLOCK_STEPS", 200)?;
    let profile = match args.get(3).map(String::as_str) {
        None => true,
        Some("noprof") => false,
        Some(other) => {
            return Err(format!(
                "the third argument may only be noprof, got {other:?}"
            ))
        }
    };
    // One pool per thread count, each scene stepped only in its own.
    let pools: Vec<_> = [1, 2]
        .iter()
        .map(|&t| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .unwrap()
        })
        .collect();
    let mut scenes_: Vec<(String, usize, Scene)> = Vec::new();
    for (ti, pool) in pools.iter().enumerate() {
        let swim = pool.install(|| {
            let spec = SwimmerSpec::chemotaxis(Chemotaxis::SwimmerB);
            let env = Box::new(Tank::new(TankDef::default()).unwrap());
            let mut sim = Simulation::new(
                &spec,
                Vec2::new(-5.75, 0.67),
                -1.35,
                env,
                Vec2::ZERO,
                StepSettings::default(),
            )
            .unwrap();
            sim.run(700).unwrap();
            sim
        });
        scenes_.push(("swim".into(), ti, Scene::Swim(Box::new(swim))));
        let (mut p, mut b) = scenes::tank(20.0, 2, SolverMode::Parallel).unwrap();
        pool.install(|| {
            for _ in 0..700 {
                p.step(0.001, &mut b).unwrap();
            }
        });
        scenes_.push(("water".into(), ti, Scene::Water(Box::new((p, b)))));
    }
    let n = scenes_.len();
    let mut walls = vec![Vec::new(); n];
    let mut stages = vec![Vec::new(); n];
    let mut quiet = Vec::with_capacity(rounds);
    for _ in 0..rounds {
        let (t0, busy0) = (Instant::now(), others_busy());
        for (i, (_, ti, sc)) in scenes_.iter_mut().enumerate() {
            pools[*ti].install(|| {
                sc.prof(profile);
                let t = Instant::now();
                sc.run(block);
                let w = t.elapsed().as_secs_f64() / block as f64;
                walls[i].push(w * 1e3);
                if profile {
                    let s = sc.times();
                    let per = |x: f64| x * 1e3 / block as f64;
                    stages[i].push([
                        per(s.sort),
                        per(s.contacts),
                        per(s.weight),
                        per(s.pressure),
                        per(s.damping),
                        per(s.collision),
                    ]);
                }
            });
        }
        // Quiet: the rest of the machine used under 5 % of one core during the round.
        let others = others_busy()
            .zip(busy0)
            .map(|(b, b0)| (b - b0) as f64 / TICKS_PER_S);
        quiet.push(others.is_some_and(|o| o < 0.05 * t0.elapsed().as_secs_f64()));
    }
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!("load {}", load.trim());
    let kept = quiet.iter().filter(|&&q| q).count();
    if kept > 0 {
        println!("medians over the {kept} of {rounds} rounds with the rest of the machine quiet");
        walls.iter_mut().for_each(|v| keep_quiet(v, &quiet));
        stages.iter_mut().for_each(|v| keep_quiet(v, &quiet));
    } else {
        println!("no round had the rest of the machine quiet: medians over all {rounds}");
    }
    println!("scene thr wall | sort contacts weight pressure damping collision | outside");
    for (i, (name, ti, _)) in scenes_.iter().enumerate() {
        let w = median(&mut walls[i].clone());
        let mut line = format!("{name:5} {} {w:.3} |", ti + 1);
        let mut sum = 0.0;
        if profile {
            for k in 0..6 {
                let mut col: Vec<f64> = stages[i].iter().map(|s| s[k]).collect();
                let m = median(&mut col);
                sum += m;
                line += &format!(" {m:.3}");
            }
            line += &format!(" | {:.3}", w - sum);
        }
        println!("{line}");
    }
    // Ratios within each round (a slow spell slows both sides), then their median.
    let ratio = |a: usize, b: usize| {
        let mut r: Vec<f64> = walls[a].iter().zip(&walls[b]).map(|(x, y)| x / y).collect();
        median(&mut r)
    };
    println!(
        "speed-up 1->2 thr: swim {:.3}, water {:.3}; swim/water 1thr {:.3}, 2thr {:.3}",
        ratio(0, 2),
        ratio(1, 3),
        ratio(0, 1),
        ratio(2, 3)
    );
    Ok(())
}

/// Keeps the entries of the rounds marked quiet (one entry per round).
fn keep_quiet<T>(v: &mut Vec<T>, quiet: &[bool]) {
    let mut round = quiet.iter();
    v.retain(|_| *round.next().unwrap_or(&false));
}
