//! Scenario files: everything a run or a set of runs needs (environment, swimmer and
//! controller, source, starts, duration, stepping, recording, seed), in RON.
//!
//! [`Scenario::load`] parses and validates a file; errors carry the file, line, column and the
//! dotted path of the field at fault. [`Scenario::simulation`] builds run `i`. The format is
//! documented with an annotated example in `docs/cli.md`.

// `!(a <= b)` on floats is deliberate in the checks below: a NaN must fail them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod error;
pub mod locate;
mod starts;

pub use error::{ScenarioError, ScenarioResult};
pub use starts::{Start, Starts};

use crate::cloud::{ParticleCloud, ParticleCloudDef};
use crate::drag::{DragDef, DragEnvironment};
use crate::environment::Environment;
use crate::error::EnvError;
use crate::limits::{self, Limits};
use crate::mobile_tank::{MobileTank, MobileTankDef};
use crate::no_fluid::NoFluid;
use crate::open_water::{OpenWater, OpenWaterDef};
use crate::simulation::{Simulation, StepSettings};
use crate::swimmer::{Swimmer, SwimmerSpec, TriangleControl};
use crate::tank::{Tank, TankDef};
use glam::Vec2;
use locate::TextMap;
use ron::extensions::Extensions;
use serde::{Deserialize, Serialize};
use shoal_rigid::World;
use shoal_swimmers::{Pacemaker, StrokeShape};
use std::path::Path;

/// Which environment, with its parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum EnvironmentDef {
    /// The walled particle tank.
    Tank(TankDef),
    /// Water only around the swimmer, moving with it, held by a weak restoring force.
    Cloud(ParticleCloudDef),
    /// A small walled tank that follows the swimmer.
    MobileTank(MobileTankDef),
    /// A patch of still water around the swimmer bounded by anchored water at the tank's fill
    /// (the default reduced environment, [`EnvironmentDef::reduced_default`]).
    OpenWater(OpenWaterDef),
    /// Quadratic drag, no particles.
    Drag(DragDef),
    /// Bodies only.
    NoFluid,
}

impl EnvironmentDef {
    /// The default reduced environment: the cheapest environment measured to swim like the
    /// 20 m tank (docs/accuracy.md, "The default reduced environment"). Use it for runs that
    /// need the tank's behaviour at a fraction of its cost; `Cloud` stays the paper's model.
    pub fn reduced_default() -> EnvironmentDef {
        EnvironmentDef::OpenWater(OpenWaterDef::default())
    }

    /// The default reduced environment for `swimmer`: open water for the triangular and
    /// soft-bodied swimmers; for the jet, which open water does not swim like the tank (a fifth
    /// of its straight speed in a 40 m tank, no turn with one chamber), the stepped mobile tank,
    /// measured within 20 % of the 40 m tank straight and in both turns at about eight times
    /// open water's cost (docs/accuracy.md §6).
    pub fn reduced_default_for(swimmer: &SwimmerSpec) -> EnvironmentDef {
        match swimmer {
            SwimmerSpec::Jet { .. } => EnvironmentDef::MobileTank(MobileTankDef::default()),
            _ => EnvironmentDef::reduced_default(),
        }
    }

    /// A fresh environment.
    pub fn build(&self) -> Result<Box<dyn Environment>, EnvError> {
        Ok(match self {
            EnvironmentDef::Tank(def) => Box::new(Tank::new(def.clone())?),
            EnvironmentDef::Cloud(def) => Box::new(ParticleCloud::new(def.clone())?),
            EnvironmentDef::MobileTank(def) => Box::new(MobileTank::new(def.clone())?),
            EnvironmentDef::OpenWater(def) => Box::new(OpenWater::new(def.clone())?),
            EnvironmentDef::Drag(def) => Box::new(DragEnvironment::new(*def)),
            EnvironmentDef::NoFluid => Box::new(NoFluid),
        })
    }

    /// Whether it has a particle fluid.
    pub fn has_fluid(&self) -> bool {
        matches!(
            self,
            EnvironmentDef::Tank(_)
                | EnvironmentDef::Cloud(_)
                | EnvironmentDef::MobileTank(_)
                | EnvironmentDef::OpenWater(_)
        )
    }

