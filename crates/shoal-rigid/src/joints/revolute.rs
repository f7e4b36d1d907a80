//! `b2RevoluteJoint`: a shared point (2 rows), with an optional angular motor (solved first)
//! and angular limits (solved as a 3x3 block with the point when active).

use glam::{Vec2, Vec3};

use crate::error::{check_finite, check_non_negative, RigidResult};
use crate::math::{cross, cross_sv, Mat22, Mat33, Rot};
use crate::settings::{ANGULAR_SLOP, LINEAR_SLOP, MAX_ANGULAR_CORRECTION};
use crate::solver_data::{SolverBody, SolverData};

use super::defs::{check_limits, RevoluteJointDef};
use super::mat33::ez_xy;
use super::LimitState;

/// A revolute joint's parameters and solver state.
#[derive(Clone, Debug)]
pub struct RevoluteJoint {
    local_anchor_a: Vec2,
    local_anchor_b: Vec2,
    reference_angle: f32,
    /// Accumulated (point x, point y, limit) impulses, N s and N m s.
    impulse: Vec3,
    /// Accumulated motor impulse, N m s.
    motor_impulse: f32,
    enable_motor: bool,
    max_motor_torque: f32,
    motor_speed: f32,
    enable_limit: bool,
    lower_angle: f32,
    upper_angle: f32,
    limit_state: LimitState,
    body_a: SolverBody,
    body_b: SolverBody,
    r_a: Vec2,
    r_b: Vec2,
    mass: Mat33,
    motor_mass: f32,
}

