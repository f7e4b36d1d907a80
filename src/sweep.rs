//! Speed against error: how much accuracy each cheaper configuration gives up against the
//! reference, the paper's 20 m tank at its settings (r = 0.125 m, dt = 1 ms, liquidfun's
//! per-step rules).
//!
//! Run from the command line with `cargo run --release --example speed_vs_error -- [--out
//! out/speed_vs_error] [--starts 40] [--b-duration 90] [--gait-duration 5] [--only
//! env|dt|radius|floor] [--reference DIR] [--threads 2]`, or in code with [`run_sweep`].
//!
//! Sweeps (each configuration differs from the reference in one thing):
//! * `env`: the tank at 10, 14 and 20 m, open water (the default reduced environment) at reach
//!   0.25 (its default), 0.5 and 1.0 body lengths, the paper's cloud at reach 0.25 (its
//!   default), 0.33, 0.75 and 1.5, the mobile tank at reach 0.75, 1.5 (its default) and 2.5,
//!   drag;
//! * `dt`: 0.5 and 2 ms, each with liquidfun's per-step rules and with the dt-consistent
//!   scaling (`TimeScaling::PAPER`; at 1 ms both are the reference fluid, bit for bit; at 2 ms
//!   the scaling refuses the step, the reference fluid being unstable there — a FAILED row),
//!   and 2 ms with the fluid in two 1 ms particle sub-steps — Swimmer B and the gaits in the
//!   default reduced environment (open water), the gaits also in the 20 m tank;
//! * `radius`: r = 0.1 and 0.15 m (0.125 is the reference) — B and the gaits in open water,
//!   the gaits also in the tank. Stride, particle mass and velocity limit follow from the
//!   diameter as in liquidfun; nothing else is changed (so the fluid's stiffness in physical
//!   time, ∝ d/dt², changes with the radius too: that is part of what is measured);
//! * `floor`: open water and the paper's cloud, each also in liquidfun's contact order — the
//!   same fluid as the parallel solver's up to float rounding, so the differences of each pair
//!   are the chaos floor below which no error means anything (reported under the table).
//!
//! `configs` (`--configs a,b`) keeps only the configurations whose folder name contains one of
//! the given strings (the reference is always run), to run a few of them at more starts.
//!
//! Per configuration: wall time per simulated second (mean over its runs, each run on one
//! worker of a `--threads` pool, so concurrent runs share the machine), the forward speed of
//! the synchronous gait and the turning rate of the 90° right-lead gait (open loop, from rest,
//! rates after the 0.7 s unactuated start) and their errors against the reference's, and the
//! mean distance between Swimmer B's endpoints and the reference's over the same `--starts`
//! starts (the paper's 16 m square, seed 1). B needs the whole start square inside the
//! water, so the 10 and 14 m tanks run the gaits only.
//!
//! Output: `OUT/<config>/` per configuration (B runs via `shoal::runner::run_set`, gait
//! results as JSON: an interrupted sweep resumes where it stopped), `OUT/speed_vs_error.md`
//! and `OUT/speed_vs_error.png` (error against cost, Pareto front marked). Configurations that
//! fail (unstable, non-finite) are listed as FAILED rows with the error.

use crate::env::{
    DragDef, EnvironmentDef, MobileTankDef, OpenWaterDef, ParticleCloudDef, Scenario, StepSettings,
    TankDef, WaterDef,
};
use crate::experiments::{gait_rates, open_loop_gait};
use crate::particles::{SolverMode, TimeScaling};
use crate::render::figures::{tile, ScatterFigure, ScatterPoint};
use crate::render::{save_png, Pixmap, Rgba};
use crate::runner::{run_set, SetOptions, SetSummary};
use crate::sets::endpoint_divergence;
use crate::swimmers::StrokeShape;
use serde::{Deserialize, Serialize};
use std::f32::consts::FRAC_PI_2;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// What to sweep and where; the defaults are the full sweep.
#[derive(Clone, Debug)]
pub struct SweepOptions {
    /// Output folder.
    pub out: PathBuf,
    /// Swimmer B starts per configuration (the first N of the paper's 40).
    pub starts: usize,
    /// Simulated time of each Swimmer B run, s.
    pub b_duration: f64,
    /// Simulated time of each gait run, s (rates over the time after 0.7 s).
    pub gait_duration: f64,
    /// Run only this sweep (env, dt, radius or floor); the reference is always run.
    pub only: Option<String>,
    /// Run only the configurations whose folder name contains one of these (empty: all); the
    /// reference is always run.
    pub configs: Vec<String>,
    /// An existing `shoal run` output folder of scenarios/tank_swimmer_b.ron with the same
    /// starts and duration, used as the reference B set instead of running it.
    pub reference: Option<PathBuf>,
    /// Worker threads (runs in parallel).
    pub threads: usize,
    /// Steps timed per block for the cost column: the synchronous gait from the origin, after
    /// its 0.7 s start, alone on one thread, the median of three consecutive blocks (the
    /// sweep's runs share the cores, so their own wall times depend on what ran beside them).
    /// 0: cost from the runs.
    pub cost_steps: u64,
    /// Show progress bars of the B sets (with the `cli` feature).
    pub progress: bool,
}

