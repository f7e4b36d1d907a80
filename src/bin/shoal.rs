//! `shoal`: run and check scenario files (documented in docs/cli.md).
//!
//! `shoal run SCENARIO.ron [--out DIR] [--runs N] [--seed S] [--duration SECONDS] [--threads T]`
//! `shoal render SCENARIO.ron --out DIR [--run I] [--every N] [--from T] [--to T] [--mp4]`
//! `shoal validate FILE...`

use clap::{Parser, Subcommand};
use shoal::env::Scenario;
use shoal::runner::{run_set, SetOptions};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser, Debug)]
#[command(
    name = "shoal",
    version,
    about = "Soft-bodied swimmers in particle-based fluids"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run a scenario's set of runs in parallel; an interrupted set resumes where it stopped.
    Run {
        /// The scenario file (RON).
        scenario: PathBuf,
        /// Output folder [default: out/<scenario file name>].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Run the first N runs only (random starts: draw N starts).
        #[arg(long)]
        runs: Option<usize>,
        /// Seed of the random starts, replacing the scenario's.
        #[arg(long)]
        seed: Option<u64>,
        /// Simulated seconds per run, replacing the scenario's.
        #[arg(long)]
        duration: Option<f64>,
        /// Worker threads (one run per task; results do not depend on it) [default: all cores].
        #[arg(long)]
        threads: Option<usize>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// Draw one run of a scenario as PNG frames (and an animated GIF, or an MP4 through ffmpeg).
    Render {
        /// The scenario file (RON).
        scenario: PathBuf,
        /// Output folder for the frames.
        #[arg(long)]
        out: PathBuf,
        /// Which run of the set.
        #[arg(long, default_value_t = 0)]
        run: usize,
        /// Steps between frames.
        #[arg(long, default_value_t = 40)]
        every: u64,
        /// First simulated time drawn, s.
        #[arg(long, default_value_t = 0.0)]
        from: f64,
        /// Last simulated time drawn, s [default: the scenario's duration].
        #[arg(long)]
        to: Option<f64>,
        /// Width of the view, m.
        #[arg(long, default_value_t = 12.0)]
        view: f32,
        /// Image width and height, px.
        #[arg(long, default_value_t = 600)]
        size: u32,
        /// Skip the animated GIF.
        #[arg(long)]
        no_gif: bool,
        /// Also encode an MP4 with ffmpeg.
        #[arg(long)]
        mp4: bool,
    },
    /// Check scenario files without running them.
    Validate {
        /// Scenario files (RON).
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
}

fn main() -> ExitCode {
    match Cli::parse().command {
        Command::Validate { files } => validate(&files),
        Command::Render {
            scenario,
            out,
            run,
            every,
            from,
            to,
            view,
            size,
            no_gif,
            mp4,
        } => {
            let result = (|| -> Result<usize, Box<dyn std::error::Error>> {
                let s = Scenario::load(&scenario)?;
                let opt = shoal::frames::RenderOptions {
                    run,
                    every,
                    from,
                    to: to.unwrap_or(s.duration),
                    view_m: view,
                    pixels: (size, size),
                    gif: !no_gif,
                    mp4,
                };
                shoal::frames::render_scenario(&s, &out, &opt)
            })();
            match result {
                Ok(n) => {
                    eprintln!("{n} frames in {}", out.display());
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::FAILURE
                }
            }
        }
        Command::Run {
            scenario,
            out,
            runs,
            seed,
            duration,
            threads,
            quiet,
        } => {
            let result = (|| -> Result<(), Box<dyn std::error::Error>> {
                let mut s = Scenario::load(&scenario)?;
                if let Some(seed) = seed {
                    s.seed = seed;
                }
                if let Some(d) = duration {
                    s.duration = d;
                }
                if let Some(n) = runs {
                    s = s.with_runs(n)?;
                }
                s.validate()?;
                let out = out.unwrap_or_else(|| {
                    let stem = scenario.file_stem().unwrap_or_default();
                    PathBuf::from("out").join(stem)
                });
                let threads = threads
                    .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
                eprintln!(
                    "{}: {} runs of {} s ({} steps) in {}, {} threads -> {}",
                    scenario.display(),
                    s.run_count(),
                    s.duration,
                    s.steps(),
                    s.environment.name(),
                    threads,
                    out.display()
                );
                let report = run_set(
                    &s,
                    &out,
                    SetOptions {
                        threads,
                        progress: !quiet,
                    },
                )?;
                eprintln!(
                    "{} runs done now, {} kept from before; summary in {}",
                    report.ran.len(),
                    report.kept.len(),
                    out.join("summary.json").display()
                );
                Ok(())
            })();
            match result {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::FAILURE
                }
            }
        }
    }
}

fn validate(files: &[PathBuf]) -> ExitCode {
    let mut ok = true;
    for f in files {
        match Scenario::load(f) {
            Ok(s) => println!(
                "{}: ok ({} run(s) of {} s, {} environment)",
                f.display(),
                s.run_count(),
                s.duration,
                s.environment.name()
            ),
            Err(e) => {
                eprintln!("{e}");
                ok = false;
            }
        }
    }
    if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
