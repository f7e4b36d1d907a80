//! Cheap proofs that a particle is clear of a fixture, so the body-contact search and
//! `SolveCollision` can skip Box2D's distance and ray-cast routines where their answer is
//! already known (no contact, no hit). Most particles a fixture's search box visits are
//! clear of it; the routines are exact calls on the shape, the tests a few vector
//! operations.
//!
//! Each test is conservative: it says "clear" only with a margin of about a hundred times the
//! rounding of the routines it stands for, so skipping them changes no result, bit for bit.
//! A polygon is tested against its face lines (the quantity Box2D's polygon
//! `ComputeDistance` returns is the largest signed distance to them, and a segment wholly
//! beyond one face line misses the polygon); a circle against its disc. Other shapes are
//! never "clear": their routines always run.

use glam::{Vec2, Vec4};
use shoal_rigid::{Shape, Transform};

/// Margin of the face-line test per metre of coordinates (relative to the body origin); the
/// routines' rounding is a few `f32::EPSILON` (1.2e-7) per metre.
const FACE_REL: f32 = 2e-5;
/// Least margin of the face-line test, m.
const FACE_ABS: f32 = 1e-5;
/// Margin of the disc test per metre of distance from the centre: larger than for faces,
/// because Box2D's circle ray cast takes a square root of a difference that cancels near
/// tangency (an error of about `sqrt(eps)` of the distance).
const DISC_REL: f32 = 2e-3;
/// Least margin of the disc test, m.
const DISC_ABS: f32 = 1e-3;
/// Rounding allowance per metre of absolute coordinates for the ray's end points (they are
/// computed in world coordinates, so rounding grows with them).
const ROUND_REL: f32 = 1e-5;
/// Allowance for the rounding of rotation components and for rotations that are not exactly
/// unit (both of the order of `f32::EPSILON`).
const ROT_SLACK: f32 = 1e-6;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    /// A polygon's face lines in world orientation, about the body origin: face `i` is
    /// `nx[i]·d.x + ny[i]·d.y - offset[i]` for `d = p - origin` (lanes past the vertex count
    /// repeat face 0, which leaves the maximum unchanged).
    Faces {
        origin: Vec2,
        nx: [Vec4; 2],
        ny: [Vec4; 2],
        offset: [Vec4; 2],
        /// More than four faces (the second lane group is used).
        wide: bool,
        /// Largest `|v.x| + |v.y|` of the vertices, body frame, m.
        extent: f32,
    },
    /// A circle: world centre and radius.
    Disc { center: Vec2, radius: f32 },
    /// Never clear.
    Unknown,
}

/// One fixture's clearance tests for one step (its body's transforms then).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Clearance {
    kind: Kind,
    /// The carried ray start of the first sub-step (`coupling::carried_start`) lies within
    /// `carry_const + carry_rate · |p - previous_origin|₁` of the particle at `p`.
    carry_const: f32,
    carry_rate: f32,
    previous_origin: Vec2,
}

impl Default for Clearance {
    fn default() -> Self {
        Clearance {
            kind: Kind::Unknown,
            carry_const: 0.0,
            carry_rate: 0.0,
            previous_origin: Vec2::ZERO,
        }
    }
}

fn l1(v: Vec2) -> f32 {
    v.x.abs() + v.y.abs()
}

