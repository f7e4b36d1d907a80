//! The paper's motion-analysis runs side by side: synchronous strokes at 14.32 Hz and at 1 Hz in
//! the tank and without fluid; anti-phase; a 90-degree phase lead each way in the tank and
//! without fluid; the drag environment with symmetric and asymmetric strokes. Prints a table of
//! net displacement, forward speed and turning rate, and writes one CSV trajectory per run.
//!
//! `cargo run --release --example motion_analysis -- [--duration 10] [--out out/motion_analysis] [--side 20]`

use clap::Parser;
use shoal::env::{DragDef, EnvironmentDef, ParticleCloudDef};
use shoal::experiments::{open_loop_gait, run_gait_table, tank};
use shoal::swimmers::StrokeShape;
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
    /// Run only the runs whose name contains this (e.g. `cloud`, `drag`).
    #[arg(long)]
    only: Option<String>,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    let in_tank = || tank(args.side);
    let cloud = || EnvironmentDef::Cloud(ParticleCloudDef::default());
    let drag = || EnvironmentDef::Drag(DragDef::default());
    let sine = StrokeShape::Sine;
    let mut runs = vec![
        (
            "forward_14hz_tank",
            open_loop_gait(0.0, 0.0, 90.0, sine),
            in_tank(),
        ),
        (
            "forward_1hz_tank",
            open_loop_gait(0.0, 0.0, TAU, sine),
            in_tank(),
        ),
        (
            "forward_14hz_no_fluid",
            open_loop_gait(0.0, 0.0, 90.0, sine),
            EnvironmentDef::NoFluid,
        ),
        (
            "anti_phase_tank",
            open_loop_gait(0.0, PI, 90.0, sine),
            in_tank(),
        ),
        (
            "right_leads_tank",
            open_loop_gait(0.0, FRAC_PI_2, 90.0, sine),
            in_tank(),
        ),
        (
            "left_leads_tank",
            open_loop_gait(FRAC_PI_2, 0.0, 90.0, sine),
            in_tank(),
        ),
        (
            "forward_14hz_cloud",
            open_loop_gait(0.0, 0.0, 90.0, sine),
            cloud(),
        ),
        (
            "right_leads_cloud",
            open_loop_gait(0.0, FRAC_PI_2, 90.0, sine),
            cloud(),
        ),
        (
            "left_leads_cloud",
            open_loop_gait(FRAC_PI_2, 0.0, 90.0, sine),
            cloud(),
        ),
        (
            "right_leads_no_fluid",
            open_loop_gait(0.0, FRAC_PI_2, 90.0, sine),
            EnvironmentDef::NoFluid,
        ),
        (
            "left_leads_no_fluid",
            open_loop_gait(FRAC_PI_2, 0.0, 90.0, sine),
            EnvironmentDef::NoFluid,
        ),
        (
            "symmetric_drag",
            open_loop_gait(0.0, 0.0, 90.0, sine),
            drag(),
        ),
        (
            "slow_contraction_drag",
            open_loop_gait(
                0.0,
                0.0,
                90.0,
                StrokeShape::Asymmetric {
                    contraction_fraction: 0.75,
                },
            ),
            drag(),
        ),
        (
            "fast_contraction_drag",
            open_loop_gait(
                0.0,
                0.0,
                90.0,
                StrokeShape::Asymmetric {
                    contraction_fraction: 0.25,
                },
            ),
            drag(),
        ),
    ];
    if let Some(only) = &args.only {
        runs.retain(|(name, _, _)| name.contains(only.as_str()));
    }
    run_gait_table(runs, args.duration, &args.out)?;
    Ok(())
}
