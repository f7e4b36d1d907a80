//! The rigid bodies as the fluid sees them: a snapshot the caller fills before each fluid step
//! and reads velocities back from afterwards (particles never step bodies).

use crate::clearance::Clearance;
use glam::Vec2;
use shoal_rigid::math::cross;
use shoal_rigid::settings::AABB_EXTENSION;
use shoal_rigid::{Aabb, Shape, Transform};

/// One rigid body as the fluid sees it.
#[derive(Clone, Debug, PartialEq)]
pub struct FluidBody {
    /// Caller's identifier (e.g. a body handle), returned untouched.
    pub key: u32,
    /// Transform at the end of the previous rigid step.
    pub transform: Transform,
    /// Transform at the start of the previous rigid step (liquidfun's `m_xf0`), for the
    /// anti-tunnelling ray start.
    pub previous_transform: Transform,
    /// Centre of mass, world frame, m.
    pub world_center: Vec2,
    /// Velocity of the centre of mass, m/s. Updated by the fluid step.
    pub linear_velocity: Vec2,
    /// Angular velocity, rad/s. Updated by the fluid step.
    pub angular_velocity: f32,
    /// Inverse mass, 1/kg; 0 for static and kinematic bodies, which then receive no impulses
    /// (Box2D's `ApplyLinearImpulse` acts on dynamic bodies only).
    pub inv_mass: f32,
    /// Inverse rotational inertia about the centre of mass, 1/(kg m²); 0 if fixed rotation.
    pub inv_inertia: f32,
}

impl FluidBody {
    /// Velocity of the body's material at the world point `p`, m/s.
    #[inline]
    pub fn velocity_at(&self, p: Vec2) -> Vec2 {
        let r = p - self.world_center;
        self.linear_velocity + self.angular_velocity * Vec2::new(-r.y, r.x)
    }

    /// Box2D's `ApplyLinearImpulse(impulse, point)`: impulse in N s at a world point.
    #[inline]
    pub fn apply_linear_impulse(&mut self, impulse: Vec2, point: Vec2) {
        if self.inv_mass == 0.0 {
            return;
        }
        self.linear_velocity += self.inv_mass * impulse;
        self.angular_velocity += self.inv_inertia * cross(point - self.world_center, impulse);
    }

    /// True when the body takes impulses.
    #[inline]
    pub fn is_dynamic(&self) -> bool {
        self.inv_mass > 0.0
    }
}

/// One fixture: a shape in its body's frame.
#[derive(Clone, Debug, PartialEq)]
pub struct FluidFixture {
    /// Index of the owning body in [`FluidBodies::bodies`].
    pub body: u32,
    /// Caller's identifier (e.g. a fixture handle).
    pub key: u32,
    /// Shape in the body frame.
    pub shape: Shape,
    /// Tight bounding box over both transforms, m (set by the fluid step).
    pub(crate) aabb: Aabb,
    /// The step's clearance tests (set by the fluid step).
    pub(crate) clearance: Clearance,
}

/// The bodies near the fluid, with reusable buffers: `clear` and refill each step.
#[derive(Clone, Debug, Default)]
pub struct FluidBodies {
    bodies: Vec<FluidBody>,
    fixtures: Vec<FluidFixture>,
}

/// What [`FluidBodies::push_body`] needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FluidBodyDesc {
    /// Caller's identifier.
    pub key: u32,
    /// Current transform.
    pub transform: Transform,
    /// Transform at the start of the previous rigid step (equal to `transform` for a body that
    /// was teleported or just created).
    pub previous_transform: Transform,
    /// Centre of mass, world frame, m.
    pub world_center: Vec2,
    /// m/s.
    pub linear_velocity: Vec2,
    /// rad/s.
    pub angular_velocity: f32,
    /// 1/kg, 0 unless dynamic.
    pub inv_mass: f32,
    /// 1/(kg m²) about the centre of mass.
    pub inv_inertia: f32,
}

