//! 2D rotation and rigid transform helpers in Box2D's conventions (radians, metres).

use glam::Vec2;

/// A rotation stored as sine and cosine, as Box2D's `b2Rot`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rot {
    /// Sine of the angle.
    pub s: f32,
    /// Cosine of the angle.
    pub c: f32,
}

impl Rot {
    /// The identity rotation.
    pub const IDENTITY: Rot = Rot { s: 0.0, c: 1.0 };

    /// Rotation by `angle`, radians.
    #[inline]
    pub fn new(angle: f32) -> Rot {
        Rot {
            s: angle.sin(),
            c: angle.cos(),
        }
    }

    /// The angle of this rotation, radians in (-pi, pi].
    #[inline]
    pub fn angle(self) -> f32 {
        self.s.atan2(self.c)
    }

    /// Rotates `v`.
    #[inline]
    pub fn apply(self, v: Vec2) -> Vec2 {
        Vec2::new(self.c * v.x - self.s * v.y, self.s * v.x + self.c * v.y)
    }

    /// Rotates `v` by the inverse of this rotation.
    #[inline]
    pub fn apply_inv(self, v: Vec2) -> Vec2 {
        Vec2::new(self.c * v.x + self.s * v.y, -self.s * v.x + self.c * v.y)
    }

    /// `self * other`.
    #[inline]
    #[allow(clippy::should_implement_trait)]
    pub fn mul(self, other: Rot) -> Rot {
        Rot {
            s: self.s * other.c + self.c * other.s,
            c: self.c * other.c - self.s * other.s,
        }
    }

    /// `inverse(self) * other`.
    #[inline]
    pub fn mul_t(self, other: Rot) -> Rot {
        Rot {
            s: self.c * other.s - self.s * other.c,
            c: self.c * other.c + self.s * other.s,
        }
    }

    /// The x axis of the rotated frame.
    #[inline]
    pub fn x_axis(self) -> Vec2 {
        Vec2::new(self.c, self.s)
    }
}

/// A rigid transform: translation `p` (m) and rotation `q`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// Translation, m.
    pub p: Vec2,
    /// Rotation.
    pub q: Rot,
}

impl Default for Transform {
    fn default() -> Self {
        Transform::IDENTITY
    }
}

impl Transform {
    /// The identity transform.
    pub const IDENTITY: Transform = Transform {
        p: Vec2::ZERO,
        q: Rot::IDENTITY,
    };

    /// A transform from a position (m) and an angle (rad).
    #[inline]
    pub fn new(p: Vec2, angle: f32) -> Transform {
        Transform {
            p,
            q: Rot::new(angle),
        }
    }

    /// Maps a local point to the world frame.
    #[inline]
    pub fn apply(&self, v: Vec2) -> Vec2 {
        self.q.apply(v) + self.p
    }

    /// Maps a world point to the local frame.
    #[inline]
    pub fn apply_inv(&self, v: Vec2) -> Vec2 {
        self.q.apply_inv(v - self.p)
    }

    /// `inverse(self) * other`: `other` expressed in this frame.
    #[inline]
    pub fn mul_t(&self, other: &Transform) -> Transform {
        Transform {
            p: self.q.apply_inv(other.p - self.p),
            q: self.q.mul_t(other.q),
        }
    }
}

/// 2D cross product of two vectors (a scalar).
#[inline]
pub fn cross(a: Vec2, b: Vec2) -> f32 {
    a.x * b.y - a.y * b.x
}

/// Cross product of a scalar (an angular quantity about z) and a vector: `s × v`.
#[inline]
pub fn cross_sv(s: f32, v: Vec2) -> Vec2 {
    Vec2::new(-s * v.y, s * v.x)
}

/// Cross product of a vector and a scalar: `v × s`.
#[inline]
pub fn cross_vs(v: Vec2, s: f32) -> Vec2 {
    Vec2::new(s * v.y, -s * v.x)
}

