//! Sequential-impulse contact solver (Box2D 2.3's `b2ContactSolver`): friction then normal
//! impulses per contact, a 2-point block LCP for two-point manifolds, accumulated impulses
//! warm-started across steps, and non-linear Gauss–Seidel position correction.
//!
//! Operation order follows Box2D so float results match it step for step.

use super::arena::Arena;
use super::contact::Contact;
use crate::body::Body;
use crate::collision::{ManifoldType, WorldManifold};
use crate::fixture::Fixture;
use crate::math::{cross, cross_sv, cross_vs, normalize, Mat22, Rot, Transform};
use crate::settings::{
    BAUMGARTE, LINEAR_SLOP, MAX_LINEAR_CORRECTION, MAX_MANIFOLD_POINTS, TOI_BAUMGARTE,
    VELOCITY_THRESHOLD,
};
use crate::solver_data::{Position, TimeStep, Velocity};
use glam::Vec2;

/// Largest condition number of the 2-point block matrix before falling back to one point.
const MAX_CONDITION_NUMBER: f32 = 1000.0;

#[derive(Clone, Copy, Debug, Default)]
struct VelocityPoint {
    r_a: Vec2,
    r_b: Vec2,
    normal_impulse: f32,
    tangent_impulse: f32,
    normal_mass: f32,
    tangent_mass: f32,
    velocity_bias: f32,
}

#[derive(Clone, Copy, Debug, Default)]
struct VelocityConstraint {
    points: [VelocityPoint; MAX_MANIFOLD_POINTS],
    normal: Vec2,
    normal_mass: Mat22,
    k: Mat22,
    index_a: usize,
    index_b: usize,
    inv_mass_a: f32,
    inv_mass_b: f32,
    inv_i_a: f32,
    inv_i_b: f32,
    friction: f32,
    restitution: f32,
    tangent_speed: f32,
    /// May drop to 1 when the block matrix is ill-conditioned.
    point_count: usize,
    contact: u32,
}

#[derive(Clone, Copy, Debug, Default)]
struct PositionConstraint {
    local_points: [Vec2; MAX_MANIFOLD_POINTS],
    local_normal: Vec2,
    local_point: Vec2,
    index_a: usize,
    index_b: usize,
    inv_mass_a: f32,
    inv_mass_b: f32,
    local_center_a: Vec2,
    local_center_b: Vec2,
    inv_i_a: f32,
    inv_i_b: f32,
    kind: ManifoldType,
    radius_a: f32,
    radius_b: f32,
    point_count: usize,
}

/// Constraint buffers, kept between steps so steady-state steps do not allocate.
#[derive(Default)]
pub(crate) struct ContactSolver {
    velocity: Vec<VelocityConstraint>,
    position: Vec<PositionConstraint>,
}

/// Transform of a body origin from its solver position (centre of mass and angle).
#[inline]
fn origin_transform(p: &Position, local_center: Vec2) -> Transform {
    let q = Rot::new(p.a);
    Transform {
        p: p.c - q.apply(local_center),
        q,
    }
}

impl ContactSolver {
    /// Box2D's `b2ContactSolver` constructor: copy what the solver needs of each touching
    /// contact in `island` (bodies' `island_index` must be set) and seed warm-start impulses.
    pub fn init(
        &mut self,
        step: &TimeStep,
        island: &[u32],
        contacts: &Arena<Contact>,
        bodies: &Arena<Body>,
        fixtures: &Arena<Fixture>,
    ) {
        self.velocity.clear();
        self.position.clear();
        for &id in island {
            let c = &contacts[id];
            let (ba, bb) = (&bodies[c.body_a.0], &bodies[c.body_b.0]);
            let m = &c.manifold;
            let mut vc = VelocityConstraint {
                friction: c.friction,
                restitution: c.restitution,
                tangent_speed: c.tangent_speed,
                index_a: ba.island_index,
                index_b: bb.island_index,
                inv_mass_a: ba.inv_mass,
                inv_mass_b: bb.inv_mass,
                inv_i_a: ba.inv_inertia,
                inv_i_b: bb.inv_inertia,
                contact: id,
                point_count: m.point_count,
                ..VelocityConstraint::default()
            };
            let mut pc = PositionConstraint {
                index_a: ba.island_index,
                index_b: bb.island_index,
                inv_mass_a: ba.inv_mass,
                inv_mass_b: bb.inv_mass,
                local_center_a: ba.sweep.local_center,
                local_center_b: bb.sweep.local_center,
                inv_i_a: ba.inv_inertia,
                inv_i_b: bb.inv_inertia,
                local_normal: m.local_normal,
                local_point: m.local_point,
                point_count: m.point_count,
                radius_a: fixtures[c.fixture_a.0].shape.radius(),
                radius_b: fixtures[c.fixture_b.0].shape.radius(),
                kind: m.kind,
                ..PositionConstraint::default()
            };
            for j in 0..m.point_count {
                let cp = &m.points[j];
                let vcp = &mut vc.points[j];
                if step.warm_starting {
                    vcp.normal_impulse = step.dt_ratio * cp.normal_impulse;
                    vcp.tangent_impulse = step.dt_ratio * cp.tangent_impulse;
                }
                pc.local_points[j] = cp.local_point;
            }
            self.velocity.push(vc);
            self.position.push(pc);
        }
    }

