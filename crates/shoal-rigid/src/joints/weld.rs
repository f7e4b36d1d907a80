//! `b2WeldJoint`: point and angle held together (a 3x3 block), or a rigid point with a soft
//! angular spring when `frequency_hz > 0` (same implicit formulation as the distance spring).

use glam::{Vec2, Vec3};

use crate::math::{cross, cross_sv, Mat33, Rot};
use crate::settings::{ANGULAR_SLOP, LINEAR_SLOP};
use crate::solver_data::{SolverBody, SolverData};

use super::defs::WeldJointDef;
use super::mat33::{inverse22, mul22, mul33, sym_inverse33};

/// A weld joint's parameters and solver state.
#[derive(Clone, Debug)]
pub struct WeldJoint {
    local_anchor_a: Vec2,
    local_anchor_b: Vec2,
    reference_angle: f32,
    frequency_hz: f32,
    damping_ratio: f32,
    /// Accumulated (point x, point y, angle) impulses, N s and N m s.
    impulse: Vec3,
    gamma: f32,
    bias: f32,
    body_a: SolverBody,
    body_b: SolverBody,
    r_a: Vec2,
    r_b: Vec2,
    mass: Mat33,
}

impl WeldJoint {
    pub(crate) fn new(def: &WeldJointDef) -> Self {
        WeldJoint {
            local_anchor_a: def.local_anchor_a,
            local_anchor_b: def.local_anchor_b,
            reference_angle: def.reference_angle,
            frequency_hz: def.frequency_hz,
            damping_ratio: def.damping_ratio,
            impulse: Vec3::ZERO,
            gamma: 0.0,
            bias: 0.0,
            body_a: SolverBody::default(),
            body_b: SolverBody::default(),
            r_a: Vec2::ZERO,
            r_b: Vec2::ZERO,
            mass: Mat33::default(),
        }
    }

    /// Anchor on body A relative to its origin, m.
    pub fn local_anchor_a(&self) -> Vec2 {
        self.local_anchor_a
    }

    /// Anchor on body B relative to its origin, m.
    pub fn local_anchor_b(&self) -> Vec2 {
        self.local_anchor_b
    }

    /// Relative angle held by the joint, rad.
    pub fn reference_angle(&self) -> f32 {
        self.reference_angle
    }

    /// Angular spring natural frequency, Hz (0 = rigid).
    pub fn frequency(&self) -> f32 {
        self.frequency_hz
    }

    /// Angular damping ratio.
    pub fn damping_ratio(&self) -> f32 {
        self.damping_ratio
    }

    pub(crate) fn init_velocity_constraints(
        &mut self,
        data: &mut SolverData<'_>,
        a: SolverBody,
        b: SolverBody,
    ) {
        self.body_a = a;
        self.body_b = b;
        let (aa, ab) = (data.positions[a.index].a, data.positions[b.index].a);
        let (mut va, mut wa) = (data.velocities[a.index].v, data.velocities[a.index].w);
        let (mut vb, mut wb) = (data.velocities[b.index].v, data.velocities[b.index].w);
        let (qa, qb) = (Rot::new(aa), Rot::new(ab));

        self.r_a = qa.apply(self.local_anchor_a - a.local_center);
        self.r_b = qb.apply(self.local_anchor_b - b.local_center);
        let (ra, rb) = (self.r_a, self.r_b);
        let (ma, mb, ia, ib) = (a.inv_mass, b.inv_mass, a.inv_i, b.inv_i);

        let k = point_angle_matrix(ma, mb, ia, ib, ra, rb);

        if self.frequency_hz > 0.0 {
            self.mass = inverse22(&k);

            let mut inv_m = ia + ib;
            let m = if inv_m > 0.0 { 1.0 / inv_m } else { 0.0 };
            let c = ab - aa - self.reference_angle;
            let omega = 2.0 * std::f32::consts::PI * self.frequency_hz;
            let damping = 2.0 * m * self.damping_ratio * omega;
            let stiffness = m * omega * omega;
            let h = data.step.dt;
            self.gamma = h * (damping + h * stiffness);
            self.gamma = if self.gamma != 0.0 {
                1.0 / self.gamma
            } else {
                0.0
            };
            self.bias = c * h * stiffness * self.gamma;

            inv_m += self.gamma;
            self.mass.ez.z = if inv_m != 0.0 { 1.0 / inv_m } else { 0.0 };
        } else {
            self.mass = sym_inverse33(&k);
            self.gamma = 0.0;
            self.bias = 0.0;
        }

        if data.step.warm_starting {
            self.impulse *= data.step.dt_ratio;
            let p = Vec2::new(self.impulse.x, self.impulse.y);
            va -= ma * p;
            wa -= ia * (cross(ra, p) + self.impulse.z);
            vb += mb * p;
            wb += ib * (cross(rb, p) + self.impulse.z);
        } else {
            self.impulse = Vec3::ZERO;
        }

        data.velocities[a.index].v = va;
        data.velocities[a.index].w = wa;
        data.velocities[b.index].v = vb;
        data.velocities[b.index].w = wb;
    }