    /// Short name, as the environment's own.
    pub fn name(&self) -> &'static str {
        match self {
            EnvironmentDef::Tank(_) => "tank",
            EnvironmentDef::Cloud(_) => "cloud",
            EnvironmentDef::MobileTank(_) => "mobile_tank",
            EnvironmentDef::OpenWater(_) => "open_water",
            EnvironmentDef::Drag(_) => "drag",
            EnvironmentDef::NoFluid => "no_fluid",
        }
    }
}

fn default_record_interval() -> f64 {
    0.05
}

/// A run, or a set of runs that differ only in their start.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Free text: what the run reproduces.
    #[serde(default)]
    pub description: String,
    /// The water (or its absence).
    pub environment: EnvironmentDef,
    /// The swimmer and its controller. The unactuated warm-up is the pacemaker's (or jet
    /// controller's) `start_time`, 0.7 s by default.
    pub swimmer: SwimmerSpec,
    /// Gradient source, m.
    #[serde(default)]
    pub source: Vec2,
    /// Initial conditions, one run each.
    pub starts: Starts,
    /// Simulated time of each run, s (warm-up included).
    pub duration: f64,
    /// Time step and iterations.
    #[serde(default)]
    pub step: StepSettings,
    /// Simulated time between recorded samples, s (rounded to whole steps, at least one).
    #[serde(default = "default_record_interval")]
    pub record_interval: f64,
    /// Seed of the random starts.
    #[serde(default)]
    pub seed: u64,
    /// Resource limits (particles, steps per run); see [`Limits`].
    #[serde(default, skip_serializing_if = "Limits::is_default")]
    pub limits: Limits,
}

fn ron_options() -> ron::Options {
    // `Variant(field: ...)` for newtype variants holding structs, and bare values for options.
    ron::Options::default()
        .with_default_extension(Extensions::UNWRAP_VARIANT_NEWTYPES | Extensions::IMPLICIT_SOME)
}

