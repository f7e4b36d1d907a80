//! The main job: Swimmer B in the paper's 20 m tank of two overlapping water groups, from a
//! seeded random start in the 16 m square centred on the source, for 90 s.
//!
//! `cargo run --release --example tank_swimmer_b -- [--duration 90] [--out out/tank_swimmer_b] [--seed 1]`
//!
//! Writes `OUT/trajectory.csv` (streamed as it runs) and `OUT/summary.json`, and prints the
//! distance to the source at the start and the end.

use clap::Parser;
use glam::Vec2;
use indicatif::{ProgressBar, ProgressStyle};
use rand::{Rng, SeedableRng};
use shoal::env::{run_recorded, Recorder, Simulation, StepSettings, SwimmerSpec, Tank, TankDef};
use shoal::frames::FrameRecorder;
use shoal::render::{ParticleColouring, RenderStyle};
use shoal::swimmers::Chemotaxis;
use std::path::PathBuf;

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
    let settings = StepSettings::default();
    let source = Vec2::ZERO;
    // The paper's starts: uniform in the 16 m square centred on the source, any heading.
    let mut rng = rand_pcg::Pcg64::seed_from_u64(args.seed);
    let center = source + Vec2::new(rng.gen_range(-8.0..8.0), rng.gen_range(-8.0..8.0));
    let heading = rng.gen_range(-std::f32::consts::PI..std::f32::consts::PI);

    let tank = Tank::new(TankDef {
        side: args.side,
        center: source,
        ..TankDef::default()
    })?;
    let mut sim = Simulation::new(
        &SwimmerSpec::chemotaxis(Chemotaxis::SwimmerB),
        center,
        heading,
        Box::new(tank),
        source,
        settings,
    )?;
    std::fs::create_dir_all(&args.out)?;
    let every = ((args.record_every / settings.dt as f64).round() as u64).max(1);
    let mut recorder = Recorder::new(every)?.with_csv(args.out.join("trajectory.csv"))?;
    let steps = (args.duration / settings.dt as f64).round() as u64;
    println!(
        "Swimmer B, {} m tank ({} particles), start ({:.2}, {:.2}) heading {:.2} rad, {} s",
        args.side,
        sim.sample().particles,
        center.x,
        center.y,
        heading,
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
