//! Upper bounds on every count a scenario can ask for, checked before anything is allocated or
//! run, so that a typo (or an optimiser) cannot make a run abort on memory or never finish.
//!
//! Two of them, the particle count and the step count, are real resource limits a study may
//! need to raise: they are [`Limits`], settable per scenario (`limits: (max_particles: ...)`).
//! The others bound counts far beyond any meaningful value; they are constants.

use serde::{Deserialize, Serialize};

/// Default largest number of particles an environment may create: 5 million, about
/// 1.75 GB at the 350 bytes per particle measured (see [`BYTES_PER_PARTICLE`]), 200 times
/// the paper's 20 m tank.
pub const DEFAULT_MAX_PARTICLES: u64 = 5_000_000;

/// Default largest number of steps per run: 10⁹ (11.6 simulated days at the paper's 1 ms
/// step; the paper's runs are 90,000 steps).
pub const DEFAULT_MAX_STEPS: u64 = 1_000_000_000;

/// Peak memory per particle of a running fluid, bytes: particle state, contacts, the
/// neighbour grid and the body coupling buffers. Measured as the peak resident size of
/// `shoal run` over 50 steps of `tank_swimmer_a.ron` with a 40 m tank (90,726 particles,
/// 35.9 MB) less that with the shipped 20 m tank (22,886 particles, 12.7 MB), by
/// `/usr/bin/time -v`: 342 bytes, rounded up. Used only to state the memory an estimate
/// stands for.
pub const BYTES_PER_PARTICLE: u64 = 350;

/// Largest rigid velocity or position iteration count (Box2D uses 8 and 3; the paper 1 and 1).
pub const MAX_SOLVER_ITERATIONS: u32 = 1_000;

/// Largest number of overlapping particle groups an environment fills (the paper uses 2;
/// each doubles the particle count, which [`Limits::max_particles`] bounds as well).
pub const MAX_GROUPS: u32 = 64;

/// Largest number of particles the cloud moves (or refills) per step: 10,000, about ten times
/// the paper's whole cloud.
pub const MAX_EXCHANGES_PER_STEP: u32 = 10_000;

/// Largest number of runs in a set.
pub const MAX_RUNS: usize = 100_000;

/// Smallest swimmer length, in particle diameters, for which the fluid model is used: the
/// particles must resolve the swimmer, so that the water pushes on its faces through many
/// particle contacts rather than a few particles hitting it like hail. The paper's triangle
/// spans 8 diameters of its water and the jet swimmer 12; at one or two the swimmer is
/// thrown around by single particles (a 2 m swimmer among 100 m particles reaches
/// 1,700 m/s in 0.3 s).
pub const MIN_SWIMMER_DIAMETERS: f32 = 4.0;

/// Largest distance from the origin of any position a scenario gives (source, starts, tank
/// centre), m: f32 positions resolve 8 mm at 10⁵ m, and further out the geometry overflows.
pub const MAX_COORDINATE: f32 = 1e5;

/// Largest magnitude of a start heading, rad: f32 resolves 0.06 mrad at 1,000 rad, but at
/// 4·10⁹ rad its spacing is 256 rad, so the swimmer's vertices, placed at the heading plus fixed
/// angles, would all land at one angle (a degenerate body).
pub const MAX_HEADING: f32 = 1_000.0;

/// Largest value of each drag coefficient (`DragDef.density`, `shape_coefficient`,
/// `normal_to_tangential`): 10⁶ times the paper's. Their product times a squared body speed
/// must stay finite in f32 (3.4·10³⁸) for the drag's cap to act on it; at 10⁶ each and the
/// runaway guard's 2,000 m/s it is 4·10²⁴ N per metre of face.
pub const MAX_DRAG_COEFFICIENT: f32 = 1e6;

/// Largest cloud restoring stiffness, 1/s²: 10⁹ times the paper's. The spring's acceleration
/// is the stiffness times a particle's distance beyond the confining square before it is
/// capped; the product must stay finite in f32 for the cap to act (at 10³⁸ it overflowed to
/// infinity, and the capped vector was NaN).
pub const MAX_RESTORING_STIFFNESS: f32 = 1e12;

/// The settable resource limits of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Limits {
    /// Largest number of particles the environment may create (estimated from its definition
    /// before anything is created) [`DEFAULT_MAX_PARTICLES`].
    pub max_particles: u64,
    /// Largest number of steps of one run (`duration / dt`) [`DEFAULT_MAX_STEPS`].
    pub max_steps: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_particles: DEFAULT_MAX_PARTICLES,
            max_steps: DEFAULT_MAX_STEPS,
        }
    }
}

impl Limits {
    /// Whether these are the defaults (then a scenario's text leaves them out).
    pub fn is_default(&self) -> bool {
        *self == Limits::default()
    }
}

/// Particles liquidfun's lattice puts in a `width` × `width` box, per group: one per
/// `stride` in each direction (the lattice is aligned to the stride, so one more row and
/// column at most). In f64, so that absurd sizes give a large number, not an overflow.
pub fn lattice_count(width: f32, radius: f32) -> f64 {
    let stride = shoal_particles::config::PARTICLE_STRIDE as f64 * 2.0 * radius as f64;
    let per_side = (width as f64 / stride).ceil() + 1.0;
    per_side * per_side
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lattice_count_matches_the_paper_tank() {
        // docs/liquidfun-algorithm.md §8: a 20 m box of 0.125 m particles is 107 x 107 points;
        // the estimate may exceed it by at most one row and column.
        let n = lattice_count(20.0, 0.125);
        assert!((107.0 * 107.0..=108.0 * 108.0).contains(&n), "{n}");
    }
}