    pub(crate) fn solve_velocity_constraints(&mut self, data: &mut SolverData<'_>) {
        let (a, b) = (self.body_a, self.body_b);
        let (mut va, mut wa) = (data.velocities[a.index].v, data.velocities[a.index].w);
        let (mut vb, mut wb) = (data.velocities[b.index].v, data.velocities[b.index].w);
        let (ma, mb, ia, ib) = (a.inv_mass, b.inv_mass, a.inv_i, b.inv_i);
        let (ra, rb) = (self.r_a, self.r_b);

        if self.frequency_hz > 0.0 {
            // Soft angle first, then the rigid point with what the angle row left.
            let cdot2 = wb - wa;
            let impulse2 = -self.mass.ez.z * (cdot2 + self.bias + self.gamma * self.impulse.z);
            self.impulse.z += impulse2;
            wa -= ia * impulse2;
            wb += ib * impulse2;

            let cdot1 = vb + cross_sv(wb, rb) - va - cross_sv(wa, ra);
            let impulse1 = -mul22(&self.mass, cdot1);
            self.impulse.x += impulse1.x;
            self.impulse.y += impulse1.y;

            let p = impulse1;
            va -= ma * p;
            wa -= ia * cross(ra, p);
            vb += mb * p;
            wb += ib * cross(rb, p);
        } else {
            let cdot1 = vb + cross_sv(wb, rb) - va - cross_sv(wa, ra);
            let cdot2 = wb - wa;
            let impulse = -mul33(&self.mass, Vec3::new(cdot1.x, cdot1.y, cdot2));
            self.impulse += impulse;

            let p = Vec2::new(impulse.x, impulse.y);
            va -= ma * p;
            wa -= ia * (cross(ra, p) + impulse.z);
            vb += mb * p;
            wb += ib * (cross(rb, p) + impulse.z);
        }

        data.velocities[a.index].v = va;
        data.velocities[a.index].w = wa;
        data.velocities[b.index].v = vb;
        data.velocities[b.index].w = wb;
    }

    pub(crate) fn solve_position_constraints(&mut self, data: &mut SolverData<'_>) -> bool {
        let (a, b) = (self.body_a, self.body_b);
        let (mut ca, mut aa) = (data.positions[a.index].c, data.positions[a.index].a);
        let (mut cb, mut ab) = (data.positions[b.index].c, data.positions[b.index].a);
        let (qa, qb) = (Rot::new(aa), Rot::new(ab));
        let (ma, mb, ia, ib) = (a.inv_mass, b.inv_mass, a.inv_i, b.inv_i);

        let ra = qa.apply(self.local_anchor_a - a.local_center);
        let rb = qb.apply(self.local_anchor_b - b.local_center);
        let k = point_angle_matrix(ma, mb, ia, ib, ra, rb);

        let position_error;
        let angular_error;
        if self.frequency_hz > 0.0 {
            // The angle is a spring: only the point is corrected.
            let c1 = cb + rb - ca - ra;
            position_error = c1.length();
            angular_error = 0.0;

            let p = -k.solve22(c1);
            ca -= ma * p;
            aa -= ia * cross(ra, p);
            cb += mb * p;
            ab += ib * cross(rb, p);
        } else {
            let c1 = cb + rb - ca - ra;
            let c2 = ab - aa - self.reference_angle;
            position_error = c1.length();
            angular_error = c2.abs();

            let impulse = -k.solve33(Vec3::new(c1.x, c1.y, c2));
            let p = Vec2::new(impulse.x, impulse.y);
            ca -= ma * p;
            aa -= ia * (cross(ra, p) + impulse.z);
            cb += mb * p;
            ab += ib * (cross(rb, p) + impulse.z);
        }

        data.positions[a.index].c = ca;
        data.positions[a.index].a = aa;
        data.positions[b.index].c = cb;
        data.positions[b.index].a = ab;

        position_error <= LINEAR_SLOP && angular_error <= ANGULAR_SLOP
    }

    pub(crate) fn reaction_force(&self, inv_dt: f32) -> Vec2 {
        inv_dt * Vec2::new(self.impulse.x, self.impulse.y)
    }

    pub(crate) fn reaction_torque(&self, inv_dt: f32) -> f32 {
        inv_dt * self.impulse.z
    }
}

/// The 3x3 effective mass of the point (2 rows) and angle rows.
fn point_angle_matrix(ma: f32, mb: f32, ia: f32, ib: f32, ra: Vec2, rb: Vec2) -> Mat33 {
    let xy = -ra.y * ra.x * ia - rb.y * rb.x * ib;
    let xz = -ra.y * ia - rb.y * ib;
    let yz = ra.x * ia + rb.x * ib;
    Mat33 {
        ex: Vec3::new(ma + mb + ra.y * ra.y * ia + rb.y * rb.y * ib, xy, xz),
        ey: Vec3::new(xy, ma + mb + ra.x * ra.x * ia + rb.x * rb.x * ib, yz),
        ez: Vec3::new(xz, yz, ia + ib),
    }
}
