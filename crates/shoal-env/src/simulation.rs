//! The coupled world and its step: one function that reads top to bottom.

use crate::environment::Environment;
use crate::error::{invalid, EnvError, EnvResult};
use crate::guard::Guard;
use crate::record::Sample;
use crate::swimmer::{Pose, Swimmer, SwimmerSpec, TriangleControl};
use glam::Vec2;
use shoal_particles::rigid_coupling::{step_coupled, CoupledStepError, RigidCoupling};
use shoal_rigid::World;
use shoal_swimmers::{SideDrive, SoftController};

pub use crate::settings::StepSettings;

/// A swimmer in an environment, with the gradient source. Built from validated parts, it keeps
/// them: the world, swimmer, environment and settings are read through accessors and change
/// only by stepping.
pub struct Simulation {
    world: World,
    swimmer: Swimmer,
    environment: Box<dyn Environment>,
    source: Vec2,
    settings: StepSettings,
    /// Rigid sub-steps per step: the settings', or the environment's default.
    rigid_substeps: u32,
    steps: u64,
    coupling: RigidCoupling,
    /// The swimmer's bodies, listed once (they never change), sorted, for the per-step checks.
    swimmer_bodies: Vec<shoal_rigid::BodyHandle>,
    guard: Guard,
    wall_contact: WallContact,
    /// Whether the world holds any body besides the swimmer's (walls are made in `setup`).
    has_walls: bool,
}

