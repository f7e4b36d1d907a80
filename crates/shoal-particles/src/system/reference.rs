//! The reference pipeline: one call per liquidfun stage, in `b2ParticleSystem::Solve`'s order
//! for plain water (docs/liquidfun-algorithm.md §2), each a sequential loop in liquidfun's
//! order, with libstdc++'s sort ties, so the reference traces are matched bit for bit. It
//! runs on the calling thread and never touches rayon's pool.

use super::{Clock, ParticleSystem};
use crate::bodies::FluidBodies;
use crate::config::StepConsts;
use crate::coupling::{solve_collision, update_body_contacts};
use crate::stages;

impl ParticleSystem {
    /// One sub-step; false if no particle is left.
    pub(super) fn reference_substep(
        &mut self,
        k: &StepConsts,
        bodies: &mut FluidBodies,
        first_iteration: bool,
    ) -> bool {
        let mut clock = Clock::new(self.profile.is_some());
        // `UpdateContacts`: keys, sort, renumbering (which also drops the destroyed particles,
        // liquidfun's `SolveZombie`), then `FindContacts`.
        self.sort_reference(k.inv_diameter);
        if self.parts.len() == 0 {
            return false;
        }
        self.lap(&mut clock, |t| &mut t.sort);
        let pos = &self.parts.pos;
        let path = self.def.search_path;
        self.grid
            .find_contacts(pos, k.inv_diameter, k.squared_diameter, false, path);
        // `UpdateBodyContacts`.
        let hint = self.bounds_hint.take();
        let (out, lists) = (&mut self.body_contacts, &mut self.body_contact_lists);
        update_body_contacts(
            pos,
            &self.grid.keys,
            hint,
            bodies,
            k,
            out,
            lists,
            false,
            None,
        );
        self.lap(&mut clock, |t| &mut t.contacts);
        let (parts, grid, bcs) = (&mut self.parts, &self.grid, &self.body_contacts);
        stages::compute_weight(parts, grid, bcs);
        self.lap(&mut clock, |t| &mut t.weight);
        let (parts, grid, bcs) = (&mut self.parts, &self.grid, &self.body_contacts);
        stages::solve_force(parts, k);
        stages::solve_gravity(parts, k);
        stages::solve_pressure(parts, grid, bcs, bodies.bodies_mut(), k);
        self.lap(&mut clock, |t| &mut t.pressure);
        let (parts, grid, bcs) = (&mut self.parts, &self.grid, &self.body_contacts);
        stages::solve_damping(parts, grid, bcs, bodies.bodies_mut(), k);
        self.lap(&mut clock, |t| &mut t.damping);
        let (parts, grid) = (&mut self.parts, &self.grid);
        stages::limit_velocity(parts, k);
        solve_collision(parts, grid, bodies, k, first_iteration, None);
        stages::integrate(parts, k);
        self.lap(&mut clock, |t| &mut t.collision);
        true
    }

    /// Sorts slots into key order with liquidfun's tie order, dropping destroyed particles.
    pub(super) fn sort_reference(&mut self, inv_diameter: f32) {
        let g = &mut self.grid;
        g.sort_liquidfun(&self.parts.pos, &self.parts.zombie, inv_diameter);
        self.parts.permute(&g.order, &mut g.keys, false, None);
        g.build_strips();
    }
}
