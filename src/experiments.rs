//! Helpers shared by the examples that reproduce the paper's runs: run one configured swimmer
//! in one environment, stream its trajectory to CSV, and summarise it as a table row.

use glam::Vec2;
use shoal_env::{
    run_recorded, DragDef, DragEnvironment, EnvResult, Environment, NoFluid, Recorder, RunSummary,
    Simulation, StepSettings, SwimmerSpec, Tank, TankDef,
};
use std::path::Path;

/// Which environment a run uses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EnvChoice {
    /// Walled tank of this side, m, centred on the origin.
    Tank(f32),
    /// Sfakiotakis–Tsakiris drag.
    Drag,
    /// No fluid.
    NoFluid,
}

impl EnvChoice {
    /// Builds the environment.
    pub fn build(self) -> EnvResult<Box<dyn Environment>> {
        Ok(match self {
            EnvChoice::Tank(side) => Box::new(Tank::new(TankDef {
                side,
                ..TankDef::default()
            })?),
            EnvChoice::Drag => Box::new(DragEnvironment::new(DragDef::default())),
            EnvChoice::NoFluid => Box::new(NoFluid),
        })
    }

    /// Short label.
    pub fn label(self) -> String {
        match self {
            EnvChoice::Tank(side) => format!("tank {side} m"),
            EnvChoice::Drag => "drag".into(),
            EnvChoice::NoFluid => "no fluid".into(),
        }
    }
}

/// One named run of the motion analysis.
#[derive(Clone, Debug)]
pub struct GaitRun {
    /// Name (also the CSV file stem).
    pub name: String,
    /// Swimmer and controller.
    pub spec: SwimmerSpec,
    /// Environment.
    pub env: EnvChoice,
}

/// Result of a [`GaitRun`]: the summary and rates over the actuated part of the run.
#[derive(Clone, Debug)]
pub struct GaitResult {
    /// The run.
    pub run: GaitRun,
    /// Its summary.
    pub summary: RunSummary,
    /// Displacement along the initial heading over the actuated time, m/s.
    pub forward_speed: f32,
    /// Heading change over the actuated time, rad/s (left turns positive).
    pub turning_rate: f32,
}

/// Runs `run` from the origin heading +x (source far away, so sensors play no part) for
/// `duration` s, writing `out/NAME.csv`. Rates are taken over the time after `start_time` s.
pub fn run_gait(
    run: &GaitRun,
    duration: f64,
    start_time: f64,
    out: &Path,
) -> EnvResult<GaitResult> {
    let settings = StepSettings::default();
    let mut sim = Simulation::new(
        &run.spec,
        Vec2::ZERO,
        0.0,
        run.env.build()?,
        Vec2::new(1.0e3, 0.0),
        settings,
    )?;
    let mut recorder = Recorder::new(10)?.with_csv(out.join(format!("{}.csv", run.name)))?;
    let steps = (duration / settings.dt as f64).round() as u64;
    let summary = run_recorded(&mut sim, steps, &mut recorder, |_| {})?;
    let active = (duration - start_time).max(settings.dt as f64) as f32;
    let at_start = recorder
        .samples()
        .iter()
        .find(|s| s.time >= start_time - 1e-9)
        .copied()
        .unwrap_or(recorder.samples()[0]);
    let heading0 = Vec2::new(summary.start_heading.cos(), summary.start_heading.sin());
    Ok(GaitResult {
        run: run.clone(),
        forward_speed: (summary.final_center - at_start.pose.center).dot(heading0) / active,
        turning_rate: (summary.final_heading - at_start.pose.heading) / active,
        summary,
    })
}

/// A Markdown table of gait results.
pub fn gait_table(results: &[GaitResult]) -> String {
    let mut s = String::from(
        "| run | environment | net displacement (m) | forward speed (m/s) | turning rate (rad/s) | wall (s) |\n|---|---|---|---|---|---|\n",
    );
    for r in results {
        s += &format!(
            "| {} | {} | {:.3} | {:.3} | {:.3} | {:.1} |\n",
            r.run.name,
            r.run.env.label(),
            r.summary.displacement,
            r.forward_speed,
            r.turning_rate,
            r.summary.wall_s
        );
    }
    s
}
