//! How a run steps: the one place for the time step, the rigid solver's iterations and
//! sub-steps, and the particle solver's sub-steps, contact order and time scaling.

use crate::error::{invalid, EnvResult};
use serde::{Deserialize, Serialize};
use shoal_particles::{SearchPath, SolverMode, TimeScaling};

/// Largest accepted [`StepSettings::rigid_substeps`] (a 1 ms step cut to 1 µs).
pub const MAX_RIGID_SUBSTEPS: u32 = 1000;

/// Largest accepted [`StepSettings::particle_iterations`] (liquidfun's clamp of
/// `particleIterations`).
pub const MAX_PARTICLE_ITERATIONS: u32 = 8;

/// Time stepping and solver settings of a run; defaults are the paper's. Checked by
/// [`StepSettings::validate`], which [`Simulation::new`](crate::Simulation::new) calls: a
/// simulation keeps the settings it was built with.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StepSettings {
    /// Time step, s (1 ms).
    pub dt: f32,
    /// Rigid velocity iterations (1).
    pub velocity_iterations: u32,
    /// Rigid position iterations (1).
    pub position_iterations: u32,
    /// Rigid sub-steps per step: the environment's forces and the rigid solve run this many
    /// times per step, each over `dt / rigid_substeps`; the controller runs once per step.
    /// Only environments without particles may sub-step (the fluid steps once per rigid step,
    /// as in liquidfun). Unset: the environment's own default, 8 under drag
    /// ([`DEFAULT_DRAG_SUBSTEPS`](crate::drag::DEFAULT_DRAG_SUBSTEPS)) and 1 otherwise.
    pub rigid_substeps: Option<u32>,
    /// Particle sub-steps per step (liquidfun's `particleIterations`, 1 to 8; 1).
    pub particle_iterations: u32,
    /// Contact order of the particle solver (`Parallel`; `LiquidfunOrder` follows the
    /// reference traces, single-threaded).
    pub particle_mode: SolverMode,
    /// How the fluid's pressure, damping and velocity limit depend on the step (`PerStep`,
    /// liquidfun's; see [`shoal_particles::time_scaling`]).
    pub time_scaling: TimeScaling,
    /// Implementation of the particle solver's contact search (`Auto`: the fastest this CPU
    /// has). Every path gives the same results bit for bit, so this only matters for speed
    /// and for testing a path; one this CPU lacks is refused.
    pub particle_search_path: SearchPath,
}

impl Default for StepSettings {
    fn default() -> Self {
        StepSettings {
            dt: 1e-3,
            velocity_iterations: 1,
            position_iterations: 1,
            rigid_substeps: None,
            particle_iterations: 1,
            particle_mode: SolverMode::default(),
            time_scaling: TimeScaling::PerStep,
            particle_search_path: SearchPath::Auto,
        }
    }
}

impl StepSettings {
    /// Checks every field on its own; the error names the field (`StepSettings.FIELD`).
    ///
    /// Time steps above 20 ms are refused: the swimmer's 100 Hz springs need `2 pi f dt` well
    /// below 1, and liquidfun's per-step pressure rule makes the fluid meaningless at such
    /// steps.
    pub fn validate(&self) -> EnvResult<()> {
        if !(self.dt.is_finite() && self.dt > 0.0 && self.dt <= 0.02) {
            return Err(invalid(
                "StepSettings.dt",
                self.dt,
                "must be in (0, 0.02] s",
            ));
        }
        if self.velocity_iterations == 0 {
            return Err(invalid(
                "StepSettings.velocity_iterations",
                0,
                "must be >= 1",
            ));
        }
        if let Some(n) = self.rigid_substeps {
            if !(1..=MAX_RIGID_SUBSTEPS).contains(&n) {
                return Err(invalid(
                    "StepSettings.rigid_substeps",
                    n,
                    "must be in 1..=1000",
                ));
            }
        }
        if !(1..=MAX_PARTICLE_ITERATIONS).contains(&self.particle_iterations) {
            return Err(invalid(
                "StepSettings.particle_iterations",
                self.particle_iterations,
                "must be 1 to 8 (liquidfun's clamp)",
            ));
        }
        self.time_scaling.validate()?;
        if !self.particle_search_path.is_supported() {
            return Err(invalid(
                "StepSettings.particle_search_path",
                self.particle_search_path,
                "this CPU lacks the instructions of this search path (Auto picks the fastest \
                 one it has)",
            ));
        }
        Ok(())
    }

    /// [`validate`](Self::validate), then what depends on the environment: with a particle
    /// fluid (`has_fluid`) the rigid step cannot be sub-stepped.
    pub fn validate_for(&self, has_fluid: bool) -> EnvResult<()> {
        self.validate()?;
        if has_fluid && self.rigid_substeps.is_some_and(|n| n > 1) {
            return Err(invalid(
                "StepSettings.rigid_substeps",
                self.rigid_substeps,
                "must be 1 with a particle fluid (it steps once per rigid step)",
            ));
        }
        Ok(())
    }
}
