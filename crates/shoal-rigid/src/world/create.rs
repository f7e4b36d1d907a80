//! Creating and destroying bodies and fixtures, and what depends on the set of fixtures
//! (mass properties, broad-phase proxies).

use super::World;
use crate::body::{Body, BodyDef, BodyType};
use crate::error::{RigidError, RigidResult};
use crate::fixture::{Fixture, FixtureDef};
use crate::handle::{BodyHandle, FixtureHandle};
use glam::Vec2;

impl World {
    /// Adds a body (Box2D's `CreateBody`). Rejects non-finite numbers and negative damping,
    /// naming the field.
    pub fn create_body(&mut self, def: &BodyDef) -> RigidResult<BodyHandle> {
        def.validate()?;
        let h = BodyHandle(self.bodies.insert(Body::new(def)));
        self.body_order.push(h);
        Ok(h)
    }

    /// Attaches a shape to `body` (Box2D's `CreateFixture`). Density, friction and restitution
    /// must be finite and >= 0, and the shape valid. A fixture with density > 0 recomputes the
    /// body's mass. New contacts are found at the start of the next step.
    pub fn create_fixture(
        &mut self,
        body: BodyHandle,
        def: &FixtureDef,
    ) -> RigidResult<FixtureHandle> {
        self.try_body(body)?;
        def.validate()?;
        let h = FixtureHandle(self.fixtures.insert(Fixture::new(body, def)));
        let b = &mut self.bodies[body.0];
        if b.enabled {
            let f = &mut self.fixtures[h.0];
            let aabb = f.shape.compute_aabb(&b.xf);
            f.aabb = aabb;
            f.proxy = Some(self.cm.broad_phase.create_proxy(aabb, h));
        }
        b.fixtures.insert(0, h);
        if def.density > 0.0 {
            self.reset_mass_data(body)?;
        }
        self.new_fixture = true;
        Ok(h)
    }

    /// Removes a fixture, its contacts and its proxy, and recomputes the body's mass.
    pub fn destroy_fixture(&mut self, h: FixtureHandle) -> RigidResult<()> {
        let body = self.try_fixture(h)?.body;
        let b = &mut self.bodies[body.0];
        if let Some(pos) = b.fixtures.iter().position(|&f| f == h) {
            b.fixtures.remove(pos);
        }
        loop {
            let found = self.bodies[body.0]
                .contact_edges
                .iter()
                .rev()
                .map(|e| e.contact)
                .find(|&c| {
                    let c = &self.cm.contacts[c];
                    c.fixture_a == h || c.fixture_b == h
                });
            match found {
                Some(id) => self.cm.destroy(id, &mut self.bodies, &self.fixtures),
                None => break,
            }
        }
        if let Some(p) = self.fixtures[h.0].proxy.take() {
            self.cm.broad_phase.destroy_proxy(p);
        }
        self.fixtures.remove(h.0);
        self.reset_mass_data(body)
    }

    /// Removes a body with its joints, contacts and fixtures (Box2D's `DestroyBody`).
    pub fn destroy_body(&mut self, h: BodyHandle) -> RigidResult<()> {
        self.try_body(h)?;
        while let Some(e) = self.bodies[h.0].joint_edges.last().copied() {
            self.destroy_joint(e.joint)?;
        }
        while let Some(e) = self.bodies[h.0].contact_edges.last().copied() {
            self.cm.destroy(e.contact, &mut self.bodies, &self.fixtures);
        }
        let fixtures = std::mem::take(&mut self.bodies[h.0].fixtures);
        for f in fixtures {
            if let Some(p) = self.fixtures[f.0].proxy.take() {
                self.cm.broad_phase.destroy_proxy(p);
            }
            self.fixtures.remove(f.0);
        }
        self.bodies.remove(h.0);
        if let Some(pos) = self.body_order.iter().position(|&b| b == h) {
            self.body_order.remove(pos);
        }
        Ok(())
    }