impl Clearance {
    /// The tests for `shape` on a body now at `xf`, at `xf0` at the start of the previous rigid
    /// step, with centre of mass `world_center`.
    pub fn new(shape: &Shape, xf: &Transform, xf0: &Transform, world_center: Vec2) -> Clearance {
        let kind = match shape {
            Shape::Polygon(poly) => {
                let (vs, ns) = (poly.vertices(), poly.normals());
                let face = |i: usize| {
                    let j = if i < vs.len() { i } else { 0 };
                    (xf.q.apply(ns[j]), ns[j].dot(vs[j]))
                };
                let lanes = |first: usize| {
                    let f: [(Vec2, f32); 4] = std::array::from_fn(|l| face(first + l));
                    (
                        Vec4::new(f[0].0.x, f[1].0.x, f[2].0.x, f[3].0.x),
                        Vec4::new(f[0].0.y, f[1].0.y, f[2].0.y, f[3].0.y),
                        Vec4::new(f[0].1, f[1].1, f[2].1, f[3].1),
                    )
                };
                let (a, b) = (lanes(0), lanes(4));
                Kind::Faces {
                    origin: xf.p,
                    nx: [a.0, b.0],
                    ny: [a.1, b.1],
                    offset: [a.2, b.2],
                    wide: vs.len() > 4,
                    extent: vs.iter().map(|&v| l1(v)).fold(0.0, f32::max),
                }
            }
            Shape::Circle(c) => Kind::Disc {
                // As Box2D's circle routines compute it.
                center: xf.apply(c.center),
                radius: c.radius,
            },
            Shape::Edge(_) => Kind::Unknown,
        };
        // The rotation over the previous step, as a bound on `|q q0ᵀ - I|` (and `|q - q0|`).
        let turn = (xf.q.c - xf0.q.c).abs() + (xf.q.s - xf0.q.s).abs() + ROT_SLACK;
        let shift = l1(xf.p - xf0.p);
        let round = ROUND_REL * (1.0 + l1(xf.p) + l1(xf0.p));
        let (carry_const, carry_rate) = match shape {
            // Circles are re-rotated about the centre of mass: the start moves with the centre
            // of mass's offset from the origin, whatever the particle's.
            Shape::Circle(_) => (
                shift + turn * l1(world_center - xf.p) + round + ROUND_REL * l1(world_center),
                ROUND_REL,
            ),
            _ => (shift + round, turn + ROUND_REL),
        };
        Clearance {
            kind,
            carry_const,
            carry_rate,
            previous_origin: xf0.p,
        }
    }

    /// How far `p` is provably clear of the shape: beyond one of the polygon's face lines, or
    /// outside the circle's disc, less a margin for rounding; minus infinity for other shapes
    /// and for any NaN. When `gap < room(p)`, the shape's `compute_distance(p)` is at least
    /// `gap`, and no segment within `gap` of `p` meets the shape, so its `ray_cast` misses.
    #[inline]
    pub fn room(&self, p: Vec2) -> f32 {
        let room = match self.kind {
            Kind::Faces {
                origin,
                nx,
                ny,
                offset,
                wide,
                extent,
            } => {
                let d = p - origin;
                let margin = FACE_ABS + FACE_REL * (l1(d) + extent);
                let mut e = (nx[0] * d.x + ny[0] * d.y - offset[0]).max_element();
                if wide {
                    e = e.max((nx[1] * d.x + ny[1] * d.y - offset[1]).max_element());
                }
                e - margin
            }
            Kind::Disc { center, radius } => {
                let d = p - center;
                d.length() - radius - (DISC_ABS + DISC_REL * l1(d))
            }
            Kind::Unknown => f32::NEG_INFINITY,
        };
        // `max` drops a NaN operand: NaN becomes minus infinity, never clear.
        room.max(f32::NEG_INFINITY)
    }

    /// True only when `gap < room(p)` (see [`Clearance::room`]).
    #[inline]
    pub fn clear_of(&self, p: Vec2, gap: f32) -> bool {
        gap < self.room(p)
    }

    /// How far from the particle at `p` the first sub-step's carried ray start can lie
    /// (`coupling::carried_start`), with its rounding.
    #[inline]
    pub fn carry(&self, p: Vec2) -> f32 {
        self.carry_const + self.carry_rate * l1(p - self.previous_origin)
    }

    /// How far from `p` the ray `SolveCollision` casts for a particle at `p` moving at `v` can
    /// reach (`coupling::ray_step`): its end `p + dt v`, and on the first sub-step its start
    /// carried with the body ([`Clearance::carry`]).
    #[inline]
    pub fn ray_reach(&self, p: Vec2, v: Vec2, dt: f32, carried: bool) -> f32 {
        let start = if carried { self.carry(p) } else { 0.0 };
        ray_end_reach(p, v, dt) + start
    }
}

