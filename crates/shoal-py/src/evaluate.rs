//! Batch evaluation from Python: one call per batch, the GIL released around the whole batch,
//! the genomes spread over a rayon pool exactly as `shoal evaluate` spreads them.

use crate::spec::EvaluationSpec;
use crate::{array, f64_bytes};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use shoal_evolve::{evaluate_batch_seeded, Evaluation, Measures, Status};

/// Names of the per-start measures, in the order of the last axis of `measures`.
const MEASURES: [&str; 13] = [
    "start_x",
    "start_y",
    "end_x",
    "end_y",
    "start_heading",
    "displacement",
    "forward",
    "speed",
    "mean_source_distance",
    "final_source_distance",
    "actuator_work",
    "mass",
    "simulated_s",
];

fn measure_row(m: &Measures) -> [f64; 13] {
    [
        m.start.x as f64,
        m.start.y as f64,
        m.end.x as f64,
        m.end.y as f64,
        m.start_heading as f64,
        m.displacement,
        m.forward,
        m.speed,
        m.mean_source_distance,
        m.final_source_distance,
        m.actuator_work,
        m.mass,
        m.simulated_s,
    ]
}

/// The names of the last axis of `Results.measures`.
#[pyfunction]
pub fn measure_names() -> Vec<&'static str> {
    MEASURES.to_vec()
}

/// For measuring the boundary's cost: the seconds `evaluate_batch` takes on the pool for
/// these genomes (spec seed), timed inside Rust around the same call `evaluate_raw` and
/// `shoal evaluate` make, with no conversion on either side of it.
#[pyfunction]
#[pyo3(signature = (genomes, rows, cols, spec, threads = None))]
pub fn rust_batch_seconds(
    py: Python<'_>,
    genomes: &[u8],
    rows: usize,
    cols: usize,
    spec: &EvaluationSpec,
    threads: Option<usize>,
) -> PyResult<f64> {
    let genes = decode_genomes(genomes, rows, cols)?;
    let pool = crate::pools::pool(threads)?;
    let spec = &spec.inner;
    let seeds = vec![spec.seed; rows];
    Ok(py.detach(|| {
        let clock = std::time::Instant::now();
        let evals = pool.install(|| evaluate_batch_seeded(&genes, &seeds, spec));
        let s = clock.elapsed().as_secs_f64();
        drop(evals);
        s
    }))
}

fn decode_genomes(genomes: &[u8], rows: usize, cols: usize) -> PyResult<Vec<Vec<f64>>> {
    if rows.checked_mul(cols).and_then(|n| n.checked_mul(8)) != Some(genomes.len()) {
        return Err(PyValueError::new_err(format!(
            "genomes: {} bytes for a ({rows}, {cols}) float64 array",
            genomes.len()
        )));
    }
    Ok(if cols == 0 {
        vec![Vec::new(); rows]
    } else {
        genomes
            .chunks_exact(8 * cols)
            .map(|row| {
                row.chunks_exact(8)
                    .map(|b| f64::from_ne_bytes(b.try_into().expect("8 bytes")))
                    .collect()
            })
            .collect()
    })
}

/// `genomes`: `rows * cols` native float64 values, row-major; `seeds`: `rows` native uint64
/// values or None (the spec's seed for all). Returns a dict of arrays (see `shoal.Results`).
#[pyfunction]
#[pyo3(signature = (genomes, rows, cols, spec, seeds = None, threads = None))]
pub fn evaluate_raw<'py>(
    py: Python<'py>,
    genomes: &[u8],
    rows: usize,
    cols: usize,
    spec: &EvaluationSpec,
    seeds: Option<&[u8]>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let genes = decode_genomes(genomes, rows, cols)?;
    let seeds: Vec<u64> = match seeds {
        None => vec![spec.inner.seed; rows],
        Some(b) if b.len() == 8 * rows => b
            .chunks_exact(8)
            .map(|b| u64::from_ne_bytes(b.try_into().expect("8 bytes")))
            .collect(),
        Some(b) => {
            return Err(PyValueError::new_err(format!(
                "seeds: {} values for {rows} genomes",
                b.len() / 8
            )))
        }
    };
    let pool = crate::pools::pool(threads)?;
    let spec = &spec.inner;
    // As `shoal evaluate`: the batch installed on a pool of the asked size.
    let evals: Vec<Evaluation> =
        py.detach(|| pool.install(|| evaluate_batch_seeded(&genes, &seeds, spec)));
    results(py, &evals, spec.starts.count())
}

fn results<'py>(
    py: Python<'py>,
    evals: &[Evaluation],
    starts: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let p = evals.len();
    let k = MEASURES.len();
    let mut per_start = vec![f64::NAN; p * starts];
    let mut measures = vec![f64::NAN; p * starts * k];
    for (i, e) in evals.iter().enumerate() {
        for (s, f) in e.per_start.iter().take(starts).enumerate() {
            per_start[i * starts + s] = *f;
        }
        for (s, m) in e.measures.iter().take(starts).enumerate() {
            let at = (i * starts + s) * k;
            measures[at..at + k].copy_from_slice(&measure_row(m));
        }
    }
    let d = PyDict::new(py);
    let col = |f: fn(&Evaluation) -> f64| f64_bytes(evals.iter().map(f));
    d.set_item("fitness", array(py, &col(|e| e.fitness), "float64", &[p])?)?;
    d.set_item(
        "fitness_std",
        array(py, &col(|e| e.fitness_std), "float64", &[p])?,
    )?;
    d.set_item("wall_s", array(py, &col(|e| e.wall_s), "float64", &[p])?)?;
    let seeds: Vec<u8> = evals.iter().flat_map(|e| e.seed.to_ne_bytes()).collect();
    d.set_item("seeds", array(py, &seeds, "uint64", &[p])?)?;
    let failed: Vec<u8> = evals.iter().map(|e| e.is_failed() as u8).collect();
    d.set_item("failed", array(py, &failed, "bool", &[p])?)?;
    let reasons: Vec<Option<&str>> = evals
        .iter()
        .map(|e| match &e.status {
            Status::Ok => None,
            Status::Failed { reason } => Some(reason.as_str()),
        })
        .collect();
    d.set_item("reasons", reasons)?;
    d.set_item(
        "per_start",
        array(py, &f64_bytes(per_start), "float64", &[p, starts])?,
    )?;
    d.set_item(
        "measures",
        array(py, &f64_bytes(measures), "float64", &[p, starts, k])?,
    )?;
    // The records exactly as `shoal evaluate` writes them (its `evaluation` field).
    let json = serde_json::to_string(evals)
        .map_err(|e| PyValueError::new_err(format!("results JSON: {e}")))?;
    d.set_item("json", json)?;
    Ok(d)
}
