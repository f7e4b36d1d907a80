//! `b2CollidePolygons` (Box2D 2.3.0): separating-axis search on both polygons, reference face
//! chosen with a small tolerance (so it does not flicker between near-equal faces), incident
//! edge clipped against the reference face's side planes.

use super::clip::{clip_segment_to_line, ClipVertex};
use super::manifold::{ContactFeature, FeatureType, Manifold, ManifoldType};
use crate::math::{cross_vs, normalize, Transform};
use crate::settings::{LINEAR_SLOP, MAX_MANIFOLD_POINTS};
use crate::shape::PolygonShape;

/// Largest separation of `poly2` from the face normals of `poly1`, and that face's index
/// (brute force over every face, as Box2D 2.3).
fn find_max_separation(
    poly1: &PolygonShape,
    xf1: &Transform,
    poly2: &PolygonShape,
    xf2: &Transform,
) -> (usize, f32) {
    let n1s = poly1.normals();
    let v1s = poly1.vertices();
    let v2s = poly2.vertices();
    // poly1 expressed in poly2's frame.
    let xf = xf2.mul_t(xf1);
    let mut best_index = 0;
    let mut max_separation = -f32::MAX;
    for i in 0..poly1.count() {
        let n = xf.q.apply(n1s[i]);
        let v1 = xf.apply(v1s[i]);
        let si = v2s
            .iter()
            .map(|&v2| n.dot(v2 - v1))
            .fold(f32::MAX, f32::min);
        if si > max_separation {
            max_separation = si;
            best_index = i;
        }
    }
    (best_index, max_separation)
}

/// The edge of `poly2` most anti-parallel to face `edge1` of `poly1`, in world frame.
fn find_incident_edge(
    poly1: &PolygonShape,
    xf1: &Transform,
    edge1: usize,
    poly2: &PolygonShape,
    xf2: &Transform,
) -> [ClipVertex; 2] {
    let normal1 = xf2.q.apply_inv(xf1.q.apply(poly1.normals()[edge1]));
    let normals2 = poly2.normals();
    let mut index = 0;
    let mut min_dot = f32::MAX;
    for (i, n2) in normals2.iter().enumerate() {
        let dot = normal1.dot(*n2);
        if dot < min_dot {
            min_dot = dot;
            index = i;
        }
    }
    let i1 = index;
    let i2 = if i1 + 1 < poly2.count() { i1 + 1 } else { 0 };
    let make = |i: usize| ClipVertex {
        v: xf2.apply(poly2.vertices()[i]),
        id: ContactFeature {
            index_a: edge1 as u8,
            index_b: i as u8,
            type_a: FeatureType::Face,
            type_b: FeatureType::Vertex,
        },
    };
    [make(i1), make(i2)]
}

/// Manifold of two polygons. The normal points from A to B; feature ids are reported in A/B
/// order even when B holds the reference face.
pub fn collide_polygons(
    poly_a: &PolygonShape,
    xf_a: &Transform,
    poly_b: &PolygonShape,
    xf_b: &Transform,
) -> Manifold {
    let mut manifold = Manifold::default();
    let total_radius = poly_a.radius + poly_b.radius;

    let (edge_a, separation_a) = find_max_separation(poly_a, xf_a, poly_b, xf_b);
    if separation_a > total_radius {
        return manifold;
    }
    let (edge_b, separation_b) = find_max_separation(poly_b, xf_b, poly_a, xf_a);
    if separation_b > total_radius {
        return manifold;
    }

    // Prefer A's face unless B's is clearly better, so the choice is stable.
    let k_tol = 0.1 * LINEAR_SLOP;
    let (poly1, xf1, poly2, xf2, edge1, flip) = if separation_b > separation_a + k_tol {
        manifold.kind = ManifoldType::FaceB;
        (poly_b, xf_b, poly_a, xf_a, edge_b, true)
    } else {
        manifold.kind = ManifoldType::FaceA;
        (poly_a, xf_a, poly_b, xf_b, edge_a, false)
    };

    let incident_edge = find_incident_edge(poly1, xf1, edge1, poly2, xf2);

    let count1 = poly1.count();
    let vertices1 = poly1.vertices();
    let iv1 = edge1;
    let iv2 = if edge1 + 1 < count1 { edge1 + 1 } else { 0 };
    let mut v11 = vertices1[iv1];
    let mut v12 = vertices1[iv2];

    let (_, local_tangent) = normalize(v12 - v11);
    let local_normal = cross_vs(local_tangent, 1.0);
    let plane_point = 0.5 * (v11 + v12);

    let tangent = xf1.q.apply(local_tangent);
    let normal = cross_vs(tangent, 1.0);
    v11 = xf1.apply(v11);
    v12 = xf1.apply(v12);

    let front_offset = normal.dot(v11);
    // Side planes pushed out by the skins so touching corners still make contacts.
    let side_offset1 = -tangent.dot(v11) + total_radius;
    let side_offset2 = tangent.dot(v12) + total_radius;

    let (clip_points1, np) = clip_segment_to_line(&incident_edge, -tangent, side_offset1, iv1);
    if np < 2 {
        return manifold;
    }
    let (clip_points2, np) = clip_segment_to_line(&clip_points1, tangent, side_offset2, iv2);
    if np < 2 {
        return manifold;
    }

    manifold.local_normal = local_normal;
    manifold.local_point = plane_point;
    let mut point_count = 0;
    for cp in clip_points2.iter().take(MAX_MANIFOLD_POINTS) {
        let separation = normal.dot(cp.v) - front_offset;
        if separation <= total_radius {
            let mp = &mut manifold.points[point_count];
            mp.local_point = xf2.apply_inv(cp.v);
            mp.id = if flip {
                ContactFeature {
                    index_a: cp.id.index_b,
                    index_b: cp.id.index_a,
                    type_a: cp.id.type_b,
                    type_b: cp.id.type_a,
                }
            } else {
                cp.id
            };
            point_count += 1;
        }
    }
    manifold.point_count = point_count;
    manifold
}