    /// Box2D's `InitializeVelocityConstraints`: world-frame anchors, effective masses,
    /// restitution bias and the block matrix.
    pub fn initialize_velocity_constraints(
        &mut self,
        positions: &[Position],
        velocities: &[Velocity],
        contacts: &Arena<Contact>,
    ) {
        for (vc, pc) in self.velocity.iter_mut().zip(&self.position) {
            let manifold = &contacts[vc.contact].manifold;
            let (ia, ib) = (vc.index_a, vc.index_b);
            let (m_a, m_b, i_a, i_b) = (vc.inv_mass_a, vc.inv_mass_b, vc.inv_i_a, vc.inv_i_b);
            let (c_a, c_b) = (positions[ia].c, positions[ib].c);
            let (v_a, w_a) = (velocities[ia].v, velocities[ia].w);
            let (v_b, w_b) = (velocities[ib].v, velocities[ib].w);
            let xf_a = origin_transform(&positions[ia], pc.local_center_a);
            let xf_b = origin_transform(&positions[ib], pc.local_center_b);
            let wm = WorldManifold::new(manifold, &xf_a, pc.radius_a, &xf_b, pc.radius_b);
            vc.normal = wm.normal;
            let tangent = cross_vs(vc.normal, 1.0);
            for j in 0..vc.point_count {
                let vcp = &mut vc.points[j];
                vcp.r_a = wm.points[j] - c_a;
                vcp.r_b = wm.points[j] - c_b;
                let rn_a = cross(vcp.r_a, vc.normal);
                let rn_b = cross(vcp.r_b, vc.normal);
                let k_normal = m_a + m_b + i_a * rn_a * rn_a + i_b * rn_b * rn_b;
                vcp.normal_mass = if k_normal > 0.0 { 1.0 / k_normal } else { 0.0 };
                let rt_a = cross(vcp.r_a, tangent);
                let rt_b = cross(vcp.r_b, tangent);
                let k_tangent = m_a + m_b + i_a * rt_a * rt_a + i_b * rt_b * rt_b;
                vcp.tangent_mass = if k_tangent > 0.0 {
                    1.0 / k_tangent
                } else {
                    0.0
                };
                vcp.velocity_bias = 0.0;
                let v_rel = vc
                    .normal
                    .dot(v_b + cross_sv(w_b, vcp.r_b) - v_a - cross_sv(w_a, vcp.r_a));
                if v_rel < -VELOCITY_THRESHOLD {
                    vcp.velocity_bias = -vc.restitution * v_rel;
                }
            }
            if vc.point_count == 2 {
                let (p1, p2) = (&vc.points[0], &vc.points[1]);
                let rn1_a = cross(p1.r_a, vc.normal);
                let rn1_b = cross(p1.r_b, vc.normal);
                let rn2_a = cross(p2.r_a, vc.normal);
                let rn2_b = cross(p2.r_b, vc.normal);
                let k11 = m_a + m_b + i_a * rn1_a * rn1_a + i_b * rn1_b * rn1_b;
                let k22 = m_a + m_b + i_a * rn2_a * rn2_a + i_b * rn2_b * rn2_b;
                let k12 = m_a + m_b + i_a * rn1_a * rn2_a + i_b * rn1_b * rn2_b;
                if k11 * k11 < MAX_CONDITION_NUMBER * (k11 * k22 - k12 * k12) {
                    vc.k = Mat22 {
                        ex: Vec2::new(k11, k12),
                        ey: Vec2::new(k12, k22),
                    };
                    vc.normal_mass = vc.k.inverse();
                } else {
                    // Nearly redundant points: solve only the first.
                    vc.point_count = 1;
                }
            }
        }
    }

