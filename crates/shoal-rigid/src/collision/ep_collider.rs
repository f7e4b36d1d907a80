//! `b2CollideEdgeAndPolygon` (Box2D 2.3's `b2EPCollider`): the polygon against an edge that may
//! be one link of a chain. The ghost vertices decide which side of the edge is "front" and
//! limit the collision normals the polygon's faces may produce, so a box sliding along a chain
//! does not catch on the internal vertices.

use super::clip::{clip_segment_to_line, ClipVertex};
use super::manifold::{ContactFeature, FeatureType, Manifold, ManifoldType};
use crate::math::{cross, normalize, Transform};
use crate::settings::{ANGULAR_SLOP, MAX_MANIFOLD_POINTS, MAX_POLYGON_VERTICES, POLYGON_RADIUS};
use crate::shape::{EdgeShape, PolygonShape};
use glam::Vec2;

#[derive(Clone, Copy, PartialEq, Eq)]
enum AxisKind {
    Unknown,
    EdgeA,
    EdgeB,
}

/// A candidate separating axis.
#[derive(Clone, Copy)]
struct EpAxis {
    kind: AxisKind,
    index: usize,
    separation: f32,
}

/// The reference face used for clipping, in the edge's frame.
struct ReferenceFace {
    i1: usize,
    i2: usize,
    v1: Vec2,
    normal: Vec2,
    side_normal1: Vec2,
    side_offset1: f32,
    side_normal2: Vec2,
    side_offset2: f32,
}

/// The polygon's skin plus the edge's skin, m.
const EP_RADIUS: f32 = 2.0 * POLYGON_RADIUS;

/// Per-call state of the edge-polygon collider (all in the edge's frame).
struct EpCollider {
    vertices: [Vec2; MAX_POLYGON_VERTICES],
    normals: [Vec2; MAX_POLYGON_VERTICES],
    count: usize,
    v1: Vec2,
    v2: Vec2,
    normal: Vec2,
    lower_limit: Vec2,
    upper_limit: Vec2,
    front: bool,
}

impl EpCollider {
    fn compute_edge_separation(&self) -> EpAxis {
        let separation = self.vertices[..self.count]
            .iter()
            .map(|&v| self.normal.dot(v - self.v1))
            .fold(f32::MAX, f32::min);
        EpAxis {
            kind: AxisKind::EdgeA,
            index: if self.front { 0 } else { 1 },
            separation,
        }
    }

    fn compute_polygon_separation(&self) -> EpAxis {
        let mut axis = EpAxis {
            kind: AxisKind::Unknown,
            index: usize::MAX,
            separation: -f32::MAX,
        };
        let perp = Vec2::new(-self.normal.y, self.normal.x);
        for i in 0..self.count {
            let n = -self.normals[i];
            let s1 = n.dot(self.vertices[i] - self.v1);
            let s2 = n.dot(self.vertices[i] - self.v2);
            let s = s1.min(s2);
            if s > EP_RADIUS {
                // No collision.
                return EpAxis {
                    kind: AxisKind::EdgeB,
                    index: i,
                    separation: s,
                };
            }
            // Adjacency: reject normals outside the cone the ghost vertices allow.
            if n.dot(perp) >= 0.0 {
                if (n - self.upper_limit).dot(self.normal) < -ANGULAR_SLOP {
                    continue;
                }
            } else if (n - self.lower_limit).dot(self.normal) < -ANGULAR_SLOP {
                continue;
            }
            if s > axis.separation {
                axis = EpAxis {
                    kind: AxisKind::EdgeB,
                    index: i,
                    separation: s,
                };
            }
        }
        axis
    }
}