/// How far from `p` the end `p + dt v` of a particle's ray can lie, with its rounding (a NaN
/// velocity gives NaN, never clear).
#[inline]
pub(crate) fn ray_end_reach(p: Vec2, v: Vec2, dt: f32) -> f32 {
    dt * l1(v) + ROUND_REL * (1.0 + l1(p))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bodies::FluidBody;
    use crate::coupling::carried_start;
    use shoal_rigid::shape::RayCastInput;
    use shoal_rigid::{CircleShape, PolygonShape};

    /// SplitMix64: a fixed stream of cases, so a failure reproduces.
    struct Rng(u64);

    impl Rng {
        fn next(&mut self) -> u64 {
            self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^ (z >> 31)
        }
        /// Uniform in `[lo, hi)`.
        fn range(&mut self, lo: f32, hi: f32) -> f32 {
            lo + (hi - lo) * ((self.next() >> 40) as f32 / (1u64 << 24) as f32)
        }
        fn vec(&mut self, r: f32) -> Vec2 {
            Vec2::new(self.range(-r, r), self.range(-r, r))
        }
        fn pick(&mut self, n: usize) -> usize {
            (self.next() % n as u64) as usize
        }
    }

    /// A box, a convex polygon of up to eight vertices or a circle, of sizes from a scale's
    /// thickness to a tank wall.
    fn shape(rng: &mut Rng) -> Shape {
        let size = [0.005, 0.05, 0.75, 10.0][rng.pick(4)];
        match rng.pick(3) {
            0 => {
                let (hx, hy) = (rng.range(0.2, 1.0) * size, rng.range(0.2, 1.0) * size);
                let (c, a) = (rng.vec(size), rng.range(-3.2, 3.2));
                Shape::Polygon(PolygonShape::new_oriented_box(hx, hy, c, a).unwrap())
            }
            1 => loop {
                let n = 3 + rng.pick(6);
                let pts: Vec<Vec2> = (0..n).map(|_| rng.vec(size)).collect();
                if let Ok(p) = PolygonShape::new(&pts) {
                    break Shape::Polygon(p);
                }
            },
            _ => {
                Shape::Circle(CircleShape::new(rng.vec(size), rng.range(0.1, 1.0) * size).unwrap())
            }
        }
    }

    /// A body somewhere from the origin to a kilometre out, having moved a little (or not at
    /// all) over the previous step.
    fn body(rng: &mut Rng) -> FluidBody {
        let far = [0.0, 1.0, 30.0, 1000.0][rng.pick(4)];
        let transform = Transform::new(rng.vec(far), rng.range(-3.2, 3.2));
        let previous_transform = if rng.pick(4) == 0 {
            transform
        } else {
            let step = [1e-4, 3e-3, 0.05][rng.pick(3)];
            let angle = transform.q.s.atan2(transform.q.c);
            Transform::new(transform.p + rng.vec(step), angle + rng.range(-step, step))
        };
        FluidBody {
            key: 0,
            transform,
            previous_transform,
            world_center: transform.p + rng.vec(1.0),
            linear_velocity: Vec2::ZERO,
            angular_velocity: 0.0,
            inv_mass: 1.0,
            inv_inertia: 1.0,
        }
    }

    /// A point near the shape's boundary at about `gap` (within a ten-thousandth, so on the
    /// edge of the margins), or anywhere in its neighbourhood.
    fn point(rng: &mut Rng, shape: &Shape, xf: &Transform, gap: f32) -> Vec2 {
        let near = gap * (1.0 + rng.range(-1e-4, 1e-4));
        match shape {
            Shape::Polygon(p) if rng.pick(2) == 0 => {
                let i = rng.pick(p.count());
                let (v, n) = (p.vertices()[i], p.normals()[i]);
                let w = p.vertices()[(i + 1) % p.count()];
                let along = v + rng.range(-0.2, 1.2) * (w - v);
                xf.apply(along + near * n)
            }
            Shape::Circle(c) if rng.pick(2) == 0 => {
                let a = rng.range(-3.2, 3.2);
                xf.apply(c.center) + (c.radius + near) * Vec2::new(a.cos(), a.sin())
            }
            _ => {
                let b = shape.compute_aabb(xf);
                let r = 2.0 * gap;
                let lo = b.lower - Vec2::splat(r);
                let hi = b.upper + Vec2::splat(r);
                Vec2::new(rng.range(lo.x, hi.x), rng.range(lo.y, hi.y))
            }
        }
    }

    #[test]
    fn clear_points_are_out_of_contact_range() {
        let mut rng = Rng(1);
        let (mut clear, mut total) = (0usize, 0usize);
        for _ in 0..4000 {
            let s = shape(&mut rng);
            let b = body(&mut rng);
            let c = Clearance::new(&s, &b.transform, &b.previous_transform, b.world_center);
            for _ in 0..50 {
                let any = rng.range(0.001, 1.0);
                let gap = [0.25, any][rng.pick(2)];
                let p = point(&mut rng, &s, &b.transform, gap);
                total += 1;
                if c.clear_of(p, gap) {
                    clear += 1;
                    let d = s.compute_distance(&b.transform, p).distance;
                    assert!(
                        d >= gap,
                        "{s:?} at {:?}: {p} is clear of {gap}, distance {d}",
                        b.transform
                    );
                }
            }
        }
        // Not vacuous: a good share of the points (a third are drawn anywhere nearby) is clear.
        assert!(clear * 5 > total, "{clear} of {total} clear");
    }

    #[test]
    fn rays_from_clear_points_miss() {
        let mut rng = Rng(2);
        let (mut clear, mut total) = (0usize, 0usize);
        let dt = 1e-3;
        for _ in 0..4000 {
            let s = shape(&mut rng);
            let b = body(&mut rng);
            let c = Clearance::new(&s, &b.transform, &b.previous_transform, b.world_center);
            for _ in 0..50 {
                // Steps up to liquidfun's velocity limit (a diameter per step).
                let speed = [0.01, 1.0, 250.0][rng.pick(3)];
                let v = rng.vec(speed);
                let carried = rng.pick(2) == 0;
                let reach = c.ray_reach(Vec2::ZERO, v, dt, false);
                let at = reach * rng.range(0.5, 3.0);
                let p = point(&mut rng, &s, &b.transform, at);
                let reach = c.ray_reach(p, v, dt, carried);
                total += 1;
                // Either form of the test (per fixture, `coupling::NearPass::collide`; per
                // particle against the marked room, `NearPass::clear`).
                let carry = if carried { c.carry(p) } else { 0.0 };
                let marked = ray_end_reach(p, v, dt) < (c.room(p) - carry).max(f32::NEG_INFINITY);
                if !(c.clear_of(p, reach) || marked) {
                    continue;
                }
                clear += 1;
                let p1 = if carried { carried_start(&s, &b, p) } else { p };
                let input = RayCastInput {
                    p1,
                    p2: p + dt * v,
                    max_fraction: 1.0,
                };
                let hit = s.ray_cast(&input, &b.transform);
                assert!(
                    hit.is_none(),
                    "{s:?} at {:?}: ray {input:?} from clear {p} hit {hit:?}",
                    b.transform
                );
            }
        }
        assert!(clear * 5 > total, "{clear} of {total} clear");
    }

    #[test]
    fn tight_for_boxes_and_circles() {
        // A box face and a circle: 1 mm beyond the gap is clear, 1 mm short of it is not.
        let xf = Transform::new(Vec2::new(12.0, -7.0), 0.7);
        let boxed = Shape::Polygon(
            PolygonShape::new_oriented_box(0.75, 0.025, Vec2::new(0.7, 0.0), 0.0).unwrap(),
        );
        let c = Clearance::new(&boxed, &xf, &xf, xf.p);
        let face = |h: f32| xf.apply(Vec2::new(0.3, 0.025 + h));
        assert!(c.clear_of(face(0.251), 0.25));
        assert!(!c.clear_of(face(0.249), 0.25));
        let disc = Shape::Circle(CircleShape::new(Vec2::ZERO, 0.005).unwrap());
        let c = Clearance::new(&disc, &xf, &xf, xf.p);
        let at = |h: f32| xf.p + Vec2::new(0.0, 0.005 + h);
        assert!(c.clear_of(at(0.253), 0.25));
        assert!(!c.clear_of(at(0.249), 0.25));
        assert!(!c.clear_of(Vec2::NAN, 0.25));
        assert!(!c.clear_of(at(1.0), f32::NAN));
    }
}