impl RevoluteJoint {
    pub(crate) fn new(def: &RevoluteJointDef) -> Self {
        RevoluteJoint {
            local_anchor_a: def.local_anchor_a,
            local_anchor_b: def.local_anchor_b,
            reference_angle: def.reference_angle,
            impulse: Vec3::ZERO,
            motor_impulse: 0.0,
            enable_motor: def.enable_motor,
            max_motor_torque: def.max_motor_torque,
            motor_speed: def.motor_speed,
            enable_limit: def.enable_limit,
            lower_angle: def.lower_angle,
            upper_angle: def.upper_angle,
            limit_state: LimitState::Inactive,
            body_a: SolverBody::default(),
            body_b: SolverBody::default(),
            r_a: Vec2::ZERO,
            r_b: Vec2::ZERO,
            mass: Mat33::default(),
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

    /// Angle of B minus angle of A at which the joint angle is zero, rad.
    pub fn reference_angle(&self) -> f32 {
        self.reference_angle
    }

    /// Joint angle from the bodies' angles (rad, as the bodies store them): `b − a − reference`.
    pub fn joint_angle(&self, angle_a: f32, angle_b: f32) -> f32 {
        angle_b - angle_a - self.reference_angle
    }

    /// Joint speed from the bodies' angular velocities (rad/s): `ω_b − ω_a`.
    pub fn joint_speed(&self, angular_velocity_a: f32, angular_velocity_b: f32) -> f32 {
        angular_velocity_b - angular_velocity_a
    }

    /// Whether the motor acts.
    pub fn is_motor_enabled(&self) -> bool {
        self.enable_motor
    }

    /// Switches the motor on or off.
    pub fn enable_motor(&mut self, flag: bool) {
        self.enable_motor = flag;
    }

    /// Target relative angular speed, rad/s.
    pub fn motor_speed(&self) -> f32 {
        self.motor_speed
    }

    /// Sets the target relative angular speed, rad/s (finite).
    pub fn set_motor_speed(&mut self, speed: f32) -> RigidResult<()> {
        check_finite("RevoluteJoint.motor_speed", speed)?;
        self.motor_speed = speed;
        Ok(())
    }

    /// Largest motor torque, N m.
    pub fn max_motor_torque(&self) -> f32 {
        self.max_motor_torque
    }

    /// Sets the largest motor torque, N m (finite, >= 0).
    pub fn set_max_motor_torque(&mut self, torque: f32) -> RigidResult<()> {
        check_non_negative("RevoluteJoint.max_motor_torque", torque)?;
        self.max_motor_torque = torque;
        Ok(())
    }

    /// Torque the motor applied in the last step, N m (`inv_dt` in 1/s).
    pub fn motor_torque(&self, inv_dt: f32) -> f32 {
        inv_dt * self.motor_impulse
    }

    /// Whether the angle limits act.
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

    /// Lower and upper joint angles, rad.
    pub fn limits(&self) -> (f32, f32) {
        (self.lower_angle, self.upper_angle)
    }

    /// Sets the joint angle limits, rad (finite, `lower <= upper`).
    pub fn set_limits(&mut self, lower: f32, upper: f32) -> RigidResult<()> {
        check_finite("RevoluteJoint.lower_angle", lower)?;
        check_finite("RevoluteJoint.upper_angle", upper)?;
        check_limits(
            "RevoluteJoint.lower_angle",
            lower,
            upper,
            "must be <= upper_angle",
        )?;
        if lower != self.lower_angle || upper != self.upper_angle {
            self.impulse.z = 0.0;
            self.lower_angle = lower;
            self.upper_angle = upper;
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
        let (aa, ab) = (data.positions[a.index].a, data.positions[b.index].a);
        let (mut va, mut wa) = (data.velocities[a.index].v, data.velocities[a.index].w);
        let (mut vb, mut wb) = (data.velocities[b.index].v, data.velocities[b.index].w);
        let (qa, qb) = (Rot::new(aa), Rot::new(ab));

        self.r_a = qa.apply(self.local_anchor_a - a.local_center);
        self.r_b = qb.apply(self.local_anchor_b - b.local_center);
        let (ra, rb) = (self.r_a, self.r_b);

        let (ma, mb, ia, ib) = (a.inv_mass, b.inv_mass, a.inv_i, b.inv_i);
        let fixed_rotation = ia + ib == 0.0;

        let m = &mut self.mass;
        m.ex.x = ma + mb + ra.y * ra.y * ia + rb.y * rb.y * ib;
        m.ey.x = -ra.y * ra.x * ia - rb.y * rb.x * ib;
        m.ez.x = -ra.y * ia - rb.y * ib;
        m.ex.y = m.ey.x;
        m.ey.y = ma + mb + ra.x * ra.x * ia + rb.x * rb.x * ib;
        m.ez.y = ra.x * ia + rb.x * ib;
        m.ex.z = m.ez.x;
        m.ey.z = m.ez.y;
        m.ez.z = ia + ib;

        self.motor_mass = ia + ib;
        if self.motor_mass > 0.0 {
            self.motor_mass = 1.0 / self.motor_mass;
        }

        if !self.enable_motor || fixed_rotation {
            self.motor_impulse = 0.0;
        }

        if self.enable_limit && !fixed_rotation {
            let joint_angle = ab - aa - self.reference_angle;
            if (self.upper_angle - self.lower_angle).abs() < 2.0 * ANGULAR_SLOP {
                self.limit_state = LimitState::Equal;
            } else if joint_angle <= self.lower_angle {
                if self.limit_state != LimitState::AtLower {
                    self.impulse.z = 0.0;
                }
                self.limit_state = LimitState::AtLower;
            } else if joint_angle >= self.upper_angle {
                if self.limit_state != LimitState::AtUpper {
                    self.impulse.z = 0.0;
                }
                self.limit_state = LimitState::AtUpper;
            } else {
                self.limit_state = LimitState::Inactive;
                self.impulse.z = 0.0;
            }
        } else {
            self.limit_state = LimitState::Inactive;
        }

        if data.step.warm_starting {
            self.impulse *= data.step.dt_ratio;
            self.motor_impulse *= data.step.dt_ratio;
            let p = Vec2::new(self.impulse.x, self.impulse.y);
            va -= ma * p;
            wa -= ia * (cross(ra, p) + self.motor_impulse + self.impulse.z);
            vb += mb * p;
            wb += ib * (cross(rb, p) + self.motor_impulse + self.impulse.z);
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
        let (ra, rb) = (self.r_a, self.r_b);
        let fixed_rotation = ia + ib == 0.0;

        // The motor goes first so that the point constraint has the last word.
        if self.enable_motor && self.limit_state != LimitState::Equal && !fixed_rotation {
            let cdot = wb - wa - self.motor_speed;
            let mut impulse = -self.motor_mass * cdot;
            let old_impulse = self.motor_impulse;
            let max_impulse = data.step.dt * self.max_motor_torque;
            self.motor_impulse = (self.motor_impulse + impulse).clamp(-max_impulse, max_impulse);
            impulse = self.motor_impulse - old_impulse;
            wa -= ia * impulse;
            wb += ib * impulse;
        }

        if self.enable_limit && self.limit_state != LimitState::Inactive && !fixed_rotation {
            let cdot1 = vb + cross_sv(wb, rb) - va - cross_sv(wa, ra);
            let cdot2 = wb - wa;
            let cdot = Vec3::new(cdot1.x, cdot1.y, cdot2);
            let mut impulse = -self.mass.solve33(cdot);

            match self.limit_state {
                LimitState::Equal => self.impulse += impulse,
                LimitState::AtLower | LimitState::AtUpper => {
                    let new_impulse = self.impulse.z + impulse.z;
                    let violated = if self.limit_state == LimitState::AtLower {
                        new_impulse < 0.0
                    } else {
                        new_impulse > 0.0
                    };
                    if violated {
                        // Drop the limit row: re-solve the point with the limit impulse removed.
                        let rhs = -cdot1 + self.impulse.z * ez_xy(&self.mass);
                        let reduced = self.mass.solve22(rhs);
                        impulse.x = reduced.x;
                        impulse.y = reduced.y;
                        impulse.z = -self.impulse.z;
                        self.impulse.x += reduced.x;
                        self.impulse.y += reduced.y;
                        self.impulse.z = 0.0;
                    } else {
                        self.impulse += impulse;
                    }
                }
                LimitState::Inactive => unreachable!("guarded by the branch condition"),
            }

            let p = Vec2::new(impulse.x, impulse.y);
            va -= ma * p;
            wa -= ia * (cross(ra, p) + impulse.z);
            vb += mb * p;
            wb += ib * (cross(rb, p) + impulse.z);
        } else {
            let cdot = vb + cross_sv(wb, rb) - va - cross_sv(wa, ra);
            let impulse = self.mass.solve22(-cdot);
            self.impulse.x += impulse.x;
            self.impulse.y += impulse.y;
            va -= ma * impulse;
            wa -= ia * cross(ra, impulse);
            vb += mb * impulse;
            wb += ib * cross(rb, impulse);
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
        let (ma, mb, ia, ib) = (a.inv_mass, b.inv_mass, a.inv_i, b.inv_i);
        let fixed_rotation = ia + ib == 0.0;

        let mut angular_error = 0.0f32;

        if self.enable_limit && self.limit_state != LimitState::Inactive && !fixed_rotation {
            let angle = ab - aa - self.reference_angle;
            let limit_impulse = match self.limit_state {
                LimitState::Equal => {
                    let c = (angle - self.lower_angle)
                        .clamp(-MAX_ANGULAR_CORRECTION, MAX_ANGULAR_CORRECTION);
                    angular_error = c.abs();
                    -self.motor_mass * c
                }
                LimitState::AtLower => {
                    let c = angle - self.lower_angle;
                    angular_error = -c;
                    // Slop keeps the limit from chattering in and out of contact.
                    let c = (c + ANGULAR_SLOP).clamp(-MAX_ANGULAR_CORRECTION, 0.0);
                    -self.motor_mass * c
                }
                LimitState::AtUpper => {
                    let c = angle - self.upper_angle;
                    angular_error = c;
                    let c = (c - ANGULAR_SLOP).clamp(0.0, MAX_ANGULAR_CORRECTION);
                    -self.motor_mass * c
                }
                LimitState::Inactive => 0.0,
            };
            aa -= ia * limit_impulse;
            ab += ib * limit_impulse;
        }

        let (qa, qb) = (Rot::new(aa), Rot::new(ab));
        let ra = qa.apply(self.local_anchor_a - a.local_center);
        let rb = qb.apply(self.local_anchor_b - b.local_center);

        let c = cb + rb - ca - ra;
        let position_error = c.length();

        let kxy = -ia * ra.x * ra.y - ib * rb.x * rb.y;
        let k = Mat22 {
            ex: Vec2::new(ma + mb + ia * ra.y * ra.y + ib * rb.y * rb.y, kxy),
            ey: Vec2::new(kxy, ma + mb + ia * ra.x * ra.x + ib * rb.x * rb.x),
        };
        let impulse = -k.solve(c);

        ca -= ma * impulse;
        aa -= ia * cross(ra, impulse);
        cb += mb * impulse;
        ab += ib * cross(rb, impulse);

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