impl Scenario {
    /// Reads, parses and validates the scenario at `path`.
    pub fn load(path: impl AsRef<Path>) -> ScenarioResult<Scenario> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Scenario::parse(&text, &path.display().to_string())
    }

    /// Parses and validates `text`; `origin` names it in errors (a file path).
    pub fn parse(text: &str, origin: &str) -> ScenarioResult<Scenario> {
        let map = TextMap::new(text);
        if let Some(n) = map.non_finite.first() {
            return Err(ScenarioError::Malformed {
                path: origin.to_string(),
                line: n.line,
                column: n.column,
                field: (!n.path.is_empty()).then(|| n.path.clone()),
                message: format!("{} is not allowed: every number must be finite", n.literal),
            });
        }
        let scenario: Scenario = ron_options().from_str(text).map_err(|e| {
            let offset = map.offset(e.position.line, e.position.col);
            let mut field = map.field_at(offset).map(str::to_string);
            if let ron::Error::MissingStructField { field: missing, .. } = &e.code {
                // Point at the structure that lacks it, and name the missing field itself.
                field = Some(match field {
                    Some(parent) => format!("{parent}.{missing}"),
                    None => missing.to_string(),
                });
            }
            ScenarioError::Malformed {
                path: origin.to_string(),
                line: e.position.line,
                column: e.position.col,
                field,
                message: e.code.to_string(),
            }
        })?;
        scenario.validate().map_err(|e| match e {
            ScenarioError::Invalid {
                field,
                value,
                reason,
            } => {
                let (line, column) = map.locate(&field).map_or((1, 1), |s| (s.line, s.column));
                ScenarioError::Malformed {
                    path: origin.to_string(),
                    line,
                    column,
                    message: format!("{value} {reason}"),
                    field: Some(field),
                }
            }
            other => other,
        })?;
        Ok(scenario)
    }

    /// The scenario as RON text, in the form [`Scenario::parse`] reads back to an equal value.
    pub fn to_ron(&self) -> String {
        let pretty = ron::ser::PrettyConfig::new().indentor("    ".to_string());
        ron_options()
            .to_string_pretty(self, pretty)
            .expect("scenarios hold only serialisable values")
    }

    /// Checks every value a run would use; the error names the field by its path in the file.
    pub fn validate(&self) -> ScenarioResult<()> {
        finite_positive("duration", self.duration)?;
        finite_positive("record_interval", self.record_interval)?;
        finite("source", self.source.x + self.source.y, self.source)?;
        self.step
            .validate_for(self.environment.has_fluid())
            .map_err(|e| {
                // The time scaling is the particle crate's type and names itself so.
                let e = relocate(e, "StepSettings", "step");
                relocate_invalid(e, "ParticleSystemDef", "step")
            })?;
        self.validate_counts()?;
        if self.steps() == 0 {
            return Err(invalid(
                "duration",
                self.duration,
                "is shorter than one time step",
            ));
        }
        match &self.environment {
            EnvironmentDef::Tank(def) => def.validate().map_err(|e| {
                let e = relocate(e, "TankDef", "environment");
                relocate_invalid(e, "ParticleSystemDef", "environment.water")
            })?,
            EnvironmentDef::Cloud(def) => def.validate().map_err(|e| {
                let e = relocate(e, "ParticleCloudDef", "environment");
                relocate_invalid(e, "ParticleSystemDef", "environment.water")
            })?,
            EnvironmentDef::MobileTank(def) => def.validate().map_err(|e| {
                let e = relocate(e, "MobileTankDef", "environment");
                relocate_invalid(e, "ParticleSystemDef", "environment.water")
            })?,
            EnvironmentDef::OpenWater(def) => def.validate().map_err(|e| {
                let e = relocate(e, "OpenWaterDef", "environment");
                relocate_invalid(e, "ParticleSystemDef", "environment.water")
            })?,
            EnvironmentDef::Drag(def) => def
                .validate()
                .map_err(|e| relocate(e, "DragDef", "environment"))?,
            EnvironmentDef::NoFluid => {}
        }
        self.validate_controller()?;
        self.validate_starts()
    }

    /// Every count a run loops over, against its bound in [`limits`]: a count beyond it would
    /// not finish (or not fit in memory) and is refused before anything is built.
    fn validate_counts(&self) -> ScenarioResult<()> {
        let max_iter = limits::MAX_SOLVER_ITERATIONS;
        for (field, n) in [
            ("step.velocity_iterations", self.step.velocity_iterations),
            ("step.position_iterations", self.step.position_iterations),
        ] {
            if n > max_iter {
                return Err(invalid_owned(
                    field,
                    n,
                    format!("is above the limit of {max_iter} iterations per step"),
                ));
            }
        }
        // In f64 before any conversion: a duration of 1e30 s must not saturate to u64::MAX.
        let steps = (self.duration / self.step.dt as f64).round();
        if !(steps <= self.limits.max_steps as f64) {
            return Err(invalid_owned(
                "duration",
                self.duration,
                format!(
                    "s at a {} s step is {steps:.3e} steps, above the limit of {} steps per run (limits.max_steps)",
                    self.step.dt, self.limits.max_steps
                ),
            ));
        }
        let runs = self.starts.count();
        if runs > limits::MAX_RUNS {
            let field = match self.starts {
                Starts::Random { .. } => "starts.count",
                Starts::List(_) => "starts",
            };
            return Err(invalid_owned(
                field,
                runs,
                format!("runs are above the limit of {}", limits::MAX_RUNS),
            ));
        }
        let groups = match &self.environment {
            EnvironmentDef::Tank(d) => Some(d.groups),
            EnvironmentDef::Cloud(d) => {
                for (field, n) in [
                    ("environment.exchanges_per_step", d.exchanges_per_step),
                    ("environment.max_refill_per_step", d.max_refill_per_step),
                ] {
                    if n > limits::MAX_EXCHANGES_PER_STEP {
                        return Err(invalid_owned(
                            field,
                            n,
                            format!(
                                "is above the limit of {} particles per step",
                                limits::MAX_EXCHANGES_PER_STEP
                            ),
                        ));
                    }
                }
                Some(d.groups)
            }
            EnvironmentDef::MobileTank(d) => Some(d.groups),
            EnvironmentDef::OpenWater(_) | EnvironmentDef::Drag(_) | EnvironmentDef::NoFluid => {
                None
            }
        };
        if let Some(g) = groups {
            if g > limits::MAX_GROUPS {
                return Err(invalid_owned(
                    "environment.groups",
                    g,
                    format!("is above the limit of {} groups", limits::MAX_GROUPS),
                ));
            }
        }
        Ok(())
    }

    /// The water against the swimmer (length `length`, m): small enough particles to resolve
    /// it, and few enough of them to fit the particle limit. Estimated from the definition,
    /// before any particle is created.
    fn validate_water(&self, length: f32) -> ScenarioResult<()> {
        let (water, groups, width, width_field) = match &self.environment {
            EnvironmentDef::Tank(d) => (&d.water, d.groups, d.side, "environment.side"),
            EnvironmentDef::Cloud(d) => {
                let side = d
                    .side
                    .unwrap_or(length * (1.0 + 2.0 * d.reach_body_lengths));
                let created = side * d.creation_area_ratio.sqrt();
                let field = if d.side.is_some() {
                    "environment.side"
                } else {
                    "environment.reach_body_lengths"
                };
                (&d.water, d.groups, created, field)
            }
            EnvironmentDef::MobileTank(d) => {
                let side = d
                    .side
                    .unwrap_or(length * (1.0 + 2.0 * d.reach_body_lengths));
                let field = if d.side.is_some() {
                    "environment.side"
                } else {
                    "environment.reach_body_lengths"
                };
                (&d.water, d.groups, side, field)
            }
            EnvironmentDef::OpenWater(d) => {
                let side = d
                    .side
                    .unwrap_or(length * (1.0 + 2.0 * d.reach_body_lengths));
                let field = if d.side.is_some() {
                    "environment.side"
                } else {
                    "environment.reach_body_lengths"
                };
                // Still water plus the held ring, at `fill` particles per lattice cell.
                let ring = 2.0 * d.ring_diameters * d.water.diameter();
                let layers = if d.fill.is_finite() {
                    d.fill.ceil().clamp(1.0, 1e6) as u32
                } else {
                    1
                };
                (&d.water, layers, side + ring, field)
            }
            EnvironmentDef::Drag(_) | EnvironmentDef::NoFluid => return Ok(()),
        };
        let diameter = water.diameter();
        if !(length >= limits::MIN_SWIMMER_DIAMETERS * diameter) {
            return Err(invalid_owned(
                "environment.water.radius",
                water.radius,
                format!(
                    "m particles are too large for the {length:.3} m swimmer: the fluid model needs the swimmer to span at least {} particle diameters (radius at most {:.4} m)",
                    limits::MIN_SWIMMER_DIAMETERS,
                    length / (2.0 * limits::MIN_SWIMMER_DIAMETERS)
                ),
            ));
        }
        if !(width >= 2.0 * diameter) {
            return Err(invalid_owned(
                width_field,
                width,
                format!("m of water must be at least two particle diameters ({diameter} m) across"),
            ));
        }
        let estimate = groups as f64 * limits::lattice_count(width, water.radius);
        let max = self.limits.max_particles;
        if !(estimate <= max as f64) {
            // Blame the particle size when it is below the paper's, else the size of the water.
            let field = if water.radius < crate::water::WaterDef::default().radius {
                "environment.water.radius"
            } else {
                width_field
            };
            let value = if field == "environment.water.radius" {
                format!("{:?}", water.radius)
            } else {
                format!("{width:?} m")
            };
            return Err(ScenarioError::Invalid {
                field: field.to_string(),
                value,
                reason: format!(
                    "gives about {estimate:.3e} particles ({groups} group(s) over a {width} m square of {} m particles, about {:.1} GB), above the limit of {max} (limits.max_particles)",
                    water.radius,
                    estimate * limits::BYTES_PER_PARTICLE as f64 / 1e9
                ),
            });
        }
        Ok(())
    }

    fn validate_controller(&self) -> ScenarioResult<()> {
        // A stroke faster than half the step rate is not resolved (and a huge one overflows
        // its phase to a NaN rest length).
        let nyquist = std::f32::consts::PI / self.step.dt;
        let (field, w) = match &self.swimmer {
            SwimmerSpec::Triangle { pacemaker, .. } => (
                "swimmer.pacemaker.angular_frequency",
                pacemaker.angular_frequency,
            ),
            SwimmerSpec::Jet { controller, .. } => (
                "swimmer.controller.angular_frequency",
                controller.angular_frequency,
            ),
            // Its controller checks its own rates against the step (`check_step` below).
            SwimmerSpec::SoftBody { .. } => ("swimmer.controller", 0.0),
        };
        if w > nyquist {
            return Err(invalid_owned(
                field,
                w,
                format!(
                    "rad/s is above pi / dt = {nyquist} rad/s: the step cannot resolve the stroke"
                ),
            ));
        }
        let (shape, prefix) = match &self.swimmer {
            SwimmerSpec::Triangle {
                body,
                pacemaker,
                control,
            } => {
                validate_pacemaker(pacemaker)?;
                // The actuated sides must reach across the back side at their shortest, or the
                // triangle folds flat and inverts.
                let amplitude = match control {
                    TriangleControl::OpenLoop(d) => {
                        d.amplitude_left.abs().max(d.amplitude_right.abs())
                    }
                    TriangleControl::Chemotaxis(_) => shoal_swimmers::chemotaxis::BASE_AMPLITUDE,
                };
                if 2.0 * (pacemaker.base_length - amplitude) <= body.side {
                    return Err(invalid(
                        "swimmer.pacemaker.base_length",
                        pacemaker.base_length,
                        "less the stroke amplitude must exceed half the body's side: shorter, \
                         the triangle folds flat",
                    ));
                }
                if let TriangleControl::OpenLoop(d) = control {
                    let v = [
                        d.amplitude_left,
                        d.amplitude_right,
                        d.phase_left,
                        d.phase_right,
                    ];
                    if v.iter().any(|x| !x.is_finite()) {
                        return Err(invalid("swimmer.control", d, "must be finite"));
                    }
                    if d.amplitude_left.abs().max(d.amplitude_right.abs()) >= pacemaker.base_length
                    {
                        return Err(invalid(
                            "swimmer.control",
                            d,
                            "amplitudes must be smaller than the pacemaker's base_length",
                        ));
                    }
                }
                (pacemaker.shape, "swimmer.pacemaker")
            }
            SwimmerSpec::SoftBody { body, controller } => {
                return body
                    .validate(controller)
                    .and_then(|()| controller.check_step(self.step.dt))
                    .map_err(|e| relocate_soft_body(EnvError::from(e)));
            }
            SwimmerSpec::Jet { controller: c, .. } => {
                finite_positive(
                    "swimmer.controller.amplitude_fraction",
                    c.amplitude_fraction as f64,
                )?;
                if c.amplitude_fraction >= 1.0 {
                    return Err(invalid(
                        "swimmer.controller.amplitude_fraction",
                        c.amplitude_fraction,
                        "must be below 1: at 1 a closing chamber's walls meet",
                    ));
                }
                finite_non_negative(
                    "swimmer.controller.angular_frequency",
                    c.angular_frequency as f64,
                )?;
                finite_non_negative("swimmer.controller.start_time", c.start_time as f64)?;
                for (k, pi) in c.pi.iter().enumerate() {
                    if !(pi.kp.is_finite() && pi.ki.is_finite() && pi.max_output > 0.0) {
                        return Err(invalid(
                            "swimmer.controller.pi",
                            (k, pi),
                            "gains must be finite and max_output > 0",
                        ));
                    }
                }
                (c.shape, "swimmer.controller")
            }
        };
        if let StrokeShape::Asymmetric {
            contraction_fraction: c,
        } = shape
        {
            if !(c > 0.0 && c < 1.0) {
                return Err(ScenarioError::Invalid {
                    field: format!("{prefix}.shape.contraction_fraction"),
                    value: format!("{c:?}"),
                    reason: "must be in (0, 1)".into(),
                });
            }
        }
        Ok(())
    }

    fn validate_starts(&self) -> ScenarioResult<()> {
        match &self.starts {
            Starts::List(list) if list.is_empty() => {
                return Err(invalid("starts", "[]", "must list at least one start"))
            }
            Starts::List(list) => {
                for s in list {
                    finite("starts.center", s.center.x + s.center.y, s.center)?;
                    heading_in_range(s.heading)?;
                }
            }
            Starts::Random {
                count,
                side,
                offset,
                heading,
            } => {
                if *count == 0 {
                    return Err(invalid("starts.count", count, "must be >= 1"));
                }
                finite_positive("starts.side", *side as f64)?;
                finite("starts.offset", offset.x + offset.y, offset)?;
                if let Some(h) = heading {
                    heading_in_range(*h)?;
                }
            }
        }
        if let Starts::Random { side, .. } = &self.starts {
            // Half the side must be positive in f32 to draw from (1e-45 halves to zero).
            if !(0.5 * *side > 0.0) {
                return Err(invalid(
                    "starts.side",
                    side,
                    "is too small to draw starts from",
                ));
            }
        }
        let (lo, hi) = self.start_bounds();
        let far = |p: Vec2| !(p.abs().max_element() <= limits::MAX_COORDINATE);
        if far(self.source) {
            return Err(invalid_owned(
                "source",
                self.source,
                format!("is beyond {} m of the origin", limits::MAX_COORDINATE),
            ));
        }
        if far(lo) || far(hi) {
            return Err(invalid_owned(
                "starts",
                (lo, hi),
                format!(
                    "put the swimmer beyond {} m of the origin (corners of the start region, m)",
                    limits::MAX_COORDINATE
                ),
            ));
        }
        if let EnvironmentDef::Tank(t) = &self.environment {
            if far(t.center) {
                return Err(invalid_owned(
                    "environment.center",
                    t.center,
                    format!("is beyond {} m of the origin", limits::MAX_COORDINATE),
                ));
            }
        }
        // The swimmer must build and, in a tank, fit inside the walls from every start.
        let mut world = World::new(Vec2::ZERO);
        let swimmer = Swimmer::build(&self.swimmer, &mut world, Vec2::ZERO, 0.0).map_err(|e| {
            let e = EnvError::from(e);
            let e = relocate(e, "TriangleSwimmerDef", "swimmer.body");
            let e = relocate_invalid(e, "SoftBodyDef", "swimmer.body");
            relocate_invalid(e, "JetSwimmerDef", "swimmer.body")
        })?;
        self.validate_water(crate::cloud::swimmer_length(&world, &swimmer))?;
        if let EnvironmentDef::Tank(tank) = &self.environment {
            let reach = swimmer_reach(&world, &swimmer);
            let half = 0.5 * tank.side;
            let inside = |p: Vec2| (p - tank.center).abs().max_element() + reach < half;
            if !(inside(lo) && inside(hi)) {
                return Err(invalid(
                    "starts",
                    (lo, hi),
                    "put part of the swimmer outside the tank (corners of the start region, m)",
                ));
            }
        }
        Ok(())
    }

    /// Lower and upper corners of the box holding every start centre, m.
    fn start_bounds(&self) -> (Vec2, Vec2) {
        match &self.starts {
            Starts::Random { side, offset, .. } => {
                let c = self.source + *offset;
                (c - Vec2::splat(0.5 * side), c + Vec2::splat(0.5 * side))
            }
            Starts::List(list) => list.iter().fold(
                (Vec2::splat(f32::MAX), Vec2::splat(f32::MIN)),
                |(lo, hi), s| (lo.min(s.center), hi.max(s.center)),
            ),
        }
    }

    /// Number of runs in the set.
    pub fn run_count(&self) -> usize {
        self.starts.count()
    }

    /// Every run's start.
    pub fn starts(&self) -> Vec<Start> {
        self.starts.generate(self.source, self.seed)
    }

    /// Steps per run.
    pub fn steps(&self) -> u64 {
        (self.duration / self.step.dt as f64).round() as u64
    }

    /// Steps between recorded samples.
    pub fn record_interval_steps(&self) -> u64 {
        ((self.record_interval / self.step.dt as f64).round() as u64).max(1)
    }

    /// Keeps the first `runs` runs (random starts: draws `runs` starts, so later runs extend the
    /// same sequence).
    pub fn with_runs(mut self, runs: usize) -> ScenarioResult<Scenario> {
        match &mut self.starts {
            Starts::List(list) if runs > list.len() => {
                return Err(ScenarioError::Request(format!(
                    "--runs {runs}: the scenario lists only {} starts",
                    list.len()
                )))
            }
            Starts::List(list) => list.truncate(runs),
            Starts::Random { count, .. } => *count = runs,
        }
        self.validate()?;
        Ok(self)
    }

    /// Builds the simulation of run `index`.
    pub fn simulation(&self, index: usize) -> ScenarioResult<Simulation> {
        let starts = self.starts();
        let start = starts.get(index).ok_or_else(|| {
            ScenarioError::Request(format!(
                "run {index} does not exist: the scenario has {} runs",
                starts.len()
            ))
        })?;
        Ok(Simulation::new(
            &self.swimmer,
            start.center,
            start.heading,
            self.environment.build()?,
            self.source,
            self.step,
        )?)
    }
}

