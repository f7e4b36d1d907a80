//! Batch evaluation: a pure function of (genomes, spec, seeds), parallel over genomes.
//!
//! Each genome is decoded, checked as a scenario would be, and run from every start on one
//! rayon task. Results depend only on (genome, spec, seed): not on the thread count nor on the
//! genome's place in the batch (the fluid's own step is bit-identical for any thread count).

use crate::encoding::Encoding;
use crate::error::{invalid, EvolveResult};
use crate::fitness::{Fitness, Measures, FAILED_FITNESS, FLOOR_FITNESS};
use glam::Vec2;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use shoal_env::{
    EnvironmentDef, Scenario, Simulation, Start, Starts, StepSettings, Swimmer, SwimmerSpec,
};
use shoal_rigid::{BodyHandle, JointHandle, World};
use shoal_swimmers::jet::{LEFT, MIDDLE, RIGHT};
use std::time::Instant;

fn default_starts() -> Starts {
    Starts::List(vec![Start {
        center: Vec2::ZERO,
        heading: 0.0,
    }])
}
fn default_duration() -> f64 {
    10.0
}

/// What a wall contact does to a trial. The paper's swimmer drives its nodes at tens of m/s
/// against each other; when a wall stops its front, the actuated sides push the rest off the
/// held front and the swimmer leaves the wall many times faster than it swims (up to 25 m/s
/// for a 1.4 m/s gait, docs/walls.md). Speed gained that way is rigid-body mechanics of the
/// model, not swimming, and an optimiser finds it first: by default a trial ends at the wall.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Walls {
    /// The trial ends at the first wall contact: every measure is taken there, and the
    /// swimmer counts as held at that point for the rest of the duration (its mean distance
    /// to the source, its speed over the whole duration). Nothing after the contact scores.
    #[default]
    EndTrial,
    /// A wall contact fails the evaluation ([`FAILED_FITNESS`]).
    Fail,
    /// Walls are part of the world: the whole run scores, push-offs included.
    Allow,
}

/// How genomes are scored: the encoding, the world, the starts, the duration and the fitness.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvaluationSpec {
    /// How a genome becomes a swimmer.
    pub encoding: Encoding,
    /// The water. `None` (the default): the default reduced environment for each decoded
    /// swimmer ([`EnvironmentDef::reduced_default_for`]): open water, measured to swim like
    /// the 20 m tank at a thirtieth of its cost, or for a jet the stepped mobile tank
    /// (docs/accuracy.md §6).
    #[serde(default)]
    pub environment: Option<EnvironmentDef>,
    /// Gradient source, m.
    #[serde(default)]
    pub source: Vec2,
    /// Starts, one run each per genome (random starts are drawn from the evaluation seed).
    #[serde(default = "default_starts")]
    pub starts: Starts,
    /// Simulated time of each run, s (the pacemaker's unactuated warm-up included).
    #[serde(default = "default_duration")]
    pub duration: f64,
    /// Time step and iterations.
    #[serde(default)]
    pub step: StepSettings,
    /// What is maximised.
    #[serde(default)]
    pub fitness: Fitness,
    /// Seed of the random starts (and the default of every genome's seed).
    #[serde(default)]
    pub seed: u64,
    /// What a wall contact does (environments with walls: the tank, the mobile tank).
    #[serde(default)]
    pub walls: Walls,
}

/// How an evaluation ended.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Status {
    /// Every start ran to the end.
    Ok,
    /// The genome was invalid, or a run failed (unstable, or any other error); the fitness is
    /// [`FAILED_FITNESS`].
    Failed {
        /// Why.
        reason: String,
    },
}

/// The result of one genome.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// Mean fitness over the starts (higher is better), or [`FAILED_FITNESS`].
    pub fitness: f64,
    /// Standard deviation of the per-start fitness (0 for one start).
    pub fitness_std: f64,
    /// Fitness of each start.
    pub per_start: Vec<f64>,
    /// Measures of each start.
    pub measures: Vec<Measures>,
    /// How it ended.
    pub status: Status,
    /// Seed used for the random starts.
    pub seed: u64,
    /// Wall-clock time, s (the only field that varies between identical evaluations).
    pub wall_s: f64,
}

