//! The paper's tank scene (tests/data/liquidfun/README.md): a square of water filled by `--groups`
//! identical groups inside static box walls, no gravity, dt = 1 ms. Prints one `RESULT` line
//! with the same keys as the liquidfun harness.
//!
//! `cargo run --release --example fluid_tank -- --side 20 --groups 2 --warmup 200 --steps 2000 --threads 1 --mode fast`
//!
//! `--search-path avx512|avx2|sse2|portable` picks the contact search (default `auto`, the
//! CPU's best); the `--hash` is the same on every path.

use clap::{Parser, ValueEnum};
use shoal_particles::{scenes, SearchPath, SolverMode};
use std::time::Instant;

#[derive(Clone, Copy, Debug, ValueEnum)]
enum Mode {
    /// Sequential Gauss–Seidel in liquidfun's contact order.
    Liquidfun,
    /// Strip-parallel solver (deterministic for any thread count).
    Fast,
}

#[derive(Parser, Debug)]
struct Args {
    /// Side of the square of water, m.
    #[arg(long, default_value_t = 20.0)]
    side: f32,
    /// Number of identical overlapping groups.
    #[arg(long, default_value_t = 2)]
    groups: usize,
    /// Untimed steps first.
    #[arg(long, default_value_t = 200)]
    warmup: usize,
    /// Timed steps.
    #[arg(long, default_value_t = 2000)]
    steps: usize,
    /// Worker threads.
    #[arg(long, default_value_t = 1)]
    threads: usize,
    /// Print a per-stage time breakdown to stderr.
    #[arg(long)]
    profile: bool,
    /// Solver ordering.
    #[arg(long, value_enum, default_value_t = Mode::Fast)]
    mode: Mode,
    /// Fast mode: keep a second worker spinning through the step's serial gaps
    /// (`ParticleSystemDef::keep_worker_awake`).
    #[arg(long, default_value_t = false, action = clap::ArgAction::Set)]
    keep_worker_awake: bool,
    /// Also print a hash of every particle's position and velocity bits at the end (to check
    /// that a faster build or another thread count gives bit-identical states).
    #[arg(long)]
    hash: bool,
    /// Contact-search implementation: auto, avx512, avx2, sse2 or portable (a path this CPU
    /// lacks is refused).
    #[arg(long, default_value_t = SearchPath::Auto)]
    search_path: SearchPath,
}

/// FNV-1a over the bits of the positions and velocities, in slot order.
fn state_hash(system: &shoal_particles::ParticleSystem) -> u64 {
    let words = system.positions().iter().chain(system.velocities());
    words
        .flat_map(|v| [v.x.to_bits(), v.y.to_bits()])
        .fold(0xcbf2_9ce4_8422_2325, |h: u64, w| {
            (h ^ u64::from(w)).wrapping_mul(0x0100_0000_01b3)
        })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    let mode = match args.mode {
        Mode::Liquidfun => SolverMode::LiquidfunOrder,
        Mode::Fast => SolverMode::Parallel,
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads)
        .build()?;
    let (mut system, mut bodies) = scenes::tank(args.side, args.groups, mode)?;
    system.set_keep_worker_awake(args.keep_worker_awake);
    system.set_search_path(args.search_path)?;
    let dt = 0.001;
    let mut times = Vec::with_capacity(args.steps);
    let mut contacts = 0u64;
    let mut body_contacts = 0u64;
    pool.install(|| -> Result<(), shoal_particles::ParticleError> {
        for _ in 0..args.warmup {
            system.step(dt, &mut bodies)?;
        }
        system.set_profiling(args.profile);
        for _ in 0..args.steps {
            let t0 = Instant::now();
            system.step(dt, &mut bodies)?;
            times.push(t0.elapsed().as_secs_f64() * 1e3);
            contacts += system.contact_count() as u64;
            body_contacts += system.body_contacts().len() as u64;
        }
        Ok(())
    })?;
    if let Some(t) = system.stage_times() {
        let per = |x: f64| x * 1e3 / args.steps.max(1) as f64;
        eprintln!(
            "stages ms/step: sort {:.3} contacts {:.3} weight {:.3} pressure {:.3} damping {:.3} collision+integrate {:.3}",
            per(t.sort), per(t.contacts), per(t.weight), per(t.pressure), per(t.damping), per(t.collision)
        );
    }
    times.sort_by(f64::total_cmp);
    let median = if times.is_empty() {
        0.0
    } else {
        times[times.len() / 2]
    };
    let n = system.len();
    let steps = args.steps.max(1) as f64;
    eprintln!(
        "side={} groups={} threads={} mode={:?} search_path={} mean_body_contacts={:.1} mean_ms={:.4}",
        args.side,
        args.groups,
        args.threads,
        args.mode,
        system.def().search_path.resolve(),
        body_contacts as f64 / steps,
        times.iter().sum::<f64>() / steps
    );
    println!(
        "RESULT particles={n} mean_contacts={:.1} ms_per_step={median:.4} particle_steps_per_s={:.3e}",
        contacts as f64 / steps,
        n as f64 / (median * 1e-3)
    );
    if args.hash {
        println!("STATE_HASH={:016x}", state_hash(&system));
    }
    Ok(())
}
