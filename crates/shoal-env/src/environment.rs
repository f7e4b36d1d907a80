//! The one interface every environment implements: tank, drag, no fluid (and the particle
//! cloud and mobile tank, which move their water with the swimmer).

use crate::error::EnvResult;
use crate::guard::WaterHeld;
use crate::settings::StepSettings;
use crate::swimmer::Swimmer;
use shoal_particles::ParticleSystem;
use shoal_rigid::World;

/// An environment: the water (if any) and what it does to the swimmer each step.
pub trait Environment: Send {
    /// Short name for tables and file names.
    fn name(&self) -> &'static str;

    /// Called once, after the swimmer is built and before the first step: walls, water
    /// (stepped as `step` says), and removal of particles created inside the swimmer's parts.
    fn setup(&mut self, world: &mut World, swimmer: &Swimmer, step: &StepSettings)
        -> EnvResult<()>;

    /// Called every step before the rigid solve: face drag forces, or the fluid's own upkeep
    /// (restoring forces, deletions and injections, recycling).
    fn prepare_step(&mut self, world: &mut World, swimmer: &Swimmer, dt: f32) -> EnvResult<()>;

    /// Rigid sub-steps per simulation step when [`StepSettings::rigid_substeps`] is unset (1).
    /// With several, `prepare_step` is called before each sub-step with the sub-step's length.
    /// Environments with a fluid must keep 1 (the fluid steps once per rigid step, as in
    /// liquidfun).
    fn default_rigid_substeps(&self) -> u32 {
        1
    }

    /// The particle fluid, if the environment has one.
    fn fluid(&self) -> Option<&ParticleSystem>;

    /// The particle fluid, mutable.
    fn fluid_mut(&mut self) -> Option<&mut ParticleSystem>;

    /// How much water the environment holds against how much it should, for the runaway
    /// guard (see [`crate::guard`]); `None` when it has nothing to hold.
    fn water_held(&self) -> Option<WaterHeld> {
        None
    }
}
