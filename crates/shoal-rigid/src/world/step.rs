//! The world step (Box2D 2.3's `b2World::Step`), split so that a particle solver can run
//! between the narrow phase and the rigid solve, where liquidfun runs it.

use super::World;
use crate::error::{invalid, RigidResult};
use crate::solver_data::TimeStep;

impl World {
    /// Advances the world by `dt` seconds with the given solver iterations (Box2D's
    /// `Step(dt, velocityIterations, positionIterations)`). `dt = 0` only updates contacts;
    /// a negative or non-finite `dt` is an error.
    pub fn step(
        &mut self,
        dt: f32,
        velocity_iterations: u32,
        position_iterations: u32,
    ) -> RigidResult<()> {
        let step = self.begin_step(dt, velocity_iterations, position_iterations)?;
        self.finish_step(&step);
        Ok(())
    }

    /// First half of a step: pending new contacts, then the narrow phase (`Collide`). Bodies
    /// still have their end-of-previous-step transforms; this is where liquidfun runs its
    /// particle systems, which may apply impulses to bodies before [`World::finish_step`].
    pub fn begin_step(
        &mut self,
        dt: f32,
        velocity_iterations: u32,
        position_iterations: u32,
    ) -> RigidResult<TimeStep> {
        if !(dt.is_finite() && dt >= 0.0) {
            return Err(invalid("step.dt", dt, "must be finite and >= 0"));
        }
        if self.new_fixture {
            self.cm.find_new_contacts(&mut self.bodies, &self.fixtures);
            self.new_fixture = false;
        }
        let inv_dt = if dt > 0.0 { 1.0 / dt } else { 0.0 };
        let step = TimeStep {
            dt,
            inv_dt,
            dt_ratio: self.inv_dt0 * dt,
            velocity_iterations,
            position_iterations,
            warm_starting: self.warm_starting,
        };
        self.cm.collide(&mut self.bodies, &self.fixtures);
        Ok(step)
    }

    /// Second half of a step: the island solve (which records each body's previous transform
    /// first), proxy synchronisation and new contacts, then continuous collision if enabled;
    /// then forces are cleared.
    pub fn finish_step(&mut self, step: &TimeStep) {
        if step.dt > 0.0 {
            self.solve(step);
            if self.continuous {
                self.solve_toi(step);
            }
            self.inv_dt0 = step.inv_dt;
        }
        if self.auto_clear_forces {
            self.clear_forces();
        }
    }
}
