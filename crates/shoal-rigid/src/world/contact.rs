//! A potential contact between two fixtures whose fat AABBs overlap (Box2D 2.3's `b2Contact`).

use crate::collision::{collide, test_overlap, Manifold, WorldManifold};
use crate::handle::{BodyHandle, FixtureHandle};
use crate::math::Transform;
use crate::shape::Shape;

/// A contact pair, ordered as Box2D's contact registry orders shape kinds
/// (see [`should_swap`](crate::collision::should_swap)).
#[derive(Clone, Debug)]
pub struct Contact {
    pub(crate) fixture_a: FixtureHandle,
    pub(crate) fixture_b: FixtureHandle,
    pub(crate) body_a: BodyHandle,
    pub(crate) body_b: BodyHandle,
    pub(crate) manifold: Manifold,
    /// Mixed friction `sqrt(fa·fb)`.
    pub(crate) friction: f32,
    /// Mixed restitution `max(ra, rb)`.
    pub(crate) restitution: f32,
    /// Conveyor-belt speed along the tangent, m/s (always 0: kept for solver parity).
    pub(crate) tangent_speed: f32,
    pub(crate) touching: bool,
    pub(crate) enabled: bool,
    /// Set when a filter or joint changed: re-check `should_collide` at the next collide.
    pub(crate) filter_flag: bool,
    pub(crate) island_flag: bool,
    /// `toi` is valid for this step's continuous pass.
    pub(crate) toi_flag: bool,
    /// Time-of-impact sub-steps this contact caused in this step.
    pub(crate) toi_count: u32,
    /// Cached time of impact, as a fraction of the step.
    pub(crate) toi: f32,
    /// Neighbours in the world contact list (most recently created first, as Box2D's).
    pub(crate) prev: Option<u32>,
    pub(crate) next: Option<u32>,
}

/// What [`Contact::update`] needs of each side.
pub(crate) struct Side<'a> {
    pub shape: &'a Shape,
    pub xf: Transform,
    pub is_sensor: bool,
}

impl Contact {
    pub(crate) fn new(
        fixture_a: FixtureHandle,
        fixture_b: FixtureHandle,
        body_a: BodyHandle,
        body_b: BodyHandle,
        friction: f32,
        restitution: f32,
    ) -> Contact {
        Contact {
            fixture_a,
            fixture_b,
            body_a,
            body_b,
            manifold: Manifold::default(),
            friction,
            restitution,
            tangent_speed: 0.0,
            touching: false,
            enabled: true,
            filter_flag: false,
            island_flag: false,
            toi_flag: false,
            toi_count: 0,
            toi: 1.0,
            prev: None,
            next: None,
        }
    }

    /// Fixture A (the registry's primary shape).
    pub fn fixture_a(&self) -> FixtureHandle {
        self.fixture_a
    }
    /// Fixture B.
    pub fn fixture_b(&self) -> FixtureHandle {
        self.fixture_b
    }
    /// Body of fixture A.
    pub fn body_a(&self) -> BodyHandle {
        self.body_a
    }
    /// Body of fixture B.
    pub fn body_b(&self) -> BodyHandle {
        self.body_b
    }
    /// True when the shapes touch (manifold has points, or sensors overlap).
    pub fn is_touching(&self) -> bool {
        self.touching
    }
    /// The manifold in the bodies' local frames, with the accumulated impulses.
    pub fn manifold(&self) -> &Manifold {
        &self.manifold
    }
    /// Mixed friction coefficient.
    pub fn friction(&self) -> f32 {
        self.friction
    }
    /// Mixed restitution.
    pub fn restitution(&self) -> f32 {
        self.restitution
    }

    /// Box2D's `b2Contact::Update`: recompute the manifold, carry accumulated impulses over to
    /// points with the same feature key, and report whether the touching state changed (the
    /// caller then wakes both bodies).
    pub(crate) fn update(&mut self, a: Side, b: Side) -> bool {
        let old = self.manifold;
        self.enabled = true;
        let was_touching = self.touching;
        let touching = if a.is_sensor || b.is_sensor {
            self.manifold.point_count = 0;
            test_overlap(a.shape, &a.xf, b.shape, &b.xf)
        } else {
            self.manifold = collide(a.shape, &a.xf, b.shape, &b.xf);
            let count = self.manifold.point_count;
            for p in self.manifold.points[..count].iter_mut() {
                p.normal_impulse = 0.0;
                p.tangent_impulse = 0.0;
                let key = p.id.key();
                if let Some(q) = old.points[..old.point_count]
                    .iter()
                    .find(|q| q.id.key() == key)
                {
                    p.normal_impulse = q.normal_impulse;
                    p.tangent_impulse = q.tangent_impulse;
                }
            }
            count > 0
        };
        self.touching = touching;
        // Sensors do not wake bodies on a change (Box2D wakes only in the non-sensor branch).
        touching != was_touching && !(a.is_sensor || b.is_sensor)
    }

    /// The manifold in the world frame.
    pub(crate) fn world_manifold(
        &self,
        xf_a: &Transform,
        radius_a: f32,
        xf_b: &Transform,
        radius_b: f32,
    ) -> WorldManifold {
        WorldManifold::new(&self.manifold, xf_a, radius_a, xf_b, radius_b)
    }
}

/// A contact as the public iterator reports it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactInfo {
    /// Fixture A.
    pub fixture_a: FixtureHandle,
    /// Fixture B.
    pub fixture_b: FixtureHandle,
    /// True when the shapes touch.
    pub touching: bool,
    /// Number of valid manifold points.
    pub point_count: usize,
    /// Manifold in the world frame (normal from A to B).
    pub world_manifold: WorldManifold,
    /// Accumulated normal impulses of the last step, N s.
    pub normal_impulses: [f32; crate::settings::MAX_MANIFOLD_POINTS],
}
