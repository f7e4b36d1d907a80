//! The fast pipeline: liquidfun's stages fused into five passes over the particles, each
//! parallel over the grid's strips (`strips`) and bit-identical for any thread count. It
//! differs from the reference pipeline only in the Gauss–Seidel order of damping (strip
//! parity phases), in float summation order, and in sort ties.
//!
//! | pass | liquidfun stages it performs (docs/liquidfun-algorithm.md §2) |
//! |---|---|
//! | 1. sort and renumber (`Grid::sort_fast`, `Particles::permute`) | `SolveZombie`, `UpdateContacts`' tags and sort; `SolveForce` (folded into the velocity copy) |
//! | 2. weighted contact search (`Grid::find_contacts_weighted`), and alongside it: | `FindContacts`; `ComputeWeight`'s particle-contact sums; `SolvePressure`'s per-particle pressures |
//! | 2'. near-fixture marks, body search over them, gravity (the `alongside` closure) | `UpdateBodyContacts`; `SolveGravity` |
//! | 3. body weights (`fused::add_body_weights`) | `ComputeWeight`'s body-contact part (and those particles' pressures) |
//! | 4. pressure (`fused::solve_pressure`) | `SolvePressure`'s impulses |
//! | 5. damping pass (`fused::damping_pass`) | `SolveDamping`; `LimitVelocity`; `SolveCollision` and `x += dt·v` (for all but a rare few); the next pass 1's keys |
//! | 6. deferred collisions (`coupling::collide_deferred`) | `SolveCollision` and `x += dt·v` of the few pass 5 could not decide |
//!
//! Pass 5 defers a particle only when its collision depends on the swept box of all
//! particles, known once pass 5 ends (see `coupling::NearPass`). Passes 2' and 5 skip Box2D's
//! distance and ray cast wherever a conservative test proves a particle clear of a fixture
//! (`clearance`): most of a fixture's search box is, and the results do not change.

use super::{Clock, ParticleSystem};
use crate::bodies::FluidBodies;
use crate::body_split::ByFixture;
use crate::config::StepConsts;
use crate::coupling::{collide_deferred, update_body_contacts};
use crate::fused;
use crate::strips::Cut;

impl ParticleSystem {
    /// One sub-step; false if no particle is left. Must run inside rayon's pool.
    pub(super) fn fast_substep(
        &mut self,
        k: &StepConsts,
        bodies: &mut FluidBodies,
        first_iteration: bool,
    ) -> bool {
        let mut clock = Clock::new(self.profile.is_some());
        // 1. Sort and renumber, applying the pending forces on the way.
        self.sort_fast(k.inv_diameter, Some(k.dt * k.particle_inv_mass));
        if self.parts.len() == 0 {
            return false;
        }
        self.lap(&mut clock, |t| &mut t.sort);

        // 2. Contacts, with weights and pressures summed as each row's contacts are found;
        // alongside, what needs only the keys or only the velocities.
        debug_assert!(!self.parts.has_force, "pass 1 applied the pending forces");
        let parts = &mut self.parts;
        let (pos, vel) = (&parts.pos, &mut parts.vel);
        let (inv_d, sq_d) = (k.inv_diameter, k.squared_diameter);
        let hint = self.bounds_hint.take();
        let (out, lists) = (&mut self.body_contacts, &mut self.body_contact_lists);
        let near = &mut self.near;
        let alongside = |keys: &[u64]| {
            near.mark(keys, pos, bodies, (k.diameter, inv_d), first_iteration);
            update_body_contacts(pos, keys, hint, bodies, k, out, lists, true, Some(near));
            fused::solve_gravity(vel, k);
        };
        let pressure_of = crate::stages::pressure_fn(k);
        let rows_done = |w: &[f32], h: &mut [f32]| {
            h.iter_mut().zip(w).for_each(|(h, &w)| *h = pressure_of(w));
        };
        let (w, h) = (&mut parts.weight, &mut parts.pressure);
        let path = self.def.search_path;
        self.grid
            .find_contacts_weighted(path, pos, inv_d, sq_d, w, h, rows_done, alongside);
        self.lap(&mut clock, |t| &mut t.contacts);

        // Where each fixture's run of body contacts starts (`body_split`).
        let starts = &mut self.body_contact_starts;
        starts.clear();
        starts.push(0);
        let nf = bodies.fixtures().len().min(self.body_contact_lists.len());
        for list in &self.body_contact_lists[..nf] {
            starts.push(starts[starts.len() - 1] + list.len() as u32);
        }
        debug_assert_eq!(starts[nf] as usize, self.body_contacts.len());

        // 3. The body contacts' weights.
        fused::add_body_weights(&mut self.parts, &self.body_contacts, k);
        self.lap(&mut clock, |t| &mut t.weight);

        // 4. Pressure impulses.
        let (body_list, fixtures) = bodies.parts_mut();
        let by = ByFixture {
            bcs: &self.body_contacts,
            starts: &self.body_contact_starts,
        };
        let (parts, grid) = (&mut self.parts, &self.grid);
        fused::solve_pressure(parts, grid, by, body_list, k);
        self.lap(&mut clock, |t| &mut t.pressure);

        // 5. Damping, then velocity limit, collision and position update row by row.
        let mut order = std::mem::take(&mut self.grid.order);
        let mut order_ready = false;
        let cut = Cut::for_strips(self.grid.strip_count());
        let end = fused::EndOfStep {
            near: &self.near,
            fixtures,
            first_iteration,
            order: &mut order,
            order_ready: &mut order_ready,
            cut,
        };
        let by = ByFixture {
            bcs: &self.body_contacts,
            starts: &self.body_contact_starts,
        };
        let (parts, grid) = (&mut self.parts, &self.grid);
        let swept = fused::damping_pass(parts, grid, by, body_list, k, end);
        (self.grid.order, self.grid.order_ready, self.grid.order_cut) = (order, order_ready, cut);
        self.lap(&mut clock, |t| &mut t.damping);

        // 6. The collisions pass 5 deferred, now that the swept box is known.
        let keys = &self.grid.keys;
        collide_deferred(
            &mut self.parts,
            keys,
            &self.near,
            bodies,
            k,
            first_iteration,
            &swept,
        );
        self.near.clear();
        // A collision can leave a particle up to `linearSlop` outside the swept box.
        self.bounds_hint = Some(swept.expanded(k.diameter));
        self.lap(&mut clock, |t| &mut t.collision);
        true
    }

    /// Sorts slots into key order, dropping destroyed particles; `fold_force` is the step's
    /// velocity per force, to apply the pending forces while the velocities are copied (see
    /// `Particles::permute`).
    pub(super) fn sort_fast(&mut self, inv_diameter: f32, fold_force: Option<f32>) {
        let g = &mut self.grid;
        let any_zombie = self.parts.zombie_count > 0;
        g.sort_fast(
            &self.parts.pos,
            &self.parts.zombie,
            any_zombie,
            inv_diameter,
        );
        self.parts.permute(&g.order, &mut g.keys, true, fold_force);
        g.build_strips();
    }
}
