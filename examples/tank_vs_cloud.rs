//! The paper's Figure 13: Swimmer B from the same 40 starts in the 20 m tank and in the
//! particle cloud, 90 s each, with the per-run divergence of their end points; and the same
//! starts in the mobile tank (the paper's next stage), with both moving environments'
//! particle-count bands.
//!
//! `cargo run --release --example tank_vs_cloud` (the tank set is the long one: about
//! 2.5 ms a step per run, so 40 runs of 90 s take over an hour on 2 cores; `--runs 4
//! --duration 20` for a quick look). The sets go to `out/tank_vs_cloud/{tank,cloud,mobile_tank}/`; writes
//! `table.md` and `tank_vs_cloud.png` (tank paths blue, cloud paths orange, as the paper's
//! figure shows the two sets together).

use clap::Parser;
use shoal::render::figures::Run;
use shoal::render::Rgba;
use shoal::sets::{
    endpoint_divergence, outcome, outcome_table, particle_band, plot_runs, read_path, SetArgs,
};
use std::path::PathBuf;

#[derive(Parser, Debug)]
struct Args {
    #[command(flatten)]
    set: SetArgs,
    /// Folder of the cloud set [default: OUT/cloud]; `out/cloud_swimmers/swimmer_b` reuses
    /// `cloud_swimmers`' runs when the duration and runs are the same.
    #[arg(long)]
    cloud_dir: Option<PathBuf>,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    let out = args.set.out_or("out/tank_vs_cloud");
    let cloud_dir = args.cloud_dir.clone().unwrap_or_else(|| out.join("cloud"));
    let tank_dir = out.join("tank");
    let tank = args.set.scenario("tank_swimmer_b")?;
    let cloud = args.set.scenario("cloud_swimmer_b")?;
    let mobile = args.set.scenario("mobile_tank_swimmer_b")?;
    let mobile_dir = out.join("mobile_tank");
    let cloud_summary = args.set.run(&cloud, &cloud_dir)?;
    let tank_summary = args.set.run(&tank, &tank_dir)?;
    let mobile_summary = args.set.run(&mobile, &mobile_dir)?;
    let rows = vec![
        ("Swimmer B, 20 m tank".to_string(), outcome(&tank_summary)),
        ("Swimmer B, cloud".to_string(), outcome(&cloud_summary)),
        (
            "Swimmer B, mobile tank".to_string(),
            outcome(&mobile_summary),
        ),
    ];
    let mut report = outcome_table(&rows);
    for (name, dir, summary) in [
        ("cloud", &cloud_dir, &cloud_summary),
        ("mobile tank", &mobile_dir, &mobile_summary),
    ] {
        if let Some(b) = particle_band(dir, summary)? {
            report += &format!(
                "\nParticle count in the {name} over every recorded sample of every run: {} to {} \
                 (within a run, {:+.1} % to {:+.1} % of its start).\n",
                b.lowest,
                b.highest,
                100.0 * b.largest_fall,
                100.0 * b.largest_rise
            );
        }
    }
    let divergence = endpoint_divergence(&tank_summary, &cloud_summary);
    let mut d: Vec<f32> = divergence.iter().map(|&(_, d)| d).collect();
    d.sort_by(f32::total_cmp);
    if !d.is_empty() {
        let q = |x: f32| d[((d.len() - 1) as f32 * x).round() as usize];
        report += &format!(
            "\nEnd-point divergence, tank vs cloud, over {} shared starts: median {:.2} m, \
             90th percentile {:.2} m, largest {:.2} m.\n",
            d.len(),
            q(0.5),
            q(0.9),
            q(1.0)
        );
        report += "\n| run | divergence (m) | tank final distance (m) | cloud final distance (m) |\n|---|---|---|---|\n";
        for &(i, dist) in &divergence {
            let fin = |s: &shoal::runner::SetSummary| {
                s.runs
                    .iter()
                    .find(|r| r.index == i)
                    .map_or(f32::NAN, |r| r.summary.final_distance_to_source)
            };
            report += &format!(
                "| {i} | {dist:.2} | {:.2} | {:.2} |\n",
                fin(&tank_summary),
                fin(&cloud_summary)
            );
        }
    }
    let mut runs = Vec::new();
    for (dir, summary, colour) in [
        (&tank_dir, &tank_summary, Rgba::rgb(31, 119, 180)),
        (&cloud_dir, &cloud_summary, Rgba::rgb(255, 127, 14)),
    ] {
        for r in &summary.runs {
            runs.push(Run {
                points: read_path(dir, r)?,
                colour: Some(colour),
            });
        }
    }
    let png = out.join("tank_vs_cloud.png");
    plot_runs(
        &runs,
        tank.source,
        "Swimmer B: 20 m tank (blue) and particle cloud (orange)",
        &png,
    )?;
    println!("{report}");
    println!("plot: {}", png.display());
    std::fs::write(out.join("table.md"), &report)?;
    Ok(())
}
