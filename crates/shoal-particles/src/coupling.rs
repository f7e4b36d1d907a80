//! Particle–body interaction: liquidfun's `UpdateBodyContacts` (§5) and the anti-tunnelling
//! `SolveCollision` (§7).

use crate::bodies::{FluidBodies, FluidBody, FluidFixture};
use crate::clearance::ray_end_reach;
use crate::config::StepConsts;
use crate::grid::{keys_in_box, Grid, KeyWindow};
use crate::storage::Particles;
use glam::Vec2;
use rayon::prelude::*;
use shoal_rigid::math::cross;
use shoal_rigid::settings::LINEAR_SLOP;
use shoal_rigid::shape::RayCastInput;
use shoal_rigid::{Aabb, Shape};

/// A particle touching a fixture.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyContact {
    /// Slot of the particle.
    pub particle: u32,
    /// Index of the body in the [`FluidBodies`] snapshot.
    pub body: u32,
    /// Index of the fixture in the snapshot.
    pub fixture: u32,
    /// `1 - distance/d`; above 1 inside polygons.
    pub weight: f32,
    /// Unit normal from the particle towards the body.
    pub normal: Vec2,
    /// Effective mass of the pair along the normal, kg.
    pub mass: f32,
}

/// Box of all particle centres (liquidfun's `ComputeAABB` before its expansion).
pub(crate) fn particle_bounds(pos: &[Vec2]) -> Aabb {
    let mut lo = Vec2::splat(f32::MAX);
    let mut hi = Vec2::splat(-f32::MAX);
    for &p in pos {
        lo = lo.min(p);
        hi = hi.max(p);
    }
    Aabb::new(lo, hi)
}

/// Rebuilds `out` from scratch: per fixture (snapshot order), per particle in key order.
/// Fixtures are searched in parallel if asked, each into its own list of `scratch`; the lists
/// are joined in fixture order, so the result does not depend on it. With `marked` (this
/// sub-step's [`NearFixtures::mark`]), each fixture's particles are read from its candidates
/// instead of searched again.
#[allow(clippy::too_many_arguments)]
pub(crate) fn update_body_contacts(
    pos: &[Vec2],
    keys: &[u64],
    bounds: Option<Aabb>,
    bodies: &FluidBodies,
    k: &StepConsts,
    out: &mut Vec<BodyContact>,
    scratch: &mut Vec<Vec<BodyContact>>,
    parallel: bool,
    marked: Option<&NearFixtures>,
) {
    out.clear();
    let nf = bodies.fixtures().len();
    if nf == 0 {
        return;
    }
    // Only fixtures that no particle can touch are skipped, so any box holding every particle
    // gives the same contacts.
    let query = bounds
        .unwrap_or_else(|| particle_bounds(pos))
        .expanded(k.diameter);
    if scratch.len() < nf {
        scratch.resize_with(nf, Vec::new);
    }
    let work = |(fi, list): (usize, &mut Vec<BodyContact>)| {
        list.clear();
        let fixture = &bodies.fixtures()[fi];
        if !fixture.fat_aabb().overlaps(&query) {
            return;
        }
        let body = &bodies.bodies()[fixture.body as usize];
        let mut contact = |a: usize, room: f32| {
            let ap = pos[a];
            // Most particles of the box are provably beyond contact range: skip the exact
            // distance, which would find no contact.
            if k.diameter < room {
                debug_assert!(
                    fixture.shape.compute_distance(&body.transform, ap).distance >= k.diameter
                );
                return;
            }
            let pd = fixture.shape.compute_distance(&body.transform, ap);
            if pd.distance < k.diameter {
                let n = pd.normal;
                let rpn = cross(ap - body.world_center, n);
                let inv_m = k.particle_inv_mass + body.inv_mass + body.inv_inertia * rpn * rpn;
                list.push(BodyContact {
                    particle: a as u32,
                    body: fixture.body,
                    fixture: fi as u32,
                    weight: 1.0 - pd.distance * k.inv_diameter,
                    normal: -n,
                    mass: if inv_m > 0.0 { 1.0 / inv_m } else { 0.0 },
                });
            }
        };
        if let Some(near) = marked {
            for &(a, room) in &near.candidates[fi] {
                contact(a as usize, room);
            }
        } else {
            let aabb = fixture.aabb();
            keys_in_box(keys, aabb.lower, aabb.upper, k.inv_diameter, |a| {
                contact(a, fixture.clearance.room(pos[a]))
            });
        }
    };
    if parallel && !crate::pool::serial() {
        scratch[..nf].par_iter_mut().enumerate().for_each(work);
    } else {
        scratch[..nf].iter_mut().enumerate().for_each(work);
    }
    for list in &scratch[..nf] {
        out.extend_from_slice(list);
    }
}