impl Evaluation {
    fn failed(reason: String, seed: u64, wall_s: f64) -> Evaluation {
        Evaluation {
            fitness: FAILED_FITNESS,
            fitness_std: 0.0,
            per_start: vec![],
            measures: vec![],
            status: Status::Failed { reason },
            seed,
            wall_s,
        }
    }

    /// Whether the evaluation failed.
    pub fn is_failed(&self) -> bool {
        matches!(self.status, Status::Failed { .. })
    }
}

impl EvaluationSpec {
    /// Reads an evaluation spec from RON text; `origin` names it in errors.
    pub fn parse(text: &str, origin: &str) -> EvolveResult<EvaluationSpec> {
        let spec: EvaluationSpec = crate::run::ron_options().from_str(text).map_err(|e| {
            crate::error::EvolveError::Parse {
                path: origin.to_string(),
                message: e.to_string(),
            }
        })?;
        spec.validate()?;
        Ok(spec)
    }

    /// Checks the encoding, the fitness and everything a scenario checks (environment, starts,
    /// duration, step), with a placeholder swimmer.
    pub fn validate(&self) -> EvolveResult<()> {
        self.encoding.validate()?;
        self.fitness.validate()?;
        if let Encoding::Ctrnn(c) = &self.encoding {
            // Within f32 rounding: the default 0.01 s is ten of the default 1 ms steps, though
            // 0.01f32 is a hair below 10 × 0.001f32.
            if (c.tau.0 as f64) < 10.0 * self.step.dt as f64 * (1.0 - 1e-6) {
                return Err(invalid(
                    "encoding.tau",
                    c.tau,
                    "lower bound must be at least 10 time steps (forward Euler)",
                ));
            }
        }
        let mut scenario = self.scenario(
            SwimmerSpec::chemotaxis(shoal_swimmers::Chemotaxis::SwimmerA),
            self.seed,
        );
        scenario.description = "evaluation spec check".into();
        scenario.validate()?;
        // A jet's genes reach the scenario's own checks (stroke rate against the step, the
        // water sized from the swimmer): every corner of the bounds box must pass them.
        if let Encoding::Jet(e) = &self.encoding {
            for corner in e.corners() {
                scenario.swimmer = self.encoding.decode(&corner)?;
                scenario.environment = self.environment_for(&scenario.swimmer);
                scenario.validate().map_err(|err| {
                    invalid(
                        "encoding",
                        &corner,
                        format!("bounds give a jet the scenario refuses at this corner: {err}"),
                    )
                })?;
            }
        }
        Ok(())
    }

    /// The environment `swimmer` is scored in: the spec's, or the default reduced environment
    /// for it.
    pub fn environment_for(&self, swimmer: &SwimmerSpec) -> EnvironmentDef {
        self.environment
            .clone()
            .unwrap_or_else(|| EnvironmentDef::reduced_default_for(swimmer))
    }

    /// The environment's short name, or "the reduced default" when the spec names none.
    pub fn environment_name(&self) -> &'static str {
        self.environment
            .as_ref()
            .map_or("the reduced default", |e| e.name())
    }

    /// The scenario of `swimmer` under this spec, with random starts drawn from `seed`: the
    /// runs an evaluation makes, runnable with `shoal run`.
    pub fn scenario(&self, swimmer: SwimmerSpec, seed: u64) -> Scenario {
        Scenario {
            description: "an evaluated genome".into(),
            environment: self.environment_for(&swimmer),
            swimmer,
            source: self.source,
            starts: self.starts.clone(),
            duration: self.duration,
            step: self.step,
            record_interval: 0.05,
            seed,
            limits: Default::default(),
        }
    }
}

/// Evaluates every genome with the spec's seed (the same starts for all: common random numbers,
/// which makes the ranking within a generation fairer).
pub fn evaluate_batch(genomes: &[Vec<f64>], spec: &EvaluationSpec) -> Vec<Evaluation> {
    let seeds = vec![spec.seed; genomes.len()];
    evaluate_batch_seeded(genomes, &seeds, spec)
}

/// Evaluates genome `i` with seed `seeds[i]`, in parallel on the current rayon pool (one genome
/// per task). A missing seed (shorter `seeds`) is the spec's seed.
pub fn evaluate_batch_seeded(
    genomes: &[Vec<f64>],
    seeds: &[u64],
    spec: &EvaluationSpec,
) -> Vec<Evaluation> {
    genomes
        .par_iter()
        .enumerate()
        .with_max_len(1)
        .map(|(i, g)| evaluate(g, seeds.get(i).copied().unwrap_or(spec.seed), spec))
        .collect()
}

