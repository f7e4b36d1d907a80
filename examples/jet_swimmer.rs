//! The jet-propelled swimmer: straight travel (both chambers) and turns (one chamber), in the
//! tank and under drag, plus a drag run with a stroke that closes faster than it opens. Prints
//! speed and turning rate and writes one CSV trajectory per run.
//!
//! `cargo run --release --example jet_swimmer -- [--duration 10] [--out out/jet_swimmer] [--side 20]
//! [--torque N_M] [--drag-torque N_M] [--mass-scale K] [--only NAME]`

use clap::Parser;
use shoal::env::SwimmerSpec;
use shoal::env::{DragDef, EnvironmentDef};
use shoal::experiments::{run_gait_table, tank};
use shoal::swimmers::jet::{JetController, JetStroke, JetSwimmerDef};
use shoal::swimmers::StrokeShape;
use std::path::PathBuf;

#[derive(Parser, Debug)]
struct Args {
    /// Simulated time per run, s.
    #[arg(long, default_value_t = 10.0)]
    duration: f64,
    /// Output folder.
    #[arg(long, default_value = "out/jet_swimmer")]
    out: PathBuf,
    /// Unused (the runs are deterministic); accepted for a uniform interface.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Tank side, m.
    #[arg(long, default_value_t = 20.0)]
    side: f32,
    /// Run only the runs whose name contains this (e.g. `drag`, `tank`).
    #[arg(long)]
    only: Option<String>,
    /// Chamber motors' torque limit in the tank runs, N m [default: JetSwimmerDef's, 500].
    #[arg(long)]
    torque: Option<f32>,
    /// Chamber motors' torque limit in the drag runs, N m. The drag model resists a chamber
    /// with about 34 ω² N m (ω its rate, rad/s: 10.6 at the sine's peak, twice that for the
    /// fast close), so at 500 N m neither stroke follows its reference and both shrink to the
    /// same torque-limited shape; at 1e5 N m the PI controller tracks both, as the paper's
    /// controller is meant to.
    #[arg(long, default_value_t = 1.0e5)]
    drag_torque: f32,
    /// Multiplies every mass of the swimmer (triangles and vertex circles): inertia's share of
    /// the motion under drag.
    #[arg(long, default_value_t = 1.0)]
    mass_scale: f32,
}

fn jet(stroke: JetStroke, shape: StrokeShape, torque: Option<f32>, mass_scale: f32) -> SwimmerSpec {
    let default = JetSwimmerDef::default();
    SwimmerSpec::Jet {
        body: JetSwimmerDef {
            max_motor_torque: torque.unwrap_or(default.max_motor_torque),
            triangle_mass: default.triangle_mass * mass_scale,
            vertex_density: default.vertex_density * mass_scale,
            ..default
        },
        controller: JetController {
            stroke,
            shape,
            ..JetController::default()
        },
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    let in_tank = || tank(args.side);
    let sine = StrokeShape::Sine;
    // The opening follows shape(45 t): the falling half closes the chambers. A contraction
    // fraction of 0.25 closes three times faster than it opens.
    let fast_close = StrokeShape::Asymmetric {
        contraction_fraction: 0.25,
    };
    let jet_drag = |stroke, shape| jet(stroke, shape, Some(args.drag_torque), args.mass_scale);
    let jet = |stroke, shape| jet(stroke, shape, args.torque, args.mass_scale);
    let mut runs = vec![
        ("straight_tank", jet(JetStroke::Both, sine), in_tank()),
        (
            "right_chamber_tank",
            jet(JetStroke::RightOnly, sine),
            in_tank(),
        ),
        (
            "left_chamber_tank",
            jet(JetStroke::LeftOnly, sine),
            in_tank(),
        ),
        (
            "straight_drag",
            jet_drag(JetStroke::Both, sine),
            EnvironmentDef::Drag(DragDef::default()),
        ),
        (
            "right_chamber_drag",
            jet_drag(JetStroke::RightOnly, sine),
            EnvironmentDef::Drag(DragDef::default()),
        ),
        (
            "fast_close_drag",
            jet_drag(JetStroke::Both, fast_close),
            EnvironmentDef::Drag(DragDef::default()),
        ),
    ];
    if let Some(only) = &args.only {
        runs.retain(|(name, _, _)| name.contains(only.as_str()));
    }
    run_gait_table(runs, args.duration, &args.out)?;
    Ok(())
}