impl Default for SweepOptions {
    fn default() -> Self {
        SweepOptions {
            out: PathBuf::from("out/speed_vs_error"),
            starts: 40,
            b_duration: 90.0,
            gait_duration: 5.0,
            only: None,
            configs: Vec::new(),
            reference: None,
            threads: 2,
            cost_steps: 1000,
            progress: true,
        }
    }
}

/// The sweeps [`SweepOptions::only`] may name.
pub const SWEEPS: [&str; 4] = ["env", "dt", "radius", "floor"];

/// Wall seconds per simulated second of `config`'s synchronous gait, measured alone on one
/// thread: the median of three blocks of `steps` steps after the 0.7 s unactuated start.
fn measure_cost(config: &Config, steps: u64) -> Result<f64, String> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .map_err(|e| e.to_string())?;
    pool.install(|| {
        let settings = config.settings();
        let spec = open_loop_gait(0.0, 0.0, 90.0, StrokeShape::Sine);
        let env = config.environment().build().map_err(|e| e.to_string())?;
        let mut sim = crate::env::Simulation::new(
            &spec,
            glam::Vec2::ZERO,
            0.0,
            env,
            glam::Vec2::new(1.0e3, 0.0),
            settings,
        )
        .map_err(|e| e.to_string())?;
        let warm_up = (0.7 / settings.dt as f64).round() as u64;
        sim.run(warm_up).map_err(|e| e.to_string())?;
        // Three timed blocks of the continuing run; the median resists a burst of other work.
        let mut blocks = [0.0f64; 3];
        for block in &mut blocks {
            let clock = std::time::Instant::now();
            sim.run(steps).map_err(|e| e.to_string())?;
            *block = clock.elapsed().as_secs_f64() / (steps as f64 * settings.dt as f64);
        }
        blocks.sort_by(f64::total_cmp);
        Ok(blocks[1])
    })
}

/// Where the water is.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    /// Walled tank of this side, m.
    Tank(f32),
    /// Particle cloud of this reach, body lengths.
    Cloud(f32),
    /// Mobile tank of this reach, body lengths.
    Mobile(f32),
    /// Open water of this reach, body lengths.
    Open(f32),
    Drag,
}

/// One configuration.
#[derive(Clone, Debug, PartialEq)]
struct Config {
    sweep: &'static str,
    kind: Kind,
    /// Time step, s.
    dt: f32,
    /// dt-consistent scaling of the fluid's per-step rules.
    physical: bool,
    /// Particle sub-steps per step (`StepSettings.particle_iterations`).
    sub_steps: u32,
    /// Particle radius, m.
    radius: f32,
    /// liquidfun's sequential contact order instead of the parallel solver: the same fluid
    /// with other float rounding, which measures how far chaos alone spreads the results.
    liquidfun_order: bool,
    /// Run Swimmer B's set.
    b: bool,
    /// Run the two gaits.
    gaits: bool,
}

const REFERENCE: Config = Config {
    sweep: "reference",
    kind: Kind::Tank(20.0),
    dt: 0.001,
    physical: false,
    sub_steps: 1,
    radius: 0.125,
    liquidfun_order: false,
    b: true,
    gaits: true,
};

impl Config {
    /// Folder name; also the identity used to merge the same configuration of two sweeps.
    fn key(&self) -> String {
        let env = match self.kind {
            Kind::Tank(s) => format!("tank{s}m"),
            Kind::Cloud(r) => format!("cloud_reach{r}"),
            Kind::Mobile(r) => format!("mobile_reach{r}"),
            Kind::Open(r) => format!("open_reach{r}"),
            Kind::Drag => "drag".into(),
        };
        let rule = if self.physical { "physical" } else { "perstep" };
        let order = if self.liquidfun_order { "_lforder" } else { "" };
        let sub = if self.sub_steps > 1 {
            format!("_sub{}", self.sub_steps)
        } else {
            String::new()
        };
        format!(
            "{env}_dt{}ms{sub}_{rule}_r{}{order}",
            self.dt * 1e3,
            self.radius
        )
    }

    /// The configuration without what only says which runs to do (for merging sweeps).
    fn physics(&self) -> Config {
        Config {
            sweep: "",
            b: false,
            gaits: false,
            ..self.clone()
        }
    }

