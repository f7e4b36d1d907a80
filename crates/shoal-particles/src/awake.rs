//! Keeping a second worker awake through a step's serial gaps.
//!
//! A step of the fast mode opens several short parallel regions with serial work between them.
//! An idle rayon worker spins only a few microseconds before it sleeps, and waking it for the
//! next region costs about 50 µs (measured in the `speed3` work, docs/performance.md), several
//! times a step. While a step runs alone in the process, one job of it therefore keeps another
//! worker busy taking the step's own parallel work (`rayon::yield_now`) until the step ends.
//! Which thread runs a job does not change any result: the work is cut the same way.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Steps running now in this process.
static STEPPING: AtomicUsize = AtomicUsize::new(0);

/// Steps so far that ran with a second worker kept awake.
static KEPT_AWAKE: AtomicUsize = AtomicUsize::new(0);

/// How many particle steps in this process so far ran with a second worker kept awake through
/// their serial gaps (a diagnostic: a step shares the pool with other steps, or runs on a
/// one-thread pool, without it).
pub fn steps_with_awake_worker() -> usize {
    KEPT_AWAKE.load(Ordering::Relaxed)
}

/// Pauses between two looks for work by the worker kept awake. Each look (`yield_now`) reads
/// the other worker's job queue, which that worker writes at every fork and join; looking
/// after every single pause slowed the stepping thread's own jobs by up to a third
/// (timestamps per job, docs/performance.md), while a few pauses cost under a microsecond of
/// wake-up.
const PAUSES_BETWEEN_LOOKS: usize = 8;

struct Stepping;

impl Drop for Stepping {
    fn drop(&mut self) {
        STEPPING.fetch_sub(1, Ordering::AcqRel);
    }
}

/// Sets `done` when dropped, so that the waiting worker is released even if the step panics.
struct Finish<'a>(&'a AtomicBool);

impl Drop for Finish<'_> {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Release);
    }
}

/// Runs `step` on this worker. If the pool has another worker and no other step is running in
/// the process (several simulations side by side already fill the pool, and a waiting worker
/// could take up a whole other run), a second job keeps one more worker taking the pool's
/// pending work until `step` returns. Must be called from inside the pool.
pub(crate) fn with_awake_worker<R: Send>(step: impl FnOnce() -> R + Send) -> R {
    let _stepping = Stepping;
    let alone = STEPPING.fetch_add(1, Ordering::AcqRel) == 0;
    if !alone || rayon::current_num_threads() < 2 {
        return step();
    }
    KEPT_AWAKE.fetch_add(1, Ordering::Relaxed);
    let done = AtomicBool::new(false);
    let (result, ()) = rayon::join(
        || {
            let _finish = Finish(&done);
            step()
        },
        || {
            while !done.load(Ordering::Acquire) {
                if rayon::yield_now() != Some(rayon::Yield::Executed) {
                    for _ in 0..PAUSES_BETWEEN_LOOKS {
                        std::hint::spin_loop();
                    }
                }
            }
        },
    );
    result
}
