//! What the wall-kick measurements of `examples/lf_swimmer.rs` and `tests/wall_hard_case.rs`
//! share: the dry kick's scene (the 8 m tank's walls, no water) and the actuators' force.

use glam::Vec2;
use shoal::env::{EnvResult, Environment, Simulation, StepSettings, Swimmer};
use shoal::particles::ParticleSystem;
use shoal::rigid::World;
use shoal::swimmers::triangle::{LEFT_SIDE, RIGHT_SIDE};

/// The walls of an 8 m tank (1 m thick, centred on the origin), no fluid.
pub struct WallsOnly;

impl Environment for WallsOnly {
    fn name(&self) -> &'static str {
        "walls_only"
    }

    fn setup(
        &mut self,
        world: &mut World,
        _swimmer: &Swimmer,
        _step: &StepSettings,
    ) -> EnvResult<()> {
        shoal::env::tank::build_walls(world, Vec2::ZERO, 8.0, 1.0)?;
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

/// Largest force (N) the triangle's actuated sides exert in the step just taken: the joint's
/// accumulated impulse over the step length. 0 for a swimmer without actuated springs.
pub fn actuator_force(sim: &Simulation) -> f32 {
    let Swimmer::Triangle { swimmer, .. } = sim.swimmer() else {
        return 0.0;
    };
    [LEFT_SIDE, RIGHT_SIDE]
        .iter()
        .map(|&i| {
            let joint = sim.world().joint(swimmer.body.springs[i]);
            joint.as_distance().map_or(0.0, |d| d.impulse().abs()) / sim.settings().dt
        })
        .fold(0.0, f32::max)
}
