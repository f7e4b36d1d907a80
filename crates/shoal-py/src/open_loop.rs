//! `shoal.open_loop_swimmer`: a triangle or soft body prepared to be driven from Python one
//! action at a time (what `shoal.gym.SwimmerEnv` steps), with the sizes its spaces need.

use crate::scenario::scenario_error;
use crate::spec::{ron_options, to_ron};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use shoal_env::{EnvironmentDef, Scenario, Start, Starts, StepSettings, SwimmerSpec};
use shoal_swimmers::{Rhythm, SoftController};

/// A swimmer driven open loop, amplitude and phase per actuated edge set by `set_drive`.
#[pyclass(module = "shoal", frozen, get_all)]
pub struct OpenLoopSwimmer {
    /// The swimmer as RON text (a scenario's `swimmer:` field), every drive zero.
    pub ron: String,
    /// `"Triangle"` or `"SoftBody"`.
    pub kind: &'static str,
    /// Actuated edges, in drive order (the triangle: left, right).
    pub actuated_edges: usize,
    /// Sensor vertices (the triangle: back-left, back-right).
    pub sensors: usize,
    /// Base rest length of each actuated edge, m (its stroke swings about it).
    pub base_lengths: Vec<f32>,
    /// Angular frequency of the shared stroke, rad/s.
    pub angular_frequency: f32,
    /// Time before which the edges rest at their base lengths (the warm-up), s.
    pub start_time: f32,
}

#[pymethods]
impl OpenLoopSwimmer {
    fn __repr__(&self) -> String {
        format!(
            "OpenLoopSwimmer(kind={:?}, actuated_edges={}, sensors={})",
            self.kind, self.actuated_edges, self.sensors
        )
    }
}

/// Reads a swimmer's RON text (a scenario's `swimmer:` field, as `Encoding.decode` writes it)
/// and drives it open loop: the controller it had is replaced (see `SwimmerSpec::open_loop`).
/// Unreadable text, a jet, or a body a run would refuse raise `ScenarioError` naming the field
/// and value (`origin` names the text).
#[pyfunction]
#[pyo3(signature = (swimmer, origin = "<swimmer>"))]
pub fn open_loop_swimmer(swimmer: &str, origin: &str) -> PyResult<OpenLoopSwimmer> {
    let spec: SwimmerSpec = ron_options().from_str(swimmer).map_err(|e| {
        crate::ScenarioError::new_err(format!(
            "{origin}:{}:{}: swimmer: {}",
            e.position.line, e.position.col, e.code
        ))
    })?;
    let spec = spec.open_loop().ok_or_else(|| jet(origin))?;
    // Every check a run makes, through a scenario holding only this swimmer (its errors name
    // `swimmer.…` fields).
    let scenario = Scenario {
        description: String::new(),
        environment: EnvironmentDef::NoFluid,
        swimmer: spec,
        source: glam::Vec2::ZERO,
        starts: Starts::List(vec![Start {
            center: glam::Vec2::ZERO,
            heading: 0.0,
        }]),
        duration: 1.0,
        step: StepSettings::default(),
        record_interval: 0.05,
        seed: 0,
        limits: Default::default(),
    };
    scenario.validate().map_err(scenario_error)?;
    let ron = to_ron(&scenario.swimmer);
    let (kind, sensors, base_lengths, rhythm) = match scenario.swimmer {
        SwimmerSpec::Triangle { pacemaker: p, .. } => {
            let rhythm = Rhythm {
                angular_frequency: p.angular_frequency,
                shape: p.shape,
                start_time: p.start_time,
            };
            ("Triangle", 2, vec![p.base_length; 2], rhythm)
        }
        SwimmerSpec::SoftBody { body, controller } => {
            let base_lengths: Vec<f32> = body
                .edges
                .iter()
                .filter(|e| e.actuated)
                .map(|e| {
                    e.rest_length
                        .unwrap_or_else(|| body.vertices[e.a].distance(body.vertices[e.b]))
                })
                .collect();
            let rhythm = match controller {
                SoftController::Oscillators(o) => o.rhythm,
                // Not reached: `open_loop` gives oscillators.
                _ => Rhythm::default(),
            };
            ("SoftBody", body.sensors.len(), base_lengths, rhythm)
        }
        SwimmerSpec::Jet { .. } => return Err(jet(origin)),
    };
    Ok(OpenLoopSwimmer {
        ron,
        kind,
        actuated_edges: base_lengths.len(),
        sensors,
        base_lengths,
        angular_frequency: rhythm.angular_frequency,
        start_time: rhythm.start_time,
    })
}

fn jet(origin: &str) -> PyErr {
    PyValueError::new_err(format!(
        "swimmer = Jet ({origin}): only a Triangle or a SoftBody can be driven edge by edge"
    ))
}
