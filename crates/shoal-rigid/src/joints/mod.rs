//! Joints with Box2D 2.3.0 semantics: distance (rigid or spring), revolute, prismatic and weld.
//!
//! The world drives every joint through [`Joint`]: once per step
//! [`Joint::init_velocity_constraints`] (effective masses and the warm start, impulses scaled by
//! `dt_ratio`), then [`Joint::solve_velocity_constraints`] each velocity iteration and
//! [`Joint::solve_position_constraints`] each position iteration, as `b2Island::Solve` does.
//! Accumulated impulses persist in the joint between steps.

mod defs;
mod distance;
mod mat33;
mod prismatic;
mod revolute;
mod weld;

#[cfg(test)]
mod tests_distance;
#[cfg(test)]
mod tests_edge_cases;
#[cfg(test)]
mod tests_prismatic;
#[cfg(test)]
mod tests_revolute;
#[cfg(test)]
mod tests_support;
#[cfg(test)]
mod tests_validation;
#[cfg(test)]
mod tests_weld;

use glam::Vec2;

use crate::error::RigidResult;
use crate::handle::BodyHandle;
use crate::math::Transform;
use crate::solver_data::{SolverBody, SolverData};

pub use defs::{
    is_unlimited_force, unlimited_force, DistanceJointDef, JointDef, PrismaticJointDef,
    RevoluteJointDef, WeldJointDef,
};
pub use distance::DistanceJoint;
pub use prismatic::PrismaticJoint;
pub use revolute::RevoluteJoint;
pub use weld::WeldJoint;

/// Which side of a limit is active (`b2LimitState`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum LimitState {
    Inactive,
    AtLower,
    AtUpper,
    /// Lower and upper limits closer than twice the slop: held as an equality.
    Equal,
}

/// A body's state as joint getters need it (e.g. [`PrismaticJoint::joint_speed`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyMotion {
    /// The body's transform (origin and rotation).
    pub transform: Transform,
    /// Centre of mass, world frame, m.
    pub center: Vec2,
    /// Centre of mass, body frame, m.
    pub local_center: Vec2,
    /// Velocity of the centre of mass, m/s.
    pub linear_velocity: Vec2,
    /// Angular velocity, rad/s.
    pub angular_velocity: f32,
}

/// The joint-type-specific part of a [`Joint`].
#[derive(Clone, Debug)]
pub enum JointKind {
    /// See [`DistanceJoint`].
    Distance(DistanceJoint),
    /// See [`RevoluteJoint`].
    Revolute(RevoluteJoint),
    /// See [`PrismaticJoint`].
    Prismatic(PrismaticJoint),
    /// See [`WeldJoint`].
    Weld(WeldJoint),
}

/// A joint between two bodies, with its solver state.
#[derive(Clone, Debug)]
pub struct Joint {
    body_a: BodyHandle,
    body_b: BodyHandle,
    collide_connected: bool,
    /// The joint-type-specific parameters and state.
    pub kind: JointKind,
}

impl Joint {
    /// Makes a joint from a definition after [`JointDef::validate`].
    pub fn new(def: &JointDef) -> RigidResult<Joint> {
        def.validate()?;
        let kind = match def {
            JointDef::Distance(d) => JointKind::Distance(DistanceJoint::new(d)),
            JointDef::Revolute(d) => JointKind::Revolute(RevoluteJoint::new(d)),
            JointDef::Prismatic(d) => JointKind::Prismatic(PrismaticJoint::new(d)),
            JointDef::Weld(d) => JointKind::Weld(WeldJoint::new(d)),
        };
        Ok(Joint {
            body_a: def.body_a(),
            body_b: def.body_b(),
            collide_connected: def.collide_connected(),
            kind,
        })
    }

    /// First body.
    pub fn body_a(&self) -> BodyHandle {
        self.body_a
    }

    /// Second body.
    pub fn body_b(&self) -> BodyHandle {
        self.body_b
    }

    /// Whether the two bodies may collide with each other.
    pub fn collide_connected(&self) -> bool {
        self.collide_connected
    }

    /// Anchor on body A relative to its origin, m.
    pub fn local_anchor_a(&self) -> Vec2 {
        match &self.kind {
            JointKind::Distance(j) => j.local_anchor_a(),
            JointKind::Revolute(j) => j.local_anchor_a(),
            JointKind::Prismatic(j) => j.local_anchor_a(),
            JointKind::Weld(j) => j.local_anchor_a(),
        }
    }

    /// Anchor on body B relative to its origin, m.
    pub fn local_anchor_b(&self) -> Vec2 {
        match &self.kind {
            JointKind::Distance(j) => j.local_anchor_b(),
            JointKind::Revolute(j) => j.local_anchor_b(),
            JointKind::Prismatic(j) => j.local_anchor_b(),
            JointKind::Weld(j) => j.local_anchor_b(),
        }
    }

    /// Anchor on body A in the world frame given A's transform, m (`GetAnchorA`).
    pub fn anchor_a(&self, xf_a: &Transform) -> Vec2 {
        xf_a.apply(self.local_anchor_a())
    }

