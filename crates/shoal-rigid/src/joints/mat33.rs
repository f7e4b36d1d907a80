//! The `b2Mat33` operations the joints need beyond [`Mat33::solve33`]/[`Mat33::solve22`],
//! with Box2D's operation order so results round the same way.

use glam::{Vec2, Vec3};

use crate::math::Mat33;

/// Inverse of the upper-left 2x2 block, embedded in a 3x3 with zeros elsewhere; all zero when
/// singular (`b2Mat33::GetInverse22`).
pub(crate) fn inverse22(m: &Mat33) -> Mat33 {
    let (a, b, c, d) = (m.ex.x, m.ey.x, m.ex.y, m.ey.y);
    let mut det = a * d - b * c;
    if det != 0.0 {
        det = 1.0 / det;
    }
    Mat33 {
        ex: Vec3::new(det * d, -det * c, 0.0),
        ey: Vec3::new(-det * b, det * a, 0.0),
        ez: Vec3::ZERO,
    }
}

/// Inverse of a symmetric 3x3; all zero when singular (`b2Mat33::GetSymInverse33`).
pub(crate) fn sym_inverse33(m: &Mat33) -> Mat33 {
    let mut det = m.ex.dot(m.ey.cross(m.ez));
    if det != 0.0 {
        det = 1.0 / det;
    }
    let (a11, a12, a13) = (m.ex.x, m.ey.x, m.ez.x);
    let (a22, a23) = (m.ey.y, m.ez.y);
    let a33 = m.ez.z;
    let ex = Vec3::new(
        det * (a22 * a33 - a23 * a23),
        det * (a13 * a23 - a12 * a33),
        det * (a12 * a23 - a13 * a22),
    );
    let ey = Vec3::new(
        ex.y,
        det * (a11 * a33 - a13 * a13),
        det * (a13 * a12 - a11 * a23),
    );
    let ez = Vec3::new(ex.z, ey.z, det * (a11 * a22 - a12 * a12));
    Mat33 { ex, ey, ez }
}

/// `A v` (`b2Mul(b2Mat33, b2Vec3)`: `v.x ex + v.y ey + v.z ez`).
#[inline]
pub(crate) fn mul33(m: &Mat33, v: Vec3) -> Vec3 {
    Vec3::new(
        v.x * m.ex.x + v.y * m.ey.x + v.z * m.ez.x,
        v.x * m.ex.y + v.y * m.ey.y + v.z * m.ez.y,
        v.x * m.ex.z + v.y * m.ey.z + v.z * m.ez.z,
    )
}

/// Upper-left 2x2 block times `v` (`b2Mul22`).
#[inline]
pub(crate) fn mul22(m: &Mat33, v: Vec2) -> Vec2 {
    Vec2::new(m.ex.x * v.x + m.ey.x * v.y, m.ex.y * v.x + m.ey.y * v.y)
}

/// The upper-left 2x2 block's third column, `(ez.x, ez.y)`.
#[inline]
pub(crate) fn ez_xy(m: &Mat33) -> Vec2 {
    Vec2::new(m.ez.x, m.ez.y)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Mat33 {
        Mat33 {
            ex: Vec3::new(4.0, 1.0, 0.5),
            ey: Vec3::new(1.0, 3.0, 0.2),
            ez: Vec3::new(0.5, 0.2, 2.0),
        }
    }

    #[test]
    fn sym_inverse_times_matrix_is_identity() {
        let m = sample();
        let inv = sym_inverse33(&m);
        for (col, e) in [(m.ex, Vec3::X), (m.ey, Vec3::Y), (m.ez, Vec3::Z)] {
            // A well-conditioned 3x3 in f32: a few ulps of 1.
            assert!((mul33(&inv, col) - e).abs().max_element() < 1e-6);
        }
    }

    #[test]
    fn inverse22_inverts_the_block_and_zeroes_the_rest() {
        let m = sample();
        let inv = inverse22(&m);
        let v = Vec2::new(0.7, -1.3);
        let back = mul22(&m, mul22(&inv, v));
        assert!((back - v).abs().max_element() < 1e-6);
        assert_eq!(inv.ez, Vec3::ZERO);
        assert_eq!((inv.ex.z, inv.ey.z), (0.0, 0.0));
    }

    #[test]
    fn singular_matrices_give_zero() {
        let z = Mat33::default();
        assert_eq!(sym_inverse33(&z), Mat33::default());
        assert_eq!(inverse22(&z), Mat33::default());
    }
}
