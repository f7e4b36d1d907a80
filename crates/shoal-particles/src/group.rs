//! Particle groups: liquidfun's lattice fill of a shape (docs/liquidfun-algorithm.md §8).

use crate::config::PARTICLE_STRIDE;
use crate::error::{check_finite, check_finite_vec, check_non_negative, invalid};
use crate::ParticleResult;
use glam::Vec2;
use shoal_rigid::{Shape, Transform};

/// Identifier of a group (liquidfun's `b2ParticleGroup`), stored per particle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct GroupId(pub u32);

/// A filled group of water particles (liquidfun's `b2ParticleGroupDef`, water only).
#[derive(Clone, Debug, PartialEq)]
pub struct ParticleGroupDef {
    /// The shape to fill, in the group's frame: a circle or a convex polygon.
    pub shape: Shape,
    /// Group origin, world frame, m.
    pub position: Vec2,
    /// Group rotation, rad.
    pub angle: f32,
    /// Initial velocity of the group origin, m/s.
    pub linear_velocity: Vec2,
    /// Initial angular velocity about the group origin, rad/s.
    pub angular_velocity: f32,
    /// Colour or tag given to every particle.
    pub color: u32,
    /// Lattice spacing, m; 0 = liquidfun's default `0.75 · d`.
    pub stride: f32,
}

impl ParticleGroupDef {
    /// A group filling `shape` centred at `position`, at rest, default stride.
    pub fn new(shape: impl Into<Shape>, position: Vec2) -> ParticleGroupDef {
        ParticleGroupDef {
            shape: shape.into(),
            position,
            angle: 0.0,
            linear_velocity: Vec2::ZERO,
            angular_velocity: 0.0,
            color: 0,
            stride: 0.0,
        }
    }

    pub(crate) fn validate(&self) -> ParticleResult<()> {
        if let Shape::Edge(_) = self.shape {
            return Err(invalid(
                "ParticleGroupDef.shape",
                "Edge",
                "only circles and polygons can be filled",
            ));
        }
        self.shape
            .validate()
            .map_err(|_| invalid("ParticleGroupDef.shape", self.shape, "shape is invalid"))?;
        check_finite_vec("ParticleGroupDef.position", self.position)?;
        check_finite("ParticleGroupDef.angle", self.angle)?;
        check_finite_vec("ParticleGroupDef.linear_velocity", self.linear_velocity)?;
        check_finite("ParticleGroupDef.angular_velocity", self.angular_velocity)?;
        check_non_negative("ParticleGroupDef.stride", self.stride)?;
        Ok(())
    }

    /// Calls `f(position, velocity)` for each lattice point, in liquidfun's order: rows from the
    /// bottom, points aligned to multiples of the stride in the shape's frame, coordinates
    /// accumulated in float, box including the polygon skin, boundary points kept.
    pub(crate) fn for_each_point(&self, diameter: f32, mut f: impl FnMut(Vec2, Vec2)) {
        let stride = if self.stride > 0.0 {
            self.stride
        } else {
            PARTICLE_STRIDE * diameter
        };
        let identity = Transform::IDENTITY;
        let xf = Transform::new(self.position, self.angle);
        let aabb = self.shape.compute_aabb(&identity);
        let mut y = (aabb.lower.y / stride).floor() * stride;
        while y < aabb.upper.y {
            let mut x = (aabb.lower.x / stride).floor() * stride;
            while x < aabb.upper.x {
                let p = Vec2::new(x, y);
                if self.shape.test_point(&identity, p) {
                    let world = xf.apply(p);
                    let r = world - self.position;
                    let v = self.linear_velocity + self.angular_velocity * Vec2::new(-r.y, r.x);
                    f(world, v);
                }
                x += stride;
            }
            y += stride;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use shoal_rigid::{CircleShape, PolygonShape};

    fn points(def: &ParticleGroupDef) -> Vec<Vec2> {
        let mut out = Vec::new();
        def.for_each_point(0.25, |p, _| out.push(p));
        out
    }

    #[test]
    fn box_lattice_is_aligned_to_the_stride_in_the_local_frame() {
        // docs/liquidfun-algorithm.md §8: SetAsBox(10, 10) gives 107 x 107 points at ±9.9375 (0.0625 m in
        // from the faces); SetAsBox(3, 3) gives 33 x 33 with points on the faces.
        let big = points(&ParticleGroupDef::new(
            PolygonShape::new_box(10.0, 10.0).unwrap(),
            Vec2::ZERO,
        ));
        assert_eq!(big.len(), 107 * 107);
        assert_eq!(big[0], Vec2::new(-9.9375, -9.9375));
        assert_eq!(*big.last().unwrap(), Vec2::new(9.9375, 9.9375));
        let small = points(&ParticleGroupDef::new(
            PolygonShape::new_box(3.0, 3.0).unwrap(),
            Vec2::ZERO,
        ));
        assert_eq!(small.len(), 33 * 33);
        assert_eq!(small[0], Vec2::new(-3.0, -3.0));
        // Rows from the bottom, left to right.
        assert_eq!(small[1], Vec2::new(-3.0 + 0.1875, -3.0));
    }

    #[test]
    fn group_transform_and_velocity() {
        let mut def = ParticleGroupDef::new(
            CircleShape::new(Vec2::ZERO, 0.5).unwrap(),
            Vec2::new(2.0, 1.0),
        );
        def.angular_velocity = 2.0;
        def.linear_velocity = Vec2::new(1.0, 0.0);
        let mut n = 0;
        def.for_each_point(0.25, |p, v| {
            n += 1;
            assert!((p - def.position).length() <= 0.5 + 1e-6);
            let r = p - def.position;
            let expect = Vec2::new(1.0 - 2.0 * r.y, 2.0 * r.x);
            assert!((v - expect).length() < 1e-6);
        });
        // Lattice points of stride 0.1875 inside a 0.5 m circle (boundary inclusive): 21.
        assert_eq!(n, 21);
    }

    #[test]
    fn edges_are_rejected() {
        let edge = shoal_rigid::EdgeShape::new(Vec2::ZERO, Vec2::X).unwrap();
        let err = ParticleGroupDef::new(edge, Vec2::ZERO)
            .validate()
            .unwrap_err();
        assert!(err.to_string().contains("ParticleGroupDef.shape"));
    }
}
