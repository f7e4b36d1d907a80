//! Narrow-phase manifolds, GJK distance and the broad phase, with Box2D 2.3.0 semantics.
//!
//! Contact pairs are canonically ordered as Box2D's contact registry orders them
//! ([`should_swap`]); [`collide`] then dispatches to the manifold function of that pair.

pub mod broad_phase;
mod clip;
mod collide_circle;
mod collide_edge;
mod collide_polygon;
pub mod distance;
pub mod dynamic_tree;
mod ep_collider;
pub mod manifold;
// A broad-phase alternative kept for its benchmark and its test against the tree (cargo
// feature `bench-internals`; not a stable API).
#[cfg(any(test, feature = "bench-internals"))]
pub mod sweep_and_prune;
pub mod toi;

pub use broad_phase::BroadPhase;
pub use collide_circle::{collide_circles, collide_polygon_and_circle};
pub use collide_edge::collide_edge_and_circle;
pub use collide_polygon::collide_polygons;
pub use distance::{distance, DistanceInput, DistanceOutput, DistanceProxy, SimplexCache};
pub use dynamic_tree::{DynamicTree, ProxyId};
pub use ep_collider::collide_edge_and_polygon;
pub use manifold::{
    ContactFeature, FeatureType, Manifold, ManifoldPoint, ManifoldType, WorldManifold,
};
#[cfg(any(test, feature = "bench-internals"))]
pub use sweep_and_prune::SweepAndPrune;
pub use toi::{time_of_impact, Sweep, ToiInput, ToiOutput, ToiState};

pub use crate::shape::ShapeKind;

use crate::math::Transform;
use crate::shape::Shape;

/// Box2D's contact registry order: true when the pair `(a, b)` must be swapped so that the
/// first shape is the registry's primary one (edge before polygon before circle).
pub fn should_swap(a: ShapeKind, b: ShapeKind) -> bool {
    use ShapeKind::*;
    matches!((a, b), (Circle, Polygon) | (Circle, Edge) | (Polygon, Edge))
}

/// False for pairs Box2D has no manifold function for (edge against edge).
pub fn can_collide(a: ShapeKind, b: ShapeKind) -> bool {
    !(a == ShapeKind::Edge && b == ShapeKind::Edge)
}

/// Manifold of a canonically ordered pair (see [`should_swap`]). Edge-edge pairs give an empty
/// manifold; a pair out of canonical order is a caller bug (debug assertion, else empty).
pub fn collide(a: &Shape, xf_a: &Transform, b: &Shape, xf_b: &Transform) -> Manifold {
    match (a, b) {
        (Shape::Circle(ca), Shape::Circle(cb)) => collide_circles(ca, xf_a, cb, xf_b),
        (Shape::Polygon(pa), Shape::Circle(cb)) => collide_polygon_and_circle(pa, xf_a, cb, xf_b),
        (Shape::Polygon(pa), Shape::Polygon(pb)) => collide_polygons(pa, xf_a, pb, xf_b),
        (Shape::Edge(ea), Shape::Circle(cb)) => collide_edge_and_circle(ea, xf_a, cb, xf_b),
        (Shape::Edge(ea), Shape::Polygon(pb)) => collide_edge_and_polygon(ea, xf_a, pb, xf_b),
        _ => {
            // Only edge-edge is legitimately empty; a swapped pair is a bug in the caller.
            debug_assert!(
                !can_collide(a.kind(), b.kind()),
                "collide({:?}, {:?}): pair not in should_swap order",
                a.kind(),
                b.kind()
            );
            Manifold::default()
        }
    }
}

/// Box2D's `b2TestOverlap` for two shapes (sensors): GJK distance with the skin radii
/// included, overlapping when below `10 * f32::EPSILON` m.
pub fn test_overlap(a: &Shape, xf_a: &Transform, b: &Shape, xf_b: &Transform) -> bool {
    let input = DistanceInput {
        proxy_a: DistanceProxy::new(a),
        proxy_b: DistanceProxy::new(b),
        transform_a: *xf_a,
        transform_b: *xf_b,
        use_radii: true,
    };
    let mut cache = SimplexCache::default();
    distance(&input, &mut cache).distance < 10.0 * f32::EPSILON
}

#[cfg(test)]
mod tests;

#[cfg(test)]
mod broad_tests;
