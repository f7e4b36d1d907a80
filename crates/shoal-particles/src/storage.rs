//! Structure-of-arrays particle storage with stable handles.
//!
//! Slots are renumbered at the start of every step (the neighbour grid sorts them into row-major
//! cell order, which is also when destroyed particles are dropped), so a slot index is only
//! meaningful until the next step; a [`ParticleHandle`] stays valid for a particle's lifetime.

use glam::Vec2;

/// Stable identity of a particle. Handles of destroyed particles are recycled with a new
/// generation, so a stale handle is detected rather than aliased.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ParticleHandle {
    /// Entry in the handle table.
    pub index: u32,
    /// Incremented each time the entry is reused.
    pub generation: u32,
}

/// Sentinel slot of a free handle-table entry.
const NO_SLOT: u32 = u32::MAX;

/// Per-particle arrays, all of length `len()`.
#[derive(Default)]
pub(crate) struct Particles {
    /// Position, m.
    pub pos: Vec<Vec2>,
    /// Velocity, m/s.
    pub vel: Vec<Vec2>,
    /// Pending force, N, applied at the start of the next sub-step (liquidfun's force buffer).
    pub force: Vec<Vec2>,
    /// Sum of contact weights this step, dimensionless.
    pub weight: Vec<f32>,
    /// Pressure this step (liquidfun's accumulation buffer).
    pub pressure: Vec<f32>,
    /// Group id (`u32::MAX` = no group).
    pub group: Vec<u32>,
    /// Colour or tag for visualisation.
    pub color: Vec<u32>,
    /// Handle-table entry of each slot.
    pub handle: Vec<u32>,
    /// Marked by `destroy`; removed at the next step.
    pub zombie: Vec<bool>,
    pub zombie_count: usize,
    /// True when some force is pending (liquidfun's `m_hasForce`).
    pub has_force: bool,
    handle_slot: Vec<u32>,
    handle_generation: Vec<u32>,
    free_handles: Vec<u32>,
    /// Scratch of `permute`; between steps also the pressure stage's carry.
    pub(crate) scratch_vec2: Vec<Vec2>,
    scratch_u32: Vec<u32>,
}

impl Particles {
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// Capacity of the position buffer (all per-particle buffers grow together).
    pub fn capacity(&self) -> usize {
        self.pos.capacity()
    }

    pub fn handle_table_len(&self) -> usize {
        self.handle_slot.len()
    }

    pub fn reserve(&mut self, additional: usize) {
        self.pos.reserve(additional);
        self.vel.reserve(additional);
        self.force.reserve(additional);
        self.weight.reserve(additional);
        self.pressure.reserve(additional);
        self.group.reserve(additional);
        self.color.reserve(additional);
        self.handle.reserve(additional);
        self.zombie.reserve(additional);
    }

    /// Appends a particle and returns its handle. O(1) amortised.
    pub fn push(&mut self, pos: Vec2, vel: Vec2, group: u32, color: u32) -> ParticleHandle {
        let slot = self.pos.len() as u32;
        let index = match self.free_handles.pop() {
            Some(i) => i,
            None => {
                self.handle_slot.push(NO_SLOT);
                self.handle_generation.push(0);
                (self.handle_slot.len() - 1) as u32
            }
        };
        self.handle_slot[index as usize] = slot;
        self.pos.push(pos);
        self.vel.push(vel);
        self.force.push(Vec2::ZERO);
        self.weight.push(0.0);
        self.pressure.push(0.0);
        self.group.push(group);
        self.color.push(color);
        self.handle.push(index);
        self.zombie.push(false);
        ParticleHandle {
            index,
            generation: self.handle_generation[index as usize],
        }
    }

    /// Slot of a live (not yet destroyed) particle.
    pub fn slot(&self, h: ParticleHandle) -> Option<usize> {
        let i = h.index as usize;
        if i >= self.handle_slot.len() || self.handle_generation[i] != h.generation {
            return None;
        }
        let slot = self.handle_slot[i];
        if slot == NO_SLOT || self.zombie[slot as usize] {
            return None;
        }
        Some(slot as usize)
    }

    pub fn handle_of(&self, slot: usize) -> ParticleHandle {
        let index = self.handle[slot];
        ParticleHandle {
            index,
            generation: self.handle_generation[index as usize],
        }
    }

    /// Marks a slot for removal at the next step (liquidfun's `DestroyParticle`).
    pub fn destroy(&mut self, slot: usize) {
        if !self.zombie[slot] {
            self.zombie[slot] = true;
            self.zombie_count += 1;
        }
    }

    /// Renumbers slots: new slot `i` takes old slot `perm[i].1`. Slots missing from `perm` must
    /// be zombies; their handles are freed. Weight and pressure are not carried (recomputed each
    /// step). `side` runs alongside (the grid's key extraction).
    pub fn permute(&mut self, perm: &[(u64, u32)], parallel: bool, side: impl FnOnce() + Send) {
        if self.zombie_count > 0 {
            for slot in 0..self.len() {
                if self.zombie[slot] {
                    let h = self.handle[slot] as usize;
                    self.handle_slot[h] = NO_SLOT;
                    self.handle_generation[h] = self.handle_generation[h].wrapping_add(1);
                    self.free_handles.push(h as u32);
                }
            }
            self.zombie_count = 0;
        }
        let n = perm.len();
        let has_force = self.has_force;
        // Two tasks (one wake-up of a worker instead of one per array): the Vec2 arrays in
        // one, the u32 arrays and the handle table in the other. Each gather is a plain
        // copy, so the result does not depend on the thread count.
        let vec2s = |scratch: &mut Vec<Vec2>,
                     pos: &mut Vec<Vec2>,
                     vel: &mut Vec<Vec2>,
                     force: &mut Vec<Vec2>| {
            gather(pos, scratch, perm);
            gather(vel, scratch, perm);
            if has_force {
                gather(force, scratch, perm);
            } else {
                force.truncate(n);
            }
        };
        let u32s = |scratch: &mut Vec<u32>,
                    group: &mut Vec<u32>,
                    color: &mut Vec<u32>,
                    handle: &mut Vec<u32>,
                    handle_slot: &mut [u32]| {
            gather(group, scratch, perm);
            gather(color, scratch, perm);
            gather(handle, scratch, perm);
            for (slot, &h) in handle.iter().enumerate() {
                handle_slot[h as usize] = slot as u32;
            }
        };
        let (sv, pos, vel, force) = (
            &mut self.scratch_vec2,
            &mut self.pos,
            &mut self.vel,
            &mut self.force,
        );
        let (su, group, color, handle, handle_slot) = (
            &mut self.scratch_u32,
            &mut self.group,
            &mut self.color,
            &mut self.handle,
            &mut self.handle_slot[..],
        );
        if parallel {
            rayon::join(
                || vec2s(sv, pos, vel, force),
                || {
                    u32s(su, group, color, handle, handle_slot);
                    side();
                },
            );
        } else {
            vec2s(sv, pos, vel, force);
            u32s(su, group, color, handle, handle_slot);
            side();
        }
        self.zombie.clear();
        self.zombie.resize(n, false);
        self.weight.resize(n, 0.0);
        self.pressure.resize(n, 0.0);
    }
}

/// `data = [data[perm[0].1], data[perm[1].1], ...]`, through a reused scratch buffer.
fn gather<T: Copy>(data: &mut Vec<T>, scratch: &mut Vec<T>, perm: &[(u64, u32)]) {
    scratch.clear();
    scratch.extend(perm.iter().map(|&(_, i)| data[i as usize]));
    std::mem::swap(data, scratch);
}
