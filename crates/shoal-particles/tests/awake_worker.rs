//! A second worker kept awake through a step's serial gaps changes only who runs the step's
//! parallel work, never its results. One test in this binary, so no other step shares the
//! process and the awake path is taken.

use shoal_particles::{hand_offs_taken, scenes, steps_with_awake_worker, SolverMode};

const DT: f32 = 1.0e-3;

fn state_after(steps: usize, pool: Option<&rayon::ThreadPool>) -> Vec<u32> {
    let run = || {
        let (mut system, mut walls) = scenes::tank(5.0, 2, SolverMode::Parallel).unwrap();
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

#[test]
fn an_awake_worker_leaves_every_result_bit_identical() {
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
    };
    let (one, two) = (pool(1), pool(2));
    let before = steps_with_awake_worker();
    let single = state_after(500, Some(&one));
    // A one-thread pool has no second worker to keep awake.
    assert_eq!(steps_with_awake_worker(), before);
    let handed = hand_offs_taken();
    let inside = state_after(500, Some(&two));
    // Inside a two-thread pool every step is alone in the process, so each takes the path,
    // and the second thread takes work through the hand-off slot (a 5 m tank has 20 rows,
    // so each step forks a dozen times; every fork may be taken back, but not all of them
    // over 500 steps with the other thread waiting for work).
    assert_eq!(steps_with_awake_worker(), before + 500);
    assert!(
        hand_offs_taken() > handed + 500,
        "{} hand-offs",
        hand_offs_taken() - handed
    );
    // Called from outside any pool, the step enters the global pool (its size is the
    // machine's; with one core there is nothing to keep awake, which is also correct).
    let outside = state_after(500, None);
    assert_eq!(single.len(), 2 * 2 * 1458);
    assert!(
        single == inside,
        "awake worker in a two-thread pool changed the results"
    );
    assert!(
        single == outside,
        "stepping from outside the pool changed the results"
    );
}
