//! The runaway guard: cheap physical invariants checked while a run steps, so that a run whose
//! numbers have left the model (a swimmer thrown faster than anything in the water could push
//! it, water blown out of its tank, a structure torn apart) stops with
//! [`EnvError::Unstable`] naming the invariant and its values, instead of finishing "done"
//! with a result an optimiser would score as a winner.
//!
//! The invariants and their bounds (documented with the margins measured on the shipped
//! scenarios in docs/cli.md, "Runaway guard"):
//!
//! - **body speed**, every step: no swimmer body faster than twice the fluid's velocity limit
//!   `v_max` (liquidfun clamps every particle to `v_max = diameter / dt` per sub-step,
//!   docs/liquidfun-algorithm.md §6; a body struck by particles moving at most `v_max` leaves at
//!   most at `2 v_max`, the elastic limit for a body much lighter than a particle). Without a
//!   particle fluid the bound is the swimmer's own length per step: faster, a body crosses
//!   the whole swimmer in one step, which no solver resolves.
//! - **water kinetic energy**, every [`WATER_CHECK_STEPS`] steps: the water's root-mean-square
//!   speed at most `v_max / 2`, that is its kinetic energy at most a quarter of what it would
//!   have with every particle at the velocity limit. Pressure and body impulses only redistribute
//!   the energy the swimmer puts in; water moving as a whole near the velocity limit has been
//!   driven by the numerics (a pressure beyond the model's range), not by the swimmer.
//! - **water held**, every [`WATER_CHECK_STEPS`] steps: a closed tank keeps at least
//!   [`MIN_HELD_CLOSED`] of its particles inside its walls (the mobile tank: alive); the particle
//!   cloud at least [`MIN_HELD_CLOUD`] of its target count (it deletes strays and refills, so
//!   its count moves; below half, the restoring force has lost the water).
//! - **joint separation**, every step: the two anchors of every revolute joint of the swimmer
//!   at most [`MAX_JOINT_SEPARATION`] of the swimmer's length apart (Box2D's joints are
//!   soft and drift by millimetres; a tenth of a body length means the structure came apart).

use crate::environment::Environment;
use crate::error::EnvError;
use crate::swimmer::Swimmer;
use shoal_particles::{ParticleSystemDef, TimeScaling};
use shoal_rigid::joints::JointKind;
use shoal_rigid::{BodyHandle, JointHandle, World};

/// Steps between the O(particles) water checks (body checks run every step).
pub const WATER_CHECK_STEPS: u64 = 10;
/// Largest water RMS speed, as a fraction of the fluid's velocity limit.
pub const MAX_WATER_RMS_FRACTION: f32 = 0.5;
/// Largest body speed, as a multiple of the fluid's velocity limit.
pub const MAX_BODY_SPEED_FACTOR: f32 = 2.0;
/// Smallest fraction of its particles a closed tank keeps inside its walls.
pub const MIN_HELD_CLOSED: f32 = 0.99;
/// Smallest fraction of its target count the particle cloud keeps.
pub const MIN_HELD_CLOUD: f32 = 0.5;
/// Largest separation of a revolute joint's anchors, as a fraction of the swimmer's length.
pub const MAX_JOINT_SEPARATION: f32 = 0.1;

/// How much of the water an environment holds, for the guard.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaterHeld {
    /// Particles held now.
    pub held: usize,
    /// Particles it should hold.
    pub expected: usize,
    /// Smallest allowed `held / expected`.
    pub min_fraction: f32,
}

/// Largest value each invariant reached, as a fraction of its bound (1 = at the bound); the
/// water held as the smallest fraction of its own bound reached.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Peaks {
    /// Largest swimmer body speed / its bound.
    pub body_speed: f32,
    /// Largest water RMS speed / its bound.
    pub water_rms: f32,
    /// Smallest `held / expected` of the water.
    pub water_held: Option<f32>,
    /// Largest revolute joint anchor separation / its bound.
    pub joint_separation: f32,
}

/// The guard of one run (built with the simulation).
#[derive(Clone, Debug)]
pub struct Guard {
    bodies: Vec<BodyHandle>,
    joints: Vec<JointHandle>,
    /// Largest body speed, m/s.
    pub max_body_speed: f32,
    /// Largest water RMS speed, m/s (infinite without particles).
    pub max_water_rms: f32,
    /// Largest revolute anchor separation, m.
    pub max_joint_separation: f32,
    steps: u64,
    peaks: Peaks,
}

