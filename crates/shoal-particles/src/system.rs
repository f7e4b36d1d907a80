//! The particle system: storage, neighbour grid and contact lists, and the step, which runs
//! one of two pipelines of liquidfun's stages: `reference` (one call per stage, in liquidfun's
//! order) or `fast` (fused parallel passes; its module doc maps them to the stages).

mod fast;
mod reference;

use crate::bodies::FluidBodies;
use crate::config::{ParticleSystemDef, StepConsts};
use crate::contact::Contact;
use crate::coupling::{BodyContact, NearFixtures};
use crate::error::{check_finite_vec, ParticleError};
use crate::grid::Grid;
use crate::group::{GroupId, ParticleGroupDef};
use crate::storage::{ParticleHandle, Particles};
use crate::{ParticleResult, SolverMode};
use glam::Vec2;
use shoal_rigid::{Aabb, Shape, Transform};

/// Group id of particles created outside any group.
pub const NO_GROUP: u32 = u32::MAX;

/// A liquidfun-style water particle system.
///
/// ```
/// use shoal_particles::{ParticleSystem, ParticleSystemDef, ParticleGroupDef, FluidBodies};
/// use shoal_rigid::PolygonShape;
/// use glam::Vec2;
///
/// let def = ParticleSystemDef { radius: 0.125, density: 0.005, ..Default::default() };
/// let mut system = ParticleSystem::new(def).unwrap();
/// let block = PolygonShape::new_box(1.0, 1.0).unwrap();
/// system.create_group(&ParticleGroupDef::new(block, Vec2::ZERO)).unwrap();
/// let mut bodies = FluidBodies::new();
/// system.step(0.001, &mut bodies).unwrap();
/// assert_eq!(system.len(), 121);
/// ```
pub struct ParticleSystem {
    def: ParticleSystemDef,
    parts: Particles,
    grid: Grid,
    body_contacts: Vec<BodyContact>,
    body_contact_lists: Vec<Vec<BodyContact>>,
    /// The fast pipeline's start of each fixture's run in `body_contacts` (`body_split`).
    body_contact_starts: Vec<u32>,
    /// A box holding every particle, when known without a pass over them: the last damping
    /// pass's swept box grown by a diameter (a collision can leave a particle up to
    /// `linearSlop` outside it) and by every particle created since.
    bounds_hint: Option<Aabb>,
    near: NearFixtures,
    group_count: u32,
    profile: Option<StageTimes>,
}

/// Accumulated wall time per stage, s (see [`ParticleSystem::set_profiling`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageTimes {
    /// Key computation, sort and renumbering.
    pub sort: f64,
    /// Particle and particle–body contact searches (side by side in the fast pipeline, with
    /// its gravity).
    pub contacts: f64,
    /// Weights (in the fast pipeline: the body contacts' share; the particle contacts' is
    /// summed by the search).
    pub weight: f64,
    /// Pending force, gravity and pressure.
    pub pressure: f64,
    /// Damping (in the fast pipeline also the velocity limit, collision and integration of all
    /// particles but a rare few).
    pub damping: f64,
    /// Velocity limit, anti-tunnelling collision and integration (in the fast pipeline: of the
    /// few particles the damping pass defers).
    pub collision: f64,
}

impl ParticleSystem {
    /// A system for `def` (validated; the error names the field).
    pub fn new(def: ParticleSystemDef) -> ParticleResult<ParticleSystem> {
        def.validate()?;
        Ok(ParticleSystem {
            def,
            parts: Particles::default(),
            grid: Grid::default(),
            body_contacts: Vec::new(),
            body_contact_lists: Vec::new(),
            body_contact_starts: Vec::new(),
            bounds_hint: None,
            near: NearFixtures::default(),
            group_count: 0,
            profile: None,
        })
    }

    /// The definition.
    pub fn def(&self) -> &ParticleSystemDef {
        &self.def
    }

    /// Switches the contact-stage ordering.
    pub fn set_mode(&mut self, mode: SolverMode) {
        self.def.mode = mode;
    }