    fn label(&self) -> String {
        let env = match self.kind {
            Kind::Tank(s) => format!("tank {s} m"),
            Kind::Cloud(r) => format!("cloud, reach {r}"),
            Kind::Mobile(r) => format!("mobile tank, reach {r}"),
            Kind::Open(r) => format!("open water, reach {r}"),
            Kind::Drag => "drag".into(),
        };
        let mut s = env;
        if self.kind != Kind::Drag {
            let rule = if self.physical {
                "dt-consistent"
            } else {
                "per-step"
            };
            let _ = write!(s, ", dt {} ms {rule}, r {} m", self.dt * 1e3, self.radius);
            if self.sub_steps > 1 {
                let _ = write!(s, ", {} particle sub-steps", self.sub_steps);
            }
            if self.liquidfun_order {
                s += ", liquidfun order";
            }
        }
        s
    }

    fn water(&self) -> WaterDef {
        WaterDef {
            radius: self.radius,
            ..WaterDef::default()
        }
    }

    fn environment(&self) -> EnvironmentDef {
        let water = self.water();
        match self.kind {
            Kind::Tank(side) => EnvironmentDef::Tank(TankDef {
                side,
                water,
                ..TankDef::default()
            }),
            Kind::Cloud(reach) => EnvironmentDef::Cloud(ParticleCloudDef {
                reach_body_lengths: reach,
                water,
                ..ParticleCloudDef::default()
            }),
            Kind::Mobile(reach) => EnvironmentDef::MobileTank(MobileTankDef {
                reach_body_lengths: reach,
                water,
                ..MobileTankDef::default()
            }),
            Kind::Open(reach) => EnvironmentDef::OpenWater(OpenWaterDef {
                reach_body_lengths: reach,
                water,
                ..OpenWaterDef::default()
            }),
            Kind::Drag => EnvironmentDef::Drag(DragDef::default()),
        }
    }

    fn settings(&self) -> StepSettings {
        StepSettings {
            dt: self.dt,
            particle_iterations: self.sub_steps,
            particle_mode: if self.liquidfun_order {
                SolverMode::LiquidfunOrder
            } else {
                SolverMode::Parallel
            },
            time_scaling: if self.physical {
                TimeScaling::PAPER
            } else {
                TimeScaling::PerStep
            },
            ..StepSettings::default()
        }
    }
}

fn sweeps() -> Vec<Config> {
    let base = |sweep, kind, b| Config {
        sweep,
        kind,
        b,
        ..REFERENCE
    };
    let mut v = Vec::new();
    for side in [10.0, 14.0] {
        v.push(base("env", Kind::Tank(side), false));
    }
    for reach in [open_reach(), 0.5, 1.0] {
        v.push(base("env", Kind::Open(reach), true));
    }
    for reach in [default_reach(), 0.33, 0.75, 1.5] {
        v.push(base("env", Kind::Cloud(reach), true));
    }
    for reach in [0.75, 1.5, 2.5] {
        v.push(base("env", Kind::Mobile(reach), true));
    }
    v.push(base("env", Kind::Drag, true));
    for (kind, b) in [(Kind::Open(open_reach()), true), (Kind::Tank(20.0), false)] {
        for dt in [0.0005, 0.002] {
            for physical in [false, true] {
                v.push(Config {
                    dt,
                    physical,
                    ..base("dt", kind, b)
                });
            }
        }
        // The rigid bodies at 2 ms, the fluid in two 1 ms sub-steps: the reference fluid.
        v.push(Config {
            dt: 0.002,
            sub_steps: 2,
            ..base("dt", kind, b)
        });
    }
    for (kind, b) in [(Kind::Open(open_reach()), true), (Kind::Tank(20.0), false)] {
        for radius in [0.1, 0.15] {
            v.push(Config {
                radius,
                ..base("radius", kind, b)
            });
        }
    }
    // Open water and the default cloud twice each, differing only in float rounding.
    for kind in [Kind::Open(open_reach()), Kind::Cloud(default_reach())] {
        v.push(base("floor", kind, true));
        v.push(Config {
            liquidfun_order: true,
            ..base("floor", kind, true)
        });
    }
    v
}

/// Open water's default reach, body lengths (`OpenWaterDef::default()`).
fn open_reach() -> f32 {
    OpenWaterDef::default().reach_body_lengths
}

/// The default cloud's reach, body lengths (`ParticleCloudDef::default()`).
fn default_reach() -> f32 {
    ParticleCloudDef::default().reach_body_lengths
}

