//! The paper's motion-analysis runs side by side: synchronous strokes at 14.32 Hz and at 1 Hz in
//! the tank and without fluid; anti-phase; a 90-degree phase lead each way in the tank and
//! without fluid; the drag environment with symmetric and asymmetric strokes. Prints a table of
//! net displacement, forward speed and turning rate, and writes one CSV trajectory per run.
//!
//! `cargo run --release --example motion_analysis -- [--duration 10] [--out out/motion_analysis] [--side 20]`

use clap::Parser;
use rayon::prelude::*;
use shoal::env::{SwimmerSpec, TriangleControl};
use shoal::experiments::{gait_table, run_gait, EnvChoice, GaitRun};
use shoal::swimmers::triangle::TriangleSwimmerDef;
use shoal::swimmers::{Pacemaker, SideDrive, StrokeShape};
use std::f32::consts::{FRAC_PI_2, PI, TAU};
use std::path::PathBuf;

#[derive(Parser, Debug)]
struct Args {
    /// Simulated time per run, s.
    #[arg(long, default_value_t = 10.0)]
    duration: f64,
    /// Output folder.
    #[arg(long, default_value = "out/motion_analysis")]
    out: PathBuf,
    /// Unused (the runs are deterministic); accepted for a uniform interface.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Tank side, m.
    #[arg(long, default_value_t = 20.0)]
    side: f32,
}

fn gait(
    phase_left: f32,
    phase_right: f32,
    angular_frequency: f32,
    shape: StrokeShape,
) -> SwimmerSpec {
    SwimmerSpec::Triangle {
        body: TriangleSwimmerDef::default(),
        pacemaker: Pacemaker {
            angular_frequency,
            shape,
            ..Pacemaker::default()
        },
        control: TriangleControl::OpenLoop(SideDrive {
            amplitude_left: 0.5,
            amplitude_right: 0.5,
            phase_left,
            phase_right,
        }),
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    std::fs::create_dir_all(&args.out)?;
    let tank = EnvChoice::Tank(args.side);
    let sine = StrokeShape::Sine;
    let runs = vec![
        ("forward_14hz_tank", gait(0.0, 0.0, 90.0, sine), tank),
        ("forward_1hz_tank", gait(0.0, 0.0, TAU, sine), tank),
        (
            "forward_14hz_no_fluid",
            gait(0.0, 0.0, 90.0, sine),
            EnvChoice::NoFluid,
        ),
        ("anti_phase_tank", gait(0.0, PI, 90.0, sine), tank),
        ("right_leads_tank", gait(0.0, FRAC_PI_2, 90.0, sine), tank),
        ("left_leads_tank", gait(FRAC_PI_2, 0.0, 90.0, sine), tank),
        (
            "right_leads_no_fluid",
            gait(0.0, FRAC_PI_2, 90.0, sine),
            EnvChoice::NoFluid,
        ),
        (
            "left_leads_no_fluid",
            gait(FRAC_PI_2, 0.0, 90.0, sine),
            EnvChoice::NoFluid,
        ),
        (
            "symmetric_drag",
            gait(0.0, 0.0, 90.0, sine),
            EnvChoice::Drag,
        ),
        (
            "slow_contraction_drag",
            gait(
                0.0,
                0.0,
                90.0,
                StrokeShape::Asymmetric {
                    contraction_fraction: 0.75,
                },
            ),
            EnvChoice::Drag,
        ),
        (
            "fast_contraction_drag",
            gait(
                0.0,
                0.0,
                90.0,
                StrokeShape::Asymmetric {
                    contraction_fraction: 0.25,
                },
            ),
            EnvChoice::Drag,
        ),
    ];
    let runs: Vec<GaitRun> = runs
        .into_iter()
        .map(|(name, spec, env)| GaitRun {
            name: name.into(),
            spec,
            env,
        })
        .collect();
    println!(
        "{} runs of {} s (0.7 s unactuated start) ...",
        runs.len(),
        args.duration
    );
    let results = runs
        .par_iter()
        .map(|r| run_gait(r, args.duration, 0.7, &args.out))
        .collect::<Result<Vec<_>, _>>()?;
    let table = gait_table(&results);
    println!("{table}");
    std::fs::write(args.out.join("table.md"), table)?;
    Ok(())
}
