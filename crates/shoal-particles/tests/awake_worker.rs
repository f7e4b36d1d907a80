//! A second worker kept awake through a step's serial gaps (`keep_worker_awake`) changes only
//! who runs the step's parallel work, never its results. One test in this binary, so no other
//! step shares the process and the awake path is taken. With `--features bench-internals` it
//! also checks, by the scheduler's counters, that the path was taken.

use shoal_particles::{scenes, SolverMode};

const DT: f32 = 1.0e-3;

fn state_after(steps: usize, awake: bool, pool: Option<&rayon::ThreadPool>) -> Vec<u32> {
    let run = || {
        let (mut system, mut walls) = scenes::tank(5.0, 2, SolverMode::Parallel).unwrap();
        system.set_keep_worker_awake(awake);
        for _ in 0..steps {
            system.step(DT, &mut walls).unwrap();
        }
        system
            .positions()
            .iter()
            .chain(system.velocities())
            .flat_map(|v| [v.x.to_bits(), v.y.to_bits()])
            .collect::<Vec<u32>>()
    };
    match pool {
        Some(p) => p.install(run),
        None => run(),
    }
}

/// The scheduler's counters (steps kept awake, hand-offs taken), when exposed.
fn counters() -> Option<(usize, usize)> {
    #[cfg(feature = "bench-internals")]
    {
        use shoal_particles::internals::{hand_offs_taken, steps_with_awake_worker};
        Some((steps_with_awake_worker(), hand_offs_taken()))
    }
    #[cfg(not(feature = "bench-internals"))]
    None
}

#[test]
fn an_awake_worker_leaves_every_result_bit_identical() {
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
    };
    let (one, two) = (pool(1), pool(2));
    let c0 = counters();
    let single = state_after(500, true, Some(&one));
    // A one-thread pool has no second worker to keep awake.
    let c1 = counters();
    assert_eq!(c1.map(|c| c.0), c0.map(|c| c.0));
    let off = state_after(500, false, Some(&two));
    // Turned off, no step keeps a worker awake.
    let c2 = counters();
    assert_eq!(c2.map(|c| c.0), c1.map(|c| c.0));
    let inside = state_after(500, true, Some(&two));
    if let (Some((steps1, handed1)), Some((steps2, handed2))) = (c2, counters()) {
        // Inside a two-thread pool every step is alone in the process, so each takes the
        // path, and the second thread takes some work through the hand-off slot (how much
        // depends on the machine's load: every fork may be taken back, but not all of them
        // over 500 steps with the other thread waiting for work).
        assert_eq!(steps2, steps1 + 500);
        assert!(handed2 > handed1, "no hand-off taken");
    }
    // Called from outside any pool, the step enters the global pool (its size is the
    // machine's; with one core there is nothing to keep awake, which is also correct).
    let outside = state_after(500, true, None);
    assert_eq!(single.len(), 2 * 2 * 1458);
    assert!(
        single == off,
        "two threads without the awake worker changed the results"
    );
    assert!(
        single == inside,
        "awake worker in a two-thread pool changed the results"
    );
    assert!(
        single == outside,
        "stepping from outside the pool changed the results"
    );
}
