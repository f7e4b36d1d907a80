//! Time of impact (Box2D 2.3's `b2TimeOfImpact`): conservative advancement driven by
//! separation functions built from the GJK simplex, with a mixed bisection/secant root finder.
//! Used by continuous collision to stop fast bodies from tunnelling.

use super::distance::{distance, DistanceInput, DistanceProxy, SimplexCache};
use crate::math::{cross_vs, normalize, Rot, Transform};
use crate::settings::{LINEAR_SLOP, MAX_POLYGON_VERTICES};
use glam::Vec2;

/// Motion of a body over a step, for time of impact (Box2D's `b2Sweep`): the centre of mass
/// and the angle move linearly from (`c0`, `a0`) at `alpha0` to (`c`, `a`) at 1.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sweep {
    /// Centre of mass in the body frame, m.
    pub local_center: Vec2,
    /// Centre of mass at `alpha0`, world frame, m.
    pub c0: Vec2,
    /// Centre of mass at the end of the step, world frame, m.
    pub c: Vec2,
    /// Angle at `alpha0`, rad.
    pub a0: f32,
    /// Angle at the end of the step, rad.
    pub a: f32,
    /// Fraction of the step already done at (`c0`, `a0`), in [0, 1).
    pub alpha0: f32,
}

impl Sweep {
    /// Body transform at fraction `beta` in [0, 1] of the sweep's interval.
    pub fn transform(&self, beta: f32) -> Transform {
        let center = (1.0 - beta) * self.c0 + beta * self.c;
        let angle = (1.0 - beta) * self.a0 + beta * self.a;
        let q = Rot::new(angle);
        Transform {
            p: center - q.apply(self.local_center),
            q,
        }
    }

    /// Moves the start of the sweep forward to `alpha` (Box2D's `Advance`).
    pub fn advance(&mut self, alpha: f32) {
        debug_assert!(self.alpha0 < 1.0);
        let beta = (alpha - self.alpha0) / (1.0 - self.alpha0);
        self.c0 += beta * (self.c - self.c0);
        self.a0 += beta * (self.a - self.a0);
        self.alpha0 = alpha;
    }

    /// Wraps the angles so `a0` lies in [0, 2 pi) (keeps the interpolation accurate).
    pub fn normalize(&mut self) {
        let two_pi = 2.0 * std::f32::consts::PI;
        let d = two_pi * (self.a0 / two_pi).floor();
        self.a0 -= d;
        self.a -= d;
    }
}

/// A time-of-impact query.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ToiInput {
    /// Shape A.
    pub proxy_a: DistanceProxy,
    /// Shape B.
    pub proxy_b: DistanceProxy,
    /// Motion of A.
    pub sweep_a: Sweep,
    /// Motion of B.
    pub sweep_b: Sweep,
    /// End of the interval searched, as a sweep fraction (usually 1).
    pub t_max: f32,
}

/// How a time-of-impact query ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ToiState {
    /// Not computed.
    Unknown,
    /// The root finder did not converge (t is the last safe time).
    Failed,
    /// The cores already overlap at the start.
    Overlapped,
    /// The shapes come within the target separation at `t`.
    Touching,
    /// They stay apart over the whole interval.
    Separated,
}

/// Result of [`time_of_impact`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ToiOutput {
    /// Outcome.
    pub state: ToiState,
    /// Sweep fraction of the impact (or `t_max` when separated).
    pub t: f32,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum SepKind {
    Points,
    FaceA,
    FaceB,
}

/// Separation of the two shapes along an axis fixed by the GJK simplex, as a function of t.
struct SeparationFunction<'a> {
    proxy_a: &'a DistanceProxy,
    proxy_b: &'a DistanceProxy,
    sweep_a: Sweep,
    sweep_b: Sweep,
    kind: SepKind,
    /// Face midpoint in the face body's frame (face kinds).
    local_point: Vec2,
    /// World axis (points) or face normal in the face body's frame.
    axis: Vec2,
}

