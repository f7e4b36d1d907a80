//! Rigid bodies: their definition and the state the world keeps for each (Box2D 2.3's `b2Body`).
//!
//! Bodies live in the [`World`](crate::World)'s arena and are addressed by
//! [`BodyHandle`](crate::BodyHandle); everything that changes a body goes through the world,
//! because it may have to wake islands, move broad-phase proxies or re-filter contacts.

use crate::collision::Sweep;
use crate::error::{check_finite, check_finite_vec, check_non_negative, RigidResult};
use crate::handle::{FixtureHandle, JointHandle};
use crate::math::{cross_sv, Rot, Transform};
use glam::Vec2;
use serde::{Deserialize, Serialize};

/// How a body moves.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum BodyType {
    /// Never moves; infinite mass. Box2D's default.
    #[default]
    Static,
    /// Moves with its set velocity; infinite mass, unaffected by forces and contacts.
    Kinematic,
    /// Moved by gravity, forces, contacts and joints.
    Dynamic,
}

/// Everything needed to create a body. `Default` gives Box2D 2.3's `b2BodyDef` defaults.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct BodyDef {
    /// Static, kinematic or dynamic (default static).
    pub body_type: BodyType,
    /// World position of the body origin, m.
    pub position: Vec2,
    /// World angle, rad.
    pub angle: f32,
    /// Linear velocity of the body origin, m/s.
    pub linear_velocity: Vec2,
    /// Angular velocity, rad/s.
    pub angular_velocity: f32,
    /// Linear damping, 1/s (velocity scaled by `1/(1 + dt·damping)` each step), >= 0.
    pub linear_damping: f32,
    /// Angular damping, 1/s, >= 0.
    pub angular_damping: f32,
    /// Whether the body may fall asleep (default true).
    pub allow_sleep: bool,
    /// Whether the body starts awake (default true).
    pub awake: bool,
    /// Prevents rotation (inverse inertia 0).
    pub fixed_rotation: bool,
    /// A bullet also gets continuous collision against other dynamic bodies.
    pub bullet: bool,
    /// Multiplier of the world gravity (default 1).
    pub gravity_scale: f32,
    /// A disabled body has no broad-phase proxies and takes no part in the step (Box2D's `active`).
    pub enabled: bool,
}

impl Default for BodyDef {
    fn default() -> Self {
        BodyDef {
            body_type: BodyType::Static,
            position: Vec2::ZERO,
            angle: 0.0,
            linear_velocity: Vec2::ZERO,
            angular_velocity: 0.0,
            linear_damping: 0.0,
            angular_damping: 0.0,
            allow_sleep: true,
            awake: true,
            fixed_rotation: false,
            bullet: false,
            gravity_scale: 1.0,
            enabled: true,
        }
    }
}

impl BodyDef {
    /// A dynamic body at `position` (m), otherwise default.
    pub fn dynamic(position: Vec2) -> BodyDef {
        BodyDef {
            body_type: BodyType::Dynamic,
            position,
            ..BodyDef::default()
        }
    }

    /// A static body at `position` (m), otherwise default.
    pub fn fixed(position: Vec2) -> BodyDef {
        BodyDef {
            position,
            ..BodyDef::default()
        }
    }

    /// Rejects non-finite numbers and negative damping.
    pub fn validate(&self) -> RigidResult<()> {
        check_finite_vec("BodyDef.position", self.position)?;
        check_finite("BodyDef.angle", self.angle)?;
        check_finite_vec("BodyDef.linear_velocity", self.linear_velocity)?;
        check_finite("BodyDef.angular_velocity", self.angular_velocity)?;
        check_non_negative("BodyDef.linear_damping", self.linear_damping)?;
        check_non_negative("BodyDef.angular_damping", self.angular_damping)?;
        check_finite("BodyDef.gravity_scale", self.gravity_scale)?;
        Ok(())
    }
}

/// A contact touching a body, and the body on its other side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ContactEdge {
    pub contact: u32,
    pub other: crate::BodyHandle,
}

/// A joint attached to a body, and the body on its other side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct JointEdge {
    pub joint: JointHandle,
    pub other: crate::BodyHandle,
    /// The joint's `collide_connected`, fixed at creation.
    pub collide_connected: bool,
}

/// A rigid body's state. Read it with [`World::body`](crate::World::body); change it through
/// the world.
#[derive(Clone, Debug)]
pub struct Body {
    pub(crate) body_type: BodyType,
    pub(crate) xf: Transform,
    /// liquidfun's `m_xf0`: the transform at the start of the last solve.
    pub(crate) xf0: Transform,
    pub(crate) sweep: Sweep,
    pub(crate) linear_velocity: Vec2,
    pub(crate) angular_velocity: f32,
    pub(crate) force: Vec2,
    pub(crate) torque: f32,
    /// Most recently created first, as Box2D's fixture list.
    pub(crate) fixtures: Vec<FixtureHandle>,
    /// Box2D prepends edges; these Vecs append, so Box2D order is reverse iteration.
    pub(crate) contact_edges: Vec<ContactEdge>,
    pub(crate) joint_edges: Vec<JointEdge>,
    pub(crate) mass: f32,
    pub(crate) inv_mass: f32,
    /// Rotational inertia about the centre of mass, kg m².
    pub(crate) inertia_c: f32,
    pub(crate) inv_inertia: f32,
    pub(crate) linear_damping: f32,
    pub(crate) angular_damping: f32,
    pub(crate) gravity_scale: f32,
    pub(crate) sleep_time: f32,
    pub(crate) awake: bool,
    pub(crate) auto_sleep: bool,
    pub(crate) fixed_rotation: bool,
    pub(crate) bullet: bool,
    pub(crate) enabled: bool,
    pub(crate) island_flag: bool,
    pub(crate) island_index: usize,
}