    /// Turns [`ParticleSystemDef::keep_worker_awake`] on or off.
    pub fn set_keep_worker_awake(&mut self, on: bool) {
        self.def.keep_worker_awake = on;
    }

    /// Switches the contact-search implementation (results do not change; a path this CPU
    /// lacks is refused).
    pub fn set_search_path(&mut self, path: crate::SearchPath) -> ParticleResult<()> {
        path.validate()?;
        self.def.search_path = path;
        Ok(())
    }

    /// Number of particles, including ones destroyed since the last step.
    pub fn len(&self) -> usize {
        self.parts.len()
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.parts.len() == 0
    }

    /// Number of particles not marked for destruction.
    pub fn live_count(&self) -> usize {
        self.parts.len() - self.parts.zombie_count
    }

    /// Particle buffer capacity (grows by doubling, never shrinks).
    pub fn capacity(&self) -> usize {
        self.parts.capacity()
    }

    /// Entries in the handle table (live plus recyclable).
    pub fn handle_table_len(&self) -> usize {
        self.parts.handle_table_len()
    }

    /// Mass of one particle, kg.
    pub fn particle_mass(&self) -> f32 {
        self.def.particle_mass()
    }

    /// Creates one particle; it joins the next step. O(1) amortised.
    pub fn create_particle(
        &mut self,
        position: Vec2,
        velocity: Vec2,
        color: u32,
    ) -> ParticleResult<ParticleHandle> {
        check_finite_vec("ParticleDef.position", position)?;
        check_finite_vec("ParticleDef.velocity", velocity)?;
        self.push_checked(position, velocity, NO_GROUP, color)
    }

    fn push_checked(
        &mut self,
        p: Vec2,
        v: Vec2,
        group: u32,
        color: u32,
    ) -> ParticleResult<ParticleHandle> {
        if self.def.max_count > 0 && self.live_count() >= self.def.max_count {
            return Err(ParticleError::Full {
                max_count: self.def.max_count,
            });
        }
        if let Some(b) = &mut self.bounds_hint {
            *b = b.union(&Aabb::new(p, p));
        }
        Ok(self.parts.push(p, v, group, color))
    }

    /// Fills a shape with particles at liquidfun's lattice; returns the group and the handles of
    /// its particles in creation order (liquidfun's index order within the group). Overlapping
    /// groups are allowed (identical ones give exact twins).
    pub fn create_group(
        &mut self,
        def: &ParticleGroupDef,
    ) -> ParticleResult<(GroupId, Vec<ParticleHandle>)> {
        def.validate()?;
        let id = self.group_count;
        self.group_count += 1;
        let mut handles = Vec::new();
        let mut result = Ok(());
        let diameter = self.def.diameter();
        let mut points = Vec::new();
        def.for_each_point(diameter, |p, v| points.push((p, v)));
        self.parts.reserve(points.len());
        for (p, v) in points {
            match self.push_checked(p, v, id, def.color) {
                Ok(h) => handles.push(h),
                Err(e) => {
                    result = Err(e);
                    break;
                }
            }
        }
        // liquidfun re-sorts its proxies when a group is created (`UpdateContacts(true)`); the
        // order of ties carries over into the first step, so do the same.
        match self.def.mode {
            SolverMode::LiquidfunOrder => self.sort_reference(1.0 / diameter),
            SolverMode::Parallel => self.sort_fast(1.0 / diameter, None),
        }
        result.map(|_| (GroupId(id), handles))
    }

    /// Marks a particle for destruction at the next step (liquidfun's `DestroyParticle`); it
    /// stays readable until then. O(1).
    pub fn destroy_particle(&mut self, h: ParticleHandle) -> ParticleResult<()> {
        let slot = self.slot(h)?;
        self.parts.destroy(slot);
        Ok(())
    }