    /// Applies the seeded impulses.
    pub fn warm_start(&self, velocities: &mut [Velocity]) {
        for vc in &self.velocity {
            let (ia, ib) = (vc.index_a, vc.index_b);
            let (m_a, m_b, i_a, i_b) = (vc.inv_mass_a, vc.inv_mass_b, vc.inv_i_a, vc.inv_i_b);
            let (mut v_a, mut w_a) = (velocities[ia].v, velocities[ia].w);
            let (mut v_b, mut w_b) = (velocities[ib].v, velocities[ib].w);
            let normal = vc.normal;
            let tangent = cross_vs(normal, 1.0);
            for vcp in &vc.points[..vc.point_count] {
                let p = vcp.normal_impulse * normal + vcp.tangent_impulse * tangent;
                w_a -= i_a * cross(vcp.r_a, p);
                v_a -= m_a * p;
                w_b += i_b * cross(vcp.r_b, p);
                v_b += m_b * p;
            }
            velocities[ia] = Velocity { v: v_a, w: w_a };
            velocities[ib] = Velocity { v: v_b, w: w_b };
        }
    }

    /// One velocity iteration over all contacts.
    pub fn solve_velocity_constraints(&mut self, velocities: &mut [Velocity]) {
        for vc in self.velocity.iter_mut() {
            let (ia, ib) = (vc.index_a, vc.index_b);
            let (m_a, m_b, i_a, i_b) = (vc.inv_mass_a, vc.inv_mass_b, vc.inv_i_a, vc.inv_i_b);
            let (mut v_a, mut w_a) = (velocities[ia].v, velocities[ia].w);
            let (mut v_b, mut w_b) = (velocities[ib].v, velocities[ib].w);
            let normal = vc.normal;
            let tangent = cross_vs(normal, 1.0);
            let friction = vc.friction;

            // Friction first, so the normal constraint (more important) is solved last.
            for vcp in vc.points[..vc.point_count].iter_mut() {
                let dv = v_b + cross_sv(w_b, vcp.r_b) - v_a - cross_sv(w_a, vcp.r_a);
                let vt = dv.dot(tangent) - vc.tangent_speed;
                let mut lambda = vcp.tangent_mass * (-vt);
                let max_friction = friction * vcp.normal_impulse;
                let new_impulse = (vcp.tangent_impulse + lambda).clamp(-max_friction, max_friction);
                lambda = new_impulse - vcp.tangent_impulse;
                vcp.tangent_impulse = new_impulse;
                let p = lambda * tangent;
                v_a -= m_a * p;
                w_a -= i_a * cross(vcp.r_a, p);
                v_b += m_b * p;
                w_b += i_b * cross(vcp.r_b, p);
            }

            if vc.point_count == 1 {
                let vcp = &mut vc.points[0];
                let dv = v_b + cross_sv(w_b, vcp.r_b) - v_a - cross_sv(w_a, vcp.r_a);
                let vn = dv.dot(normal);
                let mut lambda = -vcp.normal_mass * (vn - vcp.velocity_bias);
                let new_impulse = (vcp.normal_impulse + lambda).max(0.0);
                lambda = new_impulse - vcp.normal_impulse;
                vcp.normal_impulse = new_impulse;
                let p = lambda * normal;
                v_a -= m_a * p;
                w_a -= i_a * cross(vcp.r_a, p);
                v_b += m_b * p;
                w_b += i_b * cross(vcp.r_b, p);
            } else if vc.point_count == 2 {
                let body = BlockBodies { m_a, m_b, i_a, i_b };
                body.solve_block(vc, &mut v_a, &mut w_a, &mut v_b, &mut w_b);
            }
            velocities[ia] = Velocity { v: v_a, w: w_a };
            velocities[ib] = Velocity { v: v_b, w: w_b };
        }
    }

    /// Writes the accumulated impulses back to the manifolds for the next step's warm start
    /// (only the solved points: a reduced constraint leaves the second point untouched, as Box2D).
    pub fn store_impulses(&self, contacts: &mut Arena<Contact>) {
        for vc in &self.velocity {
            let m = &mut contacts[vc.contact].manifold;
            for j in 0..vc.point_count {
                m.points[j].normal_impulse = vc.points[j].normal_impulse;
                m.points[j].tangent_impulse = vc.points[j].tangent_impulse;
            }
        }
    }

