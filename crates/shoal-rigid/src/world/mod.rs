//! The rigid-body world (Box2D 2.3's `b2World`): arenas of bodies, fixtures, joints and
//! contacts, and the step `Collide → Solve (islands) → SynchronizeFixtures → FindNewContacts`.
//!
//! ```
//! use shoal_rigid::{BodyDef, FixtureDef, PolygonShape, Vec2, World};
//!
//! let mut world = World::new(Vec2::new(0.0, -10.0));
//! let ground = world.create_body(&BodyDef::fixed(Vec2::new(0.0, -0.5)))?;
//! world.create_fixture(ground, &FixtureDef::new(PolygonShape::new_box(5.0, 0.5)?))?;
//! let crate_box = world.create_body(&BodyDef::dynamic(Vec2::new(0.0, 2.0)))?;
//! world.create_fixture(crate_box, &FixtureDef::new(PolygonShape::new_box(0.5, 0.5)?).with_density(1.0))?;
//! for _ in 0..120 {
//!     world.step(1.0 / 60.0, 8, 3)?;
//! }
//! // Resting on the ground: centre 0.5 m up, plus the polygon skins less the allowed overlap.
//! assert!((world.body(crate_box).position().y - 0.515).abs() < 0.01);
//! # Ok::<(), shoal_rigid::RigidError>(())
//! ```
//!
//! # Orders (they decide the floats)
//! Box2D keeps bodies, joints and contacts in intrusive lists with the newest first, and the
//! island solver visits them in list order. shoal keeps the same orders: bodies and joints are
//! visited newest first, each body's contact and joint edges newest first, the world contact
//! list newest first. Handles come from arenas with LIFO free lists, so a given sequence of
//! calls always produces the same handles and the same numbers.
//!
//! # Continuous collision
//! With [`World::set_continuous`] on (the default), Box2D's `SolveTOI` runs after the discrete
//! solve: a dynamic body cannot tunnel through static or kinematic bodies, and bullets not
//! through dynamic ones either. Two non-bullet dynamic bodies rely on the discrete solver.

mod arena;
mod body_ops;
mod contact;
mod contact_manager;
mod contact_solver;
mod create;
mod island;
mod query;
mod step;
mod toi;

pub use contact::{Contact, ContactInfo};

use crate::body::Body;
use crate::error::{RigidError, RigidResult};
use crate::fixture::Fixture;
use crate::handle::{BodyHandle, FixtureHandle};
use arena::Arena;
use contact_manager::ContactManager;
use glam::Vec2;
use island::Island;

/// A world of rigid bodies. See the [module docs](self) for the step and its orders.
pub struct World {
    bodies: Arena<Body>,
    /// Creation order; Box2D's body list is this reversed.
    body_order: Vec<BodyHandle>,
    fixtures: Arena<Fixture>,
    joints: joint_store::JointStore,
    cm: ContactManager,
    island: Island,
    gravity: Vec2,
    allow_sleep: bool,
    warm_starting: bool,
    continuous: bool,
    auto_clear_forces: bool,
    /// A fixture was added since the last `FindNewContacts`.
    new_fixture: bool,
    /// Inverse of the previous step's dt, 1/s (0 before the first step).
    inv_dt0: f32,
}

mod joint_store;

impl World {
    /// An empty world with gravity `gravity` (m/s²) and Box2D's defaults: sleeping allowed,
    /// warm starting on, forces cleared after each step.
    pub fn new(gravity: Vec2) -> World {
        World {
            bodies: Arena::default(),
            body_order: Vec::new(),
            fixtures: Arena::default(),
            joints: joint_store::JointStore::default(),
            cm: ContactManager::new(),
            island: Island::default(),
            gravity,
            allow_sleep: true,
            warm_starting: true,
            continuous: true,
            auto_clear_forces: true,
            new_fixture: false,
            inv_dt0: 0.0,
        }
    }

