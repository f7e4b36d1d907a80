//! `shoal`: run and check scenario files (documented in docs/cli.md).
//!
//! `shoal run SCENARIO.ron [--out DIR] [--runs N] [--seed S] [--duration SECONDS] [--threads T]`
//! `shoal render SCENARIO.ron --out DIR [--run I] [--every N] [--from T] [--to T] [--mp4]`
//! `shoal validate FILE...`
//! `shoal evaluate GENOMES.jsonl --spec SPEC.ron --out RESULTS.jsonl [--threads T]`
//! `shoal evolve RUN.ron --out DIR [--threads T]`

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
    /// Score genomes (one JSON array or object per line) under an evaluation spec; one JSON
    /// line per genome to --out; an interrupted command resumes where it stopped.
    Evaluate {
        /// The genomes (JSON lines).
        genomes: PathBuf,
        /// The evaluation spec (RON).
        #[arg(long)]
        spec: PathBuf,
        /// The results (JSON lines, appended).
        #[arg(long)]
        out: PathBuf,
        /// Worker threads (one genome per task; results do not depend on it) [default: all cores].
        #[arg(long)]
        threads: Option<usize>,
        /// Genomes per written chunk.
        #[arg(long, default_value_t = 64)]
        chunk: usize,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// Run an evolution run file; a killed run resumes from its last generation.
    Evolve {
        /// The run file (RON).
        run: PathBuf,
        /// Output folder (checkpoint.json, generations.csv, best.ron).
        #[arg(long)]
        out: PathBuf,
        /// Worker threads [default: all cores].
        #[arg(long)]
        threads: Option<usize>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// Check scenario files without running them.
    Validate {
        /// Scenario files (RON).
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
}

fn main() -> ExitCode {
    let cores = || std::thread::available_parallelism().map_or(1, |n| n.get());
    match Cli::parse().command {
        Command::Validate { files } => validate(&files),
        Command::Evaluate {
            genomes,
            spec,
            out,
            threads,
            chunk,
            quiet,
        } => report(
            shoal::evolution::evaluate_file(
                &genomes,
                &spec,
                &out,
                threads.unwrap_or_else(cores),
                chunk,
                !quiet,
            )
            .map(|n| eprintln!("{n} genomes evaluated -> {}", out.display())),
        ),
        Command::Evolve {
            run,
            out,
            threads,
            quiet,
        } => report(
            shoal::evolution::evolve_file(&run, &out, threads.unwrap_or_else(cores), !quiet).map(
                |c| {
                    if let Some((_, e)) = &c.best {
                        eprintln!(
                            "{} generations; best fitness {} -> {}",
                            c.generation,
                            e.fitness,
                            out.join("best.ron").display()
                        );
                    }
                },
            ),
        ),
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

fn report(result: Result<(), Box<dyn std::error::Error>>) -> ExitCode {
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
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
