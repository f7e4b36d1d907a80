//! The paper's open-loop gaits over an ensemble of starts, in several environments side by side.
//! Each gait of the triangle runs from `--starts` seeded random starts (centres uniform in a
//! square of side `--side` m, headings uniform), in each environment; the table gives the mean
//! and standard deviation of the speed along the heading the swimmer has at `--from` s and of
//! the turning rate, both over `--from` s to the end, and each environment's gap to the first
//! environment's mean (the reference) with the gap's standard error; a gap is relative to the
//! reference's sign, so +10 % is 10 % more in the reference's direction. One start is not
//! enough to compare environments: a gait's speed differs from start to start (where the
//! swimmer lies in the water's initial lattice, and the flow's sensitivity to it) by more than
//! some environments differ from each other.
//!
//! ```sh
//! cargo run --release --example gait_ensemble -- --env tank --env open \
//!     --env 'cand=OpenWater(fill: 2.4)' --starts 8 --seed 1 --out out/gait_ensemble
//! ```
//!
//! Each finished run is appended to `OUT/results.csv`; a rerun with the same starts, window and
//! environments skips what is there (an interruption loses nothing; adding an `--env` reuses
//! the others' runs).

#[path = "shared/environments.rs"]
mod environments;
#[path = "shared/results.rs"]
mod results;

use clap::Parser;
use rayon::prelude::*;
use shoal::env::{EnvironmentDef, Starts, StepSettings, SwimmerSpec};
use shoal::experiments::{open_loop_gait, window_rates};
use shoal::swimmers::StrokeShape;
use std::collections::HashMap;
use std::f32::consts::{FRAC_PI_2, PI, TAU};
use std::io::Write;
use std::path::PathBuf;

#[derive(Parser)]
struct Cli {
    /// An environment: `tank` (20 m), `open` (the default reduced environment), `mobile`,
    /// `cloud`, `drag`, or `NAME=RON` for any `EnvironmentDef` as the scenario files write it.
    /// Repeatable; the first is the reference. [default: tank, open]
    #[arg(long = "env")]
    envs: Vec<String>,
    /// Gaits, comma-separated: forward (both sides in phase, 14.32 Hz), right-lead, left-lead
    /// (90° phase lead of that side), anti-phase, slow (in phase at 1 Hz).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "forward,right-lead,left-lead,anti-phase"
    )]
    gaits: Vec<String>,
    /// Starts per gait and environment.
    #[arg(long, default_value_t = 8)]
    starts: usize,
    /// Seed of the starts.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Side of the square the start centres are drawn in, m (centred on the origin).
    #[arg(long, default_value_t = 1.0)]
    side: f32,
    /// Simulated time per run, s (the pacemaker starts at 0.7 s).
    #[arg(long, default_value_t = 7.0)]
    duration: f64,
    /// Start of the measuring window, s.
    #[arg(long, default_value_t = 2.0)]
    from: f64,
    /// Worker threads [default: all cores].
    #[arg(long)]
    threads: Option<usize>,
    /// Output folder.
    #[arg(long, default_value = "out/gait_ensemble")]
    out: PathBuf,
}

/// The gait's swimmer: 0.5 m sine strokes with the phases (rad) and frequency (rad/s) of the
/// paper's motion analysis.
fn gait(name: &str) -> Result<SwimmerSpec, String> {
    let (left, right, w) = match name {
        "forward" => (0.0, 0.0, 90.0),
        "right-lead" => (0.0, FRAC_PI_2, 90.0),
        "left-lead" => (FRAC_PI_2, 0.0, 90.0),
        "anti-phase" => (0.0, PI, 90.0),
        "slow" => (0.0, 0.0, TAU),
        _ => {
            return Err(format!(
                "--gaits: unknown gait {name:?} (forward, right-lead, left-lead, anti-phase, slow)"
            ))
        }
    };
    Ok(open_loop_gait(left, right, w, StrokeShape::Sine))
}

/// One finished run's figures.
#[derive(Clone, Copy)]
struct Row {
    speed: f64,
    turn: f64,
    particles: f64,
    wall: f64,
}