/// Evaluates one genome with seed `seed`. Never panics on a bad genome: it fails.
pub fn evaluate(genome: &[f64], seed: u64, spec: &EvaluationSpec) -> Evaluation {
    let clock = Instant::now();
    finish(evaluate_inner(genome, seed, spec), seed, spec, clock)
}

fn finish(
    result: EvolveResult<Vec<Measures>>,
    seed: u64,
    spec: &EvaluationSpec,
    clock: Instant,
) -> Evaluation {
    match result {
        Ok(measures) => {
            let per_start: Vec<f64> = measures
                .iter()
                .map(|m| spec.fitness.value(m))
                .map(|f| {
                    if f.is_nan() {
                        FLOOR_FITNESS
                    } else {
                        f.max(FLOOR_FITNESS)
                    }
                })
                .collect();
            let n = per_start.len() as f64;
            let mean = per_start.iter().sum::<f64>() / n;
            let var = per_start.iter().map(|f| (f - mean).powi(2)).sum::<f64>() / n;
            Evaluation {
                fitness: mean,
                fitness_std: var.sqrt(),
                per_start,
                measures,
                status: crate::evaluate::Status::Ok,
                seed,
                wall_s: clock.elapsed().as_secs_f64(),
            }
        }
        Err(e) => Evaluation::failed(e.to_string(), seed, clock.elapsed().as_secs_f64()),
    }
}

/// Evaluates a swimmer given directly (a hand-designed one, to compare with evolved genomes)
/// exactly as a genome decoding to it would be.
pub fn evaluate_swimmer(swimmer: &SwimmerSpec, seed: u64, spec: &EvaluationSpec) -> Evaluation {
    let clock = Instant::now();
    finish(run_swimmer(swimmer.clone(), seed, spec), seed, spec, clock)
}

fn evaluate_inner(genome: &[f64], seed: u64, spec: &EvaluationSpec) -> EvolveResult<Vec<Measures>> {
    run_swimmer(spec.encoding.decode(genome)?, seed, spec)
}

fn run_swimmer(
    swimmer: SwimmerSpec,
    seed: u64,
    spec: &EvaluationSpec,
) -> EvolveResult<Vec<Measures>> {
    let scenario = spec.scenario(swimmer, seed);
    scenario.validate()?;
    let steps = scenario.steps();
    let needs_work = spec.fitness.needs_work();
    let mut out = Vec::with_capacity(scenario.run_count());
    for i in 0..scenario.run_count() {
        let mut sim = scenario.simulation(i)?;
        out.push(run_one(&mut sim, steps, needs_work, spec.walls)?);
    }
    Ok(out)
}

/// A swimmer's actuator, for the work it does: an actuated spring between two nodes, or a
/// chamber motor between two triangles.
#[derive(Clone, Copy)]
enum Actuator {
    Spring {
        joint: JointHandle,
        a: BodyHandle,
        b: BodyHandle,
    },
    Motor {
        joint: JointHandle,
        a: BodyHandle,
        b: BodyHandle,
    },
}

/// The actuators of a swimmer.
fn actuators(swimmer: &Swimmer) -> Vec<Actuator> {
    match swimmer {
        Swimmer::SoftBody(s) => s
            .actuated
            .iter()
            .map(|&e| {
                let edge = s.def.edges[e];
                Actuator::Spring {
                    joint: s.body.springs[e],
                    a: s.body.nodes[edge.a],
                    b: s.body.nodes[edge.b],
                }
            })
            .collect(),
        Swimmer::Triangle { swimmer, .. } => [0, 1]
            .map(|e| {
                let edge = swimmer.def.edges[e];
                Actuator::Spring {
                    joint: swimmer.body.springs[e],
                    a: swimmer.body.nodes[edge.a],
                    b: swimmer.body.nodes[edge.b],
                }
            })
            .to_vec(),
        // Each chamber hinge's motor turns the side triangle against the middle one.
        Swimmer::Jet { swimmer, .. } => [LEFT, RIGHT]
            .into_iter()
            .zip(swimmer.chamber_joints)
            .map(|(side, joint)| Actuator::Motor {
                joint,
                a: swimmer.triangles[MIDDLE],
                b: swimmer.triangles[side],
            })
            .collect(),
    }
}

