//! The fast pipeline's body contacts, split between the serial part and the parallel jobs.
//!
//! `SolvePressure` and `SolveDamping` run the body contacts before the particle pairs, in
//! list order. A contact changes only its particle's velocity and, for a dynamic body, that
//! body's velocity, which later contacts of the body read (damping) or add to (both). So the
//! contacts of static bodies (the walls: most of them) can run in the pressure and damping
//! jobs, each job doing its own particles' contacts before its pairs, and only the dynamic
//! bodies' side stays serial. Every particle still gets its contacts in list order, before its
//! pairs, so results are unchanged to the bit.

use crate::bodies::{FluidBody, FluidFixture};
use crate::config::StepConsts;
use crate::coupling::BodyContact;
use crate::stages::{body_pressure_impulse, damp_body_contact};
use crate::storage::Particles;
use glam::Vec2;

/// The body contacts of a sub-step with where each fixture's run starts: the list is
/// fixture-major (`coupling::update_body_contacts`), each fixture's run in slot order.
#[derive(Clone, Copy)]
pub(crate) struct ByFixture<'a> {
    pub bcs: &'a [BodyContact],
    /// `starts[f] .. starts[f + 1]`: fixture `f`'s run in `bcs`.
    pub starts: &'a [u32],
}

impl ByFixture<'_> {
    /// Calls `f` on the contacts of the particles in slots `lo .. hi`, fixture by fixture, so
    /// each particle's in list order.
    #[inline]
    fn in_slots(&self, lo: usize, hi: usize, mut f: impl FnMut(&BodyContact)) {
        for w in self.starts.windows(2) {
            let run = &self.bcs[w[0] as usize..w[1] as usize];
            debug_assert!(run.windows(2).all(|p| p[0].particle < p[1].particle));
            let from = run.partition_point(|c| (c.particle as usize) < lo);
            for c in run[from..].iter().take_while(|c| (c.particle as usize) < hi) {
                f(c);
            }
        }
    }
}

/// Mask bits (`coupling::NearFixtures::mask`) of the fixtures on dynamic bodies: a particle
/// without any of them has no contact with a dynamic body.
pub(crate) fn dynamic_bits(fixtures: &[FluidFixture], bodies: &[FluidBody]) -> u64 {
    let mut bits = 0;
    for (f, fixture) in fixtures.iter().enumerate() {
        if bodies[fixture.body as usize].is_dynamic() {
            bits |= crate::coupling::fixture_bit(f);
        }
    }
    bits
}

/// The serial part of the body contacts' `SolvePressure`: the dynamic bodies' impulses (the
/// particles' side is [`pressure_in_job`]'s).
pub(crate) fn pressure_bodies(
    parts: &Particles,
    by: ByFixture<'_>,
    bodies: &mut [FluidBody],
    k: &StepConsts,
) {
    for w in by.starts.windows(2) {
        let run = &by.bcs[w[0] as usize..w[1] as usize];
        let Some(first) = run.first() else { continue };
        if !bodies[first.body as usize].is_dynamic() {
            continue;
        }
        for bc in run {
            let f = body_pressure_impulse(&parts.pressure, bc, k);
            bodies[bc.body as usize].apply_linear_impulse(f, parts.pos[bc.particle as usize]);
        }
    }
}

/// The particles' side of the body contacts' `SolvePressure` for the job of slots
/// `offset .. offset + vel.len()`, before its pairs.
#[inline]
pub(crate) fn pressure_in_job(
    by: ByFixture<'_>,
    pressure: &[f32],
    offset: usize,
    vel: &mut [Vec2],
    k: &StepConsts,
) {
    by.in_slots(offset, offset + vel.len(), |bc| {
        let f = body_pressure_impulse(pressure, bc, k);
        vel[bc.particle as usize - offset] -= k.particle_inv_mass * f;
    });
}

/// The serial part of the body contacts' `SolveDamping`, in list order: every contact with a
/// dynamic body, and every contact of a particle that may have one (a mask bit in
/// `dynamic`); [`damping_in_job`] does the rest.
pub(crate) fn damping_serial(
    parts: &mut Particles,
    by: ByFixture<'_>,
    bodies: &mut [FluidBody],
    mask: &[u64],
    dynamic: u64,
    k: &StepConsts,
) {
    if dynamic == 0 {
        return;
    }
    for w in by.starts.windows(2) {
        let run = &by.bcs[w[0] as usize..w[1] as usize];
        let Some(first) = run.first() else { continue };
        let on_dynamic = bodies[first.body as usize].is_dynamic();
        for bc in run {
            let a = bc.particle as usize;
            if !on_dynamic && mask[a] & dynamic == 0 {
                continue;
            }
            let body = &mut bodies[bc.body as usize];
            let p = parts.pos[a];
            if let Some(f) = damp_body_contact(&mut parts.vel[a], p, body, bc, k) {
                body.apply_linear_impulse(-f, p);
            }
        }
    }
}

/// The body contacts' `SolveDamping` that [`damping_serial`] left, for the job of slots
/// `offset .. offset + vel.len()` (positions `pos`, the same slots), before its pairs: contacts
/// with static bodies of particles without a dynamic one, whose bodies nothing changes.
#[inline]
#[allow(clippy::too_many_arguments)]
pub(crate) fn damping_in_job(
    by: ByFixture<'_>,
    bodies: &[FluidBody],
    mask: &[u64],
    dynamic: u64,
    offset: usize,
    vel: &mut [Vec2],
    pos: &[Vec2],
    k: &StepConsts,
) {
    by.in_slots(offset, offset + vel.len(), |bc| {
        let a = bc.particle as usize;
        let body = &bodies[bc.body as usize];
        if body.is_dynamic() || mask[a] & dynamic != 0 {
            return;
        }
        let i = a - offset;
        let f = damp_body_contact(&mut vel[i], pos[i], body, bc, k);
        debug_assert!(f.is_none() || body.inv_mass == 0.0, "a static body takes no impulse");
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    fn contact(particle: u32, body: u32) -> BodyContact {
        BodyContact {
            particle,
            body,
            fixture: 0,
            weight: 0.5,
            normal: Vec2::X,
            mass: 1.0,
        }
    }

    /// Jobs covering the slots meet every contact once, each particle's in list order.
    #[test]
    fn jobs_meet_each_contact_once_in_list_order() {
        let bcs = [
            contact(1, 0),
            contact(4, 0),
            contact(9, 0),
            contact(4, 1),
            contact(5, 1),
            contact(0, 2),
            contact(9, 2),
        ];
        let starts = [0, 3, 5, 5, 7];
        let by = ByFixture {
            bcs: &bcs,
            starts: &starts,
        };
        let mut seen = Vec::new();
        for (lo, hi) in [(0, 3), (3, 5), (5, 10)] {
            by.in_slots(lo, hi, |c| seen.push((c.particle, c.body)));
        }
        assert_eq!(
            seen,
            vec![(1, 0), (0, 2), (4, 0), (4, 1), (9, 0), (5, 1), (9, 2)]
        );
        // Per particle, the order of the list.
        for p in [4, 9] {
            let in_list: Vec<_> = bcs.iter().filter(|c| c.particle == p).map(|c| c.body).collect();
            let met: Vec<_> = seen.iter().filter(|c| c.0 == p).map(|c| c.1).collect();
            assert_eq!(in_list, met);
        }
    }
}