/// Particles inside some fixture's [`solve_collision`] search box: per slot, a mask of the
/// fixtures whose box holds it (all zero between steps), and the marked slots, with each
/// fixture's search window. The parallel mode moves every other particle in the damping pass,
/// and these ones there too after their `SolveCollision` (see [`NearPass`]).
#[derive(Default)]
pub(crate) struct NearFixtures {
    /// Bit `f` for fixture `f`; bit 63 for fixture 63 and every later one (those are told
    /// apart by their windows).
    pub mask: Vec<u64>,
    /// Per marked slot, the least over those fixtures of how far beyond its carried ray start
    /// the particle is clear of the fixture ([`crate::clearance::Clearance::room`] less `carry`):
    /// a ray ending closer than that to the particle hits none of them.
    pub room: Vec<f32>,
    pub list: Vec<u32>,
    /// Per fixture, the slots of its search box in key order that may touch it (not proven
    /// clear by more than the contact range), each with its
    /// [`crate::clearance::Clearance::room`].
    pub candidates: Vec<Vec<(u32, f32)>>,
    /// Search window of each fixture, in fixture order.
    pub windows: Vec<KeyWindow>,
    /// Particles whose collision waits for the swept box of all particles (see
    /// [`NearPass::collide`]).
    pub deferred: std::sync::Mutex<Vec<u32>>,
}

/// The mask bit of fixture `f` in [`NearFixtures::mask`].
pub(crate) fn fixture_bit(f: usize) -> u64 {
    1 << f.min(63)
}

impl NearFixtures {
    /// Marks the particles of every fixture's search box (`keys` sorted, one per slot, at
    /// `pos`), for the first sub-step if `carried`; those not proven farther than `diameter`
    /// from the fixture are its body-contact candidates.
    pub fn mark(
        &mut self,
        keys: &[u64],
        pos: &[Vec2],
        bodies: &FluidBodies,
        (diameter, inv_d): (f32, f32),
        carried: bool,
    ) {
        self.mask.resize(keys.len(), 0);
        self.room.resize(keys.len(), 0.0);
        self.windows.clear();
        let nf = bodies.fixtures().len();
        if self.candidates.len() < nf {
            self.candidates.resize_with(nf, Vec::new);
        }
        let (mask, room, list) = (&mut self.mask, &mut self.room, &mut self.list);
        for (f, fixture) in bodies.fixtures().iter().enumerate() {
            let aabb = fixture.aabb();
            self.windows
                .push(KeyWindow::of_box(aabb.lower, aabb.upper, inv_d));
            let (bit, clearance) = (fixture_bit(f), &fixture.clearance);
            let candidates = &mut self.candidates[f];
            candidates.clear();
            keys_in_box(keys, aabb.lower, aabb.upper, inv_d, |a| {
                let p = pos[a];
                let clear = clearance.room(p);
                // `update_body_contacts` skips a particle proven out of contact range (its
                // distance would find no contact), so only the others are listed.
                if diameter < clear {
                    debug_assert!({
                        let body = &bodies.bodies()[fixture.body as usize];
                        fixture.shape.compute_distance(&body.transform, p).distance >= diameter
                    });
                } else {
                    candidates.push((a as u32, clear));
                }
                let carry = if carried { clearance.carry(p) } else { 0.0 };
                // Never NaN (`max` drops it), so `min` below keeps every fixture's bound.
                let r = (clear - carry).max(f32::NEG_INFINITY);
                if mask[a] == 0 {
                    list.push(a as u32);
                    room[a] = r;
                } else {
                    room[a] = room[a].min(r);
                }
                mask[a] |= bit;
            });
        }
    }

    /// Back to no marks.
    pub fn clear(&mut self) {
        for &a in &self.list {
            self.mask[a as usize] = 0;
        }
        self.list.clear();
    }
}

