//! Entering rayon's pool: the one place the library does it, and the serial path of small
//! systems, which never does.

use std::cell::Cell;

/// Particle count below which the fast pipeline steps on the calling thread without rayon
/// ([`ParticleSystem::runs_serially`](crate::ParticleSystem::runs_serially)): a second thread
/// gains nothing on the 1,458 particles of a 5 m tank and 1.46× on the 5,618 of a 10 m tank
/// (docs/performance.md), while each fork and each entry into the pool costs a hand-off.
pub const SERIAL_BELOW: usize = 3000;

thread_local! {
    /// Set while a step runs serially on this thread.
    static SERIAL: Cell<bool> = const { Cell::new(false) };
}

/// Runs `f` on a worker of the current rayon pool: directly when called from one, else by
/// entering the pool once for all of `f`. From outside the pool every parallel region would
/// hand its work to a pool thread and sleep until woken (on one thread, half a small cloud's
/// step went to those context switches); on a worker the regions are joined without sleeping.
/// So a caller stepping many times should wrap the whole run in it, not each step.
pub fn on_worker<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    if rayon::current_thread_index().is_some() || serial() {
        f()
    } else {
        rayon::scope(|_| f())
    }
}

/// True while a serial step runs on this thread: the parallel regions run inline, in the
/// order a one-thread pool runs them (so with the same results).
#[inline]
pub(crate) fn serial() -> bool {
    SERIAL.get()
}

/// Runs `f` with this thread's parallel regions inline ([`serial`]).
pub(crate) fn serially<R>(f: impl FnOnce() -> R) -> R {
    struct Restore(bool);
    impl Drop for Restore {
        fn drop(&mut self) {
            SERIAL.set(self.0);
        }
    }
    let _restore = Restore(SERIAL.replace(true));
    f()
}

/// Threads the parallel regions may use: 1 in a serial step, else the current pool's.
#[inline]
pub(crate) fn threads() -> usize {
    if serial() {
        1
    } else {
        rayon::current_num_threads()
    }
}

#[cfg(test)]
mod tests {
    use crate::{scenes, SolverMode};

    /// FNV-1a over the bits of every position and velocity after `steps` steps of a `side` m
    /// tank on a two-thread pool, with the step forced serial or left to choose.
    fn tank_state(side: f32, steps: usize, force_serial: bool) -> (u64, bool) {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        let (mut system, mut bodies) = scenes::tank(side, 2, SolverMode::Parallel).unwrap();
        let chose_serial = pool.install(|| system.runs_serially());
        pool.install(|| {
            for _ in 0..steps {
                if force_serial {
                    super::serially(|| system.step(0.001, &mut bodies)).unwrap();
                } else {
                    system.step(0.001, &mut bodies).unwrap();
                }
            }
        });
        let words = system.positions().iter().chain(system.velocities());
        let hash = words
            .flat_map(|v| [v.x.to_bits(), v.y.to_bits()])
            .fold(0xcbf2_9ce4_8422_2325, |h: u64, w| {
                (h ^ u64::from(w)).wrapping_mul(0x0100_0000_01b3)
            });
        (hash, chose_serial)
    }

    /// The serial path is a one-thread run: bit for bit what two threads give, on a tank
    /// large enough (5,618 particles) that two threads would otherwise be used.
    #[test]
    fn a_serial_step_matches_a_two_thread_step() {
        let (parallel, chose_serial) = tank_state(10.0, 40, false);
        assert!(
            !chose_serial,
            "a 10 m tank on two threads steps in parallel"
        );
        let (serial, _) = tank_state(10.0, 40, true);
        assert_eq!(serial, parallel);
    }

    /// A 5 m tank (1,458 particles) is below `SERIAL_BELOW` and steps serially by itself.
    #[test]
    fn a_small_system_steps_serially() {
        let (_, chose_serial) = tank_state(5.0, 1, false);
        assert!(chose_serial);
    }
}