    /// Destroys every particle inside `shape` placed at `xf` (boundary inclusive); returns how
    /// many. O(N).
    pub fn destroy_in_shape(&mut self, shape: &Shape, xf: &Transform) -> usize {
        let mut n = 0;
        for slot in 0..self.parts.len() {
            if !self.parts.zombie[slot] && shape.test_point(xf, self.parts.pos[slot]) {
                self.parts.destroy(slot);
                n += 1;
            }
        }
        n
    }

    fn slot(&self, h: ParticleHandle) -> ParticleResult<usize> {
        self.parts.slot(h).ok_or(ParticleError::StaleHandle {
            index: h.index,
            generation: h.generation,
        })
    }

    /// Current slot of a live particle (valid until the next step).
    #[inline]
    pub fn index_of(&self, h: ParticleHandle) -> Option<usize> {
        self.parts.slot(h)
    }

    /// Handle of the particle in `slot`.
    #[inline]
    pub fn handle(&self, slot: usize) -> ParticleHandle {
        self.parts.handle_of(slot)
    }

    /// Position of a particle, m.
    pub fn position(&self, h: ParticleHandle) -> ParticleResult<Vec2> {
        Ok(self.parts.pos[self.slot(h)?])
    }

    /// Velocity of a particle, m/s.
    pub fn velocity(&self, h: ParticleHandle) -> ParticleResult<Vec2> {
        Ok(self.parts.vel[self.slot(h)?])
    }

    /// Sets a particle's velocity, m/s.
    pub fn set_velocity(&mut self, h: ParticleHandle, v: Vec2) -> ParticleResult<()> {
        check_finite_vec("ParticleSystem::set_velocity.v", v)?;
        let s = self.slot(h)?;
        self.parts.vel[s] = v;
        Ok(())
    }

    /// Adds a force, N, applied at the start of the next sub-step (liquidfun's
    /// `ParticleApplyForce`).
    pub fn apply_force(&mut self, h: ParticleHandle, force: Vec2) -> ParticleResult<()> {
        check_finite_vec("ParticleSystem::apply_force.force", force)?;
        let s = self.slot(h)?;
        self.add_force_at(s, force);
        Ok(())
    }

    /// Adds a force, N, to the particle in `slot` (see [`ParticleSystem::apply_force`]).
    pub fn add_force_at(&mut self, slot: usize, force: Vec2) {
        if force != Vec2::ZERO {
            self.parts.force[slot] += force;
            self.parts.has_force = true;
        }
    }

    /// Adds a velocity change, m/s, to the particle in `slot` now.
    pub fn add_velocity_at(&mut self, slot: usize, dv: Vec2) {
        self.parts.vel[slot] += dv;
    }

    /// Positions by slot, m.
    pub fn positions(&self) -> &[Vec2] {
        &self.parts.pos
    }

    /// Velocities by slot, m/s.
    pub fn velocities(&self) -> &[Vec2] {
        &self.parts.vel
    }

    /// Velocities by slot, mutable (external velocity changes).
    pub fn velocities_mut(&mut self) -> &mut [Vec2] {
        &mut self.parts.vel
    }

    /// Weights of the last step, by slot.
    pub fn weights(&self) -> &[f32] {
        &self.parts.weight
    }

    /// Pressures of the last step, by slot.
    pub fn pressures(&self) -> &[f32] {
        &self.parts.pressure
    }

    /// Group of each slot ([`NO_GROUP`] if none).
    pub fn groups(&self) -> &[u32] {
        &self.parts.group
    }

    /// Colour or tag of each slot.
    pub fn colors(&self) -> &[u32] {
        &self.parts.color
    }

    /// Pending forces by slot, N.
    pub fn forces(&self) -> &[Vec2] {
        &self.parts.force
    }

    /// Particle contacts of the last step, in the order the stages used them.
    pub fn contacts(&self) -> impl Iterator<Item = &Contact> {
        self.grid.contacts()
    }

    /// Number of particle contacts of the last step.
    pub fn contact_count(&self) -> usize {
        if self.grid.strip_bounds.is_empty() {
            0
        } else {
            self.grid.contact_count()
        }
    }

