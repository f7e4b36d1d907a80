//! Entering rayon's pool: the one place the library does it.

/// Runs `f` on a worker of the current rayon pool: directly when called from one, else by
/// entering the pool once for all of `f`. From outside the pool every parallel region would
/// hand its work to a pool thread and sleep until woken (on one thread, half a small cloud's
/// step went to those context switches); on a worker the regions are joined without sleeping.
/// So a caller stepping many times should wrap the whole run in it, not each step.
pub fn on_worker<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    if rayon::current_thread_index().is_some() {
        f()
    } else {
        rayon::scope(|_| f())
    }
}