impl Actuator {
    /// What the actuator does work along: its two nodes' positions (a spring), or its two
    /// bodies' angles, in `x` (a motor).
    fn state(&self, world: &World) -> (Vec2, Vec2) {
        match *self {
            Actuator::Spring { a, b, .. } => (world.body(a).position(), world.body(b).position()),
            Actuator::Motor { a, b, .. } => (
                Vec2::splat(world.body(a).angle()),
                Vec2::splat(world.body(b).angle()),
            ),
        }
    }

    /// The work it did over the last step, J, from its state before it: `F · (Δx_b − Δx_a)`
    /// for a spring (`F` its reaction force on `b`), `τ (Δθ_b − Δθ_a)` for a motor (`τ` its
    /// torque on `b`). `inv_dt` is the inverse of the last rigid (sub-)step, over which the
    /// joint's impulse was applied.
    fn work(&self, world: &World, before: (Vec2, Vec2), now: (Vec2, Vec2), inv_dt: f32) -> f64 {
        match *self {
            Actuator::Spring { joint, .. } => {
                let f = world.joint(joint).reaction_force(inv_dt);
                f.dot((now.1 - before.1) - (now.0 - before.0)) as f64
            }
            Actuator::Motor { joint, .. } => {
                let torque = world
                    .joint(joint)
                    .as_revolute()
                    .map_or(0.0, |r| r.motor_torque(inv_dt));
                (torque * ((now.1.x - before.1.x) - (now.0.x - before.0.x))) as f64
            }
        }
    }
}

/// Runs `steps` steps measuring the pose every step and, when asked, the actuator work:
/// per step and actuator, the positive part of [`Actuator::work`]. A wall contact ends the run
/// as `walls` says.
fn run_one(
    sim: &mut Simulation,
    steps: u64,
    needs_work: bool,
    walls: Walls,
) -> EvolveResult<Measures> {
    let start = sim.pose();
    let source = sim.source();
    let dt = sim.settings().dt;
    let actuators = if needs_work {
        actuators(sim.swimmer())
    } else {
        vec![]
    };
    // Joint impulses are those of the step's last rigid sub-step.
    let inv_dt = sim.rigid_substeps() as f32 / dt;
    let mass: f64 = sim
        .swimmer()
        .bodies()
        .iter()
        .map(|&b| sim.world().body(b).mass() as f64)
        .sum();
    let mut last: Vec<(Vec2, Vec2)> = actuators.iter().map(|a| a.state(sim.world())).collect();
    let mut work = 0.0f64;
    let mut distance_sum = 0.0f64;
    let mut run = |sim: &mut Simulation| -> EvolveResult<()> {
        for taken in 1..=steps {
            sim.step()?;
            let here = sim.pose().center.distance(source) as f64;
            distance_sum += here;
            for (k, a) in actuators.iter().enumerate() {
                let now = a.state(sim.world());
                work += a.work(sim.world(), last[k], now, inv_dt).max(0.0);
                last[k] = now;
            }
            if let Some(time) = sim.wall_contact().first {
                match walls {
                    Walls::Allow => {}
                    Walls::Fail => return Err(crate::error::EvolveError::WallContact { time }),
                    Walls::EndTrial => {
                        // Held where it touched for the rest of the duration.
                        distance_sum += here * (steps - taken) as f64;
                        return Ok(());
                    }
                }
            }
        }
        Ok(())
    };
    // The whole run on one worker of the current pool (entered once, not once per step).
    if rayon::current_thread_index().is_some() {
        run(sim)?;
    } else {
        rayon::scope(|_| run(sim))?;
    }
    let end = sim.pose();
    let d = end.center - start.center;
    let heading = Vec2::new(start.heading.cos(), start.heading.sin());
    let simulated = steps as f64 * dt as f64;
    Ok(Measures {
        start: start.center,
        end: end.center,
        start_heading: start.heading,
        displacement: d.length() as f64,
        forward: d.dot(heading) as f64,
        speed: d.length() as f64 / simulated,
        mean_source_distance: distance_sum / steps.max(1) as f64,
        final_source_distance: end.center.distance(source) as f64,
        actuator_work: work,
        mass,
        simulated_s: simulated,
        wall_contact_s: sim.wall_contact().first,
    })
}