    /// A box holding every particle if one is known without a pass over them (the last fast
    /// step's swept box, grown by a diameter and by the particles created since).
    pub(crate) fn bounds_hint(&self) -> Option<Aabb> {
        self.bounds_hint
    }

    /// Whether the next step runs on the calling thread without rayon: in `LiquidfunOrder`
    /// mode (always sequential), with fewer than [`SERIAL_BELOW`](crate::SERIAL_BELOW)
    /// particles, or on a one-thread pool. A serial step neither enters rayon's pool nor forks,
    /// and gives the results of any other thread count, bit for bit.
    pub fn runs_serially(&self) -> bool {
        self.def.mode == SolverMode::LiquidfunOrder
            || self.parts.len() < crate::SERIAL_BELOW
            || rayon::current_num_threads() == 1
    }

    /// Particle–body contacts of the last step.
    pub fn body_contacts(&self) -> &[BodyContact] {
        &self.body_contacts
    }

    /// Kinetic energy, J.
    pub fn kinetic_energy(&self) -> f64 {
        let m = self.def.particle_mass() as f64;
        0.5 * m
            * self
                .parts
                .vel
                .iter()
                .map(|v| v.length_squared() as f64)
                .sum::<f64>()
    }

    /// Turns per-stage timing on (resetting it) or off. Costs a clock read per stage.
    pub fn set_profiling(&mut self, on: bool) {
        self.profile = on.then(StageTimes::default);
    }

    /// Per-stage times accumulated since profiling was turned on.
    pub fn stage_times(&self) -> Option<StageTimes> {
        self.profile
    }

    /// One liquidfun `b2ParticleSystem::Solve` of a world step of `dt` seconds. Body velocities
    /// in `bodies` receive the particles' impulses; write them back to the rigid world after.
    /// Runs the pipeline of [`ParticleSystemDef::mode`] (`reference` or `fast`).
    pub fn step(&mut self, dt: f32, bodies: &mut FluidBodies) -> ParticleResult<()> {
        let k = StepConsts::new(&self.def, dt)?;
        if self.parts.len() == 0 {
            return Ok(());
        }
        bodies.prepare();
        match self.def.mode {
            SolverMode::LiquidfunOrder => crate::pool::serially(|| {
                for iteration in 0..self.def.iterations {
                    if !self.reference_substep(&k, bodies, iteration == 0) {
                        break;
                    }
                }
            }),
            SolverMode::Parallel if self.runs_serially() => crate::pool::serially(|| {
                for iteration in 0..self.def.iterations {
                    if !self.fast_substep(&k, bodies, iteration == 0) {
                        break;
                    }
                }
            }),
            SolverMode::Parallel => {
                let awake = self.def.keep_worker_awake;
                crate::pool::on_worker(|| {
                    crate::awake::with_awake_worker_if(awake, || {
                        for iteration in 0..self.def.iterations {
                            if !self.fast_substep(&k, bodies, iteration == 0) {
                                break;
                            }
                        }
                    })
                });
            }
        }
        Ok(())
    }

    /// Adds the time since the last lap to a stage's total, if profiling.
    fn lap(&mut self, clock: &mut Clock, stage: fn(&mut StageTimes) -> &mut f64) {
        let t = clock.lap();
        if let Some(p) = &mut self.profile {
            *stage(p) += t;
        }
    }
}

/// Lap timer that costs nothing when off.
struct Clock(Option<std::time::Instant>);

impl Clock {
    fn new(on: bool) -> Clock {
        Clock(on.then(std::time::Instant::now))
    }

