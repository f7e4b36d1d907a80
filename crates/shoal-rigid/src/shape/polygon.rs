use super::{MassData, PointDistance, RayCastInput, RayCastOutput};
use crate::aabb::Aabb;
use crate::error::{check_finite, check_finite_vec, check_positive, invalid, RigidResult};
use crate::math::{cross, cross_vs, normalize, Rot, Transform};
use crate::settings::{LINEAR_SLOP, MAX_POLYGON_VERTICES, POLYGON_RADIUS};
use glam::Vec2;

/// A solid convex polygon, vertices counter-clockwise in the body frame. Stored inline (no heap)
/// so shapes can be copied into per-step buffers freely.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PolygonShape {
    vertex_buf: [Vec2; MAX_POLYGON_VERTICES],
    normal_buf: [Vec2; MAX_POLYGON_VERTICES],
    count: usize,
    /// Area centroid, body frame, m.
    pub centroid: Vec2,
    /// Skin radius, m (Box2D's polygon radius, 0.01 m).
    pub radius: f32,
}

impl PolygonShape {
    /// A box of half-widths `hx`, `hy` (m, > 0) centred on the body origin — Box2D's
    /// `SetAsBox(hx, hy)` with its vertex order.
    pub fn new_box(hx: f32, hy: f32) -> RigidResult<PolygonShape> {
        Self::new_oriented_box(hx, hy, Vec2::ZERO, 0.0)
    }

