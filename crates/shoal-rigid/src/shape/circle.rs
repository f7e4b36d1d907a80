use super::{MassData, PointDistance, RayCastInput, RayCastOutput};
use crate::aabb::Aabb;
use crate::error::{check_finite_vec, check_positive, RigidResult};
use crate::math::{normalize, Transform};
use glam::Vec2;

/// A solid circle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CircleShape {
    /// Centre in the body frame, m.
    pub center: Vec2,
    /// Radius, m.
    pub radius: f32,
}

impl CircleShape {
    /// A circle of `radius` (m, > 0) centred at `center` (body frame, m).
    pub fn new(center: Vec2, radius: f32) -> RigidResult<CircleShape> {
        check_finite_vec("CircleShape.center", center)?;
        check_positive("CircleShape.radius", radius)?;
        Ok(CircleShape { center, radius })
    }

    pub(crate) fn compute_mass(&self, density: f32) -> MassData {
        let mass = density * std::f32::consts::PI * self.radius * self.radius;
        MassData {
            mass,
            center: self.center,
            inertia: mass * (0.5 * self.radius * self.radius + self.center.dot(self.center)),
        }
    }

    pub(crate) fn compute_aabb(&self, xf: &Transform) -> Aabb {
        let p = xf.apply(self.center);
        let r = Vec2::splat(self.radius);
        Aabb::new(p - r, p + r)
    }

    pub(crate) fn test_point(&self, xf: &Transform, p: Vec2) -> bool {
        let center = xf.apply(self.center);
        let d = p - center;
        d.dot(d) <= self.radius * self.radius
    }

    pub(crate) fn ray_cast(&self, input: &RayCastInput, xf: &Transform) -> Option<RayCastOutput> {
        let position = xf.apply(self.center);
        let s = input.p1 - position;
        let b = s.dot(s) - self.radius * self.radius;
        let r = input.p2 - input.p1;
        let c = s.dot(r);
        let rr = r.dot(r);
        let sigma = c * c - rr * b;
        if sigma < 0.0 || rr < f32::EPSILON {
            return None;
        }
        let mut a = -(c + sigma.sqrt());
        if 0.0 <= a && a <= input.max_fraction * rr {
            a /= rr;
            let (_, normal) = normalize(s + a * r);
            return Some(RayCastOutput {
                normal,
                fraction: a,
            });
        }
        None
    }

    pub(crate) fn compute_distance(&self, xf: &Transform, p: Vec2) -> PointDistance {
        let center = xf.apply(self.center);
        let (length, normal) = normalize(p - center);
        PointDistance {
            distance: length - self.radius,
            normal,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shape::Shape;

    #[test]
    fn mass_of_unit_kg_node() {
        let r = 0.005;
        let c = CircleShape::new(Vec2::ZERO, r).unwrap();
        let m = c.compute_mass(1.0 / (std::f32::consts::PI * r * r));
        assert!((m.mass - 1.0).abs() < 1e-6);
        assert!((m.inertia - 1.25e-5).abs() < 1e-10);
    }

    #[test]
    fn rejects_negative_radius() {
        let e = CircleShape::new(Vec2::ZERO, -1.0).unwrap_err();
        assert!(e.to_string().contains("CircleShape.radius"), "{e}");
        assert!(e.to_string().contains("-1"), "{e}");
    }

    #[test]
    fn ray_hits_front() {
        let s = Shape::Circle(CircleShape::new(Vec2::ZERO, 1.0).unwrap());
        let hit = s
            .ray_cast(
                &RayCastInput {
                    p1: Vec2::new(-3.0, 0.0),
                    p2: Vec2::new(3.0, 0.0),
                    max_fraction: 1.0,
                },
                &Transform::IDENTITY,
            )
            .unwrap();
        assert!((hit.fraction - 2.0 / 6.0).abs() < 1e-6);
        assert!((hit.normal - Vec2::new(-1.0, 0.0)).length() < 1e-6);
    }
}
