//! Scenario files: everything a run or a set of runs needs (environment, swimmer and
//! controller, source, starts, duration, stepping, recording, seed), in RON.
//!
//! [`Scenario::load`] parses and validates a file; errors carry the file, line, column and the
//! dotted path of the field at fault. [`Scenario::simulation`] builds run `i`. The format is
//! documented with an annotated example in `docs/cli.md`.

mod error;
pub mod locate;
mod starts;

pub use error::{ScenarioError, ScenarioResult};
pub use starts::{Start, Starts};

use crate::cloud::{ParticleCloud, ParticleCloudDef};
use crate::drag::{DragDef, DragEnvironment};
use crate::environment::Environment;
use crate::error::EnvError;
use crate::mobile_tank::{MobileTank, MobileTankDef};
use crate::no_fluid::NoFluid;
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
    /// Quadratic drag, no particles.
    Drag(DragDef),
    /// Bodies only.
    NoFluid,
}

impl EnvironmentDef {
    /// A fresh environment.
    pub fn build(&self) -> Result<Box<dyn Environment>, EnvError> {
        Ok(match self {
            EnvironmentDef::Tank(def) => Box::new(Tank::new(def.clone())?),
            EnvironmentDef::Cloud(def) => Box::new(ParticleCloud::new(def.clone())?),
            EnvironmentDef::MobileTank(def) => Box::new(MobileTank::new(def.clone())?),
            EnvironmentDef::Drag(def) => Box::new(DragEnvironment::new(*def)),
            EnvironmentDef::NoFluid => Box::new(NoFluid),
        })
    }

    /// Whether it has a particle fluid.
    pub fn has_fluid(&self) -> bool {
        matches!(
            self,
            EnvironmentDef::Tank(_) | EnvironmentDef::Cloud(_) | EnvironmentDef::MobileTank(_)
        )
    }

    /// Short name, as the environment's own.
    pub fn name(&self) -> &'static str {
        match self {
            EnvironmentDef::Tank(_) => "tank",
            EnvironmentDef::Cloud(_) => "cloud",
            EnvironmentDef::MobileTank(_) => "mobile_tank",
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
            EnvironmentDef::Drag(def) => def
                .validate()
                .map_err(|e| relocate(e, "DragDef", "environment"))?,
            EnvironmentDef::NoFluid => {}
        }
        self.validate_controller()?;
        self.validate_starts()
    }

    fn validate_controller(&self) -> ScenarioResult<()> {
        let (shape, prefix) = match &self.swimmer {
            SwimmerSpec::Triangle {
                pacemaker, control, ..
            } => {
                validate_pacemaker(pacemaker)?;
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
                    finite("starts.heading", s.heading, s.heading)?;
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
                    finite("starts.heading", *h, h)?;
                }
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
        if let EnvironmentDef::Tank(tank) = &self.environment {
            let reach = swimmer_reach(&world, &swimmer);
            let half = 0.5 * tank.side;
            let (lo, hi) = self.start_bounds();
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

fn invalid(field: &str, value: impl std::fmt::Debug, reason: &str) -> ScenarioError {
    ScenarioError::Invalid {
        field: field.to_string(),
        value: format!("{value:?}"),
        reason: reason.to_string(),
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
