//! The particle step allocates nothing in steady state (buffers are kept between steps).
//! Its own test binary, because the counting allocator is process-wide.

use shoal_particles::{scenes, SolverMode};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator unchanged, only counting calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn steady_state_steps_do_not_allocate() {
    for (mode, threads) in [
        (SolverMode::LiquidfunOrder, 1),
        (SolverMode::Parallel, 1),
        (SolverMode::Parallel, 2),
    ] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let (mut system, mut walls) = scenes::tank(5.0, 2, mode).unwrap();
            // Warm-up: buffers reach their working sizes (contact lists peak in the boil).
            for _ in 0..300 {
                system.step(0.001, &mut walls).unwrap();
            }
            let before = ALLOCATIONS.load(Ordering::Relaxed);
            for _ in 0..200 {
                system.step(0.001, &mut walls).unwrap();
            }
            let during = ALLOCATIONS.load(Ordering::Relaxed) - before;
            // Every buffer (keys, sort pairs, permutation scratch, per-row contact lists, body
            // contacts) is reused; rayon's join and parallel iterators work on the stack.
            assert_eq!(during, 0, "{mode:?} x{threads}: allocations in 200 steps");
        });
    }
}