    /// Gravity, m/s².
    pub fn gravity(&self) -> Vec2 {
        self.gravity
    }
    /// Sets gravity, m/s² (non-finite values are rejected).
    pub fn set_gravity(&mut self, gravity: Vec2) -> RigidResult<()> {
        crate::error::check_finite_vec("World.gravity", gravity)?;
        self.gravity = gravity;
        Ok(())
    }
    /// Allows or forbids sleeping; forbidding it wakes every body.
    pub fn set_allow_sleeping(&mut self, flag: bool) {
        if flag == self.allow_sleep {
            return;
        }
        self.allow_sleep = flag;
        if !flag {
            for &h in &self.body_order {
                self.bodies[h.0].wake();
            }
        }
    }
    /// Whether bodies may sleep.
    pub fn allow_sleeping(&self) -> bool {
        self.allow_sleep
    }
    /// Seeds each step's impulses with the previous step's (default on).
    pub fn set_warm_starting(&mut self, flag: bool) {
        self.warm_starting = flag;
    }
    /// Whether warm starting is on.
    pub fn warm_starting(&self) -> bool {
        self.warm_starting
    }
    /// Box2D's continuous physics (time-of-impact sub-steps after the discrete solve; default
    /// on). See the [module docs](self).
    pub fn set_continuous(&mut self, flag: bool) {
        self.continuous = flag;
    }
    /// The continuous-physics flag.
    pub fn continuous(&self) -> bool {
        self.continuous
    }
    /// Whether forces and torques are cleared after each step (default true, as Box2D).
    pub fn set_auto_clear_forces(&mut self, flag: bool) {
        self.auto_clear_forces = flag;
    }
    /// Clears every body's accumulated force and torque.
    pub fn clear_forces(&mut self) {
        for &h in &self.body_order {
            let b = &mut self.bodies[h.0];
            b.force = Vec2::ZERO;
            b.torque = 0.0;
        }
    }

    /// The body `h`. Panics if `h` is not a live body; see [`World::try_body`].
    pub fn body(&self, h: BodyHandle) -> &Body {
        self.try_body(h)
            .unwrap_or_else(|e| panic!("World::body: {e}"))
    }
    /// The body `h`, or an error if it does not exist.
    pub fn try_body(&self, h: BodyHandle) -> RigidResult<&Body> {
        self.bodies.get(h.0).ok_or(RigidError::InvalidHandle {
            what: "body",
            index: h.0 as usize,
        })
    }
    pub(crate) fn body_mut(&mut self, h: BodyHandle) -> RigidResult<&mut Body> {
        self.bodies.get_mut(h.0).ok_or(RigidError::InvalidHandle {
            what: "body",
            index: h.0 as usize,
        })
    }
    /// Number of live bodies.
    pub fn body_count(&self) -> usize {
        self.bodies.len()
    }
    /// Live bodies, most recently created first (Box2D's body-list order).
    pub fn bodies(&self) -> impl Iterator<Item = BodyHandle> + '_ {
        self.body_order.iter().rev().copied()
    }

    /// The fixture `h`. Panics if `h` is not a live fixture; see [`World::try_fixture`].
    pub fn fixture(&self, h: FixtureHandle) -> &Fixture {
        self.try_fixture(h)
            .unwrap_or_else(|e| panic!("World::fixture: {e}"))
    }
    /// The fixture `h`, or an error if it does not exist.
    pub fn try_fixture(&self, h: FixtureHandle) -> RigidResult<&Fixture> {
        self.fixtures.get(h.0).ok_or(RigidError::InvalidHandle {
            what: "fixture",
            index: h.0 as usize,
        })
    }
    /// Number of live fixtures.
    pub fn fixture_count(&self) -> usize {
        self.fixtures.len()
    }

    /// Number of contacts (pairs with overlapping fat AABBs, touching or not).
    pub fn contact_count(&self) -> usize {
        self.cm.contacts.len()
    }
    /// The bodies of every touching contact, in world-list order: the cheap query (no
    /// manifold is evaluated) for "is this body touching that one".
    pub fn touching_pairs(&self) -> impl Iterator<Item = (BodyHandle, BodyHandle)> + '_ {
        self.cm
            .iter()
            .filter(|(_, c)| c.touching)
            .map(|(_, c)| (c.body_a, c.body_b))
    }

    /// The contacts in world-list order (newest first), evaluated in the world frame.
    pub fn contacts(&self) -> impl Iterator<Item = ContactInfo> + '_ {
        self.cm.iter().map(|(_, c)| {
            let (fa, fb) = (&self.fixtures[c.fixture_a.0], &self.fixtures[c.fixture_b.0]);
            let m = c.manifold();
            let wm = c.world_manifold(
                &self.bodies[c.body_a.0].xf,
                fa.shape.radius(),
                &self.bodies[c.body_b.0].xf,
                fb.shape.radius(),
            );
            let mut normal_impulses = [0.0; crate::settings::MAX_MANIFOLD_POINTS];
            for (i, p) in m.points[..m.point_count].iter().enumerate() {
                normal_impulses[i] = p.normal_impulse;
            }
            ContactInfo {
                fixture_a: c.fixture_a,
                fixture_b: c.fixture_b,
                touching: c.touching,
                point_count: m.point_count,
                world_manifold: wm,
                normal_impulses,
            }
        })
    }
}

impl Default for World {
    fn default() -> Self {
        World::new(Vec2::ZERO)
    }
}
