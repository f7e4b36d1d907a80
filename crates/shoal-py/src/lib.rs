//! The native module `shoal._shoal` of the Python package `shoal` (documented in
//! `docs/python.md`): scenarios, evaluation specs and encodings, batch evaluation on the Rust
//! pool with the GIL released, and simulations whose state comes out as numpy arrays.
//!
//! Arrays cross the boundary as bytes: numpy's C API is not part of Python's stable ABI, and
//! one copy of a particle layer (tens of kB) costs microseconds beside a step of it.

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyTuple};

mod evaluate;
mod open_loop;
mod pools;
mod scenario;
mod simulation;
mod spec;

create_exception!(
    shoal,
    ScenarioError,
    PyValueError,
    "A scenario that cannot be read, is malformed, or describes an impossible run; the message is the CLI's (`FILE:LINE:COLUMN: field `...`: ...`)."
);
create_exception!(
    shoal,
    SpecError,
    PyValueError,
    "An evaluation spec or encoding that cannot be read or is invalid, or a genome that cannot be decoded."
);
create_exception!(
    shoal,
    SimulationError,
    PyRuntimeError,
    "A simulation that stopped: unstable, past a resource limit, or a file it could not write."
);

/// A numpy array of `dtype` and `shape` over a fresh copy of `bytes` (writable, owned by the
/// array: later steps of the simulation do not change it).
pub(crate) fn array<'py>(
    py: Python<'py>,
    bytes: &[u8],
    dtype: &str,
    shape: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    let buffer = PyByteArray::new(py, bytes);
    let np = py.import("numpy")?;
    let flat = np.call_method1("frombuffer", (buffer, dtype))?;
    flat.call_method1("reshape", (PyTuple::new(py, shape)?,))
}

/// Native-endian bytes of `values` (read back by numpy's native dtypes).
pub(crate) fn f32_bytes(values: impl IntoIterator<Item = f32>) -> Vec<u8> {
    values.into_iter().flat_map(f32::to_ne_bytes).collect()
}

/// Native-endian bytes of `values`.
pub(crate) fn f64_bytes(values: impl IntoIterator<Item = f64>) -> Vec<u8> {
    values.into_iter().flat_map(f64::to_ne_bytes).collect()
}

/// A float64 array from a list of values.
pub(crate) fn f64_array<'py>(py: Python<'py>, values: &[f64]) -> PyResult<Bound<'py, PyAny>> {
    array(
        py,
        &f64_bytes(values.iter().copied()),
        "float64",
        &[values.len()],
    )
}

#[pymodule]
fn _shoal(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("FAILED_FITNESS", shoal_evolve::FAILED_FITNESS)?;
    m.add("ScenarioError", py.get_type::<ScenarioError>())?;
    m.add("SpecError", py.get_type::<SpecError>())?;
    m.add("SimulationError", py.get_type::<SimulationError>())?;
    m.add_class::<scenario::Scenario>()?;
    m.add_class::<spec::EvaluationSpec>()?;
    m.add_class::<spec::Encoding>()?;
    m.add_class::<simulation::Simulation>()?;
    m.add_class::<simulation::Pose>()?;
    m.add_class::<open_loop::OpenLoopSwimmer>()?;
    m.add_function(wrap_pyfunction!(open_loop::open_loop_swimmer, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate::evaluate_raw, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate::measure_names, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate::rust_batch_seconds, m)?)?;
    Ok(())
}
