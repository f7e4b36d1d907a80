//! The main job: Swimmer B in the paper's 20 m tank of two overlapping water groups, from a
//! seeded random start in the 16 m square centred on the source, for 90 s: the first run of
//! `scenarios/tank_swimmer_b.ron`, with its seed, duration, tank side and sample interval
//! replaced by the flags.
//!
//! `cargo run --release --example tank_swimmer_b -- [--duration 90] [--out out/tank_swimmer_b] [--seed 1]`
//!
//! Writes `OUT/trajectory.csv` (streamed as it runs) and `OUT/summary.json`, and prints the
//! distance to the source at the start and the end.

use clap::Parser;
use indicatif::{ProgressBar, ProgressStyle};
use shoal::env::{run_recorded, EnvironmentDef, Recorder, Scenario};
use shoal::frames::FrameRecorder;
use shoal::render::{ParticleColouring, RenderStyle};
use std::path::PathBuf;

const SCENARIO: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/tank_swimmer_b.ron");

#[derive(Parser, Debug)]
struct Args {
    /// Simulated time, s.
    #[arg(long, default_value_t = 90.0)]
    duration: f64,
    /// Output folder.
    #[arg(long, default_value = "out/tank_swimmer_b")]
    out: PathBuf,
    /// Seed of the random start.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Tank side, m.
    #[arg(long, default_value_t = 20.0)]
    side: f32,
    /// Worker threads for the fluid (results do not depend on it).
    #[arg(long, default_value_t = 2)]
    threads: usize,
    /// Seconds between recorded samples.
    #[arg(long, default_value_t = 0.05)]
    record_every: f64,
    /// Also write PNG frames (and DIR/animation.gif) of the swimmer and its water here.
    #[arg(long)]
    frames: Option<PathBuf>,
    /// Steps between frames.
    #[arg(long, default_value_t = 40)]
    frame_every: u64,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads)
        .build_global()?;
    let mut scenario = Scenario::load(SCENARIO)?;
    scenario.seed = args.seed;
    scenario.duration = args.duration;
    scenario.record_interval = args.record_every;
    if let EnvironmentDef::Tank(tank) = &mut scenario.environment {
        tank.side = args.side;
    }
    let scenario = scenario.with_runs(1)?;
    let start = scenario.starts()[0];
    let mut sim = scenario.simulation(0)?;
    std::fs::create_dir_all(&args.out)?;
    let mut recorder = Recorder::new(scenario.record_interval_steps())?
        .with_csv(args.out.join("trajectory.csv"))?;
    let steps = scenario.steps();
    println!(
        "Swimmer B, {} m tank ({} particles), start ({:.2}, {:.2}) heading {:.2} rad, {} s",
        args.side,
        sim.sample().particles,
        start.center.x,
        start.center.y,
        start.heading,
        args.duration
    );
    let bar = ProgressBar::new(steps);
    bar.set_style(ProgressStyle::with_template(
        "{bar:40} {pos}/{len} steps  {elapsed_precise} elapsed, eta {eta}",
    )?);
    let mut frames = match &args.frames {
        Some(dir) => {
            // Particles coloured by speed: the swimmer's wake moves at up to a few m/s.
            let style = RenderStyle {
                colouring: ParticleColouring::BySpeed { max_speed: 2.0 },
                ..RenderStyle::default()
            };
            Some(FrameRecorder::new(
                dir,
                args.frame_every,
                12.0,
                (600, 600),
                style,
                true,
            )?)
        }
        None => None,
    };
    let mut frame_error = None;
    let summary = run_recorded(&mut sim, steps, &mut recorder, |i, sim| {
        if i % 100 == 0 {
            bar.set_position(i);
        }
        if let Some(f) = &mut frames {
            if let Err(e) = f.observe(sim) {
                frame_error.get_or_insert(e);
            }
        }
    })?;
    bar.finish_and_clear();
    if let Some(e) = frame_error {
        return Err(e.into());
    }
    if let Some(f) = frames {
        let n = f.frames_written();
        f.finish()?;
        println!("{n} frames in {}", args.frames.as_ref().unwrap().display());
    }
    std::fs::write(
        args.out.join("summary.json"),
        serde_json::to_string_pretty(&summary)?,
    )?;
    println!(
        "distance to source: start {:.2} m, end {:.2} m (closest {:.2} m); path {:.1} m",
        summary.initial_distance_to_source,
        summary.final_distance_to_source,
        summary.min_distance_to_source,
        summary.path_length
    );
    println!(
        "{} steps in {:.1} s wall ({:.2} ms/step); trajectory in {}",
        summary.steps,
        summary.wall_s,
        1e3 * summary.wall_s / summary.steps as f64,
        args.out.join("trajectory.csv").display()
    );
    Ok(())
}