    fn lap(&mut self) -> f64 {
        match &mut self.0 {
            Some(t) => {
                let now = std::time::Instant::now();
                let dt = (now - *t).as_secs_f64();
                *t = now;
                dt
            }
            None => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn system(max_count: usize) -> ParticleSystem {
        ParticleSystem::new(ParticleSystemDef {
            radius: 0.125,
            density: 0.005,
            max_count,
            ..Default::default()
        })
        .unwrap()
    }

    #[test]
    fn max_count_is_enforced_and_freed_by_destruction() {
        let mut s = system(2);
        let a = s.create_particle(Vec2::ZERO, Vec2::ZERO, 0).unwrap();
        s.create_particle(Vec2::X, Vec2::ZERO, 0).unwrap();
        assert_eq!(
            s.create_particle(Vec2::Y, Vec2::ZERO, 0),
            Err(ParticleError::Full { max_count: 2 })
        );
        s.destroy_particle(a).unwrap();
        assert!(s.create_particle(Vec2::Y, Vec2::ZERO, 0).is_ok());
    }

    #[test]
    fn keys_left_by_the_damping_pass_sort_like_fresh_ones() {
        // Exact: the same pairs, and (key, slot) pairs are unique, so one sorted order.
        let (mut s, mut bodies) = crate::scenes::tank(5.0, 2, SolverMode::Parallel).unwrap();
        for _ in 0..20 {
            s.step(0.001, &mut bodies).unwrap();
        }
        assert!(s.grid.order_ready, "the damping pass left the next keys");
        let inv_d = 1.0 / s.def.diameter();
        let key = |(i, p): (usize, &Vec2)| {
            let k = crate::grid::key_of_scaled(inv_d * p.x, inv_d * p.y);
            (k, i as u32)
        };
        let mut fresh: Vec<_> = s.parts.pos.iter().enumerate().map(key).collect();
        fresh.sort_unstable();
        let any = s.parts.zombie_count > 0;
        s.grid.sort_fast(&s.parts.pos, &s.parts.zombie, any, inv_d);
        assert_eq!(s.grid.order, fresh);
        // Again after destroying some particles and creating others (one of them destroyed
        // too): the left keys lose the destroyed ones and take the new ones in.
        s.step(0.001, &mut bodies).unwrap();
        assert!(s.grid.order_ready);
        for slot in (0..s.len()).step_by(97) {
            s.parts.destroy(slot);
        }
        for i in 0..5 {
            let p = Vec2::new(-2.0 + 0.9 * i as f32, 1.3 - 0.4 * i as f32);
            s.create_particle(p, Vec2::ZERO, 0).unwrap();
        }
        s.parts.destroy(s.len() - 2);
        let live = |(i, _): &(usize, &Vec2)| !s.parts.zombie[*i];
        let mut fresh: Vec<_> = s
            .parts
            .pos
            .iter()
            .enumerate()
            .filter(live)
            .map(key)
            .collect();
        fresh.sort_unstable();
        let any = s.parts.zombie_count > 0;
        s.grid.sort_fast(&s.parts.pos, &s.parts.zombie, any, inv_d);
        assert_eq!(s.grid.order, fresh);
    }

    #[test]
    fn destroyed_particles_leave_at_the_next_step_and_handles_survive() {
        let mut s = system(0);
        let hs: Vec<_> = (0..10)
            .map(|i| {
                s.create_particle(Vec2::new(i as f32, 0.0), Vec2::ZERO, i)
                    .unwrap()
            })
            .collect();
        s.destroy_particle(hs[3]).unwrap();
        assert_eq!(s.len(), 10, "still readable until the step");
        assert!(s.destroy_particle(hs[3]).is_err());
        s.step(0.001, &mut FluidBodies::new()).unwrap();
        assert_eq!(s.len(), 9);
        for (i, &h) in hs.iter().enumerate().filter(|(i, _)| *i != 3) {
            let slot = s.index_of(h).unwrap();
            assert_eq!(s.positions()[slot], Vec2::new(i as f32, 0.0));
            assert_eq!(s.colors()[slot], i as u32);
        }
        // The freed handle entry is reused with a new generation.
        let fresh = s.create_particle(Vec2::ZERO, Vec2::ZERO, 0).unwrap();
        assert_eq!(fresh.index, hs[3].index);
        assert_ne!(fresh.generation, hs[3].generation);
        assert!(s.position(hs[3]).is_err());
    }
}
