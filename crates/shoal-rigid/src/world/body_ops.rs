//! Changing a body or fixture between steps: teleports, velocities, forces and impulses,
//! sleep, enabling, filters. All inputs are checked: a non-finite value is an error, never a
//! NaN inside the solver.

use super::World;
use crate::body::{Body, BodyType};
use crate::error::{check_finite, check_finite_vec, RigidResult};
use crate::fixture::Filter;
use crate::handle::{BodyHandle, FixtureHandle};
use crate::math::{cross, Transform};
use glam::Vec2;

impl World {
    /// Box2D's rule for forces and impulses: they act only on dynamic bodies, wake a sleeping
    /// one if `wake`, and are dropped by a body that stays asleep. `None` when the call has no
    /// effect.
    fn awake_dynamic_body(&mut self, h: BodyHandle, wake: bool) -> RigidResult<Option<&mut Body>> {
        let b = self.body_mut(h)?;
        if b.body_type != BodyType::Dynamic {
            return Ok(None);
        }
        if wake {
            b.wake();
        }
        Ok(if b.awake { Some(b) } else { None })
    }

    /// Teleports a body (Box2D's `SetTransform`): sets the origin position (m) and angle
    /// (rad), and the previous transform too, so particle sweeps do not see a jump. Does not
    /// wake the body; looks for new contacts at once, as Box2D 2.3 does.
    pub fn set_transform(&mut self, h: BodyHandle, position: Vec2, angle: f32) -> RigidResult<()> {
        check_finite_vec("set_transform.position", position)?;
        check_finite("set_transform.angle", angle)?;
        let b = self.body_mut(h)?;
        b.xf = Transform::new(position, angle);
        b.xf0 = b.xf;
        b.sweep.c = b.xf.apply(b.sweep.local_center);
        b.sweep.a = angle;
        b.sweep.c0 = b.sweep.c;
        b.sweep.a0 = angle;
        let xf = b.xf;
        for &f in &self.bodies[h.0].fixtures {
            let fixture = &mut self.fixtures[f.0];
            let aabb = fixture.shape.compute_aabb(&xf);
            fixture.aabb = aabb;
            if let Some(p) = fixture.proxy {
                self.cm.broad_phase.move_proxy(p, aabb, Vec2::ZERO);
            }
        }
        self.cm.find_new_contacts(&mut self.bodies, &self.fixtures);
        Ok(())
    }

    /// Sets the linear velocity of the centre of mass, m/s (ignored for static bodies; a
    /// non-zero value wakes the body).
    pub fn set_linear_velocity(&mut self, h: BodyHandle, v: Vec2) -> RigidResult<()> {
        check_finite_vec("set_linear_velocity.v", v)?;
        let b = self.body_mut(h)?;
        if b.body_type == BodyType::Static {
            return Ok(());
        }
        if v.dot(v) > 0.0 {
            b.wake();
        }
        b.linear_velocity = v;
        Ok(())
    }

    /// Sets the angular velocity, rad/s (ignored for static bodies; non-zero wakes).
    pub fn set_angular_velocity(&mut self, h: BodyHandle, w: f32) -> RigidResult<()> {
        check_finite("set_angular_velocity.w", w)?;
        let b = self.body_mut(h)?;
        if b.body_type == BodyType::Static {
            return Ok(());
        }
        if w * w > 0.0 {
            b.wake();
        }
        b.angular_velocity = w;
        Ok(())
    }

    /// Adds a force (N) at a world point (m) for the next step. Only dynamic bodies respond;
    /// a sleeping body ignores it unless `wake`.
    pub fn apply_force(
        &mut self,
        h: BodyHandle,
        force: Vec2,
        point: Vec2,
        wake: bool,
    ) -> RigidResult<()> {
        check_finite_vec("apply_force.force", force)?;
        check_finite_vec("apply_force.point", point)?;
        if let Some(b) = self.awake_dynamic_body(h, wake)? {
            b.force += force;
            b.torque += cross(point - b.sweep.c, force);
        }
        Ok(())
    }

    /// Adds a force (N) at the centre of mass for the next step.
    pub fn apply_force_to_center(
        &mut self,
        h: BodyHandle,
        force: Vec2,
        wake: bool,
    ) -> RigidResult<()> {
        check_finite_vec("apply_force_to_center.force", force)?;
        if let Some(b) = self.awake_dynamic_body(h, wake)? {
            b.force += force;
        }
        Ok(())
    }

    /// Adds a torque (N m) for the next step.
    pub fn apply_torque(&mut self, h: BodyHandle, torque: f32, wake: bool) -> RigidResult<()> {
        check_finite("apply_torque.torque", torque)?;
        if let Some(b) = self.awake_dynamic_body(h, wake)? {
            b.torque += torque;
        }
        Ok(())
    }

