//! `b2PrismaticJoint`: B slides along an axis fixed in A. Rows: perpendicular offset and
//! relative angle (a 2x2 block), plus an optional motor along the axis (solved first) and a
//! translation limit (joined to the block as a 3x3 when active).

use glam::{Vec2, Vec3};

use crate::error::{check_finite, check_non_negative, RigidResult};
use crate::math::{cross, cross_sv, normalize, Mat22, Mat33, Rot, Transform};
use crate::settings::{ANGULAR_SLOP, LINEAR_SLOP, MAX_LINEAR_CORRECTION};
use crate::solver_data::{SolverBody, SolverData};

use super::defs::{check_limits, PrismaticJointDef};
use super::mat33::ez_xy;
use super::{BodyMotion, LimitState};

/// A prismatic joint's parameters and solver state.
#[derive(Clone, Debug)]
pub struct PrismaticJoint {
    local_anchor_a: Vec2,
    local_anchor_b: Vec2,
    local_x_axis_a: Vec2,
    local_y_axis_a: Vec2,
    reference_angle: f32,
    /// Accumulated (perpendicular, angular, limit) impulses, N s, N m s, N s.
    impulse: Vec3,
    /// Accumulated motor impulse, N s.
    motor_impulse: f32,
    lower_translation: f32,
    upper_translation: f32,
    max_motor_force: f32,
    motor_speed: f32,
    enable_limit: bool,
    enable_motor: bool,
    limit_state: LimitState,
    body_a: SolverBody,
    body_b: SolverBody,
    axis: Vec2,
    perp: Vec2,
    s1: f32,
    s2: f32,
    a1: f32,
    a2: f32,
    k: Mat33,
    motor_mass: f32,
}

