//! `shoal.EvaluationSpec` and `shoal.Encoding`: how genomes become swimmers and are scored.

use crate::scenario::Scenario;
use crate::{f64_array, SpecError};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use ron::extensions::Extensions;

pub(crate) fn spec_error(e: impl std::fmt::Display) -> PyErr {
    SpecError::new_err(e.to_string())
}

/// The RON dialect of scenario and spec files: `Variant(field: ...)` for newtype variants
/// holding structs, and bare values for options.
pub(crate) fn ron_options() -> ron::Options {
    ron::Options::default()
        .with_default_extension(Extensions::UNWRAP_VARIANT_NEWTYPES | Extensions::IMPLICIT_SOME)
}

pub(crate) fn to_ron<T: serde::Serialize>(value: &T) -> String {
    let pretty = ron::ser::PrettyConfig::new().indentor("    ".to_string());
    ron_options()
        .to_string_pretty(value, pretty)
        .expect("specs hold only serialisable values")
}

/// How genomes are scored: the encoding, the environment, the starts, the duration, the step
/// settings, the fitness (higher is better) and the seed, as `shoal evaluate --spec` reads it.
///
/// Immutable and picklable (as its JSON text, which round-trips every number exactly), so it
/// can be sent to worker processes; equal specs compare equal.
#[pyclass(module = "shoal", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct EvaluationSpec {
    pub(crate) inner: shoal_evolve::EvaluationSpec,
}

impl EvaluationSpec {
    fn checked(inner: shoal_evolve::EvaluationSpec) -> PyResult<EvaluationSpec> {
        inner.validate().map_err(spec_error)?;
        Ok(EvaluationSpec { inner })
    }
}

#[pymethods]
impl EvaluationSpec {
    /// Parses and validates RON text (the format of `shoal evaluate --spec FILE`).
    #[staticmethod]
    #[pyo3(signature = (text, origin = "<string>"))]
    fn from_ron(text: &str, origin: &str) -> PyResult<EvaluationSpec> {
        shoal_evolve::EvaluationSpec::parse(text, origin)
            .map(|inner| EvaluationSpec { inner })
            .map_err(spec_error)
    }

    /// Parses and validates JSON text (the serde form of the same structure, as `to_json`
    /// writes it).
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<EvaluationSpec> {
        let inner: shoal_evolve::EvaluationSpec =
            serde_json::from_str(text).map_err(|e| spec_error(format!("spec JSON: {e}")))?;
        EvaluationSpec::checked(inner)
    }

    /// Reads a spec file: JSON if its name ends in `.json`, RON otherwise.
    #[staticmethod]
    fn load(path: std::path::PathBuf) -> PyResult<EvaluationSpec> {
        let text = std::fs::read_to_string(&path)
            .map_err(|e| spec_error(format!("{}: {e}", path.display())))?;
        if path.extension().is_some_and(|e| e == "json") {
            EvaluationSpec::from_json(&text)
        } else {
            EvaluationSpec::from_ron(&text, &path.display().to_string())
        }
    }

    /// The spec as RON text (readable by `shoal evaluate --spec`).
    fn to_ron(&self) -> String {
        to_ron(&self.inner)
    }

    /// The spec as JSON text.
    fn to_json(&self) -> String {
        serde_json::to_string(&self.inner).expect("specs hold only serialisable values")
    }

    /// The encoding (gene names and bounds).
    #[getter]
    fn encoding(&self) -> Encoding {
        Encoding {
            inner: self.inner.encoding.clone(),
        }
    }

    /// Seed of the random starts (and of every genome given no seed of its own).
    #[getter]
    fn seed(&self) -> u64 {
        self.inner.seed
    }

