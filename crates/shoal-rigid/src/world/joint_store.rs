//! Joints in the world: their arena, creation and destruction (Box2D 2.3's `CreateJoint`,
//! `DestroyJoint`), and the island solver's calls into them.

use super::arena::Arena;
use super::World;
use crate::body::{Body, JointEdge};
use crate::error::RigidResult;
use crate::handle::{BodyHandle, JointHandle};
use crate::joints::{Joint, JointDef};
use crate::solver_data::{SolverBody, SolverData};

struct JointSlot {
    joint: Joint,
    island_flag: bool,
}

/// The joint arena and Box2D's joint-list order (creation order here; newest first there).
#[derive(Default)]
pub(crate) struct JointStore {
    arena: Arena<JointSlot>,
    order: Vec<JointHandle>,
}

impl JointStore {
    pub fn clear_island_flags(&mut self) {
        for &h in &self.order {
            self.arena[h.0].island_flag = false;
        }
    }

    pub fn island_flag(&self, h: JointHandle) -> bool {
        self.arena[h.0].island_flag
    }

    pub fn set_island_flag(&mut self, h: JointHandle) {
        self.arena[h.0].island_flag = true;
    }

    /// `InitVelocityConstraints` for the island's joints, in island order; the bodies'
    /// `island_index` must be set.
    pub fn init_velocity_constraints(
        &mut self,
        ids: &[JointHandle],
        data: &mut SolverData,
        bodies: &Arena<Body>,
    ) {
        let solver_body = |h: BodyHandle| {
            let b = &bodies[h.0];
            SolverBody {
                index: b.island_index,
                local_center: b.sweep.local_center,
                inv_mass: b.inv_mass,
                inv_i: b.inv_inertia,
            }
        };
        for &h in ids {
            let joint = &mut self.arena[h.0].joint;
            let (a, b) = (solver_body(joint.body_a()), solver_body(joint.body_b()));
            joint.init_velocity_constraints(data, a, b);
        }
    }

    pub fn solve_velocity_constraints(&mut self, ids: &[JointHandle], data: &mut SolverData) {
        for &h in ids {
            self.arena[h.0].joint.solve_velocity_constraints(data);
        }
    }

    /// One position iteration over the island's joints; true when every joint is within
    /// tolerance (all are solved, as Box2D does, even after one reports an error).
    pub fn solve_position_constraints(
        &mut self,
        ids: &[JointHandle],
        data: &mut SolverData,
    ) -> bool {
        let mut okay = true;
        for &h in ids {
            let joint_okay = self.arena[h.0].joint.solve_position_constraints(data);
            okay = okay && joint_okay;
        }
        okay
    }
}

impl World {
    /// Adds a joint (Box2D's `CreateJoint`). The definition is validated (a joint of a body to
    /// itself, non-finite or negative parameters are errors naming the field) and both bodies
    /// must exist. Unless `collide_connected`, contacts between the two bodies stop at the
    /// next step.
    pub fn create_joint(&mut self, def: &JointDef) -> RigidResult<JointHandle> {
        def.validate()?;
        let (a, b) = (def.body_a(), def.body_b());
        self.try_body(a)?;
        self.try_body(b)?;
        let joint = Joint::new(def)?;
        let collide_connected = joint.collide_connected();
        let h = JointHandle(self.joints.arena.insert(JointSlot {
            joint,
            island_flag: false,
        }));
        self.joints.order.push(h);
        self.bodies[a.0].joint_edges.push(JointEdge {
            joint: h,
            other: b,
            collide_connected,
        });
        self.bodies[b.0].joint_edges.push(JointEdge {
            joint: h,
            other: a,
            collide_connected,
        });
        if !collide_connected {
            self.cm.flag_between(&self.bodies[b.0], a);
        }
        Ok(h)
    }

    /// Removes a joint and wakes its bodies (Box2D's `DestroyJoint`).
    pub fn destroy_joint(&mut self, h: JointHandle) -> RigidResult<()> {
        let slot = self.joints.arena.remove(h.0).ok_or(Self::dead_joint(h.0))?;
        if let Some(pos) = self.joints.order.iter().position(|&j| j == h) {
            self.joints.order.remove(pos);
        }
        let (a, b) = (slot.joint.body_a(), slot.joint.body_b());
        for body in [a, b] {
            let body = &mut self.bodies[body.0];
            body.wake();
            if let Some(pos) = body.joint_edges.iter().position(|e| e.joint == h) {
                body.joint_edges.remove(pos);
            }
        }
        if !slot.joint.collide_connected() {
            self.cm.flag_between(&self.bodies[b.0], a);
        }
        Ok(())
    }

    /// The joint `h`. Panics if `h` is not a live joint; see [`World::try_joint`].
    pub fn joint(&self, h: JointHandle) -> &Joint {
        self.try_joint(h)
            .unwrap_or_else(|e| panic!("World::joint: {e}"))
    }

    /// The joint `h`, or an error if it does not exist.
    pub fn try_joint(&self, h: JointHandle) -> RigidResult<&Joint> {
        self.joints
            .arena
            .get(h.0)
            .map(|s| &s.joint)
            .ok_or(Self::dead_joint(h.0))
    }

    /// The joint `h`, to change its targets (rest length, motor speed, limits). Wakes both of
    /// its bodies, as Box2D's joint setters do, so the change takes effect. Panics if `h` is
    /// not a live joint; see [`World::try_joint_mut`].
    pub fn joint_mut(&mut self, h: JointHandle) -> &mut Joint {
        self.try_joint_mut(h)
            .unwrap_or_else(|e| panic!("World::joint_mut: {e}"))
    }

    /// [`World::joint_mut`] returning an error for a dead handle.
    pub fn try_joint_mut(&mut self, h: JointHandle) -> RigidResult<&mut Joint> {
        let slot = self
            .joints
            .arena
            .get_mut(h.0)
            .ok_or(Self::dead_joint(h.0))?;
        self.bodies[slot.joint.body_a().0].wake();
        self.bodies[slot.joint.body_b().0].wake();
        Ok(&mut slot.joint)
    }

    /// Number of live joints.
    pub fn joint_count(&self) -> usize {
        self.joints.arena.len()
    }

    /// Live joints, most recently created first (Box2D's joint-list order).
    pub fn joints(&self) -> impl Iterator<Item = JointHandle> + '_ {
        self.joints.order.iter().rev().copied()
    }
}