/// Largest distance from the swimmer's centre to any point of its fixtures, m.
fn swimmer_reach(world: &World, swimmer: &Swimmer) -> f32 {
    let centre = swimmer.pose(world).center;
    let mut reach = 0.0f32;
    for b in swimmer.bodies() {
        let body = world.body(b);
        let xf = body.transform();
        for &f in body.fixtures() {
            let aabb = world.fixture(f).shape().compute_aabb(&xf);
            reach = reach.max((aabb.lower - centre).abs().max_element());
            reach = reach.max((aabb.upper - centre).abs().max_element());
        }
    }
    reach
}

fn validate_pacemaker(p: &Pacemaker) -> ScenarioResult<()> {
    finite_positive("swimmer.pacemaker.base_length", p.base_length as f64)?;
    finite_non_negative(
        "swimmer.pacemaker.angular_frequency",
        p.angular_frequency as f64,
    )?;
    finite_non_negative("swimmer.pacemaker.start_time", p.start_time as f64)
}

/// A start heading must be finite and within [`limits::MAX_HEADING`] rad of zero.
fn heading_in_range(h: f32) -> ScenarioResult<()> {
    finite("starts.heading", h, h)?;
    if h.abs() > limits::MAX_HEADING {
        return Err(invalid_owned(
            "starts.heading",
            h,
            format!(
                "must be within ±{} rad (give the angle modulo 2π)",
                limits::MAX_HEADING
            ),
        ));
    }
    Ok(())
}