    /// A box of half-widths `hx`, `hy` (m) centred at `center` (body frame, m) and rotated by
    /// `angle` (rad) — Box2D's `SetAsBox(hx, hy, center, angle)`.
    pub fn new_oriented_box(
        hx: f32,
        hy: f32,
        center: Vec2,
        angle: f32,
    ) -> RigidResult<PolygonShape> {
        check_positive("PolygonShape.box.half_width", hx)?;
        check_positive("PolygonShape.box.half_height", hy)?;
        check_finite_vec("PolygonShape.box.center", center)?;
        check_finite("PolygonShape.box.angle", angle)?;
        let local = [
            Vec2::new(-hx, -hy),
            Vec2::new(hx, -hy),
            Vec2::new(hx, hy),
            Vec2::new(-hx, hy),
        ];
        let local_normals = [
            Vec2::new(0.0, -1.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(0.0, 1.0),
            Vec2::new(-1.0, 0.0),
        ];
        let xf = Transform {
            p: center,
            q: Rot::new(angle),
        };
        let (vertices, normals): (Vec<Vec2>, Vec<Vec2>) = if center == Vec2::ZERO && angle == 0.0 {
            (local.to_vec(), local_normals.to_vec())
        } else {
            (
                local.iter().map(|&v| xf.apply(v)).collect(),
                local_normals.iter().map(|&n| xf.q.apply(n)).collect(),
            )
        };
        Ok(Self::from_parts(&vertices, &normals, center))
    }

    /// A convex polygon from its vertices (any order, 3 to 8 of them, body frame, m). The
    /// vertices are ordered by Box2D 2.3's gift-wrapping hull. Rejected: non-finite points,
    /// points closer than half the linear slop, fewer than 3 or more than 8 points, points that
    /// are not all on the convex hull (non-convex or collinear input), and zero area.
    pub fn new(points: &[Vec2]) -> RigidResult<PolygonShape> {
        let n = points.len();
        if !(3..=MAX_POLYGON_VERTICES).contains(&n) {
            return Err(invalid(
                "PolygonShape.vertices",
                n,
                "a polygon needs 3 to 8 vertices",
            ));
        }
        for &p in points {
            check_finite_vec("PolygonShape.vertices", p)?;
        }
        let weld = 0.5 * LINEAR_SLOP;
        for i in 0..n {
            for j in 0..i {
                if points[i].distance_squared(points[j]) < weld * weld {
                    return Err(invalid(
                        "PolygonShape.vertices",
                        points[i],
                        "duplicate vertex (closer than 0.0025 m to another)",
                    ));
                }
            }
        }
        let hull = gift_wrap(points);
        if hull.len() != n {
            return Err(invalid(
                "PolygonShape.vertices",
                points,
                "vertices must form a convex polygon with no collinear points",
            ));
        }
        let vertices: Vec<Vec2> = hull.iter().map(|&i| points[i]).collect();
        let mut normals = Vec::with_capacity(n);
        for i in 0..n {
            let edge = vertices[(i + 1) % n] - vertices[i];
            if edge.length_squared() <= f32::EPSILON * f32::EPSILON {
                return Err(invalid("PolygonShape.vertices", points, "zero-length face"));
            }
            normals.push(normalize(cross_vs(edge, 1.0)).1);
        }
        let (centroid, area) = compute_centroid(&vertices);
        if area.is_nan() || area <= f32::EPSILON {
            return Err(invalid(
                "PolygonShape.vertices",
                points,
                "polygon has zero area",
            ));
        }
        Ok(Self::from_parts(&vertices, &normals, centroid))
    }

    fn from_parts(vertices: &[Vec2], normals: &[Vec2], centroid: Vec2) -> PolygonShape {
        let mut vertex_buf = [Vec2::ZERO; MAX_POLYGON_VERTICES];
        let mut normal_buf = [Vec2::ZERO; MAX_POLYGON_VERTICES];
        vertex_buf[..vertices.len()].copy_from_slice(vertices);
        normal_buf[..normals.len()].copy_from_slice(normals);
        PolygonShape {
            vertex_buf,
            normal_buf,
            count: vertices.len(),
            centroid,
            radius: POLYGON_RADIUS,
        }
    }

    /// Vertices, counter-clockwise, body frame, m (3 to 8).
    #[inline]
    pub fn vertices(&self) -> &[Vec2] {
        &self.vertex_buf[..self.count]
    }

    /// Outward unit normal of the face from vertex `i` to `i + 1`.
    #[inline]
    pub fn normals(&self) -> &[Vec2] {
        &self.normal_buf[..self.count]
    }

    /// The same polygon with its vertices mapped by `xf` (a shape placed within a body).
    pub fn transformed(&self, xf: &Transform) -> PolygonShape {
        let mut out = *self;
        for i in 0..self.count {
            out.vertex_buf[i] = xf.apply(self.vertex_buf[i]);
            out.normal_buf[i] = xf.q.apply(self.normal_buf[i]);
        }
        out.centroid = xf.apply(self.centroid);
        out
    }

    pub(crate) fn validate(&self) -> RigidResult<()> {
        // The hull re-run checks count, finiteness, convexity and area. Its vertex order may
        // start at another vertex than ours (SetAsBox's order differs from the hull's), so the
        // winding and normals are checked against this polygon's own faces.
        PolygonShape::new(self.vertices())?;
        let n = self.count;
        for i in 0..n {
            let v0 = self.vertex_buf[i];
            let v1 = self.vertex_buf[(i + 1) % n];
            let v2 = self.vertex_buf[(i + 2) % n];
            if cross(v1 - v0, v2 - v1) <= 0.0 {
                return Err(invalid(
                    "PolygonShape.vertices",
                    self.vertices(),
                    "vertices must be counter-clockwise",
                ));
            }
            let expected = normalize(cross_vs(v1 - v0, 1.0)).1;
            if (expected - self.normal_buf[i]).length() > 1e-3 {
                return Err(invalid(
                    "PolygonShape.normals",
                    self.normal_buf[i],
                    "normals do not match the faces",
                ));
            }
        }
        Ok(())
    }

    /// Number of vertices.
    #[inline]
    pub fn count(&self) -> usize {
        self.count
    }

    pub(crate) fn compute_mass(&self, density: f32) -> MassData {
        let n = self.count;
        // Reference point inside the polygon (the vertex average), as Box2D 2.3.
        let s = self.vertices().iter().copied().sum::<Vec2>() * (1.0 / n as f32);
        let k_inv3 = 1.0 / 3.0;
        let mut center = Vec2::ZERO;
        let mut area = 0.0;
        let mut inertia = 0.0;
        for i in 0..n {
            let e1 = self.vertex_buf[i] - s;
            let e2 = self.vertex_buf[(i + 1) % n] - s;
            let d = cross(e1, e2);
            let triangle_area = 0.5 * d;
            area += triangle_area;
            center += triangle_area * k_inv3 * (e1 + e2);
            let intx2 = e1.x * e1.x + e2.x * e1.x + e2.x * e2.x;
            let inty2 = e1.y * e1.y + e2.y * e1.y + e2.y * e2.y;
            inertia += (0.25 * k_inv3 * d) * (intx2 + inty2);
        }
        let mass = density * area;
        center *= 1.0 / area;
        let world_center = center + s;
        let mut i_origin = density * inertia;
        i_origin += mass * (world_center.dot(world_center) - center.dot(center));
        MassData {
            mass,
            center: world_center,
            inertia: i_origin,
        }
    }

    pub(crate) fn compute_aabb(&self, xf: &Transform) -> Aabb {
        let mut lower = xf.apply(self.vertex_buf[0]);
        let mut upper = lower;
        for &v in &self.vertices()[1..] {
            let w = xf.apply(v);
            lower = lower.min(w);
            upper = upper.max(w);
        }
        let r = Vec2::splat(self.radius);
        Aabb::new(lower - r, upper + r)
    }

    pub(crate) fn test_point(&self, xf: &Transform, p: Vec2) -> bool {
        let local = xf.apply_inv(p);
        self.vertices()
            .iter()
            .zip(self.normals())
            .all(|(&v, &n)| n.dot(local - v) <= 0.0)
    }

    pub(crate) fn ray_cast(&self, input: &RayCastInput, xf: &Transform) -> Option<RayCastOutput> {
        let p1 = xf.apply_inv(input.p1);
        let p2 = xf.apply_inv(input.p2);
        let d = p2 - p1;
        let mut lower = 0.0f32;
        let mut upper = input.max_fraction;
        let mut index = None;
        for (i, (&v, &n)) in self.vertices().iter().zip(self.normals()).enumerate() {
            let numerator = n.dot(v - p1);
            let denominator = n.dot(d);
            if denominator == 0.0 {
                if numerator < 0.0 {
                    return None;
                }
            } else if denominator < 0.0 && numerator < lower * denominator {
                lower = numerator / denominator;
                index = Some(i);
            } else if denominator > 0.0 && numerator < upper * denominator {
                upper = numerator / denominator;
            }
            if upper < lower {
                return None;
            }
        }
        index.map(|i| RayCastOutput {
            normal: xf.q.apply(self.normal_buf[i]),
            fraction: lower,
        })
    }

    pub(crate) fn compute_distance(&self, xf: &Transform, p: Vec2) -> PointDistance {
        let local = xf.apply_inv(p);
        let (vertices, normals) = (self.vertices(), self.normals());
        // The loops keep the index of the best vertex, not its vector: an integer select per
        // vertex instead of a vector one, and the same values.
        let mut max_distance = f32::MIN;
        let mut face = None;
        for (i, (&v, &n)) in vertices.iter().zip(normals).enumerate() {
            let dot = n.dot(local - v);
            if dot > max_distance {
                max_distance = dot;
                face = Some(i);
            }
        }
        let normal_for_max = face.map_or(local, |i| normals[i]);
        if max_distance > 0.0 {
            // liquidfun compares with vertex distances; for a convex polygon these are never
            // smaller than the face-plane distance, so this keeps the face result in practice.
            let mut nearest = None;
            let mut min_distance2 = max_distance * max_distance;
            for (i, &v) in vertices.iter().enumerate() {
                let d2 = (local - v).length_squared();
                if min_distance2 > d2 {
                    nearest = Some(i);
                    min_distance2 = d2;
                }
            }
            let min_distance = nearest.map_or(normal_for_max, |i| local - vertices[i]);
            let (_, normal) = normalize(xf.q.apply(min_distance));
            PointDistance {
                distance: min_distance2.sqrt(),
                normal,
            }
        } else {
            PointDistance {
                distance: max_distance,
                normal: xf.q.apply(normal_for_max),
            }
        }
    }
}

/// Box2D 2.3's gift-wrapping hull: indices of the hull, counter-clockwise, starting from the
/// right-most (then lowest) point.
fn gift_wrap(ps: &[Vec2]) -> Vec<usize> {
    let n = ps.len();
    let mut i0 = 0;
    let mut x0 = ps[0].x;
    for (i, p) in ps.iter().enumerate().skip(1) {
        if p.x > x0 || (p.x == x0 && p.y < ps[i0].y) {
            i0 = i;
            x0 = p.x;
        }
    }
    let mut hull = Vec::with_capacity(n);
    let mut ih = i0;
    loop {
        if hull.len() > n {
            break; // defensive: cannot happen for finite input
        }
        hull.push(ih);
        let mut ie = 0;
        for j in 1..n {
            if ie == ih {
                ie = j;
                continue;
            }
            let r = ps[ie] - ps[ih];
            let v = ps[j] - ps[ih];
            let c = cross(r, v);
            if c < 0.0 || (c == 0.0 && v.length_squared() > r.length_squared()) {
                ie = j;
            }
        }
        ih = ie;
        if ie == i0 {
            break;
        }
    }
    hull
}

fn compute_centroid(vs: &[Vec2]) -> (Vec2, f32) {
    let mut c = Vec2::ZERO;
    let mut area = 0.0;
    let inv3 = 1.0 / 3.0;
    let p1 = Vec2::ZERO;
    for i in 0..vs.len() {
        let p2 = vs[i];
        let p3 = vs[(i + 1) % vs.len()];
        let triangle_area = 0.5 * cross(p2 - p1, p3 - p1);
        area += triangle_area;
        c += triangle_area * inv3 * (p1 + p2 + p3);
    }
    (c * (1.0 / area), area)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pendulum_box_mass_matches_box2d() {
        let b = PolygonShape::new_box(0.1, 0.1).unwrap();
        let m = b.compute_mass(1.0);
        assert_eq!(m.mass, 0.040_000_003);
        assert!((m.inertia - 2.666_67e-4).abs() < 1e-8);
    }

    #[test]
    fn hull_orders_ccw_from_rightmost() {
        let p = PolygonShape::new(&[
            Vec2::new(0.0, 0.0),
            Vec2::new(0.0, 1.0),
            Vec2::new(1.0, 0.0),
        ])
        .unwrap();
        assert_eq!(p.vertices()[0], Vec2::new(1.0, 0.0));
        assert!(
            cross(
                p.vertices()[1] - p.vertices()[0],
                p.vertices()[2] - p.vertices()[0]
            ) > 0.0
        );
        let m = p.compute_mass(2.0);
        assert!((m.mass - 1.0).abs() < 1e-6);
        assert!((m.center - Vec2::splat(1.0 / 3.0)).length() < 1e-6);
    }

    #[test]
    fn rejects_non_convex_and_degenerate() {
        let concave = [
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(1.0, 0.2),
            Vec2::new(2.0, 2.0),
            Vec2::new(0.0, 2.0),
        ];
        let e = PolygonShape::new(&concave).unwrap_err();
        assert!(e.to_string().contains("PolygonShape.vertices"), "{e}");
        assert!(e.to_string().contains("convex"), "{e}");
        let collinear = [Vec2::ZERO, Vec2::new(1.0, 0.0), Vec2::new(2.0, 0.0)];
        assert!(PolygonShape::new(&collinear).is_err());
        let two = [Vec2::ZERO, Vec2::new(1.0, 0.0)];
        assert!(PolygonShape::new(&two).is_err());
        assert!(PolygonShape::new_box(-1.0, 1.0).is_err());
        assert!(PolygonShape::new(&[Vec2::ZERO, Vec2::X, Vec2::new(f32::NAN, 1.0)]).is_err());
    }

    #[test]
    fn distance_is_face_plane_and_negative_inside() {
        let b = PolygonShape::new_box(1.0, 1.0).unwrap();
        let xf = Transform::IDENTITY;
        let d = b.compute_distance(&xf, Vec2::new(1.5, 0.2));
        assert!((d.distance - 0.5).abs() < 1e-6);
        assert!((d.normal - Vec2::X).length() < 1e-6);
        let d = b.compute_distance(&xf, Vec2::new(0.9, 0.0));
        assert!((d.distance + 0.1).abs() < 1e-6);
        // Corner region: face-plane distance underestimates the true distance.
        let d = b.compute_distance(&xf, Vec2::new(1.3, 1.4));
        assert!((d.distance - 0.4).abs() < 1e-6);
    }

    /// `compute_distance` as it was written first, carrying the best face's normal and the
    /// nearest vertex's offset instead of their indices: the reference for the bits.
    fn distance_carrying_vectors(poly: &PolygonShape, xf: &Transform, p: Vec2) -> PointDistance {
        let local = xf.apply_inv(p);
        let mut max_distance = f32::MIN;
        let mut normal_for_max = local;
        for (&v, &n) in poly.vertices().iter().zip(poly.normals()) {
            let dot = n.dot(local - v);
            if dot > max_distance {
                max_distance = dot;
                normal_for_max = n;
            }
        }
        if max_distance > 0.0 {
            let mut min_distance = normal_for_max;
            let mut min_distance2 = max_distance * max_distance;
            for &v in poly.vertices() {
                let dv = local - v;
                let d2 = dv.length_squared();
                if min_distance2 > d2 {
                    min_distance = dv;
                    min_distance2 = d2;
                }
            }
            let (_, normal) = normalize(xf.q.apply(min_distance));
            PointDistance {
                distance: min_distance2.sqrt(),
                normal,
            }
        } else {
            PointDistance {
                distance: max_distance,
                normal: xf.q.apply(normal_for_max),
            }
        }
    }

    #[test]
    fn distance_equals_the_vector_carrying_loops_bit_for_bit() {
        // A fixed stream of points (a 32-bit LCG), inside, near and far from a thin box, a
        // triangle and an octagon, each turned and moved.
        let mut state = 12345u32;
        let mut next = move || {
            state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (state >> 8) as f32 / (1u32 << 24) as f32 * 2.0 - 1.0
        };
        let octagon: Vec<Vec2> = (0..8)
            .map(|i| Vec2::from_angle(i as f32 * std::f32::consts::FRAC_PI_4) * 0.3)
            .collect();
        let shapes = [
            PolygonShape::new_oriented_box(0.75, 0.02, Vec2::new(0.1, -0.2), 0.3).unwrap(),
            PolygonShape::new(&[Vec2::ZERO, Vec2::new(1.0, 0.1), Vec2::new(0.2, 0.9)]).unwrap(),
            PolygonShape::new(&octagon).unwrap(),
        ];
        let bits = |d: PointDistance| {
            (
                d.distance.to_bits(),
                d.normal.x.to_bits(),
                d.normal.y.to_bits(),
            )
        };
        for shape in &shapes {
            for _ in 0..2000 {
                let xf = Transform::new(Vec2::new(5.0 * next(), 5.0 * next()), 3.2 * next());
                let p = xf.p
                    + Vec2::new(next(), next()) * [0.05, 1.0, 3.0][(next().abs() * 2.99) as usize];
                let got = shape.compute_distance(&xf, p);
                let want = distance_carrying_vectors(shape, &xf, p);
                assert_eq!(bits(got), bits(want), "point {p}, transform {xf:?}");
            }
        }
    }

    #[test]
    fn ray_from_outside_hits_and_from_inside_misses() {
        let b = PolygonShape::new_box(0.5, 0.025).unwrap();
        let xf = Transform::IDENTITY;
        let hit = b.ray_cast(
            &RayCastInput {
                p1: Vec2::new(0.0, 1.0),
                p2: Vec2::new(0.0, -1.0),
                max_fraction: 1.0,
            },
            &xf,
        );
        let hit = hit.unwrap();
        assert!((hit.fraction - (1.0 - 0.025) / 2.0).abs() < 1e-6);
        assert!((hit.normal - Vec2::Y).length() < 1e-6);
        let inside = b.ray_cast(
            &RayCastInput {
                p1: Vec2::ZERO,
                p2: Vec2::new(0.0, -1.0),
                max_fraction: 1.0,
            },
            &xf,
        );
        assert!(inside.is_none());
    }
}
