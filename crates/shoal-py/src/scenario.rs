//! `shoal.Scenario`: a scenario file (a run, or a set of runs differing in their start).

use crate::simulation::Simulation;
use crate::ScenarioError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

pub(crate) fn scenario_error(e: shoal_env::ScenarioError) -> PyErr {
    ScenarioError::new_err(e.to_string())
}

/// A validated scenario: environment, swimmer, source, starts, duration and step settings.
///
/// Immutable; the `with_*` methods return changed copies. Picklable (as its RON text).
#[pyclass(module = "shoal", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct Scenario {
    pub(crate) inner: shoal_env::Scenario,
}

impl Scenario {
    fn checked(inner: shoal_env::Scenario) -> PyResult<Scenario> {
        inner.validate().map_err(scenario_error)?;
        Ok(Scenario { inner })
    }
}

#[pymethods]
impl Scenario {
    /// Reads, parses and validates the scenario file at `path` (RON); errors raise
    /// `ScenarioError` with `path:line:column: field ...: message`, as `shoal validate` prints.
    #[staticmethod]
    fn load(path: std::path::PathBuf) -> PyResult<Scenario> {
        shoal_env::Scenario::load(&path)
            .map(|inner| Scenario { inner })
            .map_err(scenario_error)
    }

    /// Parses and validates RON text; `origin` names it in error messages.
    #[staticmethod]
    #[pyo3(signature = (text, origin = "<string>"))]
    fn from_ron(text: &str, origin: &str) -> PyResult<Scenario> {
        shoal_env::Scenario::parse(text, origin)
            .map(|inner| Scenario { inner })
            .map_err(scenario_error)
    }

    /// The swimmer and its controller as RON text (the `swimmer:` field), e.g. for
    /// `shoal.gym.SwimmerEnv(swimmer=...)`.
    #[getter]
    fn swimmer(&self) -> String {
        crate::spec::to_ron(&self.inner.swimmer)
    }

    /// Checks every value a run would use (raises `ScenarioError`; a parsed scenario passes).
    fn validate(&self) -> PyResult<()> {
        self.inner.validate().map_err(scenario_error)
    }

    /// The scenario as RON text, which `from_ron` reads back to an equal scenario.
    fn to_ron(&self) -> String {
        self.inner.to_ron()
    }

    /// Free text: what the run reproduces.
    #[getter]
    fn description(&self) -> String {
        self.inner.description.clone()
    }

    /// Simulated time of each run, s (warm-up included).
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.duration
    }

    /// Seed of the random starts.
    #[getter]
    fn seed(&self) -> u64 {
        self.inner.seed
    }

    /// Number of runs (starts).
    #[getter]
    fn run_count(&self) -> usize {
        self.inner.run_count()
    }

    /// Steps of one run (duration / dt).
    #[getter]
    fn steps(&self) -> u64 {
        self.inner.steps()
    }

    /// Time step, s.
    #[getter]
    fn dt(&self) -> f32 {
        self.inner.step.dt
    }

    /// The environment's short name (`tank`, `cloud`, `drag`, ...).
    #[getter]
    fn environment(&self) -> &'static str {
        self.inner.environment.name()
    }

    /// The starts as `[((x, y), heading), ...]` (m, rad), random ones drawn from the seed.
    fn starts(&self) -> Vec<((f32, f32), f32)> {
        self.inner
            .starts()
            .iter()
            .map(|s| ((s.center.x, s.center.y), s.heading))
            .collect()
    }

    /// A copy with the first `runs` runs only (random starts: `runs` starts drawn).
    fn with_runs(&self, runs: usize) -> PyResult<Scenario> {
        let inner = self.inner.clone().with_runs(runs).map_err(scenario_error)?;
        Scenario::checked(inner)
    }

    /// A copy with another duration, s.
    fn with_duration(&self, duration: f64) -> PyResult<Scenario> {
        let mut inner = self.inner.clone();
        inner.duration = duration;
        Scenario::checked(inner)
    }

    /// A copy with another seed of the random starts.
    fn with_seed(&self, seed: u64) -> PyResult<Scenario> {
        let mut inner = self.inner.clone();
        inner.seed = seed;
        Scenario::checked(inner)
    }

    /// The simulation of run `run` (0-based), at time 0.
    #[pyo3(signature = (run = 0))]
    fn simulation(&self, run: usize) -> PyResult<Simulation> {
        Simulation::from_scenario(&self.inner, run)
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let from_ron = py.get_type::<Scenario>().getattr("from_ron")?;
        let text = slf.get().inner.to_ron();
        PyTuple::new(
            py,
            [from_ron.into_any(), PyTuple::new(py, [text])?.into_any()],
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario({:?}: {} run(s) of {} s in {})",
            self.inner.description,
            self.inner.run_count(),
            self.inner.duration,
            self.inner.environment.name()
        )
    }
}
