//! Coupling a [`ParticleSystem`] to a `shoal_rigid::World` the way liquidfun couples a
//! `b2ParticleSystem` to its `b2World`: the particle solve runs inside the world step, after
//! the narrow phase and before the island solve, against the bodies' end-of-previous-step
//! transforms, and its impulses go straight into body velocities (docs/liquidfun-algorithm.md §1).

use crate::bodies::{FluidBodies, FluidBodyDesc};
use crate::coupling::particle_bounds;
use crate::{ParticleResult, ParticleSystem};
use shoal_rigid::{BodyHandle, BodyType, RigidResult, World};

/// Reusable buffers for gathering bodies near the fluid.
#[derive(Default)]
pub struct RigidCoupling {
    /// Snapshot of the bodies near the fluid, refilled each step.
    pub bodies: FluidBodies,
    /// Per body handle: (epoch, index in `bodies`), to group fixtures without clearing.
    slots: Vec<(u32, u32)>,
    epoch: u32,
}

impl RigidCoupling {
    /// Empty buffers.
    pub fn new() -> RigidCoupling {
        RigidCoupling::default()
    }

    /// Refills the snapshot with every non-sensor fixture whose broad-phase box reaches the
    /// fluid (particle box grown by two diameters: the body-contact reach of one diameter plus
    /// at most one diameter of travel per step), in broad-phase query order.
    pub fn gather(&mut self, world: &World, system: &ParticleSystem) {
        self.bodies.clear();
        if system.is_empty() {
            return;
        }
        self.epoch = self.epoch.wrapping_add(1);
        if self.epoch == 0 {
            self.slots.iter_mut().for_each(|s| s.0 = 0);
            self.epoch = 1;
        }
        let reach = 2.0 * system.def().diameter();
        // The last step's swept box holds every particle, and saves a serial pass over them;
        // a larger box adds only fixtures beyond the particles' reach, which change nothing.
        let query = system
            .bounds_hint()
            .unwrap_or_else(|| particle_bounds(system.positions()))
            .expanded(reach);
        let (bodies, slots, epoch) = (&mut self.bodies, &mut self.slots, self.epoch);
        world.query_aabb(&query, |fh| {
            let fixture = world.fixture(fh);
            if fixture.is_sensor() {
                return true;
            }
            let bh = fixture.body();
            let i = bh.0 as usize;
            if slots.len() <= i {
                slots.resize(i + 1, (0, 0));
            }
            if slots[i].0 != epoch {
                let b = world.body(bh);
                let dynamic = b.body_type() == BodyType::Dynamic;
                let index = bodies.push_body(FluidBodyDesc {
                    key: bh.0,
                    transform: b.transform(),
                    previous_transform: b.previous_transform(),
                    world_center: b.world_center(),
                    linear_velocity: b.linear_velocity(),
                    angular_velocity: b.angular_velocity(),
                    inv_mass: if dynamic { b.inv_mass() } else { 0.0 },
                    inv_inertia: if dynamic { b.inv_inertia() } else { 0.0 },
                });
                slots[i] = (epoch, index as u32);
            }
            bodies.push_fixture_to(slots[i].1 as usize, fh.0, *fixture.shape());
            true
        });
    }

    /// Writes the velocities of dynamic bodies back to the world.
    pub fn write_back(&self, world: &mut World) -> RigidResult<()> {
        for b in self.bodies.bodies().iter().filter(|b| b.is_dynamic()) {
            let h = BodyHandle(b.key);
            world.set_linear_velocity(h, b.linear_velocity)?;
            world.set_angular_velocity(h, b.angular_velocity)?;
        }
        Ok(())
    }
}

/// An error from either side of a coupled step.
#[derive(Debug, thiserror::Error)]
pub enum CoupledStepError {
    /// From the rigid world.
    #[error(transparent)]
    Rigid(#[from] shoal_rigid::RigidError),
    /// From the particle system.
    #[error(transparent)]
    Particles(#[from] crate::ParticleError),
}

/// One `b2World::Step` with a particle system: narrow phase, particle solve (impulses into
/// body velocities), then the island solve.
pub fn step_coupled(
    world: &mut World,
    system: &mut ParticleSystem,
    coupling: &mut RigidCoupling,
    dt: f32,
    velocity_iterations: u32,
    position_iterations: u32,
) -> Result<(), CoupledStepError> {
    let step = world.begin_step(dt, velocity_iterations, position_iterations)?;
    if dt > 0.0 {
        coupling.gather(world, system);
        let r: ParticleResult<()> = system.step(dt, &mut coupling.bodies);
        r?;
        coupling.write_back(world)?;
    }
    world.finish_step(&step);
    Ok(())
}
