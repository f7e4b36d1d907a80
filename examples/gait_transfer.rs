//! Does a reduced environment rank gaits as the tank does? Draws random gaits of the triangle
//! (uniform within `GaitEncoding`'s bounds, seeded), scores each for speed as `evolve_gait`
//! does in every environment asked for and in the tank (`evolve_gait`'s re-measurement: the
//! 20 m tank, starting 5 m behind its centre), and prints Spearman's rank correlation with the
//! tank, the median ratio to the tank's speed and where the reduced environment's best gaits
//! rank in the tank. Evolution keeps the gaits a reduced environment ranks highest, so the
//! ranking, not one gait's speed, is what has to carry over.
//!
//! `cargo run --release --example gait_transfer -- --gaits 32 --envs open,cloud,drag --out out/gait_transfer`
//!
//! Results go to `OUT/results.csv` one line per finished evaluation, and a rerun with the same
//! `--seed` and `--duration` skips what is there (an interruption loses nothing; another
//! `--envs` reuses the tank's scores).

#[path = "evolve/common.rs"]
mod common;
#[path = "shared/environments.rs"]
mod environments;
#[path = "shared/results.rs"]
mod results;
#[path = "evolve/specs.rs"]
mod specs;

use clap::Parser;
use rand::{Rng, SeedableRng};
use rayon::prelude::*;
use shoal::env::EnvironmentDef;
use shoal::evolve::{evaluate_swimmer, EvaluationSpec};
use std::collections::HashMap;
use std::io::Write;
use std::path::PathBuf;

#[derive(Parser)]
struct Cli {
    /// Random gaits to draw.
    #[arg(long, default_value_t = 32)]
    gaits: usize,
    /// Simulated time of each evaluation, s.
    #[arg(long, default_value_t = 5.0)]
    duration: f64,
    /// Seed of the gaits (and of the evaluations).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Reduced environments to compare with the tank: any of open, cloud, drag.
    #[arg(long, value_delimiter = ',', default_value = "open")]
    envs: Vec<String>,
    /// Another environment to compare, as `NAME=RON` (an `EnvironmentDef` in RON, e.g.
    /// `fill26=OpenWater(fill: 2.6, ring_hold_time: 0.01)`); repeatable.
    #[arg(long)]
    extra: Vec<String>,
    /// Worker threads [default: all cores].
    #[arg(long)]
    threads: Option<usize>,
    /// Output folder.
    #[arg(long, default_value = "out/gait_transfer")]
    out: PathBuf,
}