fn mean_sd(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    (mean, var.sqrt())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let cli = Cli::parse();
    if cli.starts < 2 {
        return Err(format!("--starts must be at least 2 (got {})", cli.starts).into());
    }
    if !(cli.side >= 0.0 && cli.side.is_finite()) {
        return Err(format!("--side must be finite and not negative (got {})", cli.side).into());
    }
    if !(cli.from >= 0.7 && cli.duration > cli.from + 0.5 && cli.duration.is_finite()) {
        return Err(format!(
            "--from must be at least 0.7 s (the pacemaker's start) and --duration at least 0.5 s more (got {} and {})",
            cli.from, cli.duration
        )
        .into());
    }
    let env_args = if cli.envs.is_empty() {
        vec!["tank".to_string(), "open".to_string()]
    } else {
        cli.envs.clone()
    };
    let mut envs: Vec<(String, EnvironmentDef)> = Vec::new();
    for arg in &env_args {
        let (name, env) = match environments::by_name(arg) {
            Some(env) => (arg.clone(), env),
            None => environments::named(arg).map_err(|e| format!("--env {e}"))?,
        };
        if envs.iter().any(|(n, _)| *n == name) {
            return Err(format!("--env {arg:?}: the name {name:?} is given twice").into());
        }
        env.build().map_err(|e| format!("--env {name}: {e}"))?;
        envs.push((name, env));
    }
    let gaits: Vec<(String, SwimmerSpec)> = cli
        .gaits
        .iter()
        .map(|g| gait(g).map(|s| (g.clone(), s)))
        .collect::<Result<_, _>>()?;
    let starts = Starts::Random {
        count: cli.starts,
        side: cli.side,
        offset: glam::Vec2::ZERO,
        heading: None,
    }
    .generate(glam::Vec2::ZERO, cli.seed);

    // A run is known by the window, the seed, its environment's full definition, gait and start.
    let window = format!(
        "seed {} side {} duration {} from {}",
        cli.seed, cli.side, cli.duration, cli.from
    );
    let identity = |env: &EnvironmentDef| -> String {
        ron::to_string(env)
            .unwrap_or_default()
            .replace([',', '\n'], ";")
    };
    let identities: Vec<String> = envs.iter().map(|(_, e)| identity(e)).collect();
    std::fs::create_dir_all(&cli.out)?;
    let path = cli.out.join("results.csv");
    let mut done: HashMap<(String, String, usize), Row> = HashMap::new();
    if let Ok(text) = std::fs::read_to_string(&path) {
        for line in text.lines().skip(1) {
            let f: Vec<&str> = line.split(',').collect();
            if f.len() < 13 || f[0] != window {
                continue;
            }
            let Some(e) = (0..envs.len()).find(|&e| envs[e].0 == f[1] && identities[e] == f[2])
            else {
                continue;
            };
            let name = &envs[e].0;
            let num = |i: usize| f[i].parse::<f64>().unwrap_or(f64::NAN);
            if let Ok(i) = f[4].parse::<usize>() {
                let row = Row {
                    speed: num(8),
                    turn: num(9),
                    particles: num(10),
                    wall: num(11),
                };
                done.insert((name.clone(), f[3].to_string(), i), row);
            }
        }
    }
    let file = results::open_appending(
        &path,
        "window,environment,definition,gait,start,x,y,heading,speed,turning_rate,particles,wall_s,status",
    )?;
    // The reference (usually the tank, the longest) first, so its runs never wait at the end.
    let jobs: Vec<(usize, usize, usize)> = (0..envs.len())
        .flat_map(|e| (0..gaits.len()).flat_map(move |g| (0..cli.starts).map(move |i| (e, g, i))))
        .filter(|&(e, g, i)| !done.contains_key(&(envs[e].0.clone(), gaits[g].0.clone(), i)))
        .collect();
    println!(
        "{} runs of {} s to do ({} already in {})",
        jobs.len(),
        cli.duration,
        done.len(),
        path.display()
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(cli.threads.unwrap_or(0))
        .build()?;
    let finished: Vec<((String, String, usize), Row)> = pool.install(|| {
        jobs.par_iter()
            .with_max_len(1)
            .map(|&(e, g, i)| {
                let (env_name, env) = &envs[e];
                let (gait_name, spec) = &gaits[g];
                let start = starts[i];
                let (row, status) = match window_rates(
                    spec,
                    env,
                    StepSettings::default(),
                    start,
                    cli.duration,
                    cli.from,
                ) {
                    Ok(r) => (
                        Row {
                            speed: r.speed as f64,
                            turn: r.turning_rate as f64,
                            particles: r.particles,
                            wall: r.wall_s,
                        },
                        "ok".to_string(),
                    ),
                    Err(err) => (
                        Row {
                            speed: f64::NAN,
                            turn: f64::NAN,
                            particles: f64::NAN,
                            wall: f64::NAN,
                        },
                        err.to_string().replace([',', '\n'], ";"),
                    ),
                };
                let mut f = file.lock().unwrap();
                let _ = writeln!(
                    f,
                    "{window},{env_name},{},{gait_name},{i},{},{},{},{},{},{},{},{status}",
                    identities[e],
                    start.center.x,
                    start.center.y,
                    start.heading,
                    row.speed,
                    row.turn,
                    row.particles,
                    row.wall
                );
                let _ = f.flush();
                println!(
                    "{env_name:>8} {gait_name:>10} start {i:2}: {:7.3} m/s {:7.3} rad/s {status}",
                    row.speed, row.turn
                );
                ((env_name.clone(), gait_name.clone(), i), row)
            })
            .collect()
    });
    done.extend(finished);

    let mut table = format!(
        "{} starts (seed {}, centres in a {} m square, headings uniform); speed along the heading at {} s and turning rate over {}–{} s; gaps to {}'s mean ± their standard error\n\n\
         | gait | environment | runs | speed (m/s) | gap | turning rate (rad/s) | gap | particles | wall s per run |\n|---|---|---|---|---|---|---|---|---|\n",
        cli.starts, cli.seed, cli.side, cli.from, cli.from, cli.duration, envs[0].0
    );
    for (gait_name, _) in &gaits {
        let rows = |env: &str| -> Vec<Row> {
            (0..cli.starts)
                .filter_map(|i| done.get(&(env.to_string(), gait_name.clone(), i)).copied())
                .filter(|r| r.speed.is_finite() && r.turn.is_finite())
                .collect()
        };
        let stats = |rows: &[Row], pick: fn(&Row) -> f64| {
            let x: Vec<f64> = rows.iter().map(pick).collect();
            mean_sd(&x)
        };
        let reference = rows(&envs[0].0);
        let (rs, rs_sd) = stats(&reference, |r| r.speed);
        let (rt, rt_sd) = stats(&reference, |r| r.turn);
        let rn = reference.len() as f64;
        for (env_name, _) in &envs {
            let rows = rows(env_name);
            if rows.is_empty() {
                table += &format!(
                    "| {gait_name} | {env_name} | 0 of {} | — | — | — | — | — | — |\n",
                    cli.starts
                );
                continue;
            }
            let n = rows.len() as f64;
            let (s, s_sd) = stats(&rows, |r| r.speed);
            let (t, t_sd) = stats(&rows, |r| r.turn);
            let gap = |m: f64, sd: f64, rm: f64, rsd: f64| {
                if *env_name == envs[0].0 {
                    "—".to_string()
                } else {
                    // Relative to the reference's own sign: +10 % turns 10 % harder the same way.
                    let se = (sd * sd / n + rsd * rsd / rn).sqrt() / rm.abs();
                    format!("{:+.1} ± {:.1} %", 100.0 * (m - rm) / rm, 100.0 * se)
                }
            };
            let mut walls: Vec<f64> = rows.iter().map(|r| r.wall).collect();
            walls.sort_by(f64::total_cmp);
            table += &format!(
                "| {gait_name} | {env_name} | {} | {s:.3} ± {s_sd:.3} | {} | {t:.3} ± {t_sd:.3} | {} | {:.0} | {:.1} |\n",
                rows.len(),
                gap(s, s_sd, rs, rs_sd),
                gap(t, t_sd, rt, rt_sd),
                rows.iter().map(|r| r.particles).sum::<f64>() / n,
                walls[walls.len() / 2],
            );
        }
    }
    println!("\n{table}");
    std::fs::write(cli.out.join("table.md"), &table)?;
    Ok(())
}
