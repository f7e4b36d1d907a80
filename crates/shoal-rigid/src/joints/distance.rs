//! `b2DistanceJoint`: one row along the line between the anchors, rigid (with position
//! correction) or a soft spring-damper (implicit, no position correction).
//!
//! The soft form is backward Euler on `m ẍ = −c ẋ − k x` for the effective mass `m` along the
//! line: `γ = 1/(h (c + h k))`, `bias = C h k γ`, impulse `λ = −(Cdot + bias + γ λ_acc)/(K + γ)`.

use glam::Vec2;

use crate::error::{check_max_force, check_non_negative, RigidResult};
use crate::math::{cross, cross_sv, normalize, Rot};
use crate::settings::{LINEAR_SLOP, MAX_LINEAR_CORRECTION};
use crate::solver_data::{SolverBody, SolverData};

use super::defs::DistanceJointDef;

/// A distance joint's parameters and solver state.
#[derive(Clone, Debug)]
pub struct DistanceJoint {
    local_anchor_a: Vec2,
    local_anchor_b: Vec2,
    length: f32,
    frequency_hz: f32,
    damping_ratio: f32,
    /// Largest force along the line, N (infinite = none; a shoal extension).
    max_force: f32,
    /// Accumulated impulse along `u`, N s (kept between steps for warm starting).
    impulse: f32,
    gamma: f32,
    bias: f32,
    body_a: SolverBody,
    body_b: SolverBody,
    u: Vec2,
    r_a: Vec2,
    r_b: Vec2,
    mass: f32,
}

