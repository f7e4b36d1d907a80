//! Helpers shared by the examples that reproduce the paper's runs: run one configured swimmer
//! in one environment, stream its trajectory to CSV, and summarise it as a table row.

use glam::Vec2;
use rayon::prelude::*;
use shoal_env::TriangleControl;
use shoal_env::{
    run_recorded, EnvResult, EnvironmentDef, Recorder, RunSummary, Sample, Simulation, Start,
    StepSettings, SwimmerSpec, TankDef,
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

/// A short label of `env` for tables ("tank 20 m", "drag", ...).
pub fn env_label(env: &EnvironmentDef) -> String {
    match env {
        EnvironmentDef::Tank(d) => format!("tank {} m", d.side),
        EnvironmentDef::Drag(_) => "drag".into(),
        EnvironmentDef::NoFluid => "no fluid".into(),
        EnvironmentDef::Cloud(_) => "cloud".into(),
        EnvironmentDef::MobileTank(_) => "mobile tank".into(),
        EnvironmentDef::OpenWater(_) => "open water".into(),
    }
}

/// The paper's tank of side `side` (m) centred on the origin, other parameters at defaults.
pub fn tank(side: f32) -> EnvironmentDef {
    EnvironmentDef::Tank(TankDef {
        side,
        ..TankDef::default()
    })
}

/// One named run of the motion analysis.
#[derive(Clone, Debug)]
pub struct GaitRun {
    /// Name (also the CSV file stem).
    pub name: String,
    /// Swimmer and controller.
    pub spec: SwimmerSpec,
    /// Environment.
    pub env: EnvironmentDef,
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
/// `duration` s at the default step settings, writing `out/NAME.csv`. Rates are taken over
/// the time after `start_time` s (as [`gait_rates`]).
pub fn run_gait(
    run: &GaitRun,
    duration: f64,
    start_time: f64,
    out: &Path,
) -> EnvResult<GaitResult> {
    let csv = out.join(format!("{}.csv", run.name));
    let rates = gait_rates(
        &run.spec,
        &run.env,
        StepSettings::default(),
        duration,
        start_time,
        Some(&csv),
    )?;
    Ok(GaitResult {
        run: run.clone(),
        summary: rates.summary,
        forward_speed: rates.forward_speed,
        turning_rate: rates.turning_rate,
    })
}

/// Runs every `(name, spec, environment)` in parallel for `duration` s (rates after the 0.7 s
/// start), prints the table and writes it to `out/table.md` beside the per-run CSVs.
pub fn run_gait_table(
    runs: Vec<(&str, SwimmerSpec, EnvironmentDef)>,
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
            env_label(&r.run.env),
            r.summary.displacement,
            r.forward_speed,
            r.turning_rate,
            r.summary.wall_s
        );
    }
    s
}

/// What [`gait_rates`] measures.
#[derive(Clone, Debug)]
pub struct GaitRates {
    /// The run's summary.
    pub summary: RunSummary,
    /// Displacement along the initial heading over the actuated time, m/s.
    pub forward_speed: f32,
    /// Heading change over the actuated time, rad/s (left turns positive).
    pub turning_rate: f32,
}

/// The rates of an open-loop gait in any environment and stepping: `spec` from the origin
/// heading +x (source far away) in `environment` for `duration` s with `settings`, sampled
/// every 10 ms (streamed to `csv` if given). The forward speed along the initial heading and
/// the turning rate are taken from the first sample at or after `start_time` s to the end.
pub fn gait_rates(
    spec: &SwimmerSpec,
    environment: &EnvironmentDef,
    settings: StepSettings,
    duration: f64,
    start_time: f64,
    csv: Option<&Path>,
) -> EnvResult<GaitRates> {
    let (summary, at_start, _) = run_window(
        spec,
        environment,
        settings,
        Start {
            center: Vec2::ZERO,
            heading: 0.0,
        },
        duration,
        start_time,
        csv,
    )?;
    let (forward_speed, turning_rate) = rates(
        &summary,
        &at_start,
        summary.start_heading,
        duration,
        settings,
    );
    Ok(GaitRates {
        forward_speed,
        turning_rate,
        summary,
    })
}

/// What [`window_rates`] measures over its window.
#[derive(Clone, Copy, Debug)]
pub struct WindowRates {
    /// Displacement along the heading the swimmer has at the window's start, over the window's
    /// length, m/s.
    pub speed: f32,
    /// Heading change over the window's length, rad/s (left turns positive).
    pub turning_rate: f32,
    /// Mean live particle count over the window's samples.
    pub particles: f64,
    /// Wall-clock time of the whole run, s.
    pub wall_s: f64,
}

/// `spec` from `start` (source far away) in `environment` for `duration` s, its speed along
/// the heading it has at `from` s and its turning rate, both over `from` s to the end: the
/// measure of docs/accuracy.md's gait tables, where the first seconds after the pacemaker's
/// start are left out because the swimmer is still accelerating.
pub fn window_rates(
    spec: &SwimmerSpec,
    environment: &EnvironmentDef,
    settings: StepSettings,
    start: Start,
    duration: f64,
    from: f64,
) -> EnvResult<WindowRates> {
    let (summary, at_start, particles) =
        run_window(spec, environment, settings, start, duration, from, None)?;
    let (speed, turning_rate) = rates(
        &summary,
        &at_start,
        at_start.pose.heading,
        duration,
        settings,
    );
    Ok(WindowRates {
        speed,
        turning_rate,
        particles,
        wall_s: summary.wall_s,
    })
}

/// Runs `spec` from `start` for `duration` s, sampling every 10 ms; returns the summary, the
/// first sample at or after `from` s and the mean particle count from there on.
#[allow(clippy::too_many_arguments)]
fn run_window(
    spec: &SwimmerSpec,
    environment: &EnvironmentDef,
    settings: StepSettings,
    start: Start,
    duration: f64,
    from: f64,
    csv: Option<&Path>,
) -> EnvResult<(RunSummary, Sample, f64)> {
    let source = start.center + Vec2::new(1.0e3, 0.0);
    let mut sim = Simulation::new(
        spec,
        start.center,
        start.heading,
        environment.build()?,
        source,
        settings,
    )?;
    let dt = settings.dt as f64;
    let mut recorder = Recorder::new(((0.01 / dt).round() as u64).max(1))?;
    if let Some(path) = csv {
        recorder = recorder.with_csv(path)?;
    }
    let steps = (duration / dt).round() as u64;
    let summary = run_recorded(&mut sim, steps, &mut recorder, |_, _| {})?;
    let samples = recorder.samples();
    let first = samples
        .iter()
        .position(|s| s.time >= from - 1e-9)
        .unwrap_or(0);
    let window = &samples[first..];
    let particles =
        window.iter().map(|s| s.particles as f64).sum::<f64>() / window.len().max(1) as f64;
    Ok((summary, samples[first], particles))
}

/// Speed along `heading` (rad) and turning rate from `at_start` to the run's end, m/s and rad/s.
fn rates(
    summary: &RunSummary,
    at_start: &Sample,
    heading: f32,
    duration: f64,
    settings: StepSettings,
) -> (f32, f32) {
    let active = (duration - at_start.time).max(settings.dt as f64) as f32;
    let along = Vec2::from_angle(heading);
    (
        (summary.final_center - at_start.pose.center).dot(along) / active,
        (summary.final_heading - at_start.pose.heading) / active,
    )
}