impl Body {
    /// Box2D's `b2Body` constructor; `def` must have been validated.
    pub(crate) fn new(def: &BodyDef) -> Body {
        let xf = Transform::new(def.position, def.angle);
        let (mass, inv_mass) = if def.body_type == BodyType::Dynamic {
            (1.0, 1.0)
        } else {
            (0.0, 0.0)
        };
        Body {
            body_type: def.body_type,
            xf,
            xf0: xf,
            sweep: Sweep {
                local_center: Vec2::ZERO,
                c0: def.position,
                c: def.position,
                a0: def.angle,
                a: def.angle,
                alpha0: 0.0,
            },
            linear_velocity: def.linear_velocity,
            angular_velocity: def.angular_velocity,
            force: Vec2::ZERO,
            torque: 0.0,
            fixtures: Vec::new(),
            contact_edges: Vec::new(),
            joint_edges: Vec::new(),
            mass,
            inv_mass,
            inertia_c: 0.0,
            inv_inertia: 0.0,
            linear_damping: def.linear_damping,
            angular_damping: def.angular_damping,
            gravity_scale: def.gravity_scale,
            sleep_time: 0.0,
            awake: def.awake,
            auto_sleep: def.allow_sleep,
            fixed_rotation: def.fixed_rotation,
            bullet: def.bullet,
            enabled: def.enabled,
            island_flag: false,
            island_index: 0,
        }
    }

