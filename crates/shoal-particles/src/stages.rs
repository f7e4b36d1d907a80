//! liquidfun's velocity and position stages of one sub-step for plain water, one function per
//! stage, each doing its loops in liquidfun's order (docs/liquidfun-algorithm.md §2, §4, §6):
//! the reference pipeline (`system/reference.rs`) calls them one after another. The fast
//! pipeline fuses them into fewer passes (`fused`); the loops over body contacts are shared.

use crate::bodies::FluidBody;
use crate::config::{StepConsts, MIN_PARTICLE_WEIGHT};
use crate::contact::Contact;
use crate::coupling::BodyContact;
use crate::grid::Grid;
use crate::math::{b2_max, b2_min};
use crate::storage::Particles;
use glam::Vec2;

/// Runs `f(contact, &mut data[a], &mut data[b])` over each particle contact in liquidfun's
/// list order.
fn contact_pass<T: Copy, F: Fn(&Contact, &mut T, &mut T)>(grid: &Grid, data: &mut [T], f: F) {
    for list in &grid.strip_contacts[..grid.strip_count()] {
        run_list(list, 0, data, &f);
    }
}

/// One contact list in order. Contacts sharing `a` are consecutive and never have `b == a`, so
/// `data[a]` is kept in a register over its run: the same operations in the same order as
/// liquidfun's loop, without a store-to-load round trip per contact.
#[inline(always)]
pub(crate) fn run_list<T: Copy, F: Fn(&Contact, &mut T, &mut T)>(
    list: &[Contact],
    offset: usize,
    data: &mut [T],
    f: &F,
) {
    let mut i = 0;
    while i < list.len() {
        let a = list[i].a;
        let mut va = data[a as usize - offset];
        while i < list.len() && list[i].a == a {
            let c = &list[i];
            f(c, &mut va, &mut data[c.b as usize - offset]);
            i += 1;
        }
        data[a as usize - offset] = va;
    }
}

/// `ComputeWeight`: body-contact weights first, then both ends of every particle contact.
pub(crate) fn compute_weight(parts: &mut Particles, grid: &Grid, bcs: &[BodyContact]) {
    parts.weight.fill(0.0);
    for bc in bcs {
        parts.weight[bc.particle as usize] += bc.weight;
    }
    contact_pass(grid, &mut parts.weight, |c, wa, wb| {
        *wa += c.weight;
        *wb += c.weight;
    });
}

/// liquidfun's per-particle pressure of a weight sum (`SolvePressure`'s first loop).
#[inline(always)]
pub(crate) fn pressure_fn(k: &StepConsts) -> impl Fn(f32) -> f32 + Copy + Sync {
    let (ppw, max_p) = (k.pressure_per_weight, k.max_pressure);
    move |w: f32| b2_min(ppw * b2_max(0.0, w - MIN_PARTICLE_WEIGHT), max_p)
}

/// `SolveForce`: the pending force (user forces and `SolveCollision`'s parked velocity).
pub(crate) fn solve_force(parts: &mut Particles, k: &StepConsts) {
    if !parts.has_force {
        return;
    }
    let velocity_per_force = k.dt * k.particle_inv_mass;
    for (v, f) in parts.vel.iter_mut().zip(parts.force.iter_mut()) {
        *v += velocity_per_force * *f;
        *f = Vec2::ZERO;
    }
    parts.has_force = false;
}

/// `SolveGravity` (skipped at zero gravity).
pub(crate) fn solve_gravity(parts: &mut Particles, k: &StepConsts) {
    let g = k.gravity_dv;
    if g != Vec2::ZERO {
        parts.vel.iter_mut().for_each(|v| *v += g);
    }
}

/// `SolvePressure`: per-particle pressure from the weight excess, body contacts first (the wall
/// acts like a neighbour of pressure `ppw · w`, unclamped), then particle pairs.
pub(crate) fn solve_pressure(
    parts: &mut Particles,
    grid: &Grid,
    bcs: &[BodyContact],
    bodies: &mut [FluidBody],
    k: &StepConsts,
) {
    let pressure_of = pressure_fn(k);
    for (h, &w) in parts.pressure.iter_mut().zip(&parts.weight) {
        *h = pressure_of(w);
    }
    body_pressure(parts, bcs, bodies, k);
    let vpp = k.velocity_per_pressure;
    let h = &parts.pressure;
    contact_pass(grid, &mut parts.vel, |c, va, vb| {
        let f = vpp * c.weight * (h[c.a as usize] + h[c.b as usize]) * c.normal;
        *va -= f;
        *vb += f;
    });
}