/// Front-side normal and the normal limits for each convexity case (`b2EPCollider::Collide`).
/// Returns `(front, normal, lower_limit, upper_limit)`.
fn classify(edge: &EdgeShape, centroid_b: Vec2) -> (bool, Vec2, Vec2, Vec2) {
    let (v1, v2) = (edge.v1, edge.v2);
    let (_, edge1) = normalize(v2 - v1);
    let normal1 = Vec2::new(edge1.y, -edge1.x);
    let offset1 = normal1.dot(centroid_b - v1);

    let side = |from: Vec2, to: Vec2| {
        let (_, e) = normalize(to - from);
        let n = Vec2::new(e.y, -e.x);
        (e, n, n.dot(centroid_b - from))
    };

    match (edge.v0, edge.v3) {
        (Some(v0), Some(v3)) => {
            let (edge0, normal0, offset0) = side(v0, v1);
            let (edge2, normal2, offset2) = side(v2, v3);
            let convex1 = cross(edge0, edge1) >= 0.0;
            let convex2 = cross(edge1, edge2) > 0.0;
            if convex1 && convex2 {
                let front = offset0 >= 0.0 || offset1 >= 0.0 || offset2 >= 0.0;
                if front {
                    (true, normal1, normal0, normal2)
                } else {
                    (false, -normal1, -normal1, -normal1)
                }
            } else if convex1 {
                let front = offset0 >= 0.0 || (offset1 >= 0.0 && offset2 >= 0.0);
                if front {
                    (true, normal1, normal0, normal1)
                } else {
                    (false, -normal1, -normal2, -normal1)
                }
            } else if convex2 {
                let front = offset2 >= 0.0 || (offset0 >= 0.0 && offset1 >= 0.0);
                if front {
                    (true, normal1, normal1, normal2)
                } else {
                    (false, -normal1, -normal1, -normal0)
                }
            } else {
                let front = offset0 >= 0.0 && offset1 >= 0.0 && offset2 >= 0.0;
                if front {
                    (true, normal1, normal1, normal1)
                } else {
                    (false, -normal1, -normal2, -normal0)
                }
            }
        }
        (Some(v0), None) => {
            let (edge0, normal0, offset0) = side(v0, v1);
            let convex1 = cross(edge0, edge1) >= 0.0;
            if convex1 {
                let front = offset0 >= 0.0 || offset1 >= 0.0;
                if front {
                    (true, normal1, normal0, -normal1)
                } else {
                    (false, -normal1, normal1, -normal1)
                }
            } else {
                let front = offset0 >= 0.0 && offset1 >= 0.0;
                if front {
                    (true, normal1, normal1, -normal1)
                } else {
                    (false, -normal1, normal1, -normal0)
                }
            }
        }
        (None, Some(v3)) => {
            let (edge2, normal2, offset2) = side(v2, v3);
            let convex2 = cross(edge1, edge2) > 0.0;
            if convex2 {
                let front = offset1 >= 0.0 || offset2 >= 0.0;
                if front {
                    (true, normal1, -normal1, normal2)
                } else {
                    (false, -normal1, -normal1, normal1)
                }
            } else {
                let front = offset1 >= 0.0 && offset2 >= 0.0;
                if front {
                    (true, normal1, -normal1, normal1)
                } else {
                    (false, -normal1, -normal2, normal1)
                }
            }
        }
        (None, None) => {
            let front = offset1 >= 0.0;
            if front {
                (true, normal1, -normal1, -normal1)
            } else {
                (false, -normal1, normal1, normal1)
            }
        }
    }
}