/// One gait's outcome, kept as `OUT/<config>/gait_<name>.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
enum GaitOutcome {
    Done {
        forward_speed: f32,
        turning_rate: f32,
        wall_s: f64,
        simulated_s: f64,
    },
    Failed(String),
}

/// The two gaits: synchronous forward stroke, and the right side leading by 90°.
const GAITS: [(&str, f32, f32); 2] = [("forward", 0.0, 0.0), ("right_lead", 0.0, FRAC_PI_2)];

fn run_gaits(config: &Config, dir: &Path, opts: &SweepOptions) -> Result<Vec<GaitOutcome>, String> {
    std::fs::create_dir_all(dir).map_err(|e| e.to_string())?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads.max(1))
        .build()
        .map_err(|e| e.to_string())?;
    let outcomes: Vec<GaitOutcome> = pool.install(|| {
        use rayon::prelude::*;
        GAITS
            .par_iter()
            .map(|&(name, left, right)| {
                let path = dir.join(format!("gait_{name}.json"));
                let meta = format!("{}", opts.gait_duration);
                if let Ok(text) = std::fs::read_to_string(&path) {
                    if let Ok((d, o)) = serde_json::from_str::<(String, GaitOutcome)>(&text) {
                        if d == meta {
                            return o;
                        }
                    }
                }
                let spec = open_loop_gait(left, right, 90.0, StrokeShape::Sine);
                let env = config.environment();
                let settings = config.settings();
                let outcome = match gait_rates(&spec, &env, settings, opts.gait_duration, 0.7, None)
                {
                    Ok(r) => GaitOutcome::Done {
                        forward_speed: r.forward_speed,
                        turning_rate: r.turning_rate,
                        wall_s: r.summary.wall_s,
                        simulated_s: r.summary.simulated_s,
                    },
                    Err(e) => GaitOutcome::Failed(e.to_string()),
                };
                let text = serde_json::to_string(&(meta, &outcome)).expect("serialisable");
                if let Err(e) = crate::runner::write_atomic(&path, &text) {
                    eprintln!("{}: {e}", path.display());
                }
                outcome
            })
            .collect()
    });
    Ok(outcomes)
}

/// The base scenario of every B set: scenarios/tank_swimmer_b.ron with the options' starts and
/// duration.
fn base_scenario(opts: &SweepOptions) -> Result<Scenario, Box<dyn std::error::Error>> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/tank_swimmer_b.ron");
    let mut s = Scenario::load(path)?.with_runs(opts.starts)?;
    s.duration = opts.b_duration;
    Ok(s)
}

fn run_b(config: &Config, dir: &Path, opts: &SweepOptions) -> Result<SetSummary, String> {
    let mut scenario = base_scenario(opts).map_err(|e| e.to_string())?;
    scenario.environment = config.environment();
    scenario.step = config.settings();
    scenario.description = format!("speed_vs_error: Swimmer B, {}", config.label());
    let options = SetOptions {
        threads: opts.threads,
        progress: opts.progress,
    };
    let report = run_set(&scenario, dir, options).map_err(|e| e.to_string())?;
    report.summary.ok_or_else(|| "no summary".to_string())
}

/// The reference B set from `--reference DIR`, checked against the sweep's starts and
/// duration.
fn load_reference(dir: &Path, opts: &SweepOptions) -> Result<SetSummary, String> {
    let path = dir.join("summary.json");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut summary: SetSummary =
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    let starts = base_scenario(opts).map_err(|e| e.to_string())?.starts();
    summary.runs.retain(|r| r.index < opts.starts);
    for r in &summary.runs {
        let s = &starts[r.index];
        if (r.start.center - s.center).length() > 1e-4 || (r.start.heading - s.heading).abs() > 1e-4
        {
            return Err(format!(
                "{}: run {} has another start",
                dir.display(),
                r.index
            ));
        }
        // Simulated time is summed in f32 steps: 40 s comes out as 40.0000019.
        if (r.summary.simulated_s - opts.b_duration).abs() > 1e-3 {
            return Err(format!(
                "{}: run {} lasted {} s, not --b-duration {}",
                dir.display(),
                r.index,
                r.summary.simulated_s,
                opts.b_duration
            ));
        }
    }
    if summary.runs.len() < opts.starts {
        return Err(format!(
            "{}: {} of {} runs finished",
            dir.display(),
            summary.runs.len(),
            opts.starts
        ));
    }
    Ok(summary)
}

/// What one configuration gave.
#[derive(Clone, Debug, Default)]
struct Row {
    label: String,
    sweeps: Vec<&'static str>,
    /// Wall seconds per simulated second.
    cost: Option<f64>,
    forward: Option<f32>,
    turning: Option<f32>,
    /// Swimmer B's finished runs.
    b: Option<SetSummary>,
    failures: Vec<String>,
}

