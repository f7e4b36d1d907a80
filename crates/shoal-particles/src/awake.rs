//! Keeping a second worker awake through a step's serial gaps.
//!
//! A step of the fast mode opens several short parallel regions with serial work between them.
//! An idle rayon worker spins only a few microseconds before it sleeps, and waking it for the
//! next region costs about 50 µs (measured in the `speed3` work, docs/performance.md), several
//! times a step. While a step runs alone in the process, one job of it therefore keeps another
//! worker busy taking the step's own parallel work (`rayon::yield_now`) until the step ends.
//! Which thread runs a job does not change any result: the work is cut the same way.

use std::any::Any;
use std::cell::{Cell, UnsafeCell};
use std::sync::atomic::{AtomicBool, AtomicPtr, AtomicUsize, Ordering};

/// Steps running now in this process.
static STEPPING: AtomicUsize = AtomicUsize::new(0);

/// Steps so far that ran with a second worker kept awake.
static KEPT_AWAKE: AtomicUsize = AtomicUsize::new(0);

#[cfg(feature = "bench-internals")]
/// How many particle steps in this process so far ran with a second worker kept awake through
/// their serial gaps (a diagnostic: a step shares the pool with other steps, or runs on a
/// one-thread pool, without it).
pub fn steps_with_awake_worker() -> usize {
    KEPT_AWAKE.load(Ordering::Relaxed)
}

#[cfg(feature = "bench-internals")]
/// Forks of steps so far whose second half the other thread of a two-thread pool took from
/// `join`'s hand-off slot (a diagnostic, like [`steps_with_awake_worker`]).
pub fn hand_offs_taken() -> usize {
    HAND_OFFS.load(Ordering::Relaxed)
}

static HAND_OFFS: AtomicUsize = AtomicUsize::new(0);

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

/// [`with_awake_worker`] if `on` (`ParticleSystemDef::keep_worker_awake`), else `step()`.
pub(crate) fn with_awake_worker_if<R: Send>(on: bool, step: impl FnOnce() -> R + Send) -> R {
    if on {
        with_awake_worker(step)
    } else {
        step()
    }
}

/// Runs `step` on this worker. If the pool has another worker and no other step is running in
/// the process (several simulations side by side already fill the pool, and a waiting worker
/// could take up a whole other run), a second job keeps one more worker taking the pool's
/// pending work until `step` returns. Must be called from inside the pool.
pub(crate) fn with_awake_worker<R: Send>(step: impl FnOnce() -> R + Send) -> R {
    let _stepping = Stepping;
    let alone = STEPPING.fetch_add(1, Ordering::AcqRel) == 0;
    let threads = crate::pool::threads();
    if !alone || threads < 2 {
        return step();
    }
    KEPT_AWAKE.fetch_add(1, Ordering::Relaxed);
    // On two threads the step's forks go through `join`'s hand-off slot, which both threads
    // watch without sleeping (see `join`).
    keep_awake(step, threads == 2)
}

