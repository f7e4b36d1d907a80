//! The coupled world and its step: one function that reads top to bottom.

use crate::environment::Environment;
use crate::error::{invalid, EnvError, EnvResult};
use crate::guard::Guard;
use crate::record::Sample;
use crate::swimmer::{Pose, Swimmer, SwimmerSpec};
use glam::Vec2;
use serde::{Deserialize, Serialize};
use shoal_particles::rigid_coupling::RigidCoupling;
use shoal_rigid::World;

/// Time stepping and solver settings of a run; defaults are the paper's.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StepSettings {
    /// Time step, s (1 ms).
    pub dt: f32,
    /// Rigid velocity iterations (1).
    pub velocity_iterations: u32,
    /// Rigid position iterations (1).
    pub position_iterations: u32,
}

impl Default for StepSettings {
    fn default() -> Self {
        StepSettings {
            dt: 1e-3,
            velocity_iterations: 1,
            position_iterations: 1,
        }
    }
}

impl StepSettings {
    /// Rejects a non-positive or non-finite time step and zero iterations. Time steps above
    /// 20 ms are refused too: the swimmer's 100 Hz springs need `2 pi f dt` well below 1, and
    /// liquidfun's per-step pressure rule makes the fluid meaningless at such steps.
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
        Ok(())
    }
}

/// A swimmer in an environment, with the gradient source.
pub struct Simulation {
    /// The rigid world (swimmer, walls).
    pub world: World,
    /// The swimmer and its controller.
    pub swimmer: Swimmer,
    /// The environment.
    pub environment: Box<dyn Environment>,
    /// Gradient source position, m (not a physical body).
    pub source: Vec2,
    /// Stepping settings.
    pub settings: StepSettings,
    steps: u64,
    coupling: RigidCoupling,
    /// The swimmer's bodies, listed once (they never change), for the per-step check.
    swimmer_bodies: Vec<shoal_rigid::BodyHandle>,
    guard: Guard,
}

impl Simulation {
    /// Builds `swimmer` with centre `center` (m) and heading `heading` (rad), then sets up
    /// `environment` around it.
    pub fn new(
        swimmer: &SwimmerSpec,
        center: Vec2,
        heading: f32,
        mut environment: Box<dyn Environment>,
        source: Vec2,
        settings: StepSettings,
    ) -> EnvResult<Simulation> {
        settings.validate()?;
        if !center.is_finite() {
            return Err(invalid("start.center", center, "must be finite"));
        }
        if !heading.is_finite() {
            return Err(invalid("start.heading", heading, "must be finite"));
        }
        if !source.is_finite() {
            return Err(invalid("source", source, "must be finite"));
        }
        let mut world = World::new(Vec2::ZERO);
        let swimmer = Swimmer::build(swimmer, &mut world, center, heading)?;
        environment.setup(&mut world, &swimmer)?;
        let substeps = environment.rigid_substeps();
        if substeps == 0 || (substeps > 1 && environment.fluid().is_some()) {
            return Err(invalid(
                "environment.substeps",
                substeps,
                "must be 1 with a particle fluid, and at least 1 without",
            ));
        }
        let swimmer_bodies = swimmer.bodies();
        let length = crate::cloud::swimmer_length(&world, &swimmer);
        let guard = Guard::new(&world, &swimmer, environment.as_ref(), settings.dt, length);
        Ok(Simulation {
            guard,
            world,
            swimmer,
            swimmer_bodies,
            environment,
            source,
            settings,
            steps: 0,
            coupling: RigidCoupling::new(),
        })
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Simulated time, s (counted in steps, so it does not drift over long runs).
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.settings.dt as f64
    }

    /// One step, in liquidfun's order (docs/liquidfun-algorithm.md §1): the controller reads the sensors and
    /// sets joint targets; the environment does its upkeep; the rigid narrow phase; the fluid
    /// against the bodies as they stand, its impulses going into body velocities; the rigid
    /// solve.
    ///
    /// Called from outside rayon's pool, each call enters the pool once (a thread hand-off,
    /// costly beside a small cloud's step). For many
    /// steps use [`run`](Self::run) or [`run_recorded`](crate::run_recorded), which enter
    /// it once for all of them, or call `step` from inside `pool.install`.
    pub fn step(&mut self) -> EnvResult<()> {
        if rayon::current_thread_index().is_none() {
            // One entry into rayon's pool per step instead of one per parallel region of the
            // fluid (see `ParticleSystem::step`); `run` enters once for all its steps.
            return rayon::scope(|_| self.step_in_pool());
        }
        self.step_in_pool()
    }

    fn step_in_pool(&mut self) -> EnvResult<()> {
        let s = self.settings;
        let t = self.time() as f32;
        self.swimmer
            .control(&mut self.world, self.source, t, s.dt)?;
        let substeps = self.environment.rigid_substeps();
        if substeps > 1 {
            // Only fluid-free environments sub-step (checked in `new`).
            let h = s.dt / substeps as f32;
            for _ in 0..substeps {
                self.environment
                    .prepare_step(&mut self.world, &self.swimmer, h)?;
                self.world
                    .step(h, s.velocity_iterations, s.position_iterations)?;
            }
        } else {
            self.environment
                .prepare_step(&mut self.world, &self.swimmer, s.dt)?;
            let step = self
                .world
                .begin_step(s.dt, s.velocity_iterations, s.position_iterations)?;
            if let Some(fluid) = self.environment.fluid_mut() {
                self.coupling.gather(&self.world, fluid);
                fluid.step(s.dt, &mut self.coupling.bodies)?;
                self.coupling.write_back(&mut self.world)?;
            }
            self.world.finish_step(&step);
        }
        self.steps += 1;
        self.check_stable()?;
        self.guard
            .check(self.time(), &self.world, self.environment.as_ref())
    }

    /// Runs `steps` steps.
    pub fn run(&mut self, steps: u64) -> EnvResult<()> {
        rayon::scope(|_| {
            for _ in 0..steps {
                self.step_in_pool()?;
            }
            Ok(())
        })
    }

    fn check_stable(&self) -> EnvResult<()> {
        for &b in &self.swimmer_bodies {
            let body = self.world.body(b);
            if !(body.position().is_finite()
                && body.linear_velocity().is_finite()
                && body.angle().is_finite())
            {
                return Err(EnvError::Unstable {
                    time: self.time(),
                    what: format!("swimmer body {b:?} state is not finite"),
                });
            }
        }
        Ok(())
    }

    /// The runaway guard (its bounds and the largest fraction of each reached so far).
    pub fn guard(&self) -> &Guard {
        &self.guard
    }

    /// The swimmer's pose now.
    pub fn pose(&self) -> Pose {
        self.swimmer.pose(&self.world)
    }

    /// A record of now.
    pub fn sample(&self) -> Sample {
        let (sensors, drive) = self.swimmer.last_drive();
        Sample {
            time: self.time(),
            pose: self.pose(),
            sensors,
            drive,
            particles: self.environment.fluid().map_or(0, |f| f.live_count()),
        }
    }
}
