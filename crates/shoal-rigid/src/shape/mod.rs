//! Collision shapes in a body's local frame, with the geometric queries every part of shoal
//! needs: mass, AABB, point test, ray cast, and liquidfun's point distance.

mod circle;
mod edge;
mod polygon;

pub use circle::CircleShape;
pub use edge::EdgeShape;
pub use polygon::PolygonShape;

use crate::aabb::Aabb;
use crate::math::Transform;
use glam::Vec2;

/// Mass properties of a shape or body.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MassData {
    /// Mass, kg.
    pub mass: f32,
    /// Centre of mass in the local frame, m.
    pub center: Vec2,
    /// Rotational inertia about the local origin, kg m².
    pub inertia: f32,
}

/// A ray from `p1` towards `p2`, tested up to `max_fraction` of the way.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayCastInput {
    /// Start, m.
    pub p1: Vec2,
    /// End, m.
    pub p2: Vec2,
    /// Fraction of `p2 - p1` to test, usually 1.
    pub max_fraction: f32,
}

/// Where a ray hit a shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayCastOutput {
    /// Surface normal at the hit, world frame, facing the ray's start.
    pub normal: Vec2,
    /// Fraction of `p2 - p1` at the hit.
    pub fraction: f32,
}

/// liquidfun's `ComputeDistance` result: signed distance from the surface and the outward normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointDistance {
    /// Distance from the shape to the point, m (negative inside polygons).
    pub distance: f32,
    /// Direction from the shape towards the point, world frame.
    pub normal: Vec2,
}

/// A collision shape. `Copy`: every variant is stored inline, no heap.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// A solid circle.
    Circle(CircleShape),
    /// A solid convex polygon.
    Polygon(PolygonShape),
    /// A line segment (walls; chains are built from edges).
    Edge(EdgeShape),
}

/// Kind of shape, for dispatch tables.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ShapeKind {
    /// [`CircleShape`].
    Circle,
    /// [`PolygonShape`].
    Polygon,
    /// [`EdgeShape`].
    Edge,
}

impl Shape {
    /// The kind of this shape.
    pub fn kind(&self) -> ShapeKind {
        match self {
            Shape::Circle(_) => ShapeKind::Circle,
            Shape::Polygon(_) => ShapeKind::Polygon,
            Shape::Edge(_) => ShapeKind::Edge,
        }
    }

    /// Collision radius (the skin of polygons and edges, the radius of circles), m.
    pub fn radius(&self) -> f32 {
        match self {
            Shape::Circle(c) => c.radius,
            Shape::Polygon(p) => p.radius,
            Shape::Edge(e) => e.radius,
        }
    }

    /// Mass properties at `density`, kg/m².
    pub fn compute_mass(&self, density: f32) -> MassData {
        match self {
            Shape::Circle(c) => c.compute_mass(density),
            Shape::Polygon(p) => p.compute_mass(density),
            Shape::Edge(_) => MassData::default(),
        }
    }

    /// Bounding box in the world frame given the body transform (includes the skin radius).
    pub fn compute_aabb(&self, xf: &Transform) -> Aabb {
        match self {
            Shape::Circle(c) => c.compute_aabb(xf),
            Shape::Polygon(p) => p.compute_aabb(xf),
            Shape::Edge(e) => e.compute_aabb(xf),
        }
    }

    /// True when the world point `p` is inside the shape (boundary inclusive; edges: never).
    pub fn test_point(&self, xf: &Transform, p: Vec2) -> bool {
        match self {
            Shape::Circle(c) => c.test_point(xf, p),
            Shape::Polygon(poly) => poly.test_point(xf, p),
            Shape::Edge(_) => false,
        }
    }

    /// Ray cast in the world frame, Box2D 2.3 semantics (polygons one-sided, edges two-sided,
    /// skin radius ignored).
    pub fn ray_cast(&self, input: &RayCastInput, xf: &Transform) -> Option<RayCastOutput> {
        match self {
            Shape::Circle(c) => c.ray_cast(input, xf),
            Shape::Polygon(p) => p.ray_cast(input, xf),
            Shape::Edge(e) => e.ray_cast(input, xf),
        }
    }

    /// Distance from the shape to the world point `p`, as liquidfun's `ComputeDistance`
    /// (polygons: face-plane distance, skin ignored).
    pub fn compute_distance(&self, xf: &Transform, p: Vec2) -> PointDistance {
        match self {
            Shape::Circle(c) => c.compute_distance(xf, p),
            Shape::Polygon(poly) => poly.compute_distance(xf, p),
            Shape::Edge(e) => e.compute_distance(xf, p),
        }
    }

    /// Checks the shape's numbers are usable (finite, positive radius).
    pub fn validate(&self) -> crate::RigidResult<()> {
        match self {
            Shape::Circle(c) => CircleShape::new(c.center, c.radius).map(|_| ()),
            Shape::Polygon(p) => p.validate(),
            Shape::Edge(e) => EdgeShape::new(e.v1, e.v2).map(|_| ()),
        }
    }
}

impl From<CircleShape> for Shape {
    fn from(s: CircleShape) -> Self {
        Shape::Circle(s)
    }
}

impl From<PolygonShape> for Shape {
    fn from(s: PolygonShape) -> Self {
        Shape::Polygon(s)
    }
}

impl From<EdgeShape> for Shape {
    fn from(s: EdgeShape) -> Self {
        Shape::Edge(s)
    }
}