/// The parallel mode's [`solve_collision`], one particle at a time as the damping pass
/// finishes it. liquidfun skips a fixture whose fat box misses the swept box of all particles,
/// which is known only after that pass; a particle's own swept box lies inside it, so when
/// that box meets the fixture's the fixture is not skipped, and when it does not the ray
/// (start and end outside the fat box) misses anyway, unless the first sub-step's carried ray
/// start makes it hit: only then does the particle wait ([`NearFixtures::deferred`]) for
/// [`collide_deferred`]. Either way each particle gets exactly `solve_collision`'s result.
pub(crate) struct NearPass<'a> {
    pub mask: &'a [u64],
    pub room: &'a [f32],
    pub windows: &'a [KeyWindow],
    pub fixtures: &'a [FluidFixture],
    pub bodies: &'a [FluidBody],
    pub keys: &'a [u64],
    pub first_iteration: bool,
    pub deferred: &'a std::sync::Mutex<Vec<u32>>,
}

impl NearPass<'_> {
    /// True when the particle in `slot` at `ap` moving at `v` is provably not hit by any of
    /// its fixtures' rays ([`NearFixtures::room`]): [`NearPass::collide`] would change
    /// nothing.
    #[inline]
    pub fn clear(&self, slot: usize, ap: Vec2, v: Vec2, k: &StepConsts) -> bool {
        ray_end_reach(ap, v, k.dt) < self.room[slot]
    }

    /// `SolveCollision` for the particle in `slot` at `ap` with velocity `v` and pending
    /// force `force`. Returns whether a force was added, or `None` (nothing changed) if the
    /// particle was deferred.
    pub fn collide(
        &self,
        slot: usize,
        ap: Vec2,
        v: &mut Vec2,
        force: &mut Vec2,
        k: &StepConsts,
    ) -> Option<bool> {
        let (mut nv, mut nf, mut any) = (*v, *force, false);
        // One fixture's ray; false if the particle must wait.
        let mut one = |f: usize| -> bool {
            let fixture = &self.fixtures[f];
            // A particle provably clear of the fixture by more than its ray's reach is not hit
            // (`ray_step` would return `None`, which changes nothing below).
            let reach = fixture
                .clearance
                .ray_reach(ap, nv, k.dt, self.first_iteration);
            let body = &self.bodies[fixture.body as usize];
            if fixture.clearance.clear_of(ap, reach) {
                debug_assert!(ray_step(fixture, body, k, self.first_iteration, ap, nv).is_none());
                return true;
            }
            let hit = ray_step(fixture, body, k, self.first_iteration, ap, nv);
            let p2 = ap + k.dt * *v;
            let own = Aabb::new(ap.min(p2), ap.max(p2));
            if !fixture.fat_aabb().overlaps(&own) {
                return hit.is_none();
            }
            if let Some((v, f)) = hit {
                nv = v;
                if f.x != 0.0 || f.y != 0.0 {
                    nf += f;
                    any = true;
                }
            }
            true
        };
        // The fixtures whose window holds the particle, in fixture order.
        let mut bits = self.mask[slot];
        let mut waits = false;
        while bits != 0 && !waits {
            let f = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            if f < 63 {
                waits = !one(f);
            } else {
                let key = self.keys[slot];
                for g in 63..self.fixtures.len() {
                    if self.windows[g].contains(key) && !one(g) {
                        waits = true;
                        break;
                    }
                }
            }
        }
        if waits {
            let mut d = self.deferred.lock().unwrap_or_else(|e| e.into_inner());
            d.push(slot as u32);
            return None;
        }
        (*v, *force) = (nv, nf);
        Some(any)
    }
}

/// [`solve_collision`] and the position update for the particles [`NearPass::collide`]
/// deferred, once the swept box `query` of all particles is known.
pub(crate) fn collide_deferred(
    parts: &mut Particles,
    keys: &[u64],
    near: &NearFixtures,
    bodies: &FluidBodies,
    k: &StepConsts,
    first_iteration: bool,
    query: &Aabb,
) {
    let mut deferred = near.deferred.lock().unwrap_or_else(|e| e.into_inner());
    for &a in deferred.iter() {
        let a = a as usize;
        let fixtures = bodies.fixtures().iter().zip(&near.windows);
        for (fixture, window) in fixtures {
            if !fixture.fat_aabb().overlaps(query) || !window.contains(keys[a]) {
                continue;
            }
            let body = &bodies.bodies()[fixture.body as usize];
            if let Some((v, f)) = ray_step(
                fixture,
                body,
                k,
                first_iteration,
                parts.pos[a],
                parts.vel[a],
            ) {
                parts.vel[a] = v;
                if f.x != 0.0 || f.y != 0.0 {
                    parts.force[a] += f;
                    parts.has_force = true;
                }
            }
        }
        parts.pos[a] += k.dt * parts.vel[a];
    }
    deferred.clear();
}