impl FluidBodyDesc {
    /// A static body at `transform` (walls).
    pub fn fixed(key: u32, transform: Transform) -> FluidBodyDesc {
        FluidBodyDesc {
            key,
            transform,
            previous_transform: transform,
            world_center: transform.p,
            linear_velocity: Vec2::ZERO,
            angular_velocity: 0.0,
            inv_mass: 0.0,
            inv_inertia: 0.0,
        }
    }
}

impl FluidBodies {
    /// An empty snapshot.
    pub fn new() -> FluidBodies {
        FluidBodies::default()
    }

    /// Removes every body and fixture, keeping the buffers.
    pub fn clear(&mut self) {
        self.bodies.clear();
        self.fixtures.clear();
    }

    /// Adds a body and returns its index; [`FluidBodies::push_fixture`] adds to the last body.
    pub fn push_body(&mut self, desc: FluidBodyDesc) -> usize {
        self.bodies.push(FluidBody {
            key: desc.key,
            transform: desc.transform,
            previous_transform: desc.previous_transform,
            world_center: desc.world_center,
            linear_velocity: desc.linear_velocity,
            angular_velocity: desc.angular_velocity,
            inv_mass: desc.inv_mass,
            inv_inertia: desc.inv_inertia,
        });
        self.bodies.len() - 1
    }

    /// Adds a fixture to the last body.
    ///
    /// # Panics
    /// If no body was pushed yet.
    pub fn push_fixture(&mut self, key: u32, shape: Shape) {
        let body = self
            .bodies
            .len()
            .checked_sub(1)
            .expect("push_body before push_fixture");
        self.push_fixture_to(body, key, shape);
    }

    /// Adds a fixture to body `body`. Fixtures are processed in the order they were pushed
    /// (liquidfun: broad-phase query order), whatever their bodies.
    ///
    /// # Panics
    /// If `body` is not the index of a pushed body.
    pub fn push_fixture_to(&mut self, body: usize, key: u32, shape: Shape) {
        assert!(body < self.bodies.len(), "no body {body}");
        self.fixtures.push(FluidFixture {
            body: body as u32,
            key,
            shape,
            aabb: Aabb::new(Vec2::ZERO, Vec2::ZERO),
            clearance: Clearance::default(),
        });
    }

    /// The bodies, in insertion order.
    pub fn bodies(&self) -> &[FluidBody] {
        &self.bodies
    }

    /// The bodies, mutable (e.g. to move a body between fluid steps).
    pub fn bodies_mut(&mut self) -> &mut [FluidBody] {
        &mut self.bodies
    }

    /// The fixtures, in insertion order.
    pub fn fixtures(&self) -> &[FluidFixture] {
        &self.fixtures
    }

    pub(crate) fn parts_mut(&mut self) -> (&mut [FluidBody], &[FluidFixture]) {
        (&mut self.bodies, &self.fixtures)
    }

    /// Computes each fixture's bounding box over both transforms (Box2D's swept proxy box) and
    /// its clearance tests.
    pub(crate) fn prepare(&mut self) {
        for f in &mut self.fixtures {
            let b = &self.bodies[f.body as usize];
            let now = f.shape.compute_aabb(&b.transform);
            f.aabb = if b.previous_transform == b.transform {
                now
            } else {
                now.union(&f.shape.compute_aabb(&b.previous_transform))
            };
            f.clearance = Clearance::new(
                &f.shape,
                &b.transform,
                &b.previous_transform,
                b.world_center,
            );
        }
    }
}

impl FluidFixture {
    /// Tight bounding box, m.
    pub fn aabb(&self) -> Aabb {
        self.aabb
    }

    /// The broad-phase box Box2D would test (tight box fattened by `b2_aabbExtension`).
    pub(crate) fn fat_aabb(&self) -> Aabb {
        self.aabb.expanded(AABB_EXTENSION)
    }
}