/// Manifold of an edge (A) and a polygon (B). Both skins count (`2 * POLYGON_RADIUS`), as in
/// Box2D 2.3 which assumes the polygon has the default skin.
pub fn collide_edge_and_polygon(
    edge_a: &EdgeShape,
    xf_a: &Transform,
    polygon_b: &PolygonShape,
    xf_b: &Transform,
) -> Manifold {
    let mut manifold = Manifold::default();
    // The polygon in the edge's frame.
    let xf = xf_a.mul_t(xf_b);
    let centroid_b = xf.apply(polygon_b.centroid);
    let (front, normal, lower_limit, upper_limit) = classify(edge_a, centroid_b);

    let mut c = EpCollider {
        vertices: [Vec2::ZERO; MAX_POLYGON_VERTICES],
        normals: [Vec2::ZERO; MAX_POLYGON_VERTICES],
        count: polygon_b.count(),
        v1: edge_a.v1,
        v2: edge_a.v2,
        normal,
        lower_limit,
        upper_limit,
        front,
    };
    for i in 0..c.count {
        c.vertices[i] = xf.apply(polygon_b.vertices()[i]);
        c.normals[i] = xf.q.apply(polygon_b.normals()[i]);
    }

    let edge_axis = c.compute_edge_separation();
    if edge_axis.separation > EP_RADIUS {
        return manifold;
    }
    let polygon_axis = c.compute_polygon_separation();
    if polygon_axis.kind != AxisKind::Unknown && polygon_axis.separation > EP_RADIUS {
        return manifold;
    }

    // Hysteresis: prefer the edge's face unless a polygon face is clearly better.
    const K_RELATIVE_TOL: f32 = 0.98;
    const K_ABSOLUTE_TOL: f32 = 0.001;
    let primary_axis = if polygon_axis.kind == AxisKind::Unknown {
        edge_axis
    } else if polygon_axis.separation > K_RELATIVE_TOL * edge_axis.separation + K_ABSOLUTE_TOL {
        polygon_axis
    } else {
        edge_axis
    };

    let (ie, rf) = if primary_axis.kind == AxisKind::EdgeA {
        manifold.kind = ManifoldType::FaceA;
        // The polygon face most anti-parallel to the edge normal is incident.
        let mut best_index = 0;
        let mut best_value = c.normal.dot(c.normals[0]);
        for i in 1..c.count {
            let value = c.normal.dot(c.normals[i]);
            if value < best_value {
                best_value = value;
                best_index = i;
            }
        }
        let i1 = best_index;
        let i2 = if i1 + 1 < c.count { i1 + 1 } else { 0 };
        let incident = |i: usize| ClipVertex {
            v: c.vertices[i],
            id: ContactFeature {
                index_a: 0,
                index_b: i as u8,
                type_a: FeatureType::Face,
                type_b: FeatureType::Vertex,
            },
        };
        // Box2D's reference normal is the edge normal flipped for the back side, which is
        // exactly the collider's `normal`.
        let (i1r, i2r, v1, v2) = if c.front {
            (0, 1, c.v1, c.v2)
        } else {
            (1, 0, c.v2, c.v1)
        };
        (
            [incident(i1), incident(i2)],
            reference_face(i1r, i2r, v1, v2, c.normal),
        )
    } else {
        manifold.kind = ManifoldType::FaceB;
        let incident = |v: Vec2| ClipVertex {
            v,
            id: ContactFeature {
                index_a: 0,
                index_b: primary_axis.index as u8,
                type_a: FeatureType::Vertex,
                type_b: FeatureType::Face,
            },
        };
        let i1 = primary_axis.index;
        let i2 = if i1 + 1 < c.count { i1 + 1 } else { 0 };
        (
            [incident(c.v1), incident(c.v2)],
            reference_face(i1, i2, c.vertices[i1], c.vertices[i2], c.normals[i1]),
        )
    };

    let (clip_points1, np) = clip_segment_to_line(&ie, rf.side_normal1, rf.side_offset1, rf.i1);
    if np < MAX_MANIFOLD_POINTS {
        return manifold;
    }
    let (clip_points2, np) =
        clip_segment_to_line(&clip_points1, rf.side_normal2, rf.side_offset2, rf.i2);
    if np < MAX_MANIFOLD_POINTS {
        return manifold;
    }

    if primary_axis.kind == AxisKind::EdgeA {
        manifold.local_normal = rf.normal;
        manifold.local_point = rf.v1;
    } else {
        manifold.local_normal = polygon_b.normals()[rf.i1];
        manifold.local_point = polygon_b.vertices()[rf.i1];
    }

    let mut point_count = 0;
    for cp in clip_points2.iter().take(MAX_MANIFOLD_POINTS) {
        let separation = rf.normal.dot(cp.v - rf.v1);
        if separation <= EP_RADIUS {
            let mp = &mut manifold.points[point_count];
            if primary_axis.kind == AxisKind::EdgeA {
                mp.local_point = xf.apply_inv(cp.v);
                mp.id = cp.id;
            } else {
                mp.local_point = cp.v;
                mp.id = ContactFeature {
                    index_a: cp.id.index_b,
                    index_b: cp.id.index_a,
                    type_a: cp.id.type_b,
                    type_b: cp.id.type_a,
                };
            }
            point_count += 1;
        }
    }
    manifold.point_count = point_count;
    manifold
}

fn reference_face(i1: usize, i2: usize, v1: Vec2, v2: Vec2, normal: Vec2) -> ReferenceFace {
    let side_normal1 = Vec2::new(normal.y, -normal.x);
    let side_normal2 = -side_normal1;
    ReferenceFace {
        i1,
        i2,
        v1,
        normal,
        side_normal1,
        side_offset1: side_normal1.dot(v1),
        side_normal2,
        side_offset2: side_normal2.dot(v2),
    }
}
