//! Fixtures: a shape attached to a body with its material and collision filter
//! (Box2D 2.3's `b2Fixture`, one broad-phase proxy each since shoal has no multi-child chains).

use crate::aabb::Aabb;
use crate::collision::ProxyId;
use crate::error::{check_non_negative, RigidResult};
use crate::handle::BodyHandle;
use crate::shape::{MassData, Shape};
use serde::{Deserialize, Serialize};

/// Which fixtures may touch (Box2D's `b2Filter`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Filter {
    /// The categories this fixture belongs to (bits).
    pub category_bits: u16,
    /// The categories this fixture collides with (bits).
    pub mask_bits: u16,
    /// Fixtures sharing a non-zero group always collide (positive) or never (negative),
    /// whatever their categories.
    pub group_index: i16,
}

impl Default for Filter {
    fn default() -> Self {
        Filter {
            category_bits: 0x0001,
            mask_bits: 0xFFFF,
            group_index: 0,
        }
    }
}

impl Filter {
    /// Box2D's default `b2ContactFilter::ShouldCollide`.
    pub fn should_collide(&self, other: &Filter) -> bool {
        if self.group_index == other.group_index && self.group_index != 0 {
            return self.group_index > 0;
        }
        (self.mask_bits & other.category_bits) != 0 && (self.category_bits & other.mask_bits) != 0
    }
}

/// Everything needed to attach a shape to a body.
#[derive(Clone, Debug, PartialEq)]
pub struct FixtureDef {
    /// The shape, in the body frame.
    pub shape: Shape,
    /// Density, kg/m² (default 0: the fixture adds no mass), >= 0.
    pub density: f32,
    /// Coulomb friction coefficient (default 0.2), >= 0. Mixed as `sqrt(f1·f2)`.
    pub friction: f32,
    /// Restitution (default 0), >= 0. Mixed as `max(r1, r2)`.
    pub restitution: f32,
    /// A sensor detects overlap but produces no contact response.
    pub is_sensor: bool,
    /// Collision filter.
    pub filter: Filter,
}

impl FixtureDef {
    /// Box2D's `b2FixtureDef` defaults with the given shape.
    pub fn new(shape: impl Into<Shape>) -> FixtureDef {
        FixtureDef {
            shape: shape.into(),
            density: 0.0,
            friction: 0.2,
            restitution: 0.0,
            is_sensor: false,
            filter: Filter::default(),
        }
    }

    /// Sets the density, kg/m².
    pub fn with_density(mut self, density: f32) -> FixtureDef {
        self.density = density;
        self
    }

    /// Sets the friction coefficient.
    pub fn with_friction(mut self, friction: f32) -> FixtureDef {
        self.friction = friction;
        self
    }

    /// Sets the restitution.
    pub fn with_restitution(mut self, restitution: f32) -> FixtureDef {
        self.restitution = restitution;
        self
    }

    /// Makes the fixture a sensor.
    pub fn with_sensor(mut self, is_sensor: bool) -> FixtureDef {
        self.is_sensor = is_sensor;
        self
    }

    /// Sets the collision filter.
    pub fn with_filter(mut self, filter: Filter) -> FixtureDef {
        self.filter = filter;
        self
    }

    /// Rejects negative or non-finite material numbers and invalid shapes.
    pub fn validate(&self) -> RigidResult<()> {
        check_non_negative("FixtureDef.density", self.density)?;
        check_non_negative("FixtureDef.friction", self.friction)?;
        check_non_negative("FixtureDef.restitution", self.restitution)?;
        self.shape.validate()
    }
}

/// A shape attached to a body. Read it with [`World::fixture`](crate::World::fixture).
#[derive(Clone, Debug)]
pub struct Fixture {
    pub(crate) shape: Shape,
    pub(crate) body: BodyHandle,
    pub(crate) filter: Filter,
    pub(crate) is_sensor: bool,
    pub(crate) density: f32,
    pub(crate) friction: f32,
    pub(crate) restitution: f32,
    /// None while the body is disabled.
    pub(crate) proxy: Option<ProxyId>,
    /// Tight AABB of the proxy: the union over the last step's start and end poses.
    pub(crate) aabb: Aabb,
}

impl Fixture {
    pub(crate) fn new(body: BodyHandle, def: &FixtureDef) -> Fixture {
        Fixture {
            shape: def.shape.clone(),
            body,
            filter: def.filter,
            is_sensor: def.is_sensor,
            density: def.density,
            friction: def.friction,
            restitution: def.restitution,
            proxy: None,
            aabb: Aabb::new(glam::Vec2::ZERO, glam::Vec2::ZERO),
        }
    }

    /// The shape, body frame.
    pub fn shape(&self) -> &Shape {
        &self.shape
    }
    /// The body this fixture is attached to.
    pub fn body(&self) -> BodyHandle {
        self.body
    }
    /// Collision filter.
    pub fn filter(&self) -> Filter {
        self.filter
    }
    /// True for sensors.
    pub fn is_sensor(&self) -> bool {
        self.is_sensor
    }
    /// Density, kg/m².
    pub fn density(&self) -> f32 {
        self.density
    }
    /// Friction coefficient.
    pub fn friction(&self) -> f32 {
        self.friction
    }
    /// Restitution.
    pub fn restitution(&self) -> f32 {
        self.restitution
    }
    /// Mass properties of the shape at this fixture's density.
    pub fn mass_data(&self) -> MassData {
        self.shape.compute_mass(self.density)
    }
    /// The tight AABB of the broad-phase proxy: the union of the shape's boxes at the start and
    /// end of the last step (Box2D's `b2FixtureProxy::aabb`), m.
    pub fn aabb(&self) -> Aabb {
        self.aabb
    }
    /// The broad-phase proxy, if the body is enabled.
    pub fn proxy(&self) -> Option<ProxyId> {
        self.proxy
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn group(g: i16) -> Filter {
        Filter {
            group_index: g,
            ..Filter::default()
        }
    }

    #[test]
    fn group_rules() {
        assert!(!group(-1).should_collide(&group(-1)));
        assert!(group(2).should_collide(&group(2)));
        // Different groups fall back to category/mask.
        assert!(group(-1).should_collide(&group(-2)));
        let a = Filter {
            category_bits: 0x2,
            mask_bits: 0x4,
            group_index: 0,
        };
        let b = Filter {
            category_bits: 0x4,
            mask_bits: 0x2,
            group_index: 0,
        };
        let c = Filter {
            category_bits: 0x8,
            mask_bits: 0xFFFF,
            group_index: 0,
        };
        assert!(a.should_collide(&b));
        assert!(!a.should_collide(&c));
        // A positive shared group overrides a mask that would reject.
        let mut a2 = a;
        a2.group_index = 3;
        let mut c2 = c;
        c2.group_index = 3;
        assert!(a2.should_collide(&c2));
    }
}