fn evaluate(config: &Config, opts: &SweepOptions, reference_b: Option<&Path>) -> Row {
    let dir = opts.out.join(config.key());
    let mut row = Row {
        label: config.label(),
        sweeps: vec![config.sweep],
        ..Row::default()
    };
    let (mut wall, mut sim) = (0.0, 0.0);
    if config.gaits {
        match run_gaits(config, &dir, opts) {
            Ok(outcomes) => {
                for (o, (name, ..)) in outcomes.iter().zip(GAITS) {
                    match o {
                        GaitOutcome::Done {
                            forward_speed,
                            turning_rate,
                            wall_s,
                            simulated_s,
                        } => {
                            if name == "forward" {
                                row.forward = Some(*forward_speed);
                            } else {
                                row.turning = Some(*turning_rate);
                            }
                            wall += wall_s;
                            sim += simulated_s;
                        }
                        GaitOutcome::Failed(e) => row.failures.push(format!("gait {name}: {e}")),
                    }
                }
            }
            Err(e) => row.failures.push(format!("gaits: {e}")),
        }
    }
    if config.b {
        let set = match reference_b {
            Some(d) => load_reference(d, opts),
            None => run_b(config, &dir.join("b"), opts),
        };
        match set {
            Ok(s) => {
                if reference_b.is_none() {
                    for r in &s.runs {
                        wall += r.summary.wall_s;
                        sim += r.summary.simulated_s;
                    }
                }
                row.b = Some(s);
            }
            Err(e) => row.failures.push(format!("Swimmer B: {e}")),
        }
    }
    if opts.cost_steps > 0 {
        if row.failures.is_empty() {
            match measure_cost(config, opts.cost_steps) {
                Ok(c) => row.cost = Some(c),
                Err(e) => row.failures.push(format!("cost: {e}")),
            }
        }
    } else if sim > 0.0 {
        row.cost = Some(wall / sim);
    }
    row
}

/// Mean distance between the endpoints of matching runs, m, and how many matched.
fn endpoint_error(row: &Row, reference: &Row) -> Option<(f64, usize)> {
    let d = endpoint_divergence(row.b.as_ref()?, reference.b.as_ref()?);
    let n = d.len();
    (n > 0).then(|| (d.iter().map(|&(_, x)| x as f64).sum::<f64>() / n as f64, n))
}

fn fmt_opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("—".into(), |x| format!("{x:.digits$}"))
}

/// Runs the sweep into `opts.out` (resuming what an earlier call finished), writes
/// `speed_vs_error.md` and `speed_vs_error.png` there, and returns the table.
pub fn run_sweep(opts: &SweepOptions) -> Result<String, Box<dyn std::error::Error>> {
    if let Some(only) = &opts.only {
        if !SWEEPS.contains(&only.as_str()) {
            return Err(format!("--only {only}: expected env, dt, radius or floor").into());
        }
    }
    std::fs::create_dir_all(&opts.out)?;
    let (configs, sweeps_of) = selected(opts);
    let mut rows = Vec::new();
    for (i, (config, sweeps)) in configs.iter().zip(&sweeps_of).enumerate() {
        eprintln!("[{}/{}] {}", i + 1, configs.len(), config.label());
        let reference_b = (i == 0).then_some(opts.reference.as_deref()).flatten();
        let mut row = evaluate(config, opts, reference_b);
        row.sweeps = sweeps.clone();
        for f in &row.failures {
            eprintln!("  FAILED {f}");
        }
        rows.push((config.clone(), row));
    }
    let table = markdown(&rows, opts);
    std::fs::write(opts.out.join("speed_vs_error.md"), &table)?;
    let png = opts.out.join("speed_vs_error.png");
    save_png(&chart(&scores(&rows))?, &png)?;
    eprintln!(
        "wrote {} and {}",
        opts.out.join("speed_vs_error.md").display(),
        png.display()
    );
    Ok(table)
}

/// The configurations `opts` selects, the reference first, each with the sweeps that hold it
/// (merged when two sweeps hold the same one).
fn selected(opts: &SweepOptions) -> (Vec<Config>, Vec<Vec<&'static str>>) {
    let mut configs: Vec<Config> = vec![REFERENCE];
    let mut sweeps_of: Vec<Vec<&'static str>> = vec![vec!["reference"]];
    for c in sweeps() {
        if opts.only.as_deref().is_some_and(|o| o != c.sweep) {
            continue;
        }
        if !opts.configs.is_empty() && !opts.configs.iter().any(|k| c.key().contains(k.as_str())) {
            continue;
        }
        match configs.iter().position(|k| k.key() == c.key()) {
            Some(i) => {
                assert_eq!(
                    configs[i].physics(),
                    c.physics(),
                    "two configurations, one key"
                );
                configs[i].b |= c.b;
                configs[i].gaits |= c.gaits;
                sweeps_of[i].push(c.sweep);
            }
            None => {
                configs.push(c.clone());
                sweeps_of.push(vec![c.sweep]);
            }
        }
    }
    (configs, sweeps_of)
}

