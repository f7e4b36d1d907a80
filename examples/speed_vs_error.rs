//! Speed against error: how much accuracy each cheaper configuration gives up against the
//! reference, the paper's 20 m tank at its settings. The sweep, its configurations and its
//! outputs are described in [`shoal::sweep`].
//!
//! `cargo run --release --example speed_vs_error -- [--out out/speed_vs_error] [--starts 40]
//!  [--b-duration 90] [--gait-duration 5] [--only env|dt|radius|floor] [--configs KEY,..] [--reference DIR]
//!  [--threads 2] [--cost-steps 1000]`
//!
//! `--chart-from FILE[@N]` draws `OUT/speed_vs_error.png` from the N-th sweep table in FILE
//! (default the first) instead of running anything: for a table merged from several calls
//! (`tools/pareto.py`), e.g. `--chart-from docs/accuracy.md@2 --out docs/figures` and a rename.

use clap::Parser;
use shoal::sweep::{chart_from_table, run_sweep, SweepOptions};
use std::path::PathBuf;

#[derive(Parser, Debug)]
struct Args {
    /// Output folder.
    #[arg(long, default_value = "out/speed_vs_error")]
    out: PathBuf,
    /// Swimmer B starts per configuration (the first N of the paper's 40).
    #[arg(long, default_value_t = 40)]
    starts: usize,
    /// Simulated time of each Swimmer B run, s.
    #[arg(long, default_value_t = 90.0)]
    b_duration: f64,
    /// Simulated time of each gait run, s (rates over the time after 0.7 s).
    #[arg(long, default_value_t = 5.0)]
    gait_duration: f64,
    /// Run only this sweep (env, dt, radius or floor); the reference is always run.
    #[arg(long)]
    only: Option<String>,
    /// Only the configurations whose folder name contains one of these (comma-separated,
    /// e.g. `open_reach0.25,mobile_reach1.5`); the reference is always run.
    #[arg(long, value_delimiter = ',')]
    configs: Vec<String>,
    /// An existing `shoal run` output folder of scenarios/tank_swimmer_b.ron with the same
    /// starts and duration, used as the reference B set instead of running it.
    #[arg(long)]
    reference: Option<PathBuf>,
    /// Worker threads (runs in parallel).
    #[arg(long, default_value_t = 2)]
    threads: usize,
    /// Steps timed per block for the cost column (0: cost from the runs).
    #[arg(long, default_value_t = 1000)]
    cost_steps: u64,
    /// Only draw the chart of the N-th sweep table in FILE (`FILE@N`, default the first).
    #[arg(long, value_name = "FILE[@N]")]
    chart_from: Option<String>,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a = Args::parse();
    if let Some(spec) = &a.chart_from {
        let (path, nth) = match spec.rsplit_once('@') {
            Some((p, n)) => (
                p,
                n.parse()
                    .map_err(|_| format!("--chart-from {spec}: `{n}` is not a table number"))?,
            ),
            None => (spec.as_str(), 1),
        };
        let text =
            std::fs::read_to_string(path).map_err(|e| format!("--chart-from {path}: {e}"))?;
        let chart =
            chart_from_table(&text, nth).map_err(|e| format!("--chart-from {spec}: {e}"))?;
        std::fs::create_dir_all(&a.out)?;
        let png = a.out.join("speed_vs_error.png");
        shoal::render::save_png(&chart, &png)?;
        println!("wrote {}", png.display());
        return Ok(());
    }
    let table = run_sweep(&SweepOptions {
        out: a.out,
        starts: a.starts,
        b_duration: a.b_duration,
        gait_duration: a.gait_duration,
        only: a.only,
        configs: a.configs,
        reference: a.reference,
        threads: a.threads,
        cost_steps: a.cost_steps,
        progress: true,
    })?;
    println!("{table}");
    Ok(())
}
