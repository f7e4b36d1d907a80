use super::{PointDistance, RayCastInput, RayCastOutput};
use crate::aabb::Aabb;
use crate::error::{check_finite_vec, invalid, RigidResult};
use crate::math::{cross, normalize, Transform};
use crate::settings::{LINEAR_SLOP, POLYGON_RADIUS};
use glam::Vec2;

/// A line segment from `v1` to `v2`, with optional ghost vertices `v0` (before `v1`) and `v3`
/// (after `v2`) so that bodies slide smoothly along chains of edges.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeShape {
    /// First vertex, body frame, m.
    pub v1: Vec2,
    /// Second vertex, body frame, m.
    pub v2: Vec2,
    /// Ghost vertex before `v1`, if this edge continues a chain.
    pub v0: Option<Vec2>,
    /// Ghost vertex after `v2`, if the chain continues.
    pub v3: Option<Vec2>,
    /// Skin radius, m (Box2D's polygon radius).
    pub radius: f32,
}

impl EdgeShape {
    /// A lone segment between two distinct finite points (body frame, m).
    pub fn new(v1: Vec2, v2: Vec2) -> RigidResult<EdgeShape> {
        check_finite_vec("EdgeShape.v1", v1)?;
        check_finite_vec("EdgeShape.v2", v2)?;
        if v1.distance_squared(v2) <= LINEAR_SLOP * LINEAR_SLOP {
            return Err(invalid(
                "EdgeShape.v2",
                v2,
                "must be farther than linear slop (0.005 m) from v1",
            ));
        }
        Ok(EdgeShape {
            v1,
            v2,
            v0: None,
            v3: None,
            radius: POLYGON_RADIUS,
        })
    }

    /// The edges of a chain through `points` (closed into a loop when `closed`), each with its
    /// neighbours as ghost vertices — Box2D's `b2ChainShape` without its multi-child proxy,
    /// which in liquidfun duplicates particle contacts.
    pub fn chain(points: &[Vec2], closed: bool) -> RigidResult<Vec<EdgeShape>> {
        let n = points.len();
        if n < if closed { 3 } else { 2 } {
            return Err(invalid(
                "chain.points",
                n,
                "a chain needs >= 2 points (>= 3 for a loop)",
            ));
        }
        let count = if closed { n } else { n - 1 };
        let at = |i: isize| -> Option<Vec2> {
            if closed {
                Some(points[i.rem_euclid(n as isize) as usize])
            } else if i >= 0 && (i as usize) < n {
                Some(points[i as usize])
            } else {
                None
            }
        };
        (0..count as isize)
            .map(|i| {
                let mut e = EdgeShape::new(at(i).unwrap(), at(i + 1).unwrap())?;
                e.v0 = at(i - 1);
                e.v3 = at(i + 2);
                Ok(e)
            })
            .collect()
    }

    pub(crate) fn compute_aabb(&self, xf: &Transform) -> Aabb {
        let a = xf.apply(self.v1);
        let b = xf.apply(self.v2);
        let r = Vec2::splat(self.radius);
        Aabb::new(a.min(b) - r, a.max(b) + r)
    }

    pub(crate) fn ray_cast(&self, input: &RayCastInput, xf: &Transform) -> Option<RayCastOutput> {
        let p1 = xf.apply_inv(input.p1);
        let p2 = xf.apply_inv(input.p2);
        let d = p2 - p1;
        let e = self.v2 - self.v1;
        let (_, mut normal) = normalize(Vec2::new(e.y, -e.x));
        let numerator = normal.dot(self.v1 - p1);
        let denominator = normal.dot(d);
        if denominator == 0.0 {
            return None;
        }
        let t = numerator / denominator;
        if t < 0.0 || input.max_fraction < t {
            return None;
        }
        let q = p1 + t * d;
        let rr = e.dot(e);
        if rr == 0.0 {
            return None;
        }
        let s = (q - self.v1).dot(e) / rr;
        if !(0.0..=1.0).contains(&s) {
            return None;
        }
        if numerator > 0.0 {
            normal = -normal;
        }
        Some(RayCastOutput {
            normal: xf.q.apply(normal),
            fraction: t,
        })
    }

    pub(crate) fn compute_distance(&self, xf: &Transform, p: Vec2) -> PointDistance {
        let v1 = xf.apply(self.v1);
        let v2 = xf.apply(self.v2);
        let mut d = p - v1;
        let s = v2 - v1;
        let ds = d.dot(s);
        if ds > 0.0 {
            let s2 = s.dot(s);
            if ds > s2 {
                d = p - v2;
            } else {
                d -= ds / s2 * s;
            }
        }
        let (distance, normal) = normalize(d);
        PointDistance { distance, normal }
    }

    /// Which side of the edge a world point is on: > 0 to the left of `v1 -> v2`.
    pub fn side(&self, xf: &Transform, p: Vec2) -> f32 {
        let a = xf.apply(self.v1);
        let b = xf.apply(self.v2);
        cross(b - a, p - a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chain_loop_has_ghosts() {
        let pts = [
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(0.0, 1.0),
        ];
        let edges = EdgeShape::chain(&pts, true).unwrap();
        assert_eq!(edges.len(), 4);
        assert_eq!(edges[0].v0, Some(pts[3]));
        assert_eq!(edges[3].v3, Some(pts[1]));
    }

    #[test]
    fn degenerate_edge_rejected() {
        let e = EdgeShape::new(Vec2::ZERO, Vec2::new(0.001, 0.0)).unwrap_err();
        assert!(e.to_string().contains("EdgeShape.v2"));
    }

    #[test]
    fn distance_to_segment_interior_and_end() {
        let e = EdgeShape::new(Vec2::ZERO, Vec2::new(2.0, 0.0)).unwrap();
        let d = e.compute_distance(&Transform::IDENTITY, Vec2::new(1.0, -0.5));
        assert!((d.distance - 0.5).abs() < 1e-6);
        assert!((d.normal - Vec2::new(0.0, -1.0)).length() < 1e-6);
        let d = e.compute_distance(&Transform::IDENTITY, Vec2::new(3.0, 0.0));
        assert!((d.distance - 1.0).abs() < 1e-6);
    }
}
