//! GJK closest points between convex shapes (Box2D 2.3's `b2Distance`), with the simplex cache
//! that warm-starts repeated queries on the same pair (time of impact, sensors).

use crate::math::{cross, cross_sv, cross_vs, Transform};
use crate::settings::MAX_POLYGON_VERTICES;
use crate::shape::Shape;
use glam::Vec2;

/// Iteration cap of GJK (Box2D's `k_maxIters`).
const MAX_ITERS: usize = 20;

/// A convex point set plus a radius: the shape as GJK sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DistanceProxy {
    vertex_buf: [Vec2; MAX_POLYGON_VERTICES],
    count: usize,
    /// Skin or circle radius, m.
    pub radius: f32,
}

impl DistanceProxy {
    /// The proxy of a shape in its body frame (circle: its centre; edge: its two vertices).
    pub fn new(shape: &Shape) -> DistanceProxy {
        let mut vertex_buf = [Vec2::ZERO; MAX_POLYGON_VERTICES];
        let (count, radius) = match shape {
            Shape::Circle(c) => {
                vertex_buf[0] = c.center;
                (1, c.radius)
            }
            Shape::Polygon(p) => {
                vertex_buf[..p.count()].copy_from_slice(p.vertices());
                (p.count(), p.radius)
            }
            Shape::Edge(e) => {
                vertex_buf[0] = e.v1;
                vertex_buf[1] = e.v2;
                (2, e.radius)
            }
        };
        DistanceProxy {
            vertex_buf,
            count,
            radius,
        }
    }

    /// The vertices, body frame, m.
    #[inline]
    pub fn vertices(&self) -> &[Vec2] {
        &self.vertex_buf[..self.count]
    }

    /// Index of the vertex furthest along `d` (first one on ties, as Box2D).
    #[inline]
    pub fn support(&self, d: Vec2) -> usize {
        let mut best_index = 0;
        let mut best_value = self.vertex_buf[0].dot(d);
        for i in 1..self.count {
            let value = self.vertex_buf[i].dot(d);
            if value > best_value {
                best_index = i;
                best_value = value;
            }
        }
        best_index
    }

    /// Vertex `i`, body frame, m.
    #[inline]
    pub fn vertex(&self, i: usize) -> Vec2 {
        self.vertex_buf[i]
    }
}

/// The simplex of a previous query, to warm-start the next one on the same pair.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SimplexCache {
    /// Length or area of the cached simplex (to detect that it no longer fits).
    pub metric: f32,
    /// Vertices in the cache (0 = empty).
    pub count: usize,
    /// Vertex indices on shape A.
    pub index_a: [u8; 3],
    /// Vertex indices on shape B.
    pub index_b: [u8; 3],
}

/// A closest-points query.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DistanceInput {
    /// Shape A.
    pub proxy_a: DistanceProxy,
    /// Shape B.
    pub proxy_b: DistanceProxy,
    /// Body transform of A.
    pub transform_a: Transform,
    /// Body transform of B.
    pub transform_b: Transform,
    /// Measure between the rounded surfaces (true) or the cores (false).
    pub use_radii: bool,
}

/// Result of [`distance`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DistanceOutput {
    /// Closest point on A, world frame, m.
    pub point_a: Vec2,
    /// Closest point on B, world frame, m.
    pub point_b: Vec2,
    /// Distance between them, m (0 when overlapping).
    pub distance: f32,
    /// GJK iterations used.
    pub iterations: usize,
}

#[derive(Clone, Copy, Debug, Default)]
struct SimplexVertex {
    /// Support point on A, world frame.
    w_a: Vec2,
    /// Support point on B, world frame.
    w_b: Vec2,
    /// `w_b - w_a`.
    w: Vec2,
    /// Barycentric weight of the closest point.
    a: f32,
    index_a: usize,
    index_b: usize,
}

#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Simplex {
    v: [SimplexVertex; 3],
    count: usize,
}

