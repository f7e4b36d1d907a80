//! Circle manifolds: `b2CollideCircles` and `b2CollidePolygonAndCircle` (Box2D 2.3).

use super::manifold::{ContactFeature, Manifold, ManifoldType};
use crate::math::{normalize, Transform};
use crate::shape::{CircleShape, PolygonShape};
use glam::Vec2;

/// A one-point manifold whose point is circle B's centre (feature id 0, as Box2D).
fn one_point(kind: ManifoldType, local_normal: Vec2, local_point: Vec2, b: Vec2) -> Manifold {
    let mut m = Manifold {
        kind,
        local_normal,
        local_point,
        point_count: 1,
        ..Manifold::default()
    };
    m.points[0].local_point = b;
    m.points[0].id = ContactFeature::default();
    m
}

/// Manifold of two circles: one point when the centres are closer than the radii sum.
pub fn collide_circles(
    a: &CircleShape,
    xf_a: &Transform,
    b: &CircleShape,
    xf_b: &Transform,
) -> Manifold {
    let p_a = xf_a.apply(a.center);
    let p_b = xf_b.apply(b.center);
    let dist_sqr = p_a.distance_squared(p_b);
    let radius = a.radius + b.radius;
    if dist_sqr > radius * radius {
        return Manifold::default();
    }
    one_point(ManifoldType::Circles, Vec2::ZERO, a.center, b.center)
}

/// Manifold of a polygon (A, with its skin radius) and a circle (B): the face of greatest
/// separation, or the nearest vertex when the centre lies beyond a face's end.
pub fn collide_polygon_and_circle(
    a: &PolygonShape,
    xf_a: &Transform,
    b: &CircleShape,
    xf_b: &Transform,
) -> Manifold {
    // Circle centre in the polygon's frame.
    let c_local = xf_a.apply_inv(xf_b.apply(b.center));
    let radius = a.radius + b.radius;
    let vertices = a.vertices();
    let normals = a.normals();
    let count = a.count();

    let mut normal_index = 0;
    let mut separation = -f32::MAX;
    for i in 0..count {
        let s = normals[i].dot(c_local - vertices[i]);
        if s > radius {
            // Early out: a separating face.
            return Manifold::default();
        }
        if s > separation {
            separation = s;
            normal_index = i;
        }
    }

    let v1 = vertices[normal_index];
    let v2 = vertices[if normal_index + 1 < count {
        normal_index + 1
    } else {
        0
    }];

    // Centre inside the polygon: the deepest face is the contact face.
    if separation < f32::EPSILON {
        return one_point(
            ManifoldType::FaceA,
            normals[normal_index],
            0.5 * (v1 + v2),
            b.center,
        );
    }

    // Barycentric position of the centre along the face picks the Voronoi region.
    let u1 = (c_local - v1).dot(v2 - v1);
    let u2 = (c_local - v2).dot(v1 - v2);
    if u1 <= 0.0 {
        if c_local.distance_squared(v1) > radius * radius {
            return Manifold::default();
        }
        let (_, n) = normalize(c_local - v1);
        one_point(ManifoldType::FaceA, n, v1, b.center)
    } else if u2 <= 0.0 {
        if c_local.distance_squared(v2) > radius * radius {
            return Manifold::default();
        }
        let (_, n) = normalize(c_local - v2);
        one_point(ManifoldType::FaceA, n, v2, b.center)
    } else {
        let face_center = 0.5 * (v1 + v2);
        let s = (c_local - face_center).dot(normals[normal_index]);
        if s > radius {
            return Manifold::default();
        }
        one_point(
            ManifoldType::FaceA,
            normals[normal_index],
            face_center,
            b.center,
        )
    }
}