/// Cost and errors of every row against the reference (row 0): (cost, B endpoint error,
/// |forward speed error|, |turning rate error|).
type Scores = (Option<f64>, Option<f64>, Option<f64>, Option<f64>);

fn scores(rows: &[(Config, Row)]) -> Vec<Scores> {
    let reference = &rows[0].1;
    rows.iter()
        .map(|(_, r)| {
            let b = endpoint_error(r, reference).map(|(e, _)| e);
            let fwd = r
                .forward
                .zip(reference.forward)
                .map(|(a, b)| (a - b).abs() as f64);
            let turn = r
                .turning
                .zip(reference.turning)
                .map(|(a, b)| (a - b).abs() as f64);
            (r.cost, b, fwd, turn)
        })
        .collect()
}

fn markdown(rows: &[(Config, Row)], opts: &SweepOptions) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Speed against error\n\nReference: row 1 (the 20 m tank, dt 1 ms, liquidfun's per-step rules, r 0.125 m){}.\n\
         Swimmer B: {} starts of scenarios/tank_swimmer_b.ron (seed 1), {} s; gaits: {} s from rest, rates after 0.7 s.\n\
         Cost: wall seconds per simulated second, {}.\n\
         Errors: |value − reference value|; B: mean distance between endpoints of the same start.\n\
         The dt and radius sweeps run Swimmer B and the gaits in open water (reach {}), the gaits also in the 20 m tank; the 10 and 14 m tanks run the gaits only.\n",
        opts.reference
            .as_ref()
            .map_or(String::new(), |d| format!("; its B set from {}", d.display())),
        opts.starts,
        opts.b_duration,
        opts.gait_duration,
        if opts.cost_steps > 0 {
            format!(
                "of the synchronous gait from the origin, the median of three blocks of {} steps after its 0.7 s start, each configuration alone on one thread",
                opts.cost_steps
            )
        } else {
            format!("mean over the configuration's runs, {} runs at a time", opts.threads)
        },
        open_reach(),
    );
    s += TABLE_HEADER;
    s += " forward speed (m/s) | error | turning rate (rad/s) | error | B endpoint error (m) | B runs | status |\n";
    s += "|---|---|---|---|---|---|---|---|---|---|---|\n";
    let sc = scores(rows);
    for (i, ((_, r), (cost, b, fwd, turn))) in rows.iter().zip(&sc).enumerate() {
        let status = if r.failures.is_empty() {
            "ok".to_string()
        } else {
            format!("FAILED: {}", r.failures.join("; ").replace('|', "/"))
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            i + 1,
            r.sweeps.join(", "),
            r.label,
            fmt_opt(*cost, 3),
            fmt_opt(r.forward.map(f64::from), 3),
            fmt_opt(*fwd, 3),
            fmt_opt(r.turning.map(f64::from), 3),
            fmt_opt(*turn, 3),
            fmt_opt(*b, 2),
            r.b.as_ref()
                .map_or("—".into(), |b| b.runs.len().to_string()),
            status
        );
    }
    // Each liquidfun-order row against the same configuration in the parallel solver.
    for (b, (c, rb)) in rows
        .iter()
        .enumerate()
        .filter(|(_, (c, _))| c.liquidfun_order)
    {
        let twin = Config {
            liquidfun_order: false,
            ..c.clone()
        }
        .key();
        let Some(a) = rows.iter().position(|(k, _)| k.key() == twin) else {
            continue;
        };
        let ra = &rows[a].1;
        let diff = |x: Option<f32>, y: Option<f32>| {
            fmt_opt(x.zip(y).map(|(x, y)| (x - y).abs() as f64), 3)
        };
        let _ = writeln!(
            s,
            "\nChaos floor of {} (rows {} and {}: the same fluid, parallel vs liquidfun contact order, i.e. float rounding only): \
             B endpoints {} m apart on average, forward speeds {} m/s, turning rates {} rad/s. \
             Errors of this size are not distinguishable from the reference.",
            ra.label,
            a + 1,
            b + 1,
            fmt_opt(endpoint_error(ra, rb).map(|e| e.0), 2),
            diff(ra.forward, rb.forward),
            diff(ra.turning, rb.turning),
        );
    }
    // Row numbers as the table gives them (from 1).
    let rows_of = |front: Vec<usize>| {
        let numbers: Vec<String> = front.iter().map(|i| (i + 1).to_string()).collect();
        numbers.join(", ")
    };
    let _ = writeln!(
        s,
        "\nPareto front (cost against B endpoint error): rows {}.",
        rows_of(pareto(&sc, |x| x.1))
    );
    let _ = writeln!(
        s,
        "Pareto front (cost against forward-speed error): rows {}.",
        rows_of(pareto(&sc, |x| x.2))
    );
    let _ = writeln!(
        s,
        "Pareto front (cost against all three errors at once, rows with B runs): rows {}.",
        rows_of(pareto_joint(&sc))
    );
    s
}