/// The fluid's velocity limit, m/s: liquidfun's `diameter * inv_dt` of the particle sub-step
/// (or of the reference step under [`TimeScaling::Physical`]).
pub fn velocity_limit(def: &ParticleSystemDef, dt: f32) -> f32 {
    match def.time_scaling {
        TimeScaling::PerStep => def.diameter() * def.iterations as f32 / dt,
        TimeScaling::Physical { reference_dt } => def.diameter() / reference_dt,
    }
}

impl Guard {
    /// The guard of `swimmer` in `environment` at step `dt` (s), with `length` the swimmer's
    /// length (m).
    pub fn new(
        world: &World,
        swimmer: &Swimmer,
        environment: &dyn Environment,
        dt: f32,
        length: f32,
    ) -> Guard {
        let bodies = swimmer.bodies();
        let joints = world
            .joints()
            .filter(|&j| {
                let joint = world.joint(j);
                matches!(joint.kind, JointKind::Revolute(_))
                    && bodies.contains(&joint.body_a())
                    && bodies.contains(&joint.body_b())
            })
            .collect();
        let length = if length.is_finite() && length > 0.0 {
            length
        } else {
            f32::INFINITY
        };
        let (max_body_speed, max_water_rms) = match environment.fluid() {
            Some(fluid) => {
                let v = velocity_limit(fluid.def(), dt);
                (MAX_BODY_SPEED_FACTOR * v, MAX_WATER_RMS_FRACTION * v)
            }
            None => (length / dt, f32::INFINITY),
        };
        Guard {
            bodies,
            joints,
            max_body_speed,
            max_water_rms,
            max_joint_separation: MAX_JOINT_SEPARATION * length,
            steps: 0,
            peaks: Peaks::default(),
        }
    }

    /// Largest fraction of each bound reached so far.
    pub fn peaks(&self) -> Peaks {
        self.peaks
    }

    /// Checks the invariants after a step ending at `time` (s).
    pub fn check(
        &mut self,
        time: f64,
        world: &World,
        environment: &dyn Environment,
    ) -> Result<(), EnvError> {
        self.steps += 1;
        let unstable = |what: String| Err(EnvError::Unstable { time, what });
        for &b in &self.bodies {
            let body = world.body(b);
            let v = body.linear_velocity().length();
            self.peaks.body_speed = self.peaks.body_speed.max(v / self.max_body_speed);
            if v > self.max_body_speed {
                return unstable(format!(
                    "body speed: swimmer body {b:?} at {v:.1} m/s, above the bound {:.1} m/s \
                     (twice the fluid's velocity limit, or the swimmer's length per step \
                     without particles)",
                    self.max_body_speed
                ));
            }
        }
        for &j in &self.joints {
            let joint = world.joint(j);
            let a = joint.anchor_a(&world.body(joint.body_a()).transform());
            let b = joint.anchor_b(&world.body(joint.body_b()).transform());
            let d = a.distance(b);
            self.peaks.joint_separation = self
                .peaks
                .joint_separation
                .max(d / self.max_joint_separation);
            if d > self.max_joint_separation {
                return unstable(format!(
                    "joint separation: the anchors of swimmer joint {j:?} are {d:.3} m apart, \
                     above the bound {:.3} m (a tenth of the swimmer's length)",
                    self.max_joint_separation
                ));
            }
        }
        if !self.steps.is_multiple_of(WATER_CHECK_STEPS) {
            return Ok(());
        }
        if let Some(fluid) = environment.fluid() {
            // `kinetic_energy` sums every slot.
            let n = fluid.len();
            if n > 0 {
                let m = fluid.particle_mass() as f64;
                let rms = (2.0 * fluid.kinetic_energy() / (m * n as f64)).sqrt() as f32;
                self.peaks.water_rms = self.peaks.water_rms.max(rms / self.max_water_rms);
                if rms > self.max_water_rms {
                    return unstable(format!(
                        "water kinetic energy: the water's RMS speed is {rms:.1} m/s, above the \
                         bound {:.1} m/s (half the fluid's velocity limit)",
                        self.max_water_rms
                    ));
                }
            }
        }
        if let Some(w) = environment.water_held() {
            if w.expected > 0 {
                let fraction = w.held as f32 / w.expected as f32;
                let margin = fraction / w.min_fraction;
                self.peaks.water_held =
                    Some(self.peaks.water_held.map_or(margin, |p| p.min(margin)));
                if fraction < w.min_fraction {
                    return unstable(format!(
                        "water held: {} of {} particles held ({:.1} %), below the bound {:.0} %",
                        w.held,
                        w.expected,
                        100.0 * fraction,
                        100.0 * w.min_fraction
                    ));
                }
            }
        }
        Ok(())
    }
}
