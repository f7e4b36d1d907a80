//! `b2CollideEdgeAndCircle` (Box2D 2.3): Voronoi regions of the segment, with the ghost
//! vertices of a chain suppressing vertex contacts that belong to the neighbouring edge.

use super::manifold::{ContactFeature, FeatureType, Manifold, ManifoldType};
use crate::math::{normalize, Transform};
use crate::shape::{CircleShape, EdgeShape};
use glam::Vec2;

/// Manifold of an edge (A, with its skin radius) and a circle (B).
pub fn collide_edge_and_circle(
    edge_a: &EdgeShape,
    xf_a: &Transform,
    circle_b: &CircleShape,
    xf_b: &Transform,
) -> Manifold {
    // Circle centre in the edge's frame.
    let q = xf_a.apply_inv(xf_b.apply(circle_b.center));
    let a = edge_a.v1;
    let b = edge_a.v2;
    let e = b - a;

    // Barycentric coordinates of the projection of q on the segment.
    let u = e.dot(b - q);
    let v = e.dot(q - a);
    let radius = edge_a.radius + circle_b.radius;

    let vertex_manifold = |p: Vec2, index_a: u8| {
        let mut m = Manifold {
            kind: ManifoldType::Circles,
            local_normal: Vec2::ZERO,
            local_point: p,
            point_count: 1,
            ..Manifold::default()
        };
        m.points[0].local_point = circle_b.center;
        m.points[0].id = ContactFeature {
            index_a,
            index_b: 0,
            type_a: FeatureType::Vertex,
            type_b: FeatureType::Vertex,
        };
        m
    };

    // Region A (before v1).
    if v <= 0.0 {
        if q.distance_squared(a) > radius * radius {
            return Manifold::default();
        }
        // The circle is in the previous edge's face region: that edge owns the contact.
        if let Some(v0) = edge_a.v0 {
            let e1 = a - v0;
            if e1.dot(a - q) > 0.0 {
                return Manifold::default();
            }
        }
        return vertex_manifold(a, 0);
    }

    // Region B (beyond v2).
    if u <= 0.0 {
        if q.distance_squared(b) > radius * radius {
            return Manifold::default();
        }
        if let Some(v3) = edge_a.v3 {
            let e2 = v3 - b;
            if e2.dot(q - b) > 0.0 {
                return Manifold::default();
            }
        }
        return vertex_manifold(b, 1);
    }

    // Region AB (the face).
    let den = e.dot(e);
    let p = (1.0 / den) * (u * a + v * b);
    if q.distance_squared(p) > radius * radius {
        return Manifold::default();
    }
    let mut n = Vec2::new(-e.y, e.x);
    if n.dot(q - a) < 0.0 {
        n = -n;
    }
    let (_, n) = normalize(n);
    let mut m = Manifold {
        kind: ManifoldType::FaceA,
        local_normal: n,
        local_point: a,
        point_count: 1,
        ..Manifold::default()
    };
    m.points[0].local_point = circle_b.center;
    m.points[0].id = ContactFeature {
        index_a: 0,
        index_b: 0,
        type_a: FeatureType::Face,
        type_b: FeatureType::Vertex,
    };
    m
}
