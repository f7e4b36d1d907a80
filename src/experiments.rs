//! Helpers shared by the examples that reproduce the paper's runs: run one configured swimmer
//! in one environment, stream its trajectory to CSV, and summarise it as a table row.

use glam::Vec2;
use rayon::prelude::*;
use shoal_env::TriangleControl;
use shoal_env::{
    run_recorded, DragDef, DragEnvironment, EnvResult, Environment, MobileTank, MobileTankDef,
    NoFluid, ParticleCloud, ParticleCloudDef, Recorder, RunSummary, Simulation, StepSettings,
    SwimmerSpec, Tank, TankDef,
};
use shoal_swimmers::triangle::TriangleSwimmerDef;
use shoal_swimmers::{Pacemaker, SideDrive, StrokeShape};
use std::path::Path;

/// The triangular swimmer with an open-loop gait: 0.5 m strokes on both sides with phases
/// `phase_left`, `phase_right` (rad), at `angular_frequency` (rad/s), of waveform `shape`.
pub fn open_loop_gait(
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

/// Which environment a run uses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EnvChoice {
    /// Walled tank of this side, m, centred on the origin.
    Tank(f32),
    /// Sfakiotakis–Tsakiris drag.
    Drag,
    /// No fluid.
    NoFluid,
    /// The particle cloud at its defaults.
    Cloud,
    /// The mobile tank at its defaults.
    MobileTank,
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
            EnvChoice::Cloud => Box::new(ParticleCloud::new(ParticleCloudDef::default())?),
            EnvChoice::MobileTank => Box::new(MobileTank::new(MobileTankDef::default())?),
        })
    }

    /// Short label.
    pub fn label(self) -> String {
        match self {
            EnvChoice::Tank(side) => format!("tank {side} m"),
            EnvChoice::Drag => "drag".into(),
            EnvChoice::NoFluid => "no fluid".into(),
            EnvChoice::Cloud => "cloud".into(),
            EnvChoice::MobileTank => "mobile tank".into(),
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
    let summary = run_recorded(&mut sim, steps, &mut recorder, |_, _| {})?;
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

/// Runs every `(name, spec, environment)` in parallel for `duration` s (rates after the 0.7 s
/// start), prints the table and writes it to `out/table.md` beside the per-run CSVs.
pub fn run_gait_table(
    runs: Vec<(&str, SwimmerSpec, EnvChoice)>,
    duration: f64,
    out: &Path,
) -> Result<Vec<GaitResult>, Box<dyn std::error::Error>> {
    std::fs::create_dir_all(out)?;
    let runs: Vec<GaitRun> = runs
        .into_iter()
        .map(|(name, spec, env)| GaitRun {
            name: name.into(),
            spec,
            env,
        })
        .collect();
    println!(
        "{} runs of {duration} s (0.7 s unactuated start) ...",
        runs.len()
    );
    let results = runs
        .par_iter()
        .map(|r| run_gait(r, duration, 0.7, out))
        .collect::<Result<Vec<_>, _>>()?;
    let table = gait_table(&results);
    println!("{table}");
    std::fs::write(out.join("table.md"), table)?;
    Ok(results)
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

/// The rates of an open-loop gait in any environment and stepping: `spec` from the origin
/// heading +x (source far away) in `environment` for `duration` s with `settings`; returns
/// the summary, the forward speed along the initial heading (m/s) and the turning rate
/// (rad/s, left positive), both over the time after `start_time` s (as [`run_gait`]).
pub fn gait_rates(
    spec: &SwimmerSpec,
    environment: Box<dyn Environment>,
    settings: StepSettings,
    duration: f64,
    start_time: f64,
) -> EnvResult<(RunSummary, f32, f32)> {
    let source = Vec2::new(1.0e3, 0.0);
    let mut sim = Simulation::new(spec, Vec2::ZERO, 0.0, environment, source, settings)?;
    let dt = settings.dt as f64;
    let mut recorder = Recorder::new(((0.01 / dt).round() as u64).max(1))?;
    let steps = (duration / dt).round() as u64;
    let summary = run_recorded(&mut sim, steps, &mut recorder, |_, _| {})?;
    let samples = recorder.samples();
    let at_start = samples
        .iter()
        .find(|s| s.time >= start_time - 1e-9)
        .copied()
        .unwrap_or(samples[0]);
    let active = (duration - at_start.time).max(dt) as f32;
    let heading0 = Vec2::new(summary.start_heading.cos(), summary.start_heading.sin());
    let forward = (summary.final_center - at_start.pose.center).dot(heading0) / active;
    let turning = (summary.final_heading - at_start.pose.heading) / active;
    Ok((summary, forward, turning))
}