/// Rows with every score that no other such row matches or beats in cost and in all three
/// errors at once (strictly in one), by increasing cost: the settings a user might choose when
/// B's endpoints, the gait's speed and its turn all matter.
fn pareto_joint(sc: &[Scores]) -> Vec<usize> {
    let pts: Vec<(usize, [f64; 4])> = sc
        .iter()
        .enumerate()
        .filter_map(|(i, x)| Some((i, [x.0?, x.1?, x.2?, x.3?])))
        .collect();
    let dominates = |a: &[f64; 4], b: &[f64; 4]| {
        a.iter().zip(b).all(|(x, y)| x <= y) && a.iter().zip(b).any(|(x, y)| x < y)
    };
    let mut front: Vec<(usize, [f64; 4])> = pts
        .iter()
        .copied()
        .filter(|(i, p)| !pts.iter().any(|(j, q)| j != i && dominates(q, p)))
        .collect();
    front.sort_by(|a, b| a.1[0].total_cmp(&b.1[0]));
    front.into_iter().map(|p| p.0).collect()
}

/// Rows no other row beats in both cost and `error` (lower is better), by increasing cost.
fn pareto(sc: &[Scores], error: impl Fn(&Scores) -> Option<f64>) -> Vec<usize> {
    let pts: Vec<(usize, f64, f64)> = sc
        .iter()
        .enumerate()
        .filter_map(|(i, x)| Some((i, x.0?, error(x)?)))
        .collect();
    let mut front: Vec<(usize, f64, f64)> = pts
        .iter()
        .copied()
        .filter(|&(i, c, e)| {
            !pts.iter()
                .any(|&(j, c2, e2)| j != i && c2 <= c && e2 <= e && (c2 < c || e2 < e))
        })
        .collect();
    front.sort_by(|a, b| a.1.total_cmp(&b.1));
    front.into_iter().map(|p| p.0).collect()
}

/// The header of the sweep's table, as [`run_sweep`] writes it.
const TABLE_HEADER: &str = "| # | sweep | configuration | cost (s/s) |";

/// The chart [`run_sweep`] draws, from a sweep table instead of the runs: the `nth` table
/// (from 1) under the sweep's header in `markdown`, for instance one whose rows were merged
/// from several calls (`tools/pareto.py`) and copied into a document. Cells that are not
/// numbers (`—`) leave the point out, as for a failed configuration.
pub fn chart_from_table(markdown: &str, nth: usize) -> Result<Pixmap, Box<dyn std::error::Error>> {
    let sc = table_scores(markdown, nth)?;
    Ok(chart(&sc)?)
}

/// The scores of the rows of the `nth` sweep table in `markdown` (see [`chart_from_table`]):
/// cost, B endpoint error, forward-speed error and turning-rate error, by the table's columns.
fn table_scores(markdown: &str, nth: usize) -> Result<Vec<Scores>, String> {
    let mut lines = markdown.lines();
    let mut found = 0;
    for line in lines.by_ref() {
        if line.starts_with(TABLE_HEADER) {
            found += 1;
            if found == nth {
                break;
            }
        }
    }
    if found < nth || nth == 0 {
        return Err(format!(
            "table {nth}: the text holds {found} sweep table(s) (header `{TABLE_HEADER}`)"
        ));
    }
    let number = |cell: &str| cell.trim().parse::<f64>().ok();
    let mut scores = Vec::new();
    for line in lines.skip(1) {
        let cells: Vec<&str> = line.trim().trim_matches('|').split('|').collect();
        if !line.starts_with('|') || cells.len() < 11 {
            break;
        }
        if number(cells[0]) != Some((scores.len() + 1) as f64) {
            return Err(format!(
                "row {}: expected the number {} in the first column, found `{}`",
                scores.len() + 1,
                scores.len() + 1,
                cells[0].trim()
            ));
        }
        scores.push((
            number(cells[3]),
            number(cells[8]),
            number(cells[5]),
            number(cells[7]),
        ));
    }
    if scores.is_empty() {
        return Err(format!("table {nth} has no rows"));
    }
    Ok(scores)
}