fn invalid(field: &str, value: impl std::fmt::Debug, reason: &str) -> ScenarioError {
    ScenarioError::Invalid {
        field: field.to_string(),
        value: format!("{value:?}"),
        reason: reason.to_string(),
    }
}

fn invalid_owned(field: &str, value: impl std::fmt::Debug, reason: String) -> ScenarioError {
    ScenarioError::Invalid {
        field: field.to_string(),
        value: format!("{value:?}"),
        reason,
    }
}

fn finite(field: &str, probe: f32, value: impl std::fmt::Debug) -> ScenarioResult<()> {
    if probe.is_finite() {
        Ok(())
    } else {
        Err(invalid(field, value, "must be finite"))
    }
}

fn finite_positive(field: &str, v: f64) -> ScenarioResult<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, v, "must be finite and > 0"))
    }
}

fn finite_non_negative(field: &str, v: f64) -> ScenarioResult<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(invalid(field, v, "must be finite and >= 0"))
    }
}

/// Renames a soft body's or its controller's error fields to their paths in the scenario.
fn relocate_soft_body(e: EnvError) -> ScenarioError {
    let mut e = ScenarioError::Env(e);
    for (type_name, prefix) in [
        ("SoftSwimmerDef", "swimmer.body"),
        ("SoftBodyDef", "swimmer.body"),
        ("ScaleDef", "swimmer.body.scale"),
        ("EdgeSpring", "swimmer.body.edges"),
        ("Oscillators", "swimmer.controller"),
        ("Modulated", "swimmer.controller"),
        ("Ctrnn", "swimmer.controller"),
    ] {
        e = relocate_invalid(e, type_name, prefix);
    }
    e
}

