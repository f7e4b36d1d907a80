//! Bodies only: the control case of the motion analysis.

use crate::environment::Environment;
use crate::error::EnvResult;
use crate::settings::StepSettings;
use crate::swimmer::Swimmer;
use shoal_particles::ParticleSystem;
use shoal_rigid::World;

/// No water at all.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoFluid;

impl Environment for NoFluid {
    fn name(&self) -> &'static str {
        "no_fluid"
    }

    fn setup(
        &mut self,
        _world: &mut World,
        _swimmer: &Swimmer,
        _step: &StepSettings,
    ) -> EnvResult<()> {
        Ok(())
    }

    fn prepare_step(&mut self, _world: &mut World, _swimmer: &Swimmer, _dt: f32) -> EnvResult<()> {
        Ok(())
    }

    fn fluid(&self) -> Option<&ParticleSystem> {
        None
    }

    fn fluid_mut(&mut self) -> Option<&mut ParticleSystem> {
        None
    }
}
