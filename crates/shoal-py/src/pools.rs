//! The rayon pools the module runs on: built once per (process, thread count).
//!
//! Not rayon's global pool: a process forked after its workers started (multiprocessing's
//! default on Linux, e.g. `gymnasium.vector.AsyncVectorEnv`) inherits the pool but not its
//! threads, and work sent to it would wait forever. A pool remembers the process that built
//! it; a forked child builds its own.

use pyo3::exceptions::PyValueError;
use pyo3::PyResult;
use std::collections::BTreeMap;
use std::sync::{Arc, Mutex};

type Pools = BTreeMap<(u32, usize), Arc<rayon::ThreadPool>>;

/// Worker threads when none are asked for: `RAYON_NUM_THREADS` if set, else every core.
fn default_threads() -> usize {
    std::env::var("RAYON_NUM_THREADS")
        .ok()
        .and_then(|s| s.parse().ok())
        .filter(|&n: &usize| n > 0)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

/// The pool of `threads` workers (default: `default_threads()`) of this process.
pub(crate) fn pool(threads: Option<usize>) -> PyResult<Arc<rayon::ThreadPool>> {
    static POOLS: Mutex<Pools> = Mutex::new(BTreeMap::new());
    let threads = match threads {
        Some(0) => return Err(PyValueError::new_err("threads = 0: must be at least 1")),
        Some(n) => n,
        None => default_threads(),
    };
    let pid = std::process::id();
    let mut pools = POOLS.lock().unwrap_or_else(|p| p.into_inner());
    if let Some(p) = pools.get(&(pid, threads)) {
        return Ok(p.clone());
    }
    // Pools of the parent process have no threads here: forget them without dropping (their
    // workers cannot be told to stop).
    let stale: Vec<_> = pools.keys().filter(|k| k.0 != pid).copied().collect();
    for k in stale {
        if let Some(p) = pools.remove(&k) {
            std::mem::forget(p);
        }
    }
    let p = Arc::new(
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| PyValueError::new_err(format!("threads = {threads}: {e}")))?,
    );
    pools.insert((pid, threads), p.clone());
    Ok(p)
}