/// Renames an engine error's `TypeName.field` to its path in the scenario, `prefix.field`.
fn relocate(e: impl Into<EnvError>, type_name: &str, prefix: &str) -> ScenarioError {
    relocate_invalid(ScenarioError::Env(e.into()), type_name, prefix)
}

fn relocate_invalid(e: ScenarioError, type_name: &str, prefix: &str) -> ScenarioError {
    let (field, value, reason) = match &e {
        ScenarioError::Env(EnvError::InvalidParameter {
            field,
            value,
            reason,
        }) => (field.to_string(), value.clone(), reason.to_string()),
        ScenarioError::Env(EnvError::Particles(
            shoal_particles::ParticleError::InvalidParameter {
                field,
                value,
                reason,
            },
        )) => (field.to_string(), value.clone(), reason.to_string()),
        ScenarioError::Env(EnvError::Swimmer(shoal_swimmers::SwimmerError::InvalidParameter {
            field,
            value,
            reason,
        })) => (field.to_string(), value.clone(), reason.to_string()),
        ScenarioError::Invalid {
            field,
            value,
            reason,
        } => (field.clone(), value.clone(), reason.clone()),
        _ => return e,
    };
    match field
        .strip_prefix(type_name)
        .and_then(|f| f.strip_prefix('.'))
    {
        Some(rest) => ScenarioError::Invalid {
            field: format!("{prefix}.{rest}"),
            value,
            reason,
        },
        None => ScenarioError::Invalid {
            field,
            value,
            reason,
        },
    }
}
