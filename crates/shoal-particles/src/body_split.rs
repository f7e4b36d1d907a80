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
            for c in run[from..]
                .iter()
                .take_while(|c| (c.particle as usize) < hi)
            {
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
        debug_assert!(
            f.is_none() || body.inv_mass == 0.0,
            "a static body takes no impulse"
        );
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bodies::{FluidBodies, FluidBodyDesc};
    use crate::stages::{body_damping, body_pressure};
    use crate::ParticleSystemDef;
    use shoal_rigid::{CircleShape, Shape, Transform};

    /// Particles 0..8 near a static body (fixtures 0 and 2) and a dynamic one (fixture 1):
    /// some touch one fixture, some two static ones, some a static and the dynamic one.
    fn scene() -> (Particles, FluidBodies, Vec<BodyContact>, Vec<u32>, Vec<u64>) {
        let mut parts = Particles::default();
        for i in 0..8 {
            let f = i as f32;
            let p = Vec2::new(0.3 * f, 0.1 * f - 0.2);
            let v = Vec2::new(0.7 - 0.2 * f, 0.05 * f * f - 0.3);
            parts.push(p, v, 0, 0);
            parts.pressure[i] = 0.01 * (f + 1.0);
        }
        let mut bodies = FluidBodies::new();
        bodies.push_body(FluidBodyDesc::fixed(0, Transform::IDENTITY));
        let circle = Shape::Circle(CircleShape {
            center: Vec2::ZERO,
            radius: 0.5,
        });
        bodies.push_fixture(0, circle);
        bodies.push_body(FluidBodyDesc {
            key: 1,
            transform: Transform::IDENTITY,
            previous_transform: Transform::IDENTITY,
            world_center: Vec2::new(0.4, 0.1),
            linear_velocity: Vec2::new(-0.3, 0.2),
            angular_velocity: 0.8,
            inv_mass: 2.0,
            inv_inertia: 5.0,
        });
        bodies.push_fixture(1, circle);
        bodies.push_fixture_to(0, 2, circle);
        let c = |particle: u32, body: u32, fixture: u32| {
            let t = particle as f32 + 3.0 * fixture as f32;
            BodyContact {
                particle,
                body,
                fixture,
                weight: 0.2 + 0.05 * t,
                normal: Vec2::new(t.cos(), t.sin()),
                mass: 0.004 + 0.001 * t,
            }
        };
        // Fixture-major, each fixture's run in slot order.
        let bcs = vec![
            c(0, 0, 0),
            c(2, 0, 0),
            c(3, 0, 0),
            c(6, 0, 0),
            c(2, 1, 1),
            c(4, 1, 1),
            c(5, 1, 1),
            c(1, 0, 2),
            c(3, 0, 2),
            c(5, 0, 2),
            c(7, 0, 2),
        ];
        let starts = vec![0, 4, 7, 11];
        // Fixture 1's box holds particles 2, 4, 5 (its contacts) and 7 (no contact).
        let mut mask = vec![0u64; 8];
        for a in [0, 2, 3, 6] {
            mask[a] |= 1;
        }
        for a in [2, 4, 5, 7] {
            mask[a] |= 2;
        }
        for a in [1, 3, 5, 7] {
            mask[a] |= 4;
        }
        (parts, bodies, bcs, starts, mask)
    }

    fn bits(parts: &Particles, bodies: &FluidBodies) -> Vec<u32> {
        let b = bodies.bodies().iter();
        let bv = b.flat_map(|b| [b.linear_velocity.x, b.linear_velocity.y, b.angular_velocity]);
        let pv = parts.vel.iter().flat_map(|v| [v.x, v.y]);
        pv.chain(bv).map(f32::to_bits).collect()
    }

    /// The split gives liquidfun's serial loops bit for bit, whatever the jobs' cut.
    #[test]
    fn split_body_contacts_match_the_serial_loops() {
        let def = ParticleSystemDef {
            radius: 0.125,
            density: 0.005,
            ..Default::default()
        };
        let k = StepConsts::new(&def, 0.001).unwrap();
        let (_, bodies0, bcs, starts, mask) = scene();
        let by = ByFixture {
            bcs: &bcs,
            starts: &starts,
        };
        let (mut serial, mut sb) = (scene().0, bodies0.clone());
        body_pressure(&mut serial, &bcs, sb.bodies_mut(), &k);
        body_damping(&mut serial, &bcs, sb.bodies_mut(), &k);
        let dynamic = dynamic_bits(bodies0.fixtures(), bodies0.bodies());
        assert_eq!(dynamic, 2);
        for cut in [
            vec![0, 8],
            vec![0, 3, 5, 8],
            vec![0, 1, 2, 3, 4, 5, 6, 7, 8],
        ] {
            let (mut split, mut b) = (scene().0, bodies0.clone());
            pressure_bodies(&split, by, b.bodies_mut(), &k);
            for w in cut.windows(2) {
                let (lo, hi) = (w[0], w[1]);
                pressure_in_job(by, &split.pressure, lo, &mut split.vel[lo..hi], &k);
            }
            damping_serial(&mut split, by, b.bodies_mut(), &mask, dynamic, &k);
            for w in cut.windows(2) {
                let (lo, hi) = (w[0], w[1]);
                let (vel, pos) = (&mut split.vel[lo..hi], &split.pos[lo..hi]);
                damping_in_job(by, b.bodies(), &mask, dynamic, lo, vel, pos, &k);
            }
            assert_eq!(bits(&split, &b), bits(&serial, &sb), "cut {cut:?}");
        }
    }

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
            let in_list: Vec<_> = bcs
                .iter()
                .filter(|c| c.particle == p)
                .map(|c| c.body)
                .collect();
            let met: Vec<_> = seen.iter().filter(|c| c.0 == p).map(|c| c.1).collect();
            assert_eq!(in_list, met);
        }
    }
}