    /// Recomputes mass, centre of mass and inertia from the fixtures (Box2D's
    /// `ResetMassData`). A dynamic body without mass gets 1 kg so it still responds.
    pub fn reset_mass_data(&mut self, h: BodyHandle) -> RigidResult<()> {
        self.try_body(h)?;
        let fixtures = &self.fixtures;
        let b = &mut self.bodies[h.0];
        b.mass = 0.0;
        b.inv_mass = 0.0;
        b.inertia_c = 0.0;
        b.inv_inertia = 0.0;
        b.sweep.local_center = Vec2::ZERO;
        if b.body_type != BodyType::Dynamic {
            b.sweep.c0 = b.xf.p;
            b.sweep.c = b.xf.p;
            b.sweep.a0 = b.sweep.a;
            return Ok(());
        }
        let mut local_center = Vec2::ZERO;
        let mut inertia = 0.0;
        for &f in &b.fixtures {
            let f = &fixtures[f.0];
            if f.density == 0.0 {
                continue;
            }
            let md = f.mass_data();
            b.mass += md.mass;
            local_center += md.mass * md.center;
            inertia += md.inertia;
        }
        if b.mass > 0.0 {
            b.inv_mass = 1.0 / b.mass;
            local_center *= b.inv_mass;
        } else {
            b.mass = 1.0;
            b.inv_mass = 1.0;
        }
        if inertia > 0.0 && !b.fixed_rotation {
            // Shift the inertia from the body origin to the centre of mass.
            b.inertia_c = inertia - b.mass * local_center.dot(local_center);
            b.inv_inertia = 1.0 / b.inertia_c;
        }
        b.set_local_center(local_center);
        Ok(())
    }

    /// Overrides the mass properties of a dynamic body (Box2D's `SetMassData`; ignored for
    /// static and kinematic bodies). `inertia` is about the body origin; a non-positive mass
    /// becomes 1 kg, as in Box2D. Rejects non-finite values and an inertia that is not larger
    /// than `mass·|center|²` (it would leave no inertia about the centre of mass).
    pub fn set_mass_data(&mut self, h: BodyHandle, data: crate::MassData) -> RigidResult<()> {
        crate::error::check_finite("MassData.mass", data.mass)?;
        crate::error::check_finite_vec("MassData.center", data.center)?;
        crate::error::check_finite("MassData.inertia", data.inertia)?;
        let b = self.body_mut(h)?;
        if b.body_type != BodyType::Dynamic {
            return Ok(());
        }
        let mass = if data.mass > 0.0 { data.mass } else { 1.0 };
        let inertia_c = data.inertia - mass * data.center.dot(data.center);
        if data.inertia > 0.0 && !b.fixed_rotation && inertia_c <= 0.0 {
            return Err(crate::error::invalid(
                "MassData.inertia",
                data.inertia,
                "must exceed mass * |center|^2 (inertia about the body origin)",
            ));
        }
        b.mass = mass;
        b.inv_mass = 1.0 / mass;
        b.inertia_c = 0.0;
        b.inv_inertia = 0.0;
        if data.inertia > 0.0 && !b.fixed_rotation {
            b.inertia_c = inertia_c;
            b.inv_inertia = 1.0 / inertia_c;
        }
        b.set_local_center(data.center);
        Ok(())
    }

    /// Moves the proxies of a body over its sweep from the start of the step to now
    /// (Box2D's `SynchronizeFixtures`).
    pub(crate) fn synchronize_fixtures(&mut self, h: BodyHandle) {
        let b = &self.bodies[h.0];
        let xf1 = b.sweep_start_transform();
        let xf2 = b.xf;
        for &f in &b.fixtures {
            let fixture = &mut self.fixtures[f.0];
            let aabb = fixture
                .shape
                .compute_aabb(&xf1)
                .union(&fixture.shape.compute_aabb(&xf2));
            fixture.aabb = aabb;
            if let Some(p) = fixture.proxy {
                self.cm.broad_phase.move_proxy(p, aabb, xf2.p - xf1.p);
            }
        }
    }

    pub(crate) fn dead_joint(index: u32) -> RigidError {
        RigidError::InvalidHandle {
            what: "joint",
            index: index as usize,
        }
    }
}