    /// Applies an impulse (N s) at a world point (m): changes the velocity at once.
    pub fn apply_linear_impulse(
        &mut self,
        h: BodyHandle,
        impulse: Vec2,
        point: Vec2,
        wake: bool,
    ) -> RigidResult<()> {
        check_finite_vec("apply_linear_impulse.impulse", impulse)?;
        check_finite_vec("apply_linear_impulse.point", point)?;
        if let Some(b) = self.awake_dynamic_body(h, wake)? {
            b.linear_velocity += b.inv_mass * impulse;
            b.angular_velocity += b.inv_inertia * cross(point - b.sweep.c, impulse);
        }
        Ok(())
    }

    /// Applies an angular impulse, N m s.
    pub fn apply_angular_impulse(
        &mut self,
        h: BodyHandle,
        impulse: f32,
        wake: bool,
    ) -> RigidResult<()> {
        check_finite("apply_angular_impulse.impulse", impulse)?;
        if let Some(b) = self.awake_dynamic_body(h, wake)? {
            b.angular_velocity += b.inv_inertia * impulse;
        }
        Ok(())
    }

    /// Wakes a body, or puts it to sleep (which zeroes its velocity and pending forces).
    pub fn set_awake(&mut self, h: BodyHandle, awake: bool) -> RigidResult<()> {
        let b = self.body_mut(h)?;
        if awake {
            b.wake();
        } else {
            b.sleep();
        }
        Ok(())
    }

    /// Allows or forbids this body to sleep; forbidding wakes it.
    pub fn set_sleeping_allowed(&mut self, h: BodyHandle, flag: bool) -> RigidResult<()> {
        let b = self.body_mut(h)?;
        b.auto_sleep = flag;
        if !flag {
            b.wake();
        }
        Ok(())
    }

    /// Sets the gravity multiplier.
    pub fn set_gravity_scale(&mut self, h: BodyHandle, scale: f32) -> RigidResult<()> {
        check_finite("set_gravity_scale.scale", scale)?;
        self.body_mut(h)?.gravity_scale = scale;
        Ok(())
    }

    /// Sets linear and angular damping, 1/s (>= 0).
    pub fn set_damping(&mut self, h: BodyHandle, linear: f32, angular: f32) -> RigidResult<()> {
        crate::error::check_non_negative("set_damping.linear", linear)?;
        crate::error::check_non_negative("set_damping.angular", angular)?;
        let b = self.body_mut(h)?;
        b.linear_damping = linear;
        b.angular_damping = angular;
        Ok(())
    }

    /// Enables or disables a body (Box2D's `SetActive`): a disabled body loses its proxies
    /// and contacts; re-enabled, it finds contacts again at the next step.
    pub fn set_enabled(&mut self, h: BodyHandle, flag: bool) -> RigidResult<()> {
        let b = self.body_mut(h)?;
        if b.enabled == flag {
            return Ok(());
        }
        b.enabled = flag;
        let xf = b.xf;
        let n = self.bodies[h.0].fixtures.len();
        for k in 0..n {
            let f = self.bodies[h.0].fixtures[k];
            let fixture = &mut self.fixtures[f.0];
            if flag {
                let aabb = fixture.shape.compute_aabb(&xf);
                fixture.aabb = aabb;
                fixture.proxy = Some(self.cm.broad_phase.create_proxy(aabb, f));
            } else if let Some(p) = fixture.proxy.take() {
                self.cm.broad_phase.destroy_proxy(p);
            }
        }
        if !flag {
            while let Some(e) = self.bodies[h.0].contact_edges.last().copied() {
                self.cm.destroy(e.contact, &mut self.bodies, &self.fixtures);
            }
        }
        Ok(())
    }

    /// Changes a fixture's collision filter (Box2D's `SetFilterData`): its contacts are
    /// re-filtered at the next step, and its proxy is re-paired so new pairs can form.
    pub fn set_filter(&mut self, h: FixtureHandle, filter: Filter) -> RigidResult<()> {
        let body = self.try_fixture(h)?.body;
        let fixture = &mut self.fixtures[h.0];
        fixture.filter = filter;
        let proxy = fixture.proxy;
        for e in self.bodies[body.0].contact_edges.iter().rev() {
            let c = &mut self.cm.contacts[e.contact];
            if c.fixture_a == h || c.fixture_b == h {
                c.filter_flag = true;
            }
        }
        if let Some(p) = proxy {
            self.cm.broad_phase.touch_proxy(p);
        }
        Ok(())
    }
}