    /// Anchor on body B in the world frame given B's transform, m (`GetAnchorB`).
    pub fn anchor_b(&self, xf_b: &Transform) -> Vec2 {
        xf_b.apply(self.local_anchor_b())
    }

    /// Box2D's `InitVelocityConstraints`: captures the bodies' solver data, computes effective
    /// masses from `data.positions` and warm-starts `data.velocities` with the last step's
    /// impulses × `dt_ratio` (or forgets them when warm starting is off).
    pub fn init_velocity_constraints(
        &mut self,
        data: &mut SolverData<'_>,
        a: SolverBody,
        b: SolverBody,
    ) {
        match &mut self.kind {
            JointKind::Distance(j) => j.init_velocity_constraints(data, a, b),
            JointKind::Revolute(j) => j.init_velocity_constraints(data, a, b),
            JointKind::Prismatic(j) => j.init_velocity_constraints(data, a, b),
            JointKind::Weld(j) => j.init_velocity_constraints(data, a, b),
        }
    }

    /// One velocity iteration (call after [`Joint::init_velocity_constraints`] in the step).
    pub fn solve_velocity_constraints(&mut self, data: &mut SolverData<'_>) {
        match &mut self.kind {
            JointKind::Distance(j) => j.solve_velocity_constraints(data),
            JointKind::Revolute(j) => j.solve_velocity_constraints(data),
            JointKind::Prismatic(j) => j.solve_velocity_constraints(data),
            JointKind::Weld(j) => j.solve_velocity_constraints(data),
        }
    }

    /// One position iteration on `data.positions`; true when the position error is within
    /// Box2D's tolerance (linear slop 0.005 m, angular slop 2°).
    pub fn solve_position_constraints(&mut self, data: &mut SolverData<'_>) -> bool {
        match &mut self.kind {
            JointKind::Distance(j) => j.solve_position_constraints(data),
            JointKind::Revolute(j) => j.solve_position_constraints(data),
            JointKind::Prismatic(j) => j.solve_position_constraints(data),
            JointKind::Weld(j) => j.solve_position_constraints(data),
        }
    }

    /// Force on body B at its anchor during the last step, N (`inv_dt` in 1/s).
    pub fn reaction_force(&self, inv_dt: f32) -> Vec2 {
        match &self.kind {
            JointKind::Distance(j) => j.reaction_force(inv_dt),
            JointKind::Revolute(j) => j.reaction_force(inv_dt),
            JointKind::Prismatic(j) => j.reaction_force(inv_dt),
            JointKind::Weld(j) => j.reaction_force(inv_dt),
        }
    }

    /// Torque on body B during the last step, N m (`inv_dt` in 1/s).
    pub fn reaction_torque(&self, inv_dt: f32) -> f32 {
        match &self.kind {
            JointKind::Distance(_) => 0.0,
            JointKind::Revolute(j) => j.reaction_torque(inv_dt),
            JointKind::Prismatic(j) => j.reaction_torque(inv_dt),
            JointKind::Weld(j) => j.reaction_torque(inv_dt),
        }
    }

    /// The distance joint, if this is one.
    pub fn as_distance(&self) -> Option<&DistanceJoint> {
        match &self.kind {
            JointKind::Distance(j) => Some(j),
            _ => None,
        }
    }

    /// The distance joint, if this is one.
    pub fn as_distance_mut(&mut self) -> Option<&mut DistanceJoint> {
        match &mut self.kind {
            JointKind::Distance(j) => Some(j),
            _ => None,
        }
    }

    /// The revolute joint, if this is one.
    pub fn as_revolute(&self) -> Option<&RevoluteJoint> {
        match &self.kind {
            JointKind::Revolute(j) => Some(j),
            _ => None,
        }
    }

    /// The revolute joint, if this is one.
    pub fn as_revolute_mut(&mut self) -> Option<&mut RevoluteJoint> {
        match &mut self.kind {
            JointKind::Revolute(j) => Some(j),
            _ => None,
        }
    }

    /// The prismatic joint, if this is one.
    pub fn as_prismatic(&self) -> Option<&PrismaticJoint> {
        match &self.kind {
            JointKind::Prismatic(j) => Some(j),
            _ => None,
        }
    }

    /// The prismatic joint, if this is one.
    pub fn as_prismatic_mut(&mut self) -> Option<&mut PrismaticJoint> {
        match &mut self.kind {
            JointKind::Prismatic(j) => Some(j),
            _ => None,
        }
    }

    /// The weld joint, if this is one.
    pub fn as_weld(&self) -> Option<&WeldJoint> {
        match &self.kind {
            JointKind::Weld(j) => Some(j),
            _ => None,
        }
    }

    /// The weld joint, if this is one.
    pub fn as_weld_mut(&mut self) -> Option<&mut WeldJoint> {
        match &mut self.kind {
            JointKind::Weld(j) => Some(j),
            _ => None,
        }
    }
}