/// Two panels, Swimmer B's endpoint error and the forward-speed error, each against the cost
/// on a log axis, the Pareto front marked; points are labelled with their row number.
fn chart(sc: &[Scores]) -> Result<Pixmap, crate::render::RenderError> {
    let panel = |error: fn(&Scores) -> Option<f64>, title: &str| {
        let front = pareto(sc, error);
        let points: Vec<ScatterPoint> = sc
            .iter()
            .enumerate()
            .filter_map(|(i, x)| {
                Some(ScatterPoint {
                    x: x.0?,
                    y: error(x)?,
                    label: (i + 1).to_string(),
                    marked: front.contains(&i),
                })
            })
            .collect();
        ScatterFigure {
            title: Some(title.to_string()),
            x_label: "wall s per simulated s (log)".into(),
            ..ScatterFigure::default()
        }
        .draw(&points)
    };
    let panels = [
        panel(|x| x.1, "Swimmer B endpoint error (m)")?,
        panel(|x| x.2, "forward-speed error (m/s)")?,
    ];
    tile(&panels, 2, 0, Rgba::WHITE)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn keys(opts: &SweepOptions) -> Vec<String> {
        selected(opts).0.iter().map(Config::key).collect()
    }

    #[test]
    fn a_table_read_back_gives_the_fronts_its_document_states() {
        // docs/accuracy.md's 40 x 90 s table (the second sweep table there) was merged from
        // several calls; the fronts its text states must be the ones its numbers give, and the
        // chart drawn from it must be its chart.
        let doc = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/accuracy.md"));
        let sc = table_scores(doc, 2).unwrap();
        assert_eq!(sc.len(), 30);
        let rows = |front: Vec<usize>| front.iter().map(|i| i + 1).collect::<Vec<_>>();
        assert_eq!(
            rows(pareto(&sc, |x| x.1)),
            [14, 4, 12, 1],
            "B endpoint error"
        );
        assert_eq!(rows(pareto(&sc, |x| x.2)), [14, 17, 19, 1], "forward speed");
        assert_eq!(
            rows(pareto_joint(&sc)),
            [14, 17, 26, 19, 4, 29, 12, 13, 1],
            "all three"
        );
        assert!(doc.contains(
            "Pareto fronts: **B endpoint error rows 14, 4, 12, 1**; forward-speed error rows 14, 17, 19, 1;\n\
             all three errors at once rows 14, 17, 26, 19, 4, 29, 12, 13, 1."
        ));
        // Row 18 failed: no point. Row 4 is open water's default.
        assert_eq!(sc[17], (None, None, None, None));
        assert_eq!(sc[3], (Some(0.073), Some(0.42), Some(0.018), Some(0.016)));
        assert!(chart_from_table(doc, 2).is_ok());
        assert!(table_scores(doc, 3).is_err(), "only two sweep tables");
        assert!(table_scores("no table", 1).is_err());
    }

    #[test]
    fn configs_filter_keeps_the_reference_and_the_matching_configurations() {
        let opts = SweepOptions {
            configs: vec!["open_reach0.25_dt1ms_perstep_r0.125".into()],
            ..SweepOptions::default()
        };
        let (configs, sweeps) = selected(&opts);
        let k: Vec<String> = configs.iter().map(Config::key).collect();
        assert_eq!(
            k,
            [
                "tank20m_dt1ms_perstep_r0.125",
                "open_reach0.25_dt1ms_perstep_r0.125",
                "open_reach0.25_dt1ms_perstep_r0.125_lforder",
            ]
        );
        // The default open water is in the env and floor sweeps, merged into one row.
        assert_eq!(sweeps[1], ["env", "floor"]);
        assert!(configs[1].b && configs[1].gaits);
    }

    #[test]
    fn every_liquidfun_order_row_has_its_parallel_twin() {
        let all = keys(&SweepOptions::default());
        let (configs, _) = selected(&SweepOptions::default());
        let twins: Vec<String> = configs
            .iter()
            .filter(|c| c.liquidfun_order)
            .map(|c| {
                Config {
                    liquidfun_order: false,
                    ..c.clone()
                }
                .key()
            })
            .collect();
        assert_eq!(twins.len(), 2, "open water and the cloud");
        for t in twins {
            assert!(all.contains(&t), "{t} missing");
        }
        // No two configurations share a folder.
        let mut unique = all.clone();
        unique.sort();
        unique.dedup();
        assert_eq!(unique.len(), all.len());
    }

    #[test]
    fn only_keeps_one_sweep_and_the_reference() {
        let opts = SweepOptions {
            only: Some("floor".into()),
            ..SweepOptions::default()
        };
        assert_eq!(keys(&opts).len(), 5, "reference, two pairs");
    }
}