    /// Static, kinematic or dynamic.
    pub fn body_type(&self) -> BodyType {
        self.body_type
    }
    /// Transform of the body origin.
    pub fn transform(&self) -> Transform {
        self.xf
    }
    /// The transform at the start of the last solve (liquidfun's `m_xf0`, which its particle
    /// collision pass sweeps from). `set_transform` sets it too, so teleports do not sweep.
    pub fn previous_transform(&self) -> Transform {
        self.xf0
    }
    /// World position of the body origin, m.
    pub fn position(&self) -> Vec2 {
        self.xf.p
    }
    /// Angle, rad (not wrapped: accumulates over turns, as Box2D's sweep angle).
    pub fn angle(&self) -> f32 {
        self.sweep.a
    }
    /// World centre of mass, m.
    pub fn world_center(&self) -> Vec2 {
        self.sweep.c
    }
    /// Centre of mass in the body frame, m.
    pub fn local_center(&self) -> Vec2 {
        self.sweep.local_center
    }
    /// Linear velocity of the centre of mass, m/s.
    pub fn linear_velocity(&self) -> Vec2 {
        self.linear_velocity
    }
    /// Angular velocity, rad/s.
    pub fn angular_velocity(&self) -> f32 {
        self.angular_velocity
    }
    /// Accumulated force of this step, N (cleared after each step).
    pub fn force(&self) -> Vec2 {
        self.force
    }
    /// Accumulated torque of this step, N m.
    pub fn torque(&self) -> f32 {
        self.torque
    }
    /// Mass, kg (0 for static and kinematic bodies).
    pub fn mass(&self) -> f32 {
        self.mass
    }
    /// Inverse mass, 1/kg.
    pub fn inv_mass(&self) -> f32 {
        self.inv_mass
    }
    /// Rotational inertia about the body origin, kg m² (Box2D's `GetInertia`).
    pub fn inertia(&self) -> f32 {
        self.inertia_c + self.mass * self.sweep.local_center.dot(self.sweep.local_center)
    }
    /// Rotational inertia about the centre of mass, kg m².
    pub fn inertia_about_center(&self) -> f32 {
        self.inertia_c
    }
    /// Inverse rotational inertia about the centre of mass, 1/(kg m²).
    pub fn inv_inertia(&self) -> f32 {
        self.inv_inertia
    }
    /// Mass data (inertia about the body origin), as Box2D's `GetMassData`.
    pub fn mass_data(&self) -> crate::MassData {
        crate::MassData {
            mass: self.mass,
            center: self.sweep.local_center,
            inertia: self.inertia(),
        }
    }
    /// Velocity of the body material at world point `p` (m), m/s.
    pub fn linear_velocity_from_world_point(&self, p: Vec2) -> Vec2 {
        self.linear_velocity + cross_sv(self.angular_velocity, p - self.sweep.c)
    }
    /// Maps a body-frame point to the world frame.
    pub fn world_point(&self, local: Vec2) -> Vec2 {
        self.xf.apply(local)
    }
    /// Maps a world point to the body frame.
    pub fn local_point(&self, world: Vec2) -> Vec2 {
        self.xf.apply_inv(world)
    }
    /// Rotates a body-frame vector to the world frame.
    pub fn world_vector(&self, local: Vec2) -> Vec2 {
        self.xf.q.apply(local)
    }
    /// The fixtures, most recently created first (Box2D's fixture-list order).
    pub fn fixtures(&self) -> &[FixtureHandle] {
        &self.fixtures
    }
    /// Joints attached to this body, most recently created first.
    pub fn joints(&self) -> impl Iterator<Item = JointHandle> + '_ {
        self.joint_edges.iter().rev().map(|e| e.joint)
    }
    /// True when the body is simulated this step.
    pub fn is_awake(&self) -> bool {
        self.awake
    }
    /// True when the body may fall asleep.
    pub fn is_sleeping_allowed(&self) -> bool {
        self.auto_sleep
    }
    /// True when the body takes part in the simulation.
    pub fn is_enabled(&self) -> bool {
        self.enabled
    }
    /// True when rotation is locked.
    pub fn is_fixed_rotation(&self) -> bool {
        self.fixed_rotation
    }
    /// Bullet flag.
    pub fn is_bullet(&self) -> bool {
        self.bullet
    }
    /// Linear damping, 1/s.
    pub fn linear_damping(&self) -> f32 {
        self.linear_damping
    }
    /// Angular damping, 1/s.
    pub fn angular_damping(&self) -> f32 {
        self.angular_damping
    }
    /// Gravity multiplier.
    pub fn gravity_scale(&self) -> f32 {
        self.gravity_scale
    }
    /// Time the body has been below the sleep tolerances, s.
    pub fn sleep_time(&self) -> f32 {
        self.sleep_time
    }

    /// Box2D's `SetAwake(true)`.
    pub(crate) fn wake(&mut self) {
        if !self.awake {
            self.awake = true;
            self.sleep_time = 0.0;
        }
    }

    /// Box2D's `SetAwake(false)`: a sleeping body keeps no motion and no pending forces.
    pub(crate) fn sleep(&mut self) {
        self.awake = false;
        self.sleep_time = 0.0;
        self.linear_velocity = Vec2::ZERO;
        self.angular_velocity = 0.0;
        self.force = Vec2::ZERO;
        self.torque = 0.0;
    }

    /// Recomputes the origin transform from the sweep (Box2D's `SynchronizeTransform`).
    pub(crate) fn synchronize_transform(&mut self) {
        self.xf.q = Rot::new(self.sweep.a);
        self.xf.p = self.sweep.c - self.xf.q.apply(self.sweep.local_center);
    }

    /// Transform at the start of the step, from the sweep (`xf1` of `SynchronizeFixtures`).
    pub(crate) fn sweep_start_transform(&self) -> Transform {
        let q = Rot::new(self.sweep.a0);
        Transform {
            p: self.sweep.c0 - q.apply(self.sweep.local_center),
            q,
        }
    }

    /// Box2D's `b2Body::ShouldCollide`: at least one body must be dynamic, and no joint between
    /// them may forbid it (`collide_connected == false`).
    pub(crate) fn should_collide(&self, other: crate::BodyHandle, other_type: BodyType) -> bool {
        if self.body_type != BodyType::Dynamic && other_type != BodyType::Dynamic {
            return false;
        }
        !self
            .joint_edges
            .iter()
            .any(|e| e.other == other && !e.collide_connected)
    }

    /// Moves the body to fraction `alpha` of its step sweep, which becomes the sweep's new
    /// start (Box2D's `b2Body::Advance`, used by continuous collision).
    pub(crate) fn advance(&mut self, alpha: f32) {
        self.sweep.advance(alpha);
        self.sweep.c = self.sweep.c0;
        self.sweep.a = self.sweep.a0;
        self.synchronize_transform();
    }

    /// Sets the centre of mass and moves the sweep with it, keeping the velocity of the
    /// material consistent (the tail of Box2D's `ResetMassData` / `SetMassData`).
    pub(crate) fn set_local_center(&mut self, local_center: Vec2) {
        let old_center = self.sweep.c;
        self.sweep.local_center = local_center;
        self.sweep.c = self.xf.apply(local_center);
        self.sweep.c0 = self.sweep.c;
        self.linear_velocity += cross_sv(self.angular_velocity, self.sweep.c - old_center);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_box2d() {
        let d = BodyDef::default();
        assert_eq!(d.body_type, BodyType::Static);
        assert!(d.allow_sleep && d.awake && d.enabled && !d.bullet && !d.fixed_rotation);
        assert_eq!(d.gravity_scale, 1.0);
    }

    #[test]
    fn validate_names_field() {
        let d = BodyDef {
            linear_damping: -1.0,
            ..BodyDef::default()
        };
        let e = d.validate().unwrap_err().to_string();
        assert!(e.contains("BodyDef.linear_damping"), "{e}");
    }
}