/// [`with_awake_worker`] once it decided to keep a worker awake (`pair`: and to hand work off
/// through `join`'s slot).
fn keep_awake<R: Send>(step: impl FnOnce() -> R + Send, pair: bool) -> R {
    let done = AtomicBool::new(false);
    let (result, ()) = rayon::join(
        || {
            let _finish = Finish(&done);
            let _pair = pair.then(Pair::start);
            step()
        },
        || {
            let _pair = pair.then(Pair::start);
            while !done.load(Ordering::Acquire) {
                if run_handed_off() {
                    continue;
                }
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

thread_local! {
    /// Whether this thread is one of the two threads of a two-thread pool stepping together
    /// (see `join`).
    static PAIRED: Cell<bool> = const { Cell::new(false) };
}

/// Marks this thread as paired while alive.
struct Pair;

impl Pair {
    fn start() -> Pair {
        PAIRED.set(true);
        Pair
    }
}

impl Drop for Pair {
    fn drop(&mut self) {
        PAIRED.set(false);
    }
}

/// A closure handed to the other thread: published in `SLOT`, taken by one thread (or taken
/// back), `done` once run. Lives on the stack of the `join` that published it, which does not
/// return before it is done or taken back.
struct HandOff<F, R> {
    done: AtomicBool,
    work: UnsafeCell<Option<F>>,
    result: UnsafeCell<Option<std::thread::Result<R>>>,
}

/// A type-erased pointer to a `HandOff` and the function that runs it.
struct Erased {
    run: unsafe fn(*const ()),
    data: *const (),
}

/// The one pending hand-off (null when none).
static SLOT: AtomicPtr<Erased> = AtomicPtr::new(std::ptr::null_mut());

/// Runs a `HandOff<F, R>` taken from `SLOT`.
///
/// # Safety
/// `data` must point to a live `HandOff<F, R>` that this thread took from `SLOT`.
unsafe fn run_erased<F: FnOnce() -> R, R>(data: *const ()) {
    // SAFETY: per the contract, the hand-off is alive until `done` is stored, and only the
    // thread that took it touches `work` and `result` until then.
    unsafe {
        let h = &*(data as *const HandOff<F, R>);
        let f = (*h.work.get()).take().expect("a hand-off runs once");
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
        *h.result.get() = Some(r);
        h.done.store(true, Ordering::Release);
    }
}

/// Takes and runs the pending hand-off, if any. Returns whether it ran one.
fn run_handed_off() -> bool {
    let p = SLOT.swap(std::ptr::null_mut(), Ordering::AcqRel);
    if p.is_null() {
        return false;
    }
    HAND_OFFS.fetch_add(1, Ordering::Relaxed);
    // SAFETY: a published `Erased` stays alive until its hand-off is done or taken back, and
    // the swap made this thread its only taker.
    unsafe {
        let e = &*p;
        (e.run)(e.data);
    }
    true
}

/// `rayon::join`, except on a two-thread pool while a step runs alone: `b` is offered in a
/// hand-off slot that the other thread watches; whichever thread waits for the other runs
/// pending hand-offs or spins, and never sleeps. (rayon's waiting thread sleeps after some 30
/// µs without work, and waking it costs tens of µs more: measured as 15 % of a two-thread
/// step, idle between the step's parallel regions.) Which thread runs what changes no result.
pub(crate) fn join<A, B, RA, RB>(a: A, b: B) -> (RA, RB)
where
    A: FnOnce() -> RA + Send,
    B: FnOnce() -> RB + Send,
    RA: Send,
    RB: Send,
{
    if crate::pool::serial() {
        return (a(), b());
    }
    if !PAIRED.get() {
        return rayon::join(a, b);
    }
    let h = HandOff {
        done: AtomicBool::new(false),
        work: UnsafeCell::new(Some(b)),
        result: UnsafeCell::new(None),
    };
    let erased = Erased {
        run: run_erased::<B, RB>,
        data: &h as *const HandOff<B, RB> as *const (),
    };
    let me = &erased as *const Erased as *mut Erased;
    if SLOT
        .compare_exchange(
            std::ptr::null_mut(),
            me,
            Ordering::AcqRel,
            Ordering::Acquire,
        )
        .is_err()
    {
        // The slot holds a bigger piece of work (published higher up): run both here.
        let ra = a();
        let b = h.work.into_inner().expect("not handed off");
        return (ra, b());
    }
    let ra = std::panic::catch_unwind(std::panic::AssertUnwindSafe(a));
    if SLOT
        .compare_exchange(
            me,
            std::ptr::null_mut(),
            Ordering::AcqRel,
            Ordering::Acquire,
        )
        .is_ok()
    {
        // Not taken: run `b` here.
        let ra = ra.unwrap_or_else(|p| std::panic::resume_unwind(p));
        let b = h.work.into_inner().expect("not handed off");
        return (ra, b());
    }
    while !h.done.load(Ordering::Acquire) {
        if !run_handed_off() {
            std::hint::spin_loop();
        }
    }
    let rb = h
        .result
        .into_inner()
        .expect("a finished hand-off has a result");
    let ra = ra.unwrap_or_else(|p| std::panic::resume_unwind(p));
    (
        ra,
        rb.unwrap_or_else(|p: Box<dyn Any + Send>| std::panic::resume_unwind(p)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sum of `lo..hi` by halves through `join`.
    fn sum(lo: u64, hi: u64) -> u64 {
        if hi - lo <= 16 {
            return (lo..hi).sum();
        }
        let mid = (lo + hi) / 2;
        let (a, b) = join(|| sum(lo, mid), || sum(mid, hi));
        a + b
    }

    #[test]
    fn paired_joins_run_each_half_once_and_pass_panics_on() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        // Counted as a step, so that no step of another test pairs up at the same time.
        STEPPING.fetch_add(1, Ordering::AcqRel);
        let _stepping = Stepping;
        pool.install(|| {
            keep_awake(
                || {
                    // Exact integer sums: every leaf ran exactly once, whoever ran it.
                    for n in [1u64, 17, 1000, 100_000] {
                        assert_eq!(sum(0, n), n * (n - 1) / 2);
                    }
                    // A panic in either half reaches the caller, and the pair still works.
                    let left = std::panic::catch_unwind(|| join(|| panic!("left"), || 2));
                    assert!(left.is_err());
                    let right =
                        std::panic::catch_unwind(|| join(|| 1, || -> u32 { panic!("right") }));
                    assert!(right.is_err());
                    assert_eq!(join(|| 1, || 2), (1, 2));
                    assert_eq!(sum(0, 5000), 5000 * 4999 / 2);
                },
                true,
            )
        });
    }
}