impl Simplex {
    fn read_cache(
        cache: &SimplexCache,
        proxy_a: &DistanceProxy,
        xf_a: &Transform,
        proxy_b: &DistanceProxy,
        xf_b: &Transform,
    ) -> Simplex {
        let mut s = Simplex {
            count: cache.count,
            ..Simplex::default()
        };
        let make = |ia: usize, ib: usize, a: f32| {
            let w_a = xf_a.apply(proxy_a.vertex(ia));
            let w_b = xf_b.apply(proxy_b.vertex(ib));
            SimplexVertex {
                w_a,
                w_b,
                w: w_b - w_a,
                a,
                index_a: ia,
                index_b: ib,
            }
        };
        for i in 0..s.count {
            s.v[i] = make(cache.index_a[i] as usize, cache.index_b[i] as usize, 0.0);
        }
        // Flush the cache when the simplex changed shape too much since it was written.
        if s.count > 1 {
            let metric1 = cache.metric;
            let metric2 = s.metric();
            if metric2 < 0.5 * metric1 || 2.0 * metric1 < metric2 || metric2 < f32::EPSILON {
                s.count = 0;
            }
        }
        if s.count == 0 {
            s.v[0] = make(0, 0, 1.0);
            s.count = 1;
        }
        s
    }

    fn write_cache(&self, cache: &mut SimplexCache) {
        cache.metric = self.metric();
        cache.count = self.count;
        for i in 0..self.count {
            cache.index_a[i] = self.v[i].index_a as u8;
            cache.index_b[i] = self.v[i].index_b as u8;
        }
    }

    fn search_direction(&self) -> Vec2 {
        match self.count {
            1 => -self.v[0].w,
            2 => {
                let e12 = self.v[1].w - self.v[0].w;
                let sgn = cross(e12, -self.v[0].w);
                if sgn > 0.0 {
                    // Origin is left of e12.
                    cross_sv(1.0, e12)
                } else {
                    cross_vs(e12, 1.0)
                }
            }
            _ => Vec2::ZERO,
        }
    }

    fn witness_points(&self) -> (Vec2, Vec2) {
        let v = &self.v;
        match self.count {
            1 => (v[0].w_a, v[0].w_b),
            2 => (
                v[0].a * v[0].w_a + v[1].a * v[1].w_a,
                v[0].a * v[0].w_b + v[1].a * v[1].w_b,
            ),
            _ => {
                let p = v[0].a * v[0].w_a + v[1].a * v[1].w_a + v[2].a * v[2].w_a;
                (p, p)
            }
        }
    }

    fn metric(&self) -> f32 {
        let v = &self.v;
        match self.count {
            2 => v[0].w.distance(v[1].w),
            3 => cross(v[1].w - v[0].w, v[2].w - v[0].w),
            _ => 0.0,
        }
    }

    /// Closest point on the segment w1-w2 to the origin, by barycentric coordinates.
    fn solve2(&mut self) {
        let w1 = self.v[0].w;
        let w2 = self.v[1].w;
        let e12 = w2 - w1;
        // w1 region.
        let d12_2 = -w1.dot(e12);
        if d12_2 <= 0.0 {
            self.v[0].a = 1.0;
            self.count = 1;
            return;
        }
        // w2 region.
        let d12_1 = w2.dot(e12);
        if d12_1 <= 0.0 {
            self.v[1].a = 1.0;
            self.count = 1;
            self.v[0] = self.v[1];
            return;
        }
        let inv = 1.0 / (d12_1 + d12_2);
        self.v[0].a = d12_1 * inv;
        self.v[1].a = d12_2 * inv;
        self.count = 2;
    }