    /// Simulated time of each run, s.
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.duration
    }

    /// Runs (starts) per genome.
    #[getter]
    fn start_count(&self) -> usize {
        self.inner.starts.count()
    }

    /// Genome length.
    #[getter]
    fn genome_length(&self) -> usize {
        self.inner.encoding.len()
    }

    /// Gene names in genome order, e.g. `amplitude[0]`.
    #[getter]
    fn gene_names(&self) -> Vec<String> {
        self.encoding().gene_names()
    }

    /// Lower bounds of the genes, float64 array (units per gene: see `docs/evolution.md`).
    #[getter]
    fn lower<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.encoding().lower(py)
    }

    /// Upper bounds of the genes, float64 array.
    #[getter]
    fn upper<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.encoding().upper(py)
    }

    /// A copy with another duration, s.
    fn with_duration(&self, duration: f64) -> PyResult<EvaluationSpec> {
        let mut inner = self.inner.clone();
        inner.duration = duration;
        EvaluationSpec::checked(inner)
    }

    /// A copy with another seed.
    fn with_seed(&self, seed: u64) -> PyResult<EvaluationSpec> {
        let mut inner = self.inner.clone();
        inner.seed = seed;
        EvaluationSpec::checked(inner)
    }

    /// The runs an evaluation of `genome` makes, as a scenario (RON text, runnable with
    /// `shoal run`); random starts are drawn from `seed` (the spec's by default). Genes are
    /// clipped to their bounds, as in evaluation; a genome of the wrong length, with a
    /// non-finite gene, or whose body is refused raises `SpecError`.
    #[pyo3(signature = (genome, seed = None))]
    fn decode(&self, genome: Vec<f64>, seed: Option<u64>) -> PyResult<String> {
        Ok(self.scenario(genome, seed)?.inner.to_ron())
    }

    /// As `decode`, as a `Scenario`.
    #[pyo3(signature = (genome, seed = None))]
    fn scenario(&self, genome: Vec<f64>, seed: Option<u64>) -> PyResult<Scenario> {
        let swimmer = self.inner.encoding.decode(&genome).map_err(spec_error)?;
        let inner = self
            .inner
            .scenario(swimmer, seed.unwrap_or(self.inner.seed));
        inner.validate().map_err(spec_error)?;
        Ok(Scenario { inner })
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let from_json = py.get_type::<EvaluationSpec>().getattr("from_json")?;
        let text = slf.get().to_json();
        PyTuple::new(
            py,
            [from_json.into_any(), PyTuple::new(py, [text])?.into_any()],
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "EvaluationSpec({} genes, {} start(s) of {} s in {}, seed {})",
            self.inner.encoding.len(),
            self.inner.starts.count(),
            self.inner.duration,
            self.inner.environment_name(),
            self.inner.seed
        )
    }
}

/// How a flat vector of genes becomes a swimmer: gene names, bounds and decoding.
#[pyclass(module = "shoal", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct Encoding {
    inner: shoal_evolve::Encoding,
}

#[pymethods]
impl Encoding {
    /// Parses and validates an encoding in RON, e.g. `Gait(amplitude: (0.0, 0.7))`.
    #[staticmethod]
    fn from_ron(text: &str) -> PyResult<Encoding> {
        let inner: shoal_evolve::Encoding = ron_options()
            .from_str(text)
            .map_err(|e| spec_error(format!("encoding: {e}")))?;
        inner.validate().map_err(spec_error)?;
        Ok(Encoding { inner })
    }

    /// The encoding as RON text.
    fn to_ron(&self) -> String {
        to_ron(&self.inner)
    }

    /// Gene names in genome order.
    #[getter]
    fn gene_names(&self) -> Vec<String> {
        self.inner.genes().into_iter().map(|g| g.name).collect()
    }

    /// Lower bounds, float64 array.
    #[getter]
    fn lower<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let lo: Vec<f64> = self.inner.genes().iter().map(|g| g.lo).collect();
        f64_array(py, &lo)
    }

    /// Upper bounds, float64 array.
    #[getter]
    fn upper<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let hi: Vec<f64> = self.inner.genes().iter().map(|g| g.hi).collect();
        f64_array(py, &hi)
    }

    /// The centre of every gene's bounds (a neutral first genome), float64 array.
    fn center<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        f64_array(py, &self.inner.center())
    }

    /// The swimmer of `genome` as RON text (the `swimmer:` field of a scenario); genes are
    /// clipped to their bounds.
    fn decode(&self, genome: Vec<f64>) -> PyResult<String> {
        let swimmer = self.inner.decode(&genome).map_err(spec_error)?;
        Ok(to_ron(&swimmer))
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let from_ron = py.get_type::<Encoding>().getattr("from_ron")?;
        let text = slf.get().to_ron();
        PyTuple::new(
            py,
            [from_ron.into_any(), PyTuple::new(py, [text])?.into_any()],
        )
    }

    fn __repr__(&self) -> String {
        format!("Encoding({} genes)", self.inner.len())
    }
}