/// `SolvePressure`'s body-contact loop (the pressures already computed).
pub(crate) fn body_pressure(
    parts: &mut Particles,
    bcs: &[BodyContact],
    bodies: &mut [FluidBody],
    k: &StepConsts,
) {
    for bc in bcs {
        let a = bc.particle as usize;
        let f = body_pressure_impulse(&parts.pressure, bc, k);
        parts.vel[a] -= k.particle_inv_mass * f;
        bodies[bc.body as usize].apply_linear_impulse(f, parts.pos[a]);
    }
}

/// The impulse of one body contact in `SolvePressure` (on the body; the particle gets minus
/// it): a function of the pressures alone, never of a velocity.
#[inline(always)]
pub(crate) fn body_pressure_impulse(pressure: &[f32], bc: &BodyContact, k: &StepConsts) -> Vec2 {
    let (ppw, vpp) = (k.pressure_per_weight, k.velocity_per_pressure);
    let h = pressure[bc.particle as usize] + ppw * bc.weight;
    vpp * bc.weight * bc.mass * h * bc.normal
}

/// `SolveDamping`: Gauss–Seidel over body contacts, then particle contacts, damping the
/// approaching normal velocity by `max(strength · w, min(|vn|/v_c, 0.5))`.
pub(crate) fn solve_damping(
    parts: &mut Particles,
    grid: &Grid,
    bcs: &[BodyContact],
    bodies: &mut [FluidBody],
    k: &StepConsts,
) {
    body_damping(parts, bcs, bodies, k);
    let (lin, quad) = (k.linear_damping, k.quadratic_damping);
    contact_pass(grid, &mut parts.vel, |c, va, vb| {
        let vn = (*vb - *va).dot(c.normal);
        if vn < 0.0 {
            let damping = b2_max(lin * c.weight, b2_min(-quad * vn, 0.5));
            let f = damping * vn * c.normal;
            *va += f;
            *vb -= f;
        }
    });
}

/// `SolveDamping`'s body-contact loop.
pub(crate) fn body_damping(
    parts: &mut Particles,
    bcs: &[BodyContact],
    bodies: &mut [FluidBody],
    k: &StepConsts,
) {
    for bc in bcs {
        let a = bc.particle as usize;
        let body = &mut bodies[bc.body as usize];
        let p = parts.pos[a];
        if let Some(f) = damp_body_contact(&mut parts.vel[a], p, body, bc, k) {
            body.apply_linear_impulse(-f, p);
        }
    }
}

/// One body contact of `SolveDamping` on the particle at `p` with velocity `v`: damps `v` and
/// returns the impulse taken from the body (minus it goes to the body), if the pair approaches.
#[inline(always)]
pub(crate) fn damp_body_contact(
    v: &mut Vec2,
    p: Vec2,
    body: &FluidBody,
    bc: &BodyContact,
    k: &StepConsts,
) -> Option<Vec2> {
    let (lin, quad) = (k.linear_damping, k.quadratic_damping);
    let rel = body.velocity_at(p) - *v;
    let vn = rel.dot(bc.normal);
    if vn < 0.0 {
        let damping = b2_max(lin * bc.weight, b2_min(-quad * vn, 0.5));
        let f = damping * bc.mass * vn * bc.normal;
        *v += k.particle_inv_mass * f;
        Some(f)
    } else {
        None
    }
}

/// liquidfun's velocity cap of one particle (`LimitVelocity`).
#[inline(always)]
pub(crate) fn limit_one(v: &mut Vec2, cv2: f32) {
    let v2 = v.dot(*v);
    if v2 > cv2 {
        *v *= (cv2 / v2).sqrt();
    }
}

/// `LimitVelocity`: caps speed at one diameter per sub-step.
pub(crate) fn limit_velocity(parts: &mut Particles, k: &StepConsts) {
    let cv2 = k.critical_velocity_sq;
    parts.vel.iter_mut().for_each(|v| limit_one(v, cv2));
}

/// Symplectic Euler position update.
pub(crate) fn integrate(parts: &mut Particles, k: &StepConsts) {
    let dt = k.dt;
    for (p, &v) in parts.pos.iter_mut().zip(&parts.vel) {
        *p += dt * v;
    }
}