impl<'a> SeparationFunction<'a> {
    /// Builds the function from the cached simplex at time `t1`.
    fn new(
        cache: &SimplexCache,
        proxy_a: &'a DistanceProxy,
        sweep_a: Sweep,
        proxy_b: &'a DistanceProxy,
        sweep_b: Sweep,
        t1: f32,
    ) -> Self {
        let xf_a = sweep_a.transform(t1);
        let xf_b = sweep_b.transform(t1);
        let mut f = SeparationFunction {
            proxy_a,
            proxy_b,
            sweep_a,
            sweep_b,
            kind: SepKind::Points,
            local_point: Vec2::ZERO,
            axis: Vec2::ZERO,
        };
        let ia = |k: usize| cache.index_a[k] as usize;
        let ib = |k: usize| cache.index_b[k] as usize;
        if cache.count == 1 {
            let point_a = xf_a.apply(proxy_a.vertex(ia(0)));
            let point_b = xf_b.apply(proxy_b.vertex(ib(0)));
            f.axis = normalize(point_b - point_a).1;
        } else if ia(0) == ia(1) {
            // Two points on B and one on A: B's face.
            f.kind = SepKind::FaceB;
            let b1 = proxy_b.vertex(ib(0));
            let b2 = proxy_b.vertex(ib(1));
            f.axis = normalize(cross_vs(b2 - b1, 1.0)).1;
            let normal = xf_b.q.apply(f.axis);
            f.local_point = 0.5 * (b1 + b2);
            let point_b = xf_b.apply(f.local_point);
            let point_a = xf_a.apply(proxy_a.vertex(ia(0)));
            if (point_a - point_b).dot(normal) < 0.0 {
                f.axis = -f.axis;
            }
        } else {
            // Two points on A and one or two on B: A's face.
            f.kind = SepKind::FaceA;
            let a1 = proxy_a.vertex(ia(0));
            let a2 = proxy_a.vertex(ia(1));
            f.axis = normalize(cross_vs(a2 - a1, 1.0)).1;
            let normal = xf_a.q.apply(f.axis);
            f.local_point = 0.5 * (a1 + a2);
            let point_a = xf_a.apply(f.local_point);
            let point_b = xf_b.apply(proxy_b.vertex(ib(0)));
            if (point_b - point_a).dot(normal) < 0.0 {
                f.axis = -f.axis;
            }
        }
        f
    }

    /// The deepest points along the axis at time t, and their separation, m.
    fn find_min_separation(&self, t: f32) -> (usize, usize, f32) {
        let xf_a = self.sweep_a.transform(t);
        let xf_b = self.sweep_b.transform(t);
        match self.kind {
            SepKind::Points => {
                let index_a = self.proxy_a.support(xf_a.q.apply_inv(self.axis));
                let index_b = self.proxy_b.support(xf_b.q.apply_inv(-self.axis));
                (
                    index_a,
                    index_b,
                    self.evaluate_at(&xf_a, &xf_b, index_a, index_b),
                )
            }
            SepKind::FaceA => {
                let normal = xf_a.q.apply(self.axis);
                let index_b = self.proxy_b.support(xf_b.q.apply_inv(-normal));
                (
                    usize::MAX,
                    index_b,
                    self.evaluate_at(&xf_a, &xf_b, 0, index_b),
                )
            }
            SepKind::FaceB => {
                let normal = xf_b.q.apply(self.axis);
                let index_a = self.proxy_a.support(xf_a.q.apply_inv(-normal));
                (
                    index_a,
                    usize::MAX,
                    self.evaluate_at(&xf_a, &xf_b, index_a, 0),
                )
            }
        }
    }

    /// Separation of the given support points at time t, m.
    fn evaluate(&self, index_a: usize, index_b: usize, t: f32) -> f32 {
        let xf_a = self.sweep_a.transform(t);
        let xf_b = self.sweep_b.transform(t);
        self.evaluate_at(&xf_a, &xf_b, index_a, index_b)
    }

    fn evaluate_at(&self, xf_a: &Transform, xf_b: &Transform, ia: usize, ib: usize) -> f32 {
        match self.kind {
            SepKind::Points => {
                let point_a = xf_a.apply(self.proxy_a.vertex(ia));
                let point_b = xf_b.apply(self.proxy_b.vertex(ib));
                (point_b - point_a).dot(self.axis)
            }
            SepKind::FaceA => {
                let normal = xf_a.q.apply(self.axis);
                let point_a = xf_a.apply(self.local_point);
                let point_b = xf_b.apply(self.proxy_b.vertex(ib));
                (point_b - point_a).dot(normal)
            }
            SepKind::FaceB => {
                let normal = xf_b.q.apply(self.axis);
                let point_b = xf_b.apply(self.local_point);
                let point_a = xf_a.apply(self.proxy_a.vertex(ia));
                (point_a - point_b).dot(normal)
            }
        }
    }
}

/// Outer iterations of conservative advancement.
const MAX_ITERATIONS: usize = 20;
/// Iterations of the 1D root finder.
const MAX_ROOT_ITERATIONS: usize = 50;