    /// One NGS position iteration; true when the deepest penetration is within `3·slop`.
    pub fn solve_position_constraints(&self, positions: &mut [Position]) -> bool {
        let mut min_separation = 0.0f32;
        for pc in &self.position {
            let (ia, ib) = (pc.index_a, pc.index_b);
            let (m_a, m_b, i_a, i_b) = (pc.inv_mass_a, pc.inv_mass_b, pc.inv_i_a, pc.inv_i_b);
            let (mut c_a, mut a_a) = (positions[ia].c, positions[ia].a);
            let (mut c_b, mut a_b) = (positions[ib].c, positions[ib].a);
            for j in 0..pc.point_count {
                let xf_a = origin_transform(&Position { c: c_a, a: a_a }, pc.local_center_a);
                let xf_b = origin_transform(&Position { c: c_b, a: a_b }, pc.local_center_b);
                let (normal, point, separation) = position_manifold(pc, &xf_a, &xf_b, j);
                let r_a = point - c_a;
                let r_b = point - c_b;
                min_separation = min_separation.min(separation);
                let c = (BAUMGARTE * (separation + LINEAR_SLOP)).clamp(-MAX_LINEAR_CORRECTION, 0.0);
                let rn_a = cross(r_a, normal);
                let rn_b = cross(r_b, normal);
                let k = m_a + m_b + i_a * rn_a * rn_a + i_b * rn_b * rn_b;
                let impulse = if k > 0.0 { -c / k } else { 0.0 };
                let p = impulse * normal;
                c_a -= m_a * p;
                a_a -= i_a * cross(r_a, p);
                c_b += m_b * p;
                a_b += i_b * cross(r_b, p);
            }
            positions[ia] = Position { c: c_a, a: a_a };
            positions[ib] = Position { c: c_b, a: a_b };
        }
        // The penetration tolerance is looser than slop so the solver does not push apart
        // contacts it has just made.
        min_separation >= -3.0 * LINEAR_SLOP
    }
}

impl ContactSolver {
    /// Position iteration of a time-of-impact sub-step: only the two bodies of the impact
    /// (island indices `toi_a`, `toi_b`) move; everything else acts as fixed. True when the
    /// deepest penetration is within `1.5·slop`.
    pub fn solve_toi_position_constraints(
        &self,
        positions: &mut [Position],
        toi_a: usize,
        toi_b: usize,
    ) -> bool {
        let mut min_separation = 0.0f32;
        for pc in &self.position {
            let (ia, ib) = (pc.index_a, pc.index_b);
            let moves = |i: usize| i == toi_a || i == toi_b;
            let (m_a, i_a) = if moves(ia) {
                (pc.inv_mass_a, pc.inv_i_a)
            } else {
                (0.0, 0.0)
            };
            let (m_b, i_b) = if moves(ib) {
                (pc.inv_mass_b, pc.inv_i_b)
            } else {
                (0.0, 0.0)
            };
            let (mut c_a, mut a_a) = (positions[ia].c, positions[ia].a);
            let (mut c_b, mut a_b) = (positions[ib].c, positions[ib].a);
            for j in 0..pc.point_count {
                let xf_a = origin_transform(&Position { c: c_a, a: a_a }, pc.local_center_a);
                let xf_b = origin_transform(&Position { c: c_b, a: a_b }, pc.local_center_b);
                let (normal, point, separation) = position_manifold(pc, &xf_a, &xf_b, j);
                let r_a = point - c_a;
                let r_b = point - c_b;
                min_separation = min_separation.min(separation);
                let c =
                    (TOI_BAUMGARTE * (separation + LINEAR_SLOP)).clamp(-MAX_LINEAR_CORRECTION, 0.0);
                let rn_a = cross(r_a, normal);
                let rn_b = cross(r_b, normal);
                let k = m_a + m_b + i_a * rn_a * rn_a + i_b * rn_b * rn_b;
                let impulse = if k > 0.0 { -c / k } else { 0.0 };
                let p = impulse * normal;
                c_a -= m_a * p;
                a_a -= i_a * cross(r_a, p);
                c_b += m_b * p;
                a_b += i_b * cross(r_b, p);
            }
            positions[ia] = Position { c: c_a, a: a_a };
            positions[ib] = Position { c: c_b, a: a_b };
        }
        min_separation >= -1.5 * LINEAR_SLOP
    }
}