/// One fixture's `SolveCollision` on a particle at `ap` moving at `av`: if the step crosses
/// the surface, the new velocity (stopping `b2_linearSlop` in front of it) and the removed
/// momentum parked as force.
#[inline]
fn ray_step(
    fixture: &FluidFixture,
    body: &FluidBody,
    k: &StepConsts,
    first_iteration: bool,
    ap: Vec2,
    av: Vec2,
) -> Option<(Vec2, Vec2)> {
    // Even for a resting body liquidfun maps the point through xf0⁻¹ and xf, which
    // rounds; doing the same keeps wall clamps bit-faithful.
    let p1 = if first_iteration {
        carried_start(&fixture.shape, body, ap)
    } else {
        ap
    };
    let input = RayCastInput {
        p1,
        p2: ap + k.dt * av,
        max_fraction: 1.0,
    };
    // A ray outside the fat box stays `b2_aabbExtension` (0.1 m) clear of the shape, far beyond
    // any rounding of the cast: it misses, so skip the cast.
    let reach = Aabb::new(input.p1.min(input.p2), input.p1.max(input.p2));
    if !fixture.fat_aabb().overlaps(&reach) {
        return None;
    }
    let hit = fixture.shape.ray_cast(&input, &body.transform)?;
    let n = hit.normal;
    let t = hit.fraction;
    let p = (1.0 - t) * input.p1 + t * input.p2 + LINEAR_SLOP * n;
    let v = k.inv_dt * (p - ap);
    Some((v, k.inv_dt * k.particle_mass * (av - v)))
}

/// liquidfun's `SolveCollision`: a particle whose step would cross a fixture surface is stopped
/// `b2_linearSlop` in front of it, and the removed velocity is parked in its force buffer (it
/// comes back at the next sub-step's `SolveForce`; bodies receive nothing). `swept` is the
/// box of all particles' start and end points if already known.
pub(crate) fn solve_collision(
    parts: &mut Particles,
    grid: &Grid,
    bodies: &FluidBodies,
    k: &StepConsts,
    first_iteration: bool,
    swept: Option<Aabb>,
) {
    if bodies.fixtures().is_empty() || parts.len() == 0 {
        return;
    }
    let query = swept.unwrap_or_else(|| {
        let mut lo = Vec2::splat(f32::MAX);
        let mut hi = Vec2::splat(-f32::MAX);
        for (&p1, &v) in parts.pos.iter().zip(&parts.vel) {
            let p2 = p1 + k.dt * v;
            lo = lo.min(p1.min(p2));
            hi = hi.max(p1.max(p2));
        }
        Aabb::new(lo, hi)
    });
    for fixture in bodies.fixtures() {
        if !fixture.fat_aabb().overlaps(&query) {
            continue;
        }
        let body = &bodies.bodies()[fixture.body as usize];
        let aabb = fixture.aabb();
        let (pos, vel, force) = (&parts.pos, &mut parts.vel, &mut parts.force);
        let mut any_force = false;
        grid.for_each_in_box(aabb.lower, aabb.upper, k.inv_diameter, |a| {
            if let Some((v, f)) = ray_step(fixture, body, k, first_iteration, pos[a], vel[a]) {
                vel[a] = v;
                if f.x != 0.0 || f.y != 0.0 {
                    force[a] += f;
                    any_force = true;
                }
            }
        });
        if any_force && !parts.has_force {
            // liquidfun zeroes the force buffer when the first force of a step arrives; ours is
            // kept zero after SolveForce, so only the flag changes.
            parts.has_force = true;
        }
    }
}

/// Ray start on the first sub-step: the particle carried along with the body's motion over the
/// previous step (circles re-rotate about their centre of mass, as liquidfun does).
pub(crate) fn carried_start(shape: &Shape, body: &crate::bodies::FluidBody, ap: Vec2) -> Vec2 {
    let xf0 = &body.previous_transform;
    let xf = &body.transform;
    let mut p1 = xf0.apply_inv(ap);
    if let Shape::Circle(_) = shape {
        let local_center = xf.apply_inv(body.world_center);
        p1 -= local_center;
        p1 = xf0.q.apply(p1);
        p1 = xf.q.apply_inv(p1);
        p1 += local_center;
    }
    xf.apply(p1)
}
