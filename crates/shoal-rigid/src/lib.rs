//! Rigid bodies, shapes, collision, a sequential-impulse contact solver and joints with Box2D
//! 2.3.0 semantics (the engine inside liquidfun 1.1.0), written natively for shoal.
//!
//! Units are SI: metres, kilograms, seconds, radians. Being a 2D world, densities are kg/m².

pub mod aabb;
pub mod body;
pub mod collision;
pub mod error;
pub mod fixture;
pub mod handle;
pub mod joints;
pub mod math;
pub mod settings;
pub mod shape;
pub mod solver_data;
pub mod world;

pub use aabb::Aabb;
pub use body::{Body, BodyDef, BodyType};
pub use error::{RigidError, RigidResult};
pub use fixture::{Filter, Fixture, FixtureDef};
pub use glam::Vec2;
pub use handle::{BodyHandle, FixtureHandle, JointHandle};
pub use math::{Rot, Transform};
pub use shape::{CircleShape, EdgeShape, MassData, PolygonShape, Shape};
pub use world::{Contact, ContactInfo, World};
