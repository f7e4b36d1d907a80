//! The jet-propelled swimmer in the particle environments (the paper's Figures 8, 9 and 16):
//! straight travel (both chambers) and turns (one chamber) in the 20 m tank, the particle
//! cloud, the mobile tank, open water (the default reduced environment) and a 40 m tank (the
//! reference for the jet's speed: in the 20 m tank the straight run meets the wall before its
//! speed settles). Prints speed and turning rate per run, each environment's straight speed as
//! a fraction of both tanks', and writes a CSV per run, `table.md` and a trajectory plot per
//! environment (`jet_<environment>.png`).
//!
//! `cargo run --release --example jet_environments -- [--duration 3.7] [--out out/jet_environments]`
//!
//! The default 3 s of strokes (after the 0.7 s unactuated start) is as long as the 20 m tank
//! allows: the swimmer, started at its centre, reaches the wall in about that time.

use clap::Parser;
use shoal::env::SwimmerSpec;
use shoal::env::{EnvironmentDef, MobileTankDef, OpenWaterDef, ParticleCloudDef};
use shoal::experiments::{run_gait_table, tank, GaitResult};
use shoal::render::figures::Run;
use shoal::sets::{plot_runs, read_csv_path};
use shoal::swimmers::jet::{JetController, JetStroke, JetSwimmerDef};
use std::path::PathBuf;

#[derive(Parser, Debug)]
struct Args {
    /// Simulated time per run, s.
    #[arg(long, default_value_t = 3.7)]
    duration: f64,
    /// Output folder.
    #[arg(long, default_value = "out/jet_environments")]
    out: PathBuf,
    /// Unused (the runs are deterministic); accepted for a uniform interface.
    #[arg(long, default_value_t = 0)]
    seed: u64,
}

fn jet(stroke: JetStroke) -> SwimmerSpec {
    SwimmerSpec::Jet {
        body: JetSwimmerDef::default(),
        controller: JetController {
            stroke,
            ..JetController::default()
        },
    }
}

fn find<'a>(results: &'a [GaitResult], name: &str) -> Option<&'a GaitResult> {
    results.iter().find(|r| r.run.name == name)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    let envs = [
        ("tank", tank(20.0)),
        ("cloud", EnvironmentDef::Cloud(ParticleCloudDef::default())),
        (
            "mobile_tank",
            EnvironmentDef::MobileTank(MobileTankDef::default()),
        ),
        (
            "open_water",
            EnvironmentDef::OpenWater(OpenWaterDef::default()),
        ),
        ("tank40", tank(40.0)),
    ];
    let strokes = [
        ("straight", JetStroke::Both),
        ("right_chamber", JetStroke::RightOnly),
        ("left_chamber", JetStroke::LeftOnly),
    ];
    let names: Vec<(String, JetStroke, EnvironmentDef)> = envs
        .iter()
        .flat_map(|(e, env)| {
            strokes
                .iter()
                .map(move |&(s, stroke)| (format!("{s}_{e}"), stroke, env.clone()))
        })
        .collect();
    let runs = names
        .iter()
        .map(|(name, stroke, env)| (name.as_str(), jet(*stroke), env.clone()))
        .collect();
    let results = run_gait_table(runs, args.duration, &args.out)?;
    let mut notes = String::from("\n");
    for (e, _) in &envs {
        let paths = strokes
            .iter()
            .map(|(s, _)| {
                Ok(Run {
                    points: read_csv_path(&args.out.join(format!("{s}_{e}.csv")))?,
                    colour: None,
                })
            })
            .collect::<Result<Vec<_>, shoal::runner::RunnerError>>()?;
        let png = args.out.join(format!("jet_{e}.png"));
        plot_runs(
            &paths,
            glam::Vec2::ZERO,
            &format!("Jet swimmer, {e}: straight, right chamber, left chamber"),
            &png,
        )?;
        notes += &format!("plot: {}\n", png.display());
    }
    let speed = |n: &str| find(&results, n).map_or(f32::NAN, |r| r.forward_speed);
    for e in ["cloud", "mobile_tank", "open_water"] {
        let v = speed(&format!("straight_{e}"));
        notes += &format!(
            "straight speed in the {e} / in the 20 m tank: {:.2}; / in the 40 m tank: {:.2}\n",
            v / speed("straight_tank"),
            v / speed("straight_tank40")
        );
    }
    for (e, _) in &envs {
        let rate =
            |s: &str| find(&results, &format!("{s}_{e}")).map_or(f32::NAN, |r| r.turning_rate);
        notes += &format!(
            "{e}: right chamber turns {} ({:.2} rad/s), left chamber turns {} ({:.2} rad/s), straight {:.2} rad/s\n",
            if rate("right_chamber") > 0.0 { "left" } else { "right" },
            rate("right_chamber"),
            if rate("left_chamber") < 0.0 { "right" } else { "left" },
            rate("left_chamber"),
            rate("straight")
        );
    }
    println!("{notes}");
    let table = std::fs::read_to_string(args.out.join("table.md"))?;
    std::fs::write(args.out.join("table.md"), table + &notes)?;
    Ok(())
}
