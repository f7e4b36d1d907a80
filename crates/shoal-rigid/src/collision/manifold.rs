//! Contact manifolds, Box2D 2.3 style: contact points stored in a local frame so they can be
//! matched across steps (warm starting) by their feature ids.

use crate::math::Transform;
use crate::settings::MAX_MANIFOLD_POINTS;
use glam::Vec2;

/// Kind of feature that produced a contact point.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum FeatureType {
    /// A vertex.
    #[default]
    Vertex = 0,
    /// A face.
    Face = 1,
}

/// The features that intersect to form a contact point (Box2D's `b2ContactFeature`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct ContactFeature {
    /// Feature index on shape A.
    pub index_a: u8,
    /// Feature index on shape B.
    pub index_b: u8,
    /// Feature type on shape A.
    pub type_a: FeatureType,
    /// Feature type on shape B.
    pub type_b: FeatureType,
}

impl ContactFeature {
    /// A single key for matching points across steps.
    #[inline]
    pub fn key(&self) -> u32 {
        (self.index_a as u32)
            | ((self.index_b as u32) << 8)
            | ((self.type_a as u32) << 16)
            | ((self.type_b as u32) << 24)
    }
}

/// One contact point of a manifold.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ManifoldPoint {
    /// Circles: local centre of circle B. FaceA: local centre of circle B or clip point of
    /// polygon B. FaceB: clip point of polygon A. Frame: body of that shape, m.
    pub local_point: Vec2,
    /// Accumulated normal impulse, N s (kept for warm starting).
    pub normal_impulse: f32,
    /// Accumulated tangent (friction) impulse, N s.
    pub tangent_impulse: f32,
    /// Feature id, to match points between steps.
    pub id: ContactFeature,
}

/// How a manifold's normal and reference point are expressed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ManifoldType {
    /// Two circles: `local_point` is circle A's centre; the normal is computed in world space.
    #[default]
    Circles,
    /// Reference face on shape A: `local_normal` and `local_point` in body A's frame.
    FaceA,
    /// Reference face on shape B: `local_normal` and `local_point` in body B's frame.
    FaceB,
}

/// Up to two contact points between two shapes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Manifold {
    /// The points; only the first `point_count` are valid.
    pub points: [ManifoldPoint; MAX_MANIFOLD_POINTS],
    /// Reference-face normal (not used for `Circles`).
    pub local_normal: Vec2,
    /// Reference point; meaning depends on `kind`.
    pub local_point: Vec2,
    /// How to interpret the local data.
    pub kind: ManifoldType,
    /// Number of valid points (0, 1 or 2).
    pub point_count: usize,
}

/// A manifold evaluated in the world frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WorldManifold {
    /// Normal from A to B (unit length).
    pub normal: Vec2,
    /// Contact points, world frame, m (midway between the two surfaces).
    pub points: [Vec2; MAX_MANIFOLD_POINTS],
    /// Signed separations, m (negative when overlapping).
    pub separations: [f32; MAX_MANIFOLD_POINTS],
}

impl WorldManifold {
    /// Box2D's `b2WorldManifold::Initialize`.
    pub fn new(
        m: &Manifold,
        xf_a: &Transform,
        radius_a: f32,
        xf_b: &Transform,
        radius_b: f32,
    ) -> WorldManifold {
        let mut out = WorldManifold::default();
        if m.point_count == 0 {
            return out;
        }
        match m.kind {
            ManifoldType::Circles => {
                out.normal = Vec2::new(1.0, 0.0);
                let point_a = xf_a.apply(m.local_point);
                let point_b = xf_b.apply(m.points[0].local_point);
                if point_a.distance_squared(point_b) > f32::EPSILON * f32::EPSILON {
                    out.normal = (point_b - point_a).normalize();
                }
                let c_a = point_a + radius_a * out.normal;
                let c_b = point_b - radius_b * out.normal;
                out.points[0] = 0.5 * (c_a + c_b);
                out.separations[0] = (c_b - c_a).dot(out.normal);
            }
            ManifoldType::FaceA => {
                out.normal = xf_a.q.apply(m.local_normal);
                let plane_point = xf_a.apply(m.local_point);
                for i in 0..m.point_count {
                    let clip_point = xf_b.apply(m.points[i].local_point);
                    let c_a = clip_point
                        + (radius_a - (clip_point - plane_point).dot(out.normal)) * out.normal;
                    let c_b = clip_point - radius_b * out.normal;
                    out.points[i] = 0.5 * (c_a + c_b);
                    out.separations[i] = (c_b - c_a).dot(out.normal);
                }
            }
            ManifoldType::FaceB => {
                out.normal = xf_b.q.apply(m.local_normal);
                let plane_point = xf_b.apply(m.local_point);
                for i in 0..m.point_count {
                    let clip_point = xf_a.apply(m.points[i].local_point);
                    let c_b = clip_point
                        + (radius_b - (clip_point - plane_point).dot(out.normal)) * out.normal;
                    let c_a = clip_point - radius_a * out.normal;
                    out.points[i] = 0.5 * (c_a + c_b);
                    out.separations[i] = (c_a - c_b).dot(out.normal);
                }
                // Ensure the normal points from A to B.
                out.normal = -out.normal;
            }
        }
        out
    }
}