    /// Closest feature of the triangle w1-w2-w3 to the origin (Voronoi regions).
    fn solve3(&mut self) {
        let (w1, w2, w3) = (self.v[0].w, self.v[1].w, self.v[2].w);
        let e12 = w2 - w1;
        let d12_1 = w2.dot(e12);
        let d12_2 = -w1.dot(e12);
        let e13 = w3 - w1;
        let d13_1 = w3.dot(e13);
        let d13_2 = -w1.dot(e13);
        let e23 = w3 - w2;
        let d23_1 = w3.dot(e23);
        let d23_2 = -w2.dot(e23);
        let n123 = cross(e12, e13);
        let d123_1 = n123 * cross(w2, w3);
        let d123_2 = n123 * cross(w3, w1);
        let d123_3 = n123 * cross(w1, w2);

        if d12_2 <= 0.0 && d13_2 <= 0.0 {
            self.v[0].a = 1.0;
            self.count = 1;
            return;
        }
        if d12_1 > 0.0 && d12_2 > 0.0 && d123_3 <= 0.0 {
            let inv = 1.0 / (d12_1 + d12_2);
            self.v[0].a = d12_1 * inv;
            self.v[1].a = d12_2 * inv;
            self.count = 2;
            return;
        }
        if d13_1 > 0.0 && d13_2 > 0.0 && d123_2 <= 0.0 {
            let inv = 1.0 / (d13_1 + d13_2);
            self.v[0].a = d13_1 * inv;
            self.v[2].a = d13_2 * inv;
            self.count = 2;
            self.v[1] = self.v[2];
            return;
        }
        if d12_1 <= 0.0 && d23_2 <= 0.0 {
            self.v[1].a = 1.0;
            self.count = 1;
            self.v[0] = self.v[1];
            return;
        }
        if d13_1 <= 0.0 && d23_1 <= 0.0 {
            self.v[2].a = 1.0;
            self.count = 1;
            self.v[0] = self.v[2];
            return;
        }
        if d23_1 > 0.0 && d23_2 > 0.0 && d123_1 <= 0.0 {
            let inv = 1.0 / (d23_1 + d23_2);
            self.v[1].a = d23_1 * inv;
            self.v[2].a = d23_2 * inv;
            self.count = 2;
            self.v[0] = self.v[2];
            return;
        }
        // The origin is inside the triangle.
        let inv = 1.0 / (d123_1 + d123_2 + d123_3);
        self.v[0].a = d123_1 * inv;
        self.v[1].a = d123_2 * inv;
        self.v[2].a = d123_3 * inv;
        self.count = 3;
    }
}

/// Closest points of two convex shapes by GJK, warm-started from and written back to `cache`
/// (start with `SimplexCache::default()`). With `use_radii` the points lie on the rounded
/// surfaces and overlapping shapes report distance 0 at a common point.
pub fn distance(input: &DistanceInput, cache: &mut SimplexCache) -> DistanceOutput {
    let proxy_a = &input.proxy_a;
    let proxy_b = &input.proxy_b;
    let xf_a = &input.transform_a;
    let xf_b = &input.transform_b;

    let mut simplex = Simplex::read_cache(cache, proxy_a, xf_a, proxy_b, xf_b);

    // Vertices of the last simplex, to detect cycling.
    let mut save_a = [0usize; 3];
    let mut save_b = [0usize; 3];
    let mut iter = 0;
    while iter < MAX_ITERS {
        let save_count = simplex.count;
        for i in 0..save_count {
            save_a[i] = simplex.v[i].index_a;
            save_b[i] = simplex.v[i].index_b;
        }
        match simplex.count {
            2 => simplex.solve2(),
            3 => simplex.solve3(),
            _ => {}
        }
        // The origin is inside the Minkowski difference: overlap.
        if simplex.count == 3 {
            break;
        }
        let d = simplex.search_direction();
        // The origin is (numerically) on the simplex: overlap.
        if d.length_squared() < f32::EPSILON * f32::EPSILON {
            break;
        }
        let index_a = proxy_a.support(xf_a.q.apply_inv(-d));
        let index_b = proxy_b.support(xf_b.q.apply_inv(d));
        let w_a = xf_a.apply(proxy_a.vertex(index_a));
        let w_b = xf_b.apply(proxy_b.vertex(index_b));
        iter += 1;
        // A repeated support point means no more progress: converged.
        let duplicate = (0..save_count).any(|i| save_a[i] == index_a && save_b[i] == index_b);
        if duplicate {
            break;
        }
        simplex.v[simplex.count] = SimplexVertex {
            w_a,
            w_b,
            w: w_b - w_a,
            a: 0.0,
            index_a,
            index_b,
        };
        simplex.count += 1;
    }

    let (mut point_a, mut point_b) = simplex.witness_points();
    let mut dist = point_a.distance(point_b);
    simplex.write_cache(cache);

    if input.use_radii {
        let r_a = proxy_a.radius;
        let r_b = proxy_b.radius;
        if dist > r_a + r_b && dist > f32::EPSILON {
            // Shapes are still apart: move the witness points onto the surfaces.
            dist -= r_a + r_b;
            let normal = (point_b - point_a).normalize();
            point_a += r_a * normal;
            point_b -= r_b * normal;
        } else {
            let p = 0.5 * (point_a + point_b);
            point_a = p;
            point_b = p;
            dist = 0.0;
        }
    }
    DistanceOutput {
        point_a,
        point_b,
        distance: dist,
        iterations: iter,
    }
}