/// Box2D's `b2Vec2::Normalize`: returns the length and the unit vector, or `(0, v)` when the
/// length is below `f32::EPSILON` (the vector is then returned unchanged).
#[inline]
pub fn normalize(v: Vec2) -> (f32, Vec2) {
    let length = v.length();
    if length < f32::EPSILON {
        return (0.0, v);
    }
    (length, v * (1.0 / length))
}

/// 2x2 matrix stored by columns, as Box2D's `b2Mat22`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Mat22 {
    /// First column.
    pub ex: Vec2,
    /// Second column.
    pub ey: Vec2,
}

impl Mat22 {
    /// Solves `A x = b`; returns zero when `A` is singular (Box2D's behaviour).
    #[inline]
    pub fn solve(&self, b: Vec2) -> Vec2 {
        let (a11, a12, a21, a22) = (self.ex.x, self.ey.x, self.ex.y, self.ey.y);
        let mut det = a11 * a22 - a12 * a21;
        if det != 0.0 {
            det = 1.0 / det;
        }
        Vec2::new(det * (a22 * b.x - a12 * b.y), det * (a11 * b.y - a21 * b.x))
    }

    /// The inverse; zero when singular.
    #[inline]
    pub fn inverse(&self) -> Mat22 {
        let (a, b, c, d) = (self.ex.x, self.ey.x, self.ex.y, self.ey.y);
        let mut det = a * d - b * c;
        if det != 0.0 {
            det = 1.0 / det;
        }
        Mat22 {
            ex: Vec2::new(det * d, -det * c),
            ey: Vec2::new(-det * b, det * a),
        }
    }

    /// `A v`.
    #[inline]
    pub fn mul(&self, v: Vec2) -> Vec2 {
        Vec2::new(
            self.ex.x * v.x + self.ey.x * v.y,
            self.ex.y * v.x + self.ey.y * v.y,
        )
    }
}

/// 3x3 matrix stored by columns, as Box2D's `b2Mat33`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Mat33 {
    /// First column.
    pub ex: glam::Vec3,
    /// Second column.
    pub ey: glam::Vec3,
    /// Third column.
    pub ez: glam::Vec3,
}

impl Mat33 {
    /// Solves `A x = b` for the full 3x3 system; zero when singular.
    #[inline]
    pub fn solve33(&self, b: glam::Vec3) -> glam::Vec3 {
        let mut det = self.ex.dot(self.ey.cross(self.ez));
        if det != 0.0 {
            det = 1.0 / det;
        }
        glam::Vec3::new(
            det * b.dot(self.ey.cross(self.ez)),
            det * self.ex.dot(b.cross(self.ez)),
            det * self.ex.dot(self.ey.cross(b)),
        )
    }

    /// Solves the upper-left 2x2 block `A x = b`; zero when singular.
    #[inline]
    pub fn solve22(&self, b: Vec2) -> Vec2 {
        let (a11, a12, a21, a22) = (self.ex.x, self.ey.x, self.ex.y, self.ey.y);
        let mut det = a11 * a22 - a12 * a21;
        if det != 0.0 {
            det = 1.0 / det;
        }
        Vec2::new(det * (a22 * b.x - a12 * b.y), det * (a11 * b.y - a21 * b.x))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn transform_round_trip() {
        let xf = Transform::new(Vec2::new(1.0, -2.0), 0.7);
        let v = Vec2::new(0.3, 4.0);
        let back = xf.apply_inv(xf.apply(v));
        assert_relative_eq!(back.x, v.x, epsilon = 1e-5);
        assert_relative_eq!(back.y, v.y, epsilon = 1e-5);
    }

    #[test]
    fn solve33_inverts() {
        let m = Mat33 {
            ex: glam::Vec3::new(4.0, 1.0, 0.5),
            ey: glam::Vec3::new(1.0, 3.0, 0.2),
            ez: glam::Vec3::new(0.5, 0.2, 2.0),
        };
        let x = glam::Vec3::new(1.0, -2.0, 0.5);
        let b = m.ex * x.x + m.ey * x.y + m.ez * x.z;
        let s = m.solve33(b);
        assert!((s - x).length() < 1e-5);
    }
}