/// When the swimmer touched a body of the environment (a tank wall): the rigid contact that
/// lets the paper's swimmer push off a wall far faster than it swims (docs/walls.md). Read it
/// to end or discount a trial at the wall.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WallContact {
    /// Simulated time of the first step that ended with a swimmer body touching a wall, s.
    pub first: Option<f64>,
    /// Steps that ended with a swimmer body touching a wall.
    pub steps: u64,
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
        settings.validate_for(environment.fluid().is_some())?;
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
        environment.setup(&mut world, &swimmer, &settings)?;
        let rigid_substeps = settings
            .rigid_substeps
            .unwrap_or_else(|| environment.default_rigid_substeps());
        if rigid_substeps == 0 || (rigid_substeps > 1 && environment.fluid().is_some()) {
            return Err(invalid(
                "StepSettings.rigid_substeps",
                rigid_substeps,
                "must be 1 with a particle fluid, and at least 1 without",
            ));
        }
        let mut swimmer_bodies = swimmer.bodies();
        swimmer_bodies.sort_unstable();
        let has_walls = world.body_count() > swimmer_bodies.len();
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
            rigid_substeps,
            steps: 0,
            coupling: RigidCoupling::new(),
            wall_contact: WallContact::default(),
            has_walls,
        })
    }

    /// The rigid world (swimmer, walls).
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The swimmer and its controller.
    pub fn swimmer(&self) -> &Swimmer {
        &self.swimmer
    }

    /// The environment.
    pub fn environment(&self) -> &dyn Environment {
        self.environment.as_ref()
    }

    /// Gradient source position, m (not a physical body).
    pub fn source(&self) -> Vec2 {
        self.source
    }

    /// The settings it steps with (validated when it was built).
    pub fn settings(&self) -> StepSettings {
        self.settings
    }

    /// Rigid sub-steps per step: the settings' or, unset there, the environment's default.
    pub fn rigid_substeps(&self) -> u32 {
        self.rigid_substeps
    }

    /// Times the fluid's stages from now on (read with `environment().fluid()` and
    /// `stage_times`); timing changes no result. No-op without a fluid.
    pub fn set_profiling(&mut self, on: bool) {
        if let Some(fluid) = self.environment.fluid_mut() {
            fluid.set_profiling(on);
        }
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
    /// A small fluid (under [`shoal_particles::SERIAL_BELOW`] particles) or none steps on the
    /// calling thread. A larger one, called from outside rayon's pool, enters the pool once
    /// per call (a thread hand-off): for many steps use [`run`](Self::run) or
    /// [`run_recorded`](crate::run_recorded), which enter it once for all of them, or call
    /// `step` from inside `pool.install`.
    pub fn step(&mut self) -> EnvResult<()> {
        // One entry into rayon's pool per step instead of one per parallel region of the
        // fluid; `run` enters once for all its steps.
        if self.runs_serially() {
            return self.step_in_pool();
        }
        shoal_particles::on_worker(|| self.step_in_pool())
    }

    /// True when a step needs no thread of rayon's pool: no fluid, or one small enough to step
    /// serially ([`ParticleSystem::runs_serially`](shoal_particles::ParticleSystem::runs_serially)).
    pub fn runs_serially(&self) -> bool {
        self.environment.fluid().is_none_or(|f| f.runs_serially())
    }

    fn step_in_pool(&mut self) -> EnvResult<()> {
        let s = self.settings;
        let t = self.time() as f32;
        self.swimmer
            .control(&mut self.world, self.source, t, s.dt)?;
        // Only fluid-free environments sub-step (checked in `new`).
        let n = self.rigid_substeps;
        let h = s.dt / n as f32;
        for _ in 0..n {
            self.environment
                .prepare_step(&mut self.world, &self.swimmer, h)?;
            let (vi, pi) = (s.velocity_iterations, s.position_iterations);
            match self.environment.fluid_mut() {
                Some(fluid) => step_coupled(&mut self.world, fluid, &mut self.coupling, h, vi, pi)
                    .map_err(|e| match e {
                        CoupledStepError::Rigid(e) => EnvError::from(e),
                        CoupledStepError::Particles(e) => EnvError::from(e),
                    })?,
                None => self.world.step(h, vi, pi)?,
            }
        }
        self.steps += 1;
        self.note_wall_contact();
        self.check_stable()?;
        self.guard
            .check(self.time(), &self.world, self.environment.as_ref())
    }

    /// Runs `steps` steps.
    pub fn run(&mut self, steps: u64) -> EnvResult<()> {
        if self.runs_serially() {
            for _ in 0..steps {
                self.step_in_pool()?;
            }
            return Ok(());
        }
        shoal_particles::on_worker(|| {
            for _ in 0..steps {
                self.step_in_pool()?;
            }
            Ok(())
        })
    }

    /// Whether a swimmer body touches a body that is not the swimmer's (the walls: the
    /// environment's bodies are the only others in the world).
    fn note_wall_contact(&mut self) {
        if !self.has_walls {
            return;
        }
        let own = |b| self.swimmer_bodies.binary_search(&b).is_ok();
        if self.world.touching_pairs().any(|(a, b)| own(a) != own(b)) {
            self.wall_contact.steps += 1;
            self.wall_contact.first.get_or_insert(self.time());
        }
    }

    /// When the swimmer has touched a wall so far.
    pub fn wall_contact(&self) -> WallContact {
        self.wall_contact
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

    /// Replaces the stroke of an open-loop swimmer between steps: `(amplitude m, phase rad)`
    /// per actuated edge, for a triangle under `OpenLoop` control (left side, right side) or a
    /// soft body driven by `Oscillators` (edge order). For agents that choose the stroke as
    /// they go (the Python Gymnasium environment); the pacemaker keeps its time, so a new
    /// phase takes effect at once. Refused, naming the value, unless every value is finite,
    /// each amplitude is at least 0, and (triangle) the stroke leaves the triangle unfolded as
    /// a scenario requires; other swimmers and controllers are refused.
    pub fn set_drive(&mut self, drives: &[(f32, f32)]) -> EnvResult<()> {
        for (i, &(a, p)) in drives.iter().enumerate() {
            if !(a.is_finite() && p.is_finite() && a >= 0.0) {
                return Err(invalid(
                    "drive",
                    (i, a, p),
                    "(index, amplitude, phase) must be finite with amplitude >= 0",
                ));
            }
        }
        match &mut self.swimmer {
            Swimmer::Triangle {
                swimmer,
                pacemaker,
                control: control @ TriangleControl::OpenLoop(_),
                ..
            } => {
                let &[(al, pl), (ar, pr)] = drives else {
                    return Err(invalid(
                        "drive",
                        drives.len(),
                        "must hold 2 (amplitude, phase) pairs for the triangle (left, right)",
                    ));
                };
                // The built side, the scenario's `body.side`.
                let side = swimmer.def.vertices[0].distance(swimmer.def.vertices[1]);
                if 2.0 * (pacemaker.base_length - al.max(ar)) <= side {
                    return Err(invalid(
                        "drive",
                        al.max(ar),
                        "amplitude too large: the triangle would fold flat",
                    ));
                }
                *control = TriangleControl::OpenLoop(SideDrive {
                    amplitude_left: al,
                    amplitude_right: ar,
                    phase_left: pl,
                    phase_right: pr,
                });
                Ok(())
            }
            Swimmer::SoftBody(s) => match &mut s.controller {
                SoftController::Oscillators(o) if o.edges.len() == drives.len() => {
                    for (e, &(a, p)) in o.edges.iter_mut().zip(drives) {
                        e.amplitude = a;
                        e.phase = p;
                    }
                    Ok(())
                }
                SoftController::Oscillators(o) => Err(invalid(
                    "drive",
                    (drives.len(), o.edges.len()),
                    "(pairs given, actuated edges): must hold one pair per actuated edge",
                )),
                _ => Err(invalid(
                    "drive",
                    "soft body",
                    "needs an Oscillators controller",
                )),
            },
            _ => Err(invalid(
                "drive",
                "swimmer",
                "only an open-loop triangle or a soft body with Oscillators takes a drive",
            )),
        }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::no_fluid::NoFluid;
    use shoal_swimmers::Chemotaxis;

    fn triangle(control: TriangleControl) -> Simulation {
        let spec = SwimmerSpec::Triangle {
            body: Default::default(),
            pacemaker: Default::default(),
            control,
        };
        let settings = StepSettings::default();
        Simulation::new(
            &spec,
            Vec2::ZERO,
            0.0,
            Box::new(NoFluid),
            Vec2::ZERO,
            settings,
        )
        .unwrap()
    }

    #[test]
    fn set_drive_changes_the_stroke_of_an_open_loop_triangle_only() {
        let mut sim = triangle(TriangleControl::OpenLoop(SideDrive::default()));
        sim.set_drive(&[(0.4, 0.5), (0.2, -1.0)]).unwrap();
        sim.step().unwrap();
        let (_, drive) = sim.swimmer().last_drive();
        assert_eq!(
            drive,
            SideDrive {
                amplitude_left: 0.4,
                amplitude_right: 0.2,
                phase_left: 0.5,
                phase_right: -1.0
            }
        );
        for bad in [
            vec![(0.4, 0.5)],
            vec![(f32::NAN, 0.0), (0.1, 0.0)],
            vec![(-0.1, 0.0), (0.1, 0.0)],
            vec![(1.0, 0.0), (0.1, 0.0)],
        ] {
            let e = sim.set_drive(&bad).unwrap_err().to_string();
            assert!(e.contains("drive"), "{e}");
        }
        // A refused drive leaves the last good one in place.
        sim.step().unwrap();
        assert_eq!(sim.swimmer().last_drive().1.amplitude_left, 0.4);
        let mut closed = triangle(TriangleControl::Chemotaxis(Chemotaxis::SwimmerB));
        assert!(closed.set_drive(&[(0.4, 0.0), (0.4, 0.0)]).is_err());
    }
}