fn environment(name: &str) -> Result<EnvironmentDef, String> {
    match name {
        "open" | "cloud" | "drag" => Ok(environments::by_name(name).expect("a known name")),
        _ => Err(format!(
            "--envs: unknown environment {name:?} (open, cloud, drag)"
        )),
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let cli = Cli::parse();
    if cli.gaits < 3 {
        return Err(format!("--gaits must be at least 3 (got {})", cli.gaits).into());
    }
    if !(cli.duration > 0.7 && cli.duration.is_finite()) {
        return Err(format!(
            "--duration must be more than the 0.7 s warm-up (got {})",
            cli.duration
        )
        .into());
    }
    let base = specs::gait(cli.duration, cli.seed);
    let mut specs: Vec<(String, EvaluationSpec)> = vec![("tank".into(), common::in_tank(&base))];
    for name in &cli.envs {
        let mut s = base.clone();
        s.environment = Some(environment(name)?);
        specs.push((name.clone(), s));
    }
    let mut names = cli.envs.clone();
    for e in &cli.extra {
        let (name, env) = environments::named(e).map_err(|err| format!("--extra {err}"))?;
        if names.contains(&name) {
            return Err(format!("--extra {e:?}: NAME must be new").into());
        }
        let mut s = base.clone();
        s.environment = Some(env);
        specs.push((name.clone(), s));
        names.push(name);
    }
    for (name, s) in &specs {
        s.validate().map_err(|e| format!("{name}: {e}"))?;
    }
    let genes = base.encoding.genes();
    let mut rng = rand_pcg::Pcg64::seed_from_u64(cli.seed);
    let genomes: Vec<Vec<f64>> = (0..cli.gaits)
        .map(|_| genes.iter().map(|g| rng.gen_range(g.lo..=g.hi)).collect())
        .collect();

    std::fs::create_dir_all(&cli.out)?;
    let path = cli.out.join("results.csv");
    let key = format!("seed {} duration {}", cli.seed, cli.duration);
    // Finished scores: (gait, environment) → speed (NaN: failed).
    let mut done: HashMap<(usize, String), f64> = HashMap::new();
    if let Ok(text) = std::fs::read_to_string(&path) {
        for line in text.lines().skip(1) {
            let f: Vec<&str> = line.split(',').collect();
            if f.len() >= 4 && f[0] == key {
                if let (Ok(i), Ok(v)) = (f[1].parse::<usize>(), f[3].parse::<f64>()) {
                    done.insert((i, f[2].to_string()), v);
                }
            }
        }
    }
    let gene_names: Vec<_> = genes.iter().map(|g| g.name.clone()).collect();
    let file = results::open_appending(
        &path,
        &format!("run,gait,environment,speed,status,{}", gene_names.join(",")),
    )?;
    // The tank's evaluations first: they are the longest.
    let jobs: Vec<(usize, usize)> = (0..specs.len())
        .flat_map(|e| (0..cli.gaits).map(move |g| (e, g)))
        .filter(|&(e, g)| !done.contains_key(&(g, specs[e].0.clone())))
        .collect();
    println!(
        "{} evaluations to run ({} already in {})",
        jobs.len(),
        done.len(),
        path.display()
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(cli.threads.unwrap_or(0))
        .build()?;
    let finished: Vec<((usize, String), f64)> = pool.install(|| {
        jobs.par_iter()
            .with_max_len(1)
            .map(|&(e, g)| {
                let (name, spec) = &specs[e];
                let swimmer = spec.encoding.decode(&genomes[g]);
                let (speed, status) = match swimmer {
                    Ok(s) => {
                        let r = evaluate_swimmer(&s, spec.seed, spec);
                        if r.is_failed() {
                            (f64::NAN, format!("{:?}", r.status).replace(',', ";"))
                        } else {
                            (r.fitness, "ok".to_string())
                        }
                    }
                    Err(err) => (f64::NAN, format!("decode: {err}").replace(',', ";")),
                };
                let row: Vec<String> = genomes[g].iter().map(|x| format!("{x:.6}")).collect();
                let mut f = file.lock().unwrap();
                let _ = writeln!(f, "{key},{g},{name},{speed},{status},{}", row.join(","));
                let _ = f.flush();
                println!("gait {g:3} {name:>6}: {speed:8.4} m/s {status}");
                ((g, name.clone()), speed)
            })
            .collect()
    });
    done.extend(finished);

    let tank: Vec<f64> = (0..cli.gaits).map(|g| done[&(g, "tank".into())]).collect();
    println!(
        "\n{} random gaits, speed (m/s, net displacement over {} s) in the 20 m tank and in each reduced environment:",
        cli.gaits, cli.duration
    );
    print!("{:>4} {:>8}", "gait", "tank");
    for name in &names {
        print!(" {name:>8}");
    }
    println!();
    for (g, t) in tank.iter().enumerate() {
        print!("{g:4} {t:8.3}");
        for name in &names {
            print!(" {:8.3}", done[&(g, name.clone())]);
        }
        println!();
    }
    let mut tank_order: Vec<usize> = (0..cli.gaits).filter(|&g| tank[g].is_finite()).collect();
    tank_order.sort_by(|&a, &b| tank[b].total_cmp(&tank[a]));
    let tank_rank = |g: usize| tank_order.iter().position(|&x| x == g).map(|r| r + 1);
    println!("\nagainst the tank:");
    for name in &names {
        let both: Vec<usize> = (0..cli.gaits)
            .filter(|&g| tank[g].is_finite() && done[&(g, name.clone())].is_finite())
            .collect();
        let t: Vec<f64> = both.iter().map(|&g| tank[g]).collect();
        let r: Vec<f64> = both.iter().map(|&g| done[&(g, name.clone())]).collect();
        let ratio = shoal::sets::median(
            both.iter()
                .filter(|&&g| tank[g].abs() > 0.05)
                .map(|&g| done[&(g, name.clone())] / tank[g])
                .collect(),
        );
        let mut order = both.clone();
        order.sort_by(|&a, &b| done[&(b, name.clone())].total_cmp(&done[&(a, name.clone())]));
        let top: Vec<String> = order
            .iter()
            .take(3)
            .map(|&g| format!("{g} (tank rank {})", tank_rank(g).unwrap_or(0)))
            .collect();
        // 90 % bootstrap interval of the correlation: how much 32 gaits can tell.
        let mut boot = rand_pcg::Pcg64::seed_from_u64(cli.seed);
        let mut rhos: Vec<f64> = (0..2000)
            .map(|_| {
                let pick: Vec<usize> = (0..both.len())
                    .map(|_| boot.gen_range(0..both.len()))
                    .collect();
                let a: Vec<f64> = pick.iter().map(|&i| r[i]).collect();
                let b: Vec<f64> = pick.iter().map(|&i| t[i]).collect();
                shoal::sets::spearman(&a, &b)
            })
            .filter(|x| x.is_finite())
            .collect();
        rhos.sort_by(f64::total_cmp);
        let q = |x: f64| rhos[((rhos.len() - 1) as f64 * x).round() as usize];
        println!(
            "{name:>6}: Spearman {:.3} (90 % bootstrap {:.2} to {:.2}) over {} gaits; median speed ratio to the tank {:.2} (gaits moving > 0.05 m/s in the tank); its 3 best: {}",
            shoal::sets::spearman(&r, &t),
            q(0.05),
            q(0.95),
            both.len(),
            ratio,
            top.join(", ")
        );
    }
    Ok(())
}