/// First time in `[0, t_max]` at which the cores of the two swept shapes come within
/// `target = max(LINEAR_SLOP, r_a + r_b - 3 LINEAR_SLOP)` of each other (to within a quarter
/// of the linear slop), so the contact solver finds them touching but not overlapping.
pub fn time_of_impact(input: &ToiInput) -> ToiOutput {
    let mut output = ToiOutput {
        state: ToiState::Unknown,
        t: input.t_max,
    };
    let proxy_a = &input.proxy_a;
    let proxy_b = &input.proxy_b;
    let mut sweep_a = input.sweep_a;
    let mut sweep_b = input.sweep_b;
    // Large rotations make the root finder hard; wrap the angles.
    sweep_a.normalize();
    sweep_b.normalize();
    let t_max = input.t_max;

    let total_radius = proxy_a.radius + proxy_b.radius;
    let target = LINEAR_SLOP.max(total_radius - 3.0 * LINEAR_SLOP);
    let tolerance = 0.25 * LINEAR_SLOP;

    let mut t1 = 0.0;
    let mut cache = SimplexCache::default();
    let mut distance_input = DistanceInput {
        proxy_a: *proxy_a,
        proxy_b: *proxy_b,
        transform_a: Transform::IDENTITY,
        transform_b: Transform::IDENTITY,
        use_radii: false,
    };

    // Advance t1 until the shapes touch, or prove they never do.
    let mut iter = 0;
    loop {
        distance_input.transform_a = sweep_a.transform(t1);
        distance_input.transform_b = sweep_b.transform(t1);
        let d = distance(&distance_input, &mut cache);

        // The cores overlap: give up (continuous collision cannot help).
        if d.distance <= 0.0 {
            return ToiOutput {
                state: ToiState::Overlapped,
                t: 0.0,
            };
        }
        if d.distance < target + tolerance {
            return ToiOutput {
                state: ToiState::Touching,
                t: t1,
            };
        }

        let fcn = SeparationFunction::new(&cache, proxy_a, sweep_a, proxy_b, sweep_b, t1);

        // Resolve the deepest points along the separating axis; a polygon may need one pass
        // per vertex as the deepest point changes.
        let mut t2 = t_max;
        let mut done = false;
        for _ in 0..MAX_POLYGON_VERTICES {
            let (index_a, index_b, mut s2) = fcn.find_min_separation(t2);

            // Still apart at t2 along this axis: separated for the whole interval.
            if s2 > target + tolerance {
                output = ToiOutput {
                    state: ToiState::Separated,
                    t: t_max,
                };
                done = true;
                break;
            }
            // Within tolerance at t2: advance the sweeps to t2.
            if s2 > target - tolerance {
                t1 = t2;
                break;
            }
            let mut s1 = fcn.evaluate(index_a, index_b, t1);
            // Overlapping at t1 along this axis (should not happen): stop at t1.
            if s1 < target - tolerance {
                output = ToiOutput {
                    state: ToiState::Failed,
                    t: t1,
                };
                done = true;
                break;
            }
            if s1 <= target + tolerance {
                output = ToiOutput {
                    state: ToiState::Touching,
                    t: t1,
                };
                done = true;
                break;
            }

            // Root of s(t) = target in [t1, t2], alternating secant and bisection steps.
            let (mut a1, mut a2) = (t1, t2);
            for root_iter in 0..MAX_ROOT_ITERATIONS {
                let t = if root_iter & 1 == 1 {
                    a1 + (target - s1) * (a2 - a1) / (s2 - s1)
                } else {
                    0.5 * (a1 + a2)
                };
                let s = fcn.evaluate(index_a, index_b, t);
                if (s - target).abs() < tolerance {
                    t2 = t;
                    break;
                }
                if s > target {
                    a1 = t;
                    s1 = s;
                } else {
                    a2 = t;
                    s2 = s;
                }
            }
        }

        iter += 1;
        if done {
            return output;
        }
        if iter == MAX_ITERATIONS {
            // Root finder got stuck; report the last safe time.
            return ToiOutput {
                state: ToiState::Failed,
                t: t1,
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shape::{CircleShape, PolygonShape, Shape};

    fn still(p: Vec2) -> Sweep {
        Sweep {
            c0: p,
            c: p,
            ..Sweep::default()
        }
    }

    fn core_distance(input: &ToiInput, t: f32) -> f32 {
        let di = DistanceInput {
            proxy_a: input.proxy_a,
            proxy_b: input.proxy_b,
            transform_a: input.sweep_a.transform(t),
            transform_b: input.sweep_b.transform(t),
            use_radii: false,
        };
        distance(&di, &mut SimplexCache::default()).distance
    }

    fn wall() -> DistanceProxy {
        DistanceProxy::new(&Shape::Polygon(PolygonShape::new_box(0.05, 2.0).unwrap()))
    }

    #[test]
    fn fast_circle_stops_at_thin_wall() {
        // A 0.1 m ball crossing 10 m in one step through a 0.1 m thick wall at x = 0.
        let ball = DistanceProxy::new(&Shape::Circle(CircleShape::new(Vec2::ZERO, 0.1).unwrap()));
        let input = ToiInput {
            proxy_a: wall(),
            proxy_b: ball,
            sweep_a: still(Vec2::ZERO),
            sweep_b: Sweep {
                c0: Vec2::new(-5.0, 0.3),
                c: Vec2::new(5.0, 0.3),
                ..Sweep::default()
            },
            t_max: 1.0,
        };
        let out = time_of_impact(&input);
        assert_eq!(out.state, ToiState::Touching);
        // Target core gap = 0.1 + 0.01 - 0.015 = 0.095 m: the centre stops at x = -0.145,
        // t = 4.855 / 10. The gap tolerance 0.00125 m is 0.000125 of the 10 m sweep.
        assert!((out.t - 0.4855).abs() < 1.3e-4, "t = {}", out.t);
        assert!((core_distance(&input, out.t) - 0.095).abs() <= 0.00125);
    }

    #[test]
    fn spinning_box_hits_wall_at_target_gap() {
        let stick =
            DistanceProxy::new(&Shape::Polygon(PolygonShape::new_box(0.75, 0.025).unwrap()));
        let input = ToiInput {
            proxy_a: wall(),
            proxy_b: stick,
            sweep_a: still(Vec2::ZERO),
            sweep_b: Sweep {
                c0: Vec2::new(-3.0, 0.0),
                c: Vec2::new(3.0, 0.5),
                a0: 0.3,
                a: 4.0,
                ..Sweep::default()
            },
            t_max: 1.0,
        };
        let out = time_of_impact(&input);
        assert_eq!(out.state, ToiState::Touching);
        // Target gap = max(0.005, 0.02 - 0.015) = 0.005 m, met to the 0.00125 m tolerance.
        let gap = core_distance(&input, out.t);
        assert!((gap - 0.005).abs() <= 0.00125, "gap {gap} at t {}", out.t);
        // Conservative: no earlier time on a fine grid is closer than the target.
        for k in 0..200 {
            let t = out.t * k as f32 / 200.0;
            assert!(
                core_distance(&input, t) > 0.005 - 0.00125,
                "closer at t = {t}"
            );
        }
    }

    #[test]
    fn separated_and_overlapped() {
        let ball = DistanceProxy::new(&Shape::Circle(CircleShape::new(Vec2::ZERO, 0.1).unwrap()));
        let mut input = ToiInput {
            proxy_a: wall(),
            proxy_b: ball,
            sweep_a: still(Vec2::ZERO),
            sweep_b: Sweep {
                c0: Vec2::new(-5.0, 3.0),
                c: Vec2::new(5.0, 3.0),
                ..Sweep::default()
            },
            t_max: 1.0,
        };
        // Passes 0.9 m above the wall's top.
        let out = time_of_impact(&input);
        assert_eq!(
            out,
            ToiOutput {
                state: ToiState::Separated,
                t: 1.0
            }
        );
        input.sweep_b = still(Vec2::new(0.0, 0.5));
        assert_eq!(time_of_impact(&input).state, ToiState::Overlapped);
    }

    #[test]
    fn sweep_transform_and_advance() {
        let mut s = Sweep {
            local_center: Vec2::new(0.5, 0.0),
            c0: Vec2::ZERO,
            c: Vec2::new(2.0, 0.0),
            a0: 0.0,
            a: std::f32::consts::PI,
            alpha0: 0.0,
        };
        let xf = s.transform(0.5);
        // Half way: centre at (1, 0), turned 90 degrees, origin 0.5 m below the centre.
        assert!((xf.apply(Vec2::new(0.5, 0.0)) - Vec2::new(1.0, 0.0)).length() < 1e-6);
        assert!((xf.p - Vec2::new(1.0, -0.5)).length() < 1e-6);
        s.advance(0.5);
        assert!((s.c0 - Vec2::new(1.0, 0.0)).length() < 1e-6);
        assert!((s.transform(0.0).p - xf.p).length() < 1e-6);
    }
}