impl PrismaticJoint {
    pub(crate) fn new(def: &PrismaticJointDef) -> Self {
        let x_axis = normalize(def.local_axis_a).1;
        PrismaticJoint {
            local_anchor_a: def.local_anchor_a,
            local_anchor_b: def.local_anchor_b,
            local_x_axis_a: x_axis,
            local_y_axis_a: cross_sv(1.0, x_axis),
            reference_angle: def.reference_angle,
            impulse: Vec3::ZERO,
            motor_impulse: 0.0,
            lower_translation: def.lower_translation,
            upper_translation: def.upper_translation,
            max_motor_force: def.max_motor_force,
            motor_speed: def.motor_speed,
            enable_limit: def.enable_limit,
            enable_motor: def.enable_motor,
            limit_state: LimitState::Inactive,
            body_a: SolverBody::default(),
            body_b: SolverBody::default(),
            axis: Vec2::ZERO,
            perp: Vec2::ZERO,
            s1: 0.0,
            s2: 0.0,
            a1: 0.0,
            a2: 0.0,
            k: Mat33::default(),
            motor_mass: 0.0,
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

    /// Unit sliding axis in body A's frame.
    pub fn local_axis_a(&self) -> Vec2 {
        self.local_x_axis_a
    }

    /// Relative angle held by the joint, rad.
    pub fn reference_angle(&self) -> f32 {
        self.reference_angle
    }

    /// Translation of anchor B from anchor A along the axis, m, from the body transforms.
    pub fn joint_translation(&self, xf_a: &Transform, xf_b: &Transform) -> f32 {
        let d = xf_b.apply(self.local_anchor_b) - xf_a.apply(self.local_anchor_a);
        d.dot(xf_a.q.apply(self.local_x_axis_a))
    }

    /// Rate of change of the translation, m/s (includes the axis turning with body A).
    pub fn joint_speed(&self, a: &BodyMotion, b: &BodyMotion) -> f32 {
        let ra = a.transform.q.apply(self.local_anchor_a - a.local_center);
        let rb = b.transform.q.apply(self.local_anchor_b - b.local_center);
        let d = (b.center + rb) - (a.center + ra);
        let axis = a.transform.q.apply(self.local_x_axis_a);
        let (va, wa, vb, wb) = (
            a.linear_velocity,
            a.angular_velocity,
            b.linear_velocity,
            b.angular_velocity,
        );
        d.dot(cross_sv(wa, axis)) + axis.dot(vb + cross_sv(wb, rb) - va - cross_sv(wa, ra))
    }

    /// Whether the motor acts.
    pub fn is_motor_enabled(&self) -> bool {
        self.enable_motor
    }

    /// Switches the motor on or off.
    pub fn enable_motor(&mut self, flag: bool) {
        self.enable_motor = flag;
    }

    /// Target speed along the axis, m/s.
    pub fn motor_speed(&self) -> f32 {
        self.motor_speed
    }

    /// Sets the target speed along the axis, m/s (finite).
    pub fn set_motor_speed(&mut self, speed: f32) -> RigidResult<()> {
        check_finite("PrismaticJoint.motor_speed", speed)?;
        self.motor_speed = speed;
        Ok(())
    }

    /// Largest motor force, N.
    pub fn max_motor_force(&self) -> f32 {
        self.max_motor_force
    }

    /// Sets the largest motor force, N (finite, >= 0).
    pub fn set_max_motor_force(&mut self, force: f32) -> RigidResult<()> {
        check_non_negative("PrismaticJoint.max_motor_force", force)?;
        self.max_motor_force = force;
        Ok(())
    }

    /// Force the motor applied in the last step, N (`inv_dt` in 1/s).
    pub fn motor_force(&self, inv_dt: f32) -> f32 {
        inv_dt * self.motor_impulse
    }

    /// Whether the translation limits act.
    pub fn is_limit_enabled(&self) -> bool {
        self.enable_limit
    }

    /// Switches the limits on or off (a change forgets the limit impulse, as Box2D).
    pub fn enable_limit(&mut self, flag: bool) {
        if flag != self.enable_limit {
            self.enable_limit = flag;
            self.impulse.z = 0.0;
        }
    }

    /// Lower and upper translations, m.
    pub fn limits(&self) -> (f32, f32) {
        (self.lower_translation, self.upper_translation)
    }

    /// Sets the translation limits, m (finite, `lower <= upper`).
    pub fn set_limits(&mut self, lower: f32, upper: f32) -> RigidResult<()> {
        check_finite("PrismaticJoint.lower_translation", lower)?;
        check_finite("PrismaticJoint.upper_translation", upper)?;
        check_limits(
            "PrismaticJoint.lower_translation",
            lower,
            upper,
            "must be <= upper_translation",
        )?;
        if lower != self.lower_translation || upper != self.upper_translation {
            self.lower_translation = lower;
            self.upper_translation = upper;
            self.impulse.z = 0.0;
        }
        Ok(())
    }

    pub(crate) fn init_velocity_constraints(
        &mut self,
        data: &mut SolverData<'_>,
        a: SolverBody,
        b: SolverBody,
    ) {
        self.body_a = a;
        self.body_b = b;
        let (pa, pb) = (data.positions[a.index], data.positions[b.index]);
        let (mut va, mut wa) = (data.velocities[a.index].v, data.velocities[a.index].w);
        let (mut vb, mut wb) = (data.velocities[b.index].v, data.velocities[b.index].w);
        let (qa, qb) = (Rot::new(pa.a), Rot::new(pb.a));

        let ra = qa.apply(self.local_anchor_a - a.local_center);
        let rb = qb.apply(self.local_anchor_b - b.local_center);
        let d = (pb.c - pa.c) + rb - ra;
        let (ma, mb, ia, ib) = (a.inv_mass, b.inv_mass, a.inv_i, b.inv_i);

        self.axis = qa.apply(self.local_x_axis_a);
        self.a1 = cross(d + ra, self.axis);
        self.a2 = cross(rb, self.axis);
        self.motor_mass = ma + mb + ia * self.a1 * self.a1 + ib * self.a2 * self.a2;
        if self.motor_mass > 0.0 {
            self.motor_mass = 1.0 / self.motor_mass;
        }

        self.perp = qa.apply(self.local_y_axis_a);
        self.s1 = cross(d + ra, self.perp);
        self.s2 = cross(rb, self.perp);
        self.k = block_matrix(ma, mb, ia, ib, self.s1, self.s2, self.a1, self.a2);

        if self.enable_limit {
            let translation = self.axis.dot(d);
            if (self.upper_translation - self.lower_translation).abs() < 2.0 * LINEAR_SLOP {
                self.limit_state = LimitState::Equal;
            } else if translation <= self.lower_translation {
                if self.limit_state != LimitState::AtLower {
                    self.limit_state = LimitState::AtLower;
                    self.impulse.z = 0.0;
                }
            } else if translation >= self.upper_translation {
                if self.limit_state != LimitState::AtUpper {
                    self.limit_state = LimitState::AtUpper;
                    self.impulse.z = 0.0;
                }
            } else {
                self.limit_state = LimitState::Inactive;
                self.impulse.z = 0.0;
            }
        } else {
            self.limit_state = LimitState::Inactive;
            self.impulse.z = 0.0;
        }

        if !self.enable_motor {
            self.motor_impulse = 0.0;
        }

        if data.step.warm_starting {
            self.impulse *= data.step.dt_ratio;
            self.motor_impulse *= data.step.dt_ratio;
            let along = self.motor_impulse + self.impulse.z;
            let p = self.impulse.x * self.perp + along * self.axis;
            let la = self.impulse.x * self.s1 + self.impulse.y + along * self.a1;
            let lb = self.impulse.x * self.s2 + self.impulse.y + along * self.a2;
            va -= ma * p;
            wa -= ia * la;
            vb += mb * p;
            wb += ib * lb;
        } else {
            self.impulse = Vec3::ZERO;
            self.motor_impulse = 0.0;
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

        if self.enable_motor && self.limit_state != LimitState::Equal {
            let cdot = self.axis.dot(vb - va) + self.a2 * wb - self.a1 * wa;
            let mut impulse = self.motor_mass * (self.motor_speed - cdot);
            let old_impulse = self.motor_impulse;
            let max_impulse = data.step.dt * self.max_motor_force;
            self.motor_impulse = (self.motor_impulse + impulse).clamp(-max_impulse, max_impulse);
            impulse = self.motor_impulse - old_impulse;

            let p = impulse * self.axis;
            let la = impulse * self.a1;
            let lb = impulse * self.a2;
            va -= ma * p;
            wa -= ia * la;
            vb += mb * p;
            wb += ib * lb;
        }

        let cdot1 = Vec2::new(
            self.perp.dot(vb - va) + self.s2 * wb - self.s1 * wa,
            wb - wa,
        );

        if self.enable_limit && self.limit_state != LimitState::Inactive {
            let cdot2 = self.axis.dot(vb - va) + self.a2 * wb - self.a1 * wa;
            let cdot = Vec3::new(cdot1.x, cdot1.y, cdot2);

            let f1 = self.impulse;
            let df = self.k.solve33(-cdot);
            self.impulse += df;
            if self.limit_state == LimitState::AtLower {
                self.impulse.z = self.impulse.z.max(0.0);
            } else if self.limit_state == LimitState::AtUpper {
                self.impulse.z = self.impulse.z.min(0.0);
            }

            // Re-solve the block rows with the clamped limit impulse:
            // f2(1:2) = K(1:2,1:2)⁻¹ (−Cdot(1:2) − K(1:2,3) (f2(3) − f1(3))) + f1(1:2).
            let rhs = -cdot1 - (self.impulse.z - f1.z) * ez_xy(&self.k);
            let f2r = self.k.solve22(rhs) + Vec2::new(f1.x, f1.y);
            self.impulse.x = f2r.x;
            self.impulse.y = f2r.y;

            let df = self.impulse - f1;
            let p = df.x * self.perp + df.z * self.axis;
            let la = df.x * self.s1 + df.y + df.z * self.a1;
            let lb = df.x * self.s2 + df.y + df.z * self.a2;
            va -= ma * p;
            wa -= ia * la;
            vb += mb * p;
            wb += ib * lb;
        } else {
            let df = self.k.solve22(-cdot1);
            self.impulse.x += df.x;
            self.impulse.y += df.y;

            let p = df.x * self.perp;
            let la = df.x * self.s1 + df.y;
            let lb = df.x * self.s2 + df.y;
            va -= ma * p;
            wa -= ia * la;
            vb += mb * p;
            wb += ib * lb;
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

        // Fresh Jacobians at the current positions.
        let ra = qa.apply(self.local_anchor_a - a.local_center);
        let rb = qb.apply(self.local_anchor_b - b.local_center);
        let d = cb + rb - ca - ra;

        let axis = qa.apply(self.local_x_axis_a);
        let a1 = cross(d + ra, axis);
        let a2 = cross(rb, axis);
        let perp = qa.apply(self.local_y_axis_a);
        let s1 = cross(d + ra, perp);
        let s2 = cross(rb, perp);

        let c1 = Vec2::new(perp.dot(d), ab - aa - self.reference_angle);
        let mut linear_error = c1.x.abs();
        let angular_error = c1.y.abs();

        let mut active = false;
        let mut c2 = 0.0f32;
        if self.enable_limit {
            let translation = axis.dot(d);
            if (self.upper_translation - self.lower_translation).abs() < 2.0 * LINEAR_SLOP {
                c2 = translation.clamp(-MAX_LINEAR_CORRECTION, MAX_LINEAR_CORRECTION);
                linear_error = linear_error.max(translation.abs());
                active = true;
            } else if translation <= self.lower_translation {
                // Slop keeps the limit from chattering in and out of contact.
                c2 = (translation - self.lower_translation + LINEAR_SLOP)
                    .clamp(-MAX_LINEAR_CORRECTION, 0.0);
                linear_error = linear_error.max(self.lower_translation - translation);
                active = true;
            } else if translation >= self.upper_translation {
                c2 = (translation - self.upper_translation - LINEAR_SLOP)
                    .clamp(0.0, MAX_LINEAR_CORRECTION);
                linear_error = linear_error.max(translation - self.upper_translation);
                active = true;
            }
        }

        let impulse = if active {
            let k = block_matrix(ma, mb, ia, ib, s1, s2, a1, a2);
            k.solve33(-Vec3::new(c1.x, c1.y, c2))
        } else {
            let k11 = ma + mb + ia * s1 * s1 + ib * s2 * s2;
            let k12 = ia * s1 + ib * s2;
            let mut k22 = ia + ib;
            if k22 == 0.0 {
                k22 = 1.0;
            }
            let k = Mat22 {
                ex: Vec2::new(k11, k12),
                ey: Vec2::new(k12, k22),
            };
            let i = k.solve(-c1);
            Vec3::new(i.x, i.y, 0.0)
        };

        let p = impulse.x * perp + impulse.z * axis;
        let la = impulse.x * s1 + impulse.y + impulse.z * a1;
        let lb = impulse.x * s2 + impulse.y + impulse.z * a2;
        ca -= ma * p;
        aa -= ia * la;
        cb += mb * p;
        ab += ib * lb;

        data.positions[a.index].c = ca;
        data.positions[a.index].a = aa;
        data.positions[b.index].c = cb;
        data.positions[b.index].a = ab;

        linear_error <= LINEAR_SLOP && angular_error <= ANGULAR_SLOP
    }

    pub(crate) fn reaction_force(&self, inv_dt: f32) -> Vec2 {
        inv_dt * (self.impulse.x * self.perp + (self.motor_impulse + self.impulse.z) * self.axis)
    }

    pub(crate) fn reaction_torque(&self, inv_dt: f32) -> f32 {
        inv_dt * self.impulse.y
    }
}

/// The 3x3 effective mass of (perpendicular, angle, axis) rows; `k22 = 1` when neither body
/// can turn, so the angular row stays solvable (its impulse then moves nothing).
#[allow(clippy::too_many_arguments)] // the Jacobian's scalars, named as in Box2D
fn block_matrix(ma: f32, mb: f32, ia: f32, ib: f32, s1: f32, s2: f32, a1: f32, a2: f32) -> Mat33 {
    let k11 = ma + mb + ia * s1 * s1 + ib * s2 * s2;
    let k12 = ia * s1 + ib * s2;
    let k13 = ia * s1 * a1 + ib * s2 * a2;
    let mut k22 = ia + ib;
    if k22 == 0.0 {
        k22 = 1.0;
    }
    let k23 = ia * a1 + ib * a2;
    let k33 = ma + mb + ia * a1 * a1 + ib * a2 * a2;
    Mat33 {
        ex: Vec3::new(k11, k12, k13),
        ey: Vec3::new(k12, k22, k23),
        ez: Vec3::new(k13, k23, k33),
    }
}