impl DistanceJoint {
    pub(crate) fn new(def: &DistanceJointDef) -> Self {
        DistanceJoint {
            local_anchor_a: def.local_anchor_a,
            local_anchor_b: def.local_anchor_b,
            length: def.length,
            frequency_hz: def.frequency_hz,
            damping_ratio: def.damping_ratio,
            max_force: def.max_force,
            impulse: 0.0,
            gamma: 0.0,
            bias: 0.0,
            body_a: SolverBody::default(),
            body_b: SolverBody::default(),
            u: Vec2::ZERO,
            r_a: Vec2::ZERO,
            r_b: Vec2::ZERO,
            mass: 0.0,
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

    /// Rest length, m.
    pub fn length(&self) -> f32 {
        self.length
    }

    /// Sets the rest length, m (finite, >= 0); takes effect at the next step.
    pub fn set_length(&mut self, length: f32) -> RigidResult<()> {
        check_non_negative("DistanceJoint.length", length)?;
        self.length = length;
        Ok(())
    }

    /// Spring natural frequency, Hz (0 = rigid).
    pub fn frequency(&self) -> f32 {
        self.frequency_hz
    }

    /// Sets the spring natural frequency, Hz (finite, >= 0; 0 = rigid).
    pub fn set_frequency(&mut self, hz: f32) -> RigidResult<()> {
        check_non_negative("DistanceJoint.frequency_hz", hz)?;
        self.frequency_hz = hz;
        Ok(())
    }

    /// Damping ratio.
    pub fn damping_ratio(&self) -> f32 {
        self.damping_ratio
    }

    /// Sets the damping ratio (finite, >= 0; 1 = critical).
    pub fn set_damping_ratio(&mut self, ratio: f32) -> RigidResult<()> {
        check_non_negative("DistanceJoint.damping_ratio", ratio)?;
        self.damping_ratio = ratio;
        Ok(())
    }

    /// Largest force along the line, N (infinite = no limit).
    pub fn max_force(&self) -> f32 {
        self.max_force
    }

    /// Sets the largest force along the line, N (> 0, may be infinite); takes effect at the
    /// next step.
    pub fn set_max_force(&mut self, force: f32) -> RigidResult<()> {
        check_max_force("DistanceJoint.max_force", force)?;
        self.max_force = force;
        Ok(())
    }

    /// Accumulated impulse of the last step along the line A → B, N s (positive pushes apart).
    pub fn impulse(&self) -> f32 {
        self.impulse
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

        self.r_a = qa.apply(self.local_anchor_a - a.local_center);
        self.r_b = qb.apply(self.local_anchor_b - b.local_center);
        self.u = pb.c + self.r_b - pa.c - self.r_a;

        // Coincident anchors have no direction: the row is switched off.
        let length = self.u.length();
        if length > LINEAR_SLOP {
            self.u *= 1.0 / length;
        } else {
            self.u = Vec2::ZERO;
        }

        let cr_au = cross(self.r_a, self.u);
        let cr_bu = cross(self.r_b, self.u);
        let mut inv_mass =
            a.inv_mass + a.inv_i * cr_au * cr_au + b.inv_mass + b.inv_i * cr_bu * cr_bu;
        self.mass = if inv_mass != 0.0 { 1.0 / inv_mass } else { 0.0 };

        if self.frequency_hz > 0.0 {
            let c = length - self.length;
            let omega = 2.0 * std::f32::consts::PI * self.frequency_hz;
            let damping = 2.0 * self.mass * self.damping_ratio * omega;
            let stiffness = self.mass * omega * omega;
            let h = data.step.dt;
            // The extra h in γ's denominator: λ is an impulse, not a force.
            self.gamma = h * (damping + h * stiffness);
            self.gamma = if self.gamma != 0.0 {
                1.0 / self.gamma
            } else {
                0.0
            };
            self.bias = c * h * stiffness * self.gamma;
            inv_mass += self.gamma;
            self.mass = if inv_mass != 0.0 { 1.0 / inv_mass } else { 0.0 };
        } else {
            self.gamma = 0.0;
            self.bias = 0.0;
        }

        if data.step.warm_starting {
            self.impulse *= data.step.dt_ratio;
            let p = self.impulse * self.u;
            va -= a.inv_mass * p;
            wa -= a.inv_i * cross(self.r_a, p);
            vb += b.inv_mass * p;
            wb += b.inv_i * cross(self.r_b, p);
        } else {
            self.impulse = 0.0;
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

        let vpa = va + cross_sv(wa, self.r_a);
        let vpb = vb + cross_sv(wb, self.r_b);
        let cdot = self.u.dot(vpb - vpa);

        let mut impulse = -self.mass * (cdot + self.bias + self.gamma * self.impulse);
        // Motor-style limit: clamp the accumulated impulse to ±max_force·dt and apply only the
        // change. Below the limit (and with none) this is Box2D's arithmetic exactly, so a
        // limit that is never reached changes no bit.
        let accumulated = self.impulse + impulse;
        let max_impulse = self.max_force * data.step.dt;
        if accumulated > max_impulse {
            impulse = max_impulse - self.impulse;
            self.impulse = max_impulse;
        } else if accumulated < -max_impulse {
            impulse = -max_impulse - self.impulse;
            self.impulse = -max_impulse;
        } else {
            self.impulse = accumulated;
        }

        let p = impulse * self.u;
        va -= a.inv_mass * p;
        wa -= a.inv_i * cross(self.r_a, p);
        vb += b.inv_mass * p;
        wb += b.inv_i * cross(self.r_b, p);

        data.velocities[a.index].v = va;
        data.velocities[a.index].w = wa;
        data.velocities[b.index].v = vb;
        data.velocities[b.index].w = wb;
    }

    pub(crate) fn solve_position_constraints(&mut self, data: &mut SolverData<'_>) -> bool {
        // A spring is allowed to stretch; only the rigid rod is corrected.
        if self.frequency_hz > 0.0 {
            return true;
        }
        let (a, b) = (self.body_a, self.body_b);
        let (mut ca, mut aa) = (data.positions[a.index].c, data.positions[a.index].a);
        let (mut cb, mut ab) = (data.positions[b.index].c, data.positions[b.index].a);
        let (qa, qb) = (Rot::new(aa), Rot::new(ab));

        let ra = qa.apply(self.local_anchor_a - a.local_center);
        let rb = qb.apply(self.local_anchor_b - b.local_center);
        let (length, u) = normalize(cb + rb - ca - ra);
        let c = (length - self.length).clamp(-MAX_LINEAR_CORRECTION, MAX_LINEAR_CORRECTION);

        let impulse = -self.mass * c;
        let p = impulse * u;
        ca -= a.inv_mass * p;
        aa -= a.inv_i * cross(ra, p);
        cb += b.inv_mass * p;
        ab += b.inv_i * cross(rb, p);

        data.positions[a.index].c = ca;
        data.positions[a.index].a = aa;
        data.positions[b.index].c = cb;
        data.positions[b.index].a = ab;

        c.abs() < LINEAR_SLOP
    }

    pub(crate) fn reaction_force(&self, inv_dt: f32) -> Vec2 {
        (inv_dt * self.impulse) * self.u
    }
}