/// Box2D's `b2PositionSolverManifold`: normal (A to B), point and separation of point `index`.
fn position_manifold(
    pc: &PositionConstraint,
    xf_a: &Transform,
    xf_b: &Transform,
    index: usize,
) -> (Vec2, Vec2, f32) {
    match pc.kind {
        ManifoldType::Circles => {
            let point_a = xf_a.apply(pc.local_point);
            let point_b = xf_b.apply(pc.local_points[0]);
            let (_, normal) = normalize(point_b - point_a);
            let point = 0.5 * (point_a + point_b);
            let separation = (point_b - point_a).dot(normal) - pc.radius_a - pc.radius_b;
            (normal, point, separation)
        }
        ManifoldType::FaceA => {
            let normal = xf_a.q.apply(pc.local_normal);
            let plane_point = xf_a.apply(pc.local_point);
            let clip_point = xf_b.apply(pc.local_points[index]);
            let separation = (clip_point - plane_point).dot(normal) - pc.radius_a - pc.radius_b;
            (normal, clip_point, separation)
        }
        ManifoldType::FaceB => {
            let normal = xf_b.q.apply(pc.local_normal);
            let plane_point = xf_b.apply(pc.local_point);
            let clip_point = xf_a.apply(pc.local_points[index]);
            let separation = (clip_point - plane_point).dot(normal) - pc.radius_a - pc.radius_b;
            // Ensure the normal points from A to B.
            (-normal, clip_point, separation)
        }
    }
}

struct BlockBodies {
    m_a: f32,
    m_b: f32,
    i_a: f32,
    i_b: f32,
}

impl BlockBodies {
    /// The 2-point normal LCP `vn = K x + b`, `x >= 0`, `vn >= 0`, `x·vn = 0` by total
    /// enumeration of its four cases (Box2D's block solver), incremental on the accumulated
    /// impulses `a` so that `x - a` is what gets applied.
    fn solve_block(
        &self,
        vc: &mut VelocityConstraint,
        v_a: &mut Vec2,
        w_a: &mut f32,
        v_b: &mut Vec2,
        w_b: &mut f32,
    ) {
        let normal = vc.normal;
        let (cp1, cp2) = (vc.points[0], vc.points[1]);
        let a = Vec2::new(cp1.normal_impulse, cp2.normal_impulse);
        let dv1 = *v_b + cross_sv(*w_b, cp1.r_b) - *v_a - cross_sv(*w_a, cp1.r_a);
        let dv2 = *v_b + cross_sv(*w_b, cp2.r_b) - *v_a - cross_sv(*w_a, cp2.r_a);
        let vn1 = dv1.dot(normal);
        let vn2 = dv2.dot(normal);
        let mut b = Vec2::new(vn1 - cp1.velocity_bias, vn2 - cp2.velocity_bias);
        b -= vc.k.mul(a);

        let mut apply = |x: Vec2| {
            let d = x - a;
            let p1 = d.x * normal;
            let p2 = d.y * normal;
            *v_a -= self.m_a * (p1 + p2);
            *w_a -= self.i_a * (cross(cp1.r_a, p1) + cross(cp2.r_a, p2));
            *v_b += self.m_b * (p1 + p2);
            *w_b += self.i_b * (cross(cp1.r_b, p1) + cross(cp2.r_b, p2));
            x
        };

        // Case 1: both points active.
        let x = -vc.normal_mass.mul(b);
        let solved = if x.x >= 0.0 && x.y >= 0.0 {
            Some(apply(x))
        } else {
            // Case 2: point 1 active, point 2 separating.
            let x = Vec2::new(-cp1.normal_mass * b.x, 0.0);
            let vn2 = vc.k.ex.y * x.x + b.y;
            if x.x >= 0.0 && vn2 >= 0.0 {
                Some(apply(x))
            } else {
                // Case 3: point 2 active, point 1 separating.
                let x = Vec2::new(0.0, -cp2.normal_mass * b.y);
                let vn1 = vc.k.ey.x * x.y + b.x;
                if x.y >= 0.0 && vn1 >= 0.0 {
                    Some(apply(x))
                } else if b.x >= 0.0 && b.y >= 0.0 {
                    // Case 4: both separating.
                    Some(apply(Vec2::ZERO))
                } else {
                    // No solution (numerical trouble): keep the impulses.
                    None
                }
            }
        };
        if let Some(x) = solved {
            vc.points[0].normal_impulse = x.x;
            vc.points[1].normal_impulse = x.y;
        }
    }
}
