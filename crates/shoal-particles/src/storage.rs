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
    /// The pressure stage's carry.
    pub(crate) scratch_vec2: Vec<Vec2>,
    /// Where `permute` writes.
    renumbered: Renumbered,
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
    #[inline]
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

    #[inline]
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

    /// Renumbers slots: new slot `i` takes old slot `perm[i].1`, and `keys[i]` gets
    /// `perm[i].0`. Slots missing from `perm` must be zombies; their handles are freed. Weight
    /// and pressure are not carried (recomputed each step).
    ///
    /// In parallel the new slots are cut into halves (then quarters), each copying all its
    /// arrays: `perm` is nearly the identity and the strip jobs split the slots at about the
    /// same places, so a range mostly reads what the same thread wrote last step, instead of
    /// one thread copying arrays the other wrote. Every entry depends on its own old slot only, so the result does not depend on
    /// the thread count.
    ///
    /// With `fold_force = Some(velocity_per_force)`, a pending force is applied on the way
    /// (`v += velocity_per_force · f`, the same operation as liquidfun's `SolveForce`, which
    /// nothing before it in the step reads velocities to notice) and cleared, instead of a
    /// pass of its own later.
    pub fn permute(
        &mut self,
        perm: &[(u64, u32)],
        keys: &mut Vec<u64>,
        parallel: bool,
        fold_force: Option<f32>,
    ) {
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
        let s = &mut self.renumbered;
        s.pos.resize(n, Vec2::ZERO);
        s.vel.resize(n, Vec2::ZERO);
        s.force.resize(if has_force { n } else { 0 }, Vec2::ZERO);
        s.group.resize(n, 0);
        s.color.resize(n, 0);
        s.handle.resize(n, 0);
        keys.resize(n, 0);
        let fold = fold_force.filter(|_| has_force);
        let from = Columns {
            fold,
            pos: &self.pos,
            vel: &self.vel,
            force: &self.force,
            group: &self.group,
            color: &self.color,
            handle: &self.handle,
        };
        let to = ColumnsMut {
            pos: &mut s.pos,
            vel: &mut s.vel,
            force: &mut s.force,
            group: &mut s.group,
            color: &mut s.color,
            handle: &mut s.handle,
            keys,
        };
        let slots = HandleSlots(self.handle_slot.as_mut_ptr(), self.handle_slot.len());
        gather_range(perm, &from, to, 0, parallel, &slots);
        std::mem::swap(&mut self.pos, &mut s.pos);
        std::mem::swap(&mut self.vel, &mut s.vel);
        if has_force {
            std::mem::swap(&mut self.force, &mut s.force);
            self.has_force = fold.is_none();
        } else {
            // No force is pending, so every entry is zero.
            self.force.truncate(n);
        }
        std::mem::swap(&mut self.group, &mut s.group);
        std::mem::swap(&mut self.color, &mut s.color);
        std::mem::swap(&mut self.handle, &mut s.handle);
        self.zombie.clear();
        self.zombie.resize(n, false);
        self.weight.resize(n, 0.0);
        self.pressure.resize(n, 0.0);
    }
}

/// The renumbered arrays of `Particles::permute`, swapped in once filled.
#[derive(Default)]
pub(crate) struct Renumbered {
    pos: Vec<Vec2>,
    vel: Vec<Vec2>,
    force: Vec<Vec2>,
    group: Vec<u32>,
    color: Vec<u32>,
    handle: Vec<u32>,
}

/// The arrays read by the renumbering.
struct Columns<'a> {
    /// `velocity_per_force` when the pending forces are folded into the velocities.
    fold: Option<f32>,
    pos: &'a [Vec2],
    vel: &'a [Vec2],
    force: &'a [Vec2],
    group: &'a [u32],
    color: &'a [u32],
    handle: &'a [u32],
}

/// A range of new slots of every renumbered array (`force` is empty when no force is
/// pending).
struct ColumnsMut<'a> {
    pos: &'a mut [Vec2],
    vel: &'a mut [Vec2],
    force: &'a mut [Vec2],
    group: &'a mut [u32],
    color: &'a mut [u32],
    handle: &'a mut [u32],
    keys: &'a mut [u64],
}

impl<'a> ColumnsMut<'a> {
    fn split_at(self, mid: usize) -> (ColumnsMut<'a>, ColumnsMut<'a>) {
        let (p0, p1) = self.pos.split_at_mut(mid);
        let (v0, v1) = self.vel.split_at_mut(mid);
        let (f0, f1) = self.force.split_at_mut(mid.min(self.force.len()));
        let (g0, g1) = self.group.split_at_mut(mid);
        let (c0, c1) = self.color.split_at_mut(mid);
        let (h0, h1) = self.handle.split_at_mut(mid);
        let (k0, k1) = self.keys.split_at_mut(mid);
        (
            ColumnsMut {
                pos: p0,
                vel: v0,
                force: f0,
                group: g0,
                color: c0,
                handle: h0,
                keys: k0,
            },
            ColumnsMut {
                pos: p1,
                vel: v1,
                force: f1,
                group: g1,
                color: c1,
                handle: h1,
                keys: k1,
            },
        )
    }
}

/// The handle table, written by several ranges at once.
struct HandleSlots(*mut u32, usize);

// SAFETY: the ranges of `gather_range` write entries of distinct handles only (see there).
unsafe impl Sync for HandleSlots {}

/// Fewest new slots a parallel renumbering range copies.
const RENUMBER_MIN: usize = 4096;

/// Fills new slots `offset ..` of `to` from `from` through `perm`, and points their handles'
/// table entries at them; in parallel if asked, by halves down to [`RENUMBER_MIN`] slots.
fn gather_range(
    perm: &[(u64, u32)],
    from: &Columns<'_>,
    to: ColumnsMut<'_>,
    offset: usize,
    parallel: bool,
    slots: &HandleSlots,
) {
    let n = to.pos.len();
    if parallel && n >= 2 * RENUMBER_MIN {
        let mid = n / 2;
        let (left, right) = to.split_at(mid);
        crate::awake::join(
            || gather_range(perm, from, left, offset, true, slots),
            || gather_range(perm, from, right, offset + mid, true, slots),
        );
        return;
    }
    let perm = &perm[offset..offset + n];
    // One array at a time: a loop of one plain copy each keeps to two streams.
    copy_through(to.pos, from.pos, perm);
    if let Some(c) = from.fold {
        for (v, &(_, old)) in to.vel.iter_mut().zip(perm) {
            *v = from.vel[old as usize] + c * from.force[old as usize];
        }
        to.force.fill(Vec2::ZERO);
    } else {
        copy_through(to.vel, from.vel, perm);
        copy_through(to.force, from.force, perm);
    }
    copy_through(to.group, from.group, perm);
    copy_through(to.color, from.color, perm);
    copy_through(to.handle, from.handle, perm);
    for (k, &(key, _)) in to.keys.iter_mut().zip(perm) {
        *k = key;
    }
    for (i, &h) in to.handle.iter().enumerate() {
        assert!(
            (h as usize) < slots.1,
            "handle {h} outside the handle table"
        );
        // SAFETY: `h` is inside the table (checked), and each live slot holds its own handle
        // (the table maps live handles one to one onto slots), so no two new slots, in this
        // range or another, write the same entry.
        unsafe { *slots.0.add(h as usize) = (offset + i) as u32 };
    }
}

/// `to[i] = from[perm[i].1]` (`to` may be shorter than `perm`: an array left empty).
fn copy_through<T: Copy>(to: &mut [T], from: &[T], perm: &[(u64, u32)]) {
    for (t, &(_, old)) in to.iter_mut().zip(perm) {
        *t = from[old as usize];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `n` particles with distinct values in every array and a pending force on every third.
    fn particles(n: usize) -> (Particles, Vec<ParticleHandle>) {
        let mut p = Particles::default();
        let hs = (0..n)
            .map(|i| {
                let x = i as f32;
                p.push(
                    Vec2::new(x, -x),
                    Vec2::new(0.5 * x, 1.0),
                    i as u32,
                    7 * i as u32,
                )
            })
            .collect();
        for i in (0..n).step_by(3) {
            p.force[i] = Vec2::new(0.25 * i as f32, -3.0);
        }
        p.has_force = true;
        (p, hs)
    }

    /// A permutation far from the identity: odd slots first, each half reversed.
    fn perm(n: usize) -> Vec<(u64, u32)> {
        let odd = (1..n).step_by(2).rev();
        let even = (0..n).step_by(2).rev();
        odd.chain(even)
            .enumerate()
            .map(|(i, old)| (1000 + i as u64, old as u32))
            .collect()
    }

    /// Renumbering gives every array, key and handle its old slot's entry, with the pending
    /// force folded in exactly as `v + c·f` or carried over.
    #[test]
    fn renumbering_moves_every_entry_with_its_slot() {
        for n in [0, 1, 7, 300, 5000] {
            for fold in [None, Some(0.125f32)] {
                let (mut p, hs) = particles(n);
                let old = (p.pos.clone(), p.vel.clone(), p.force.clone());
                let (old_group, old_color) = (p.group.clone(), p.color.clone());
                let order = perm(n);
                let mut keys = Vec::new();
                p.permute(&order, &mut keys, false, fold);
                for (i, &(key, o)) in order.iter().enumerate() {
                    let o = o as usize;
                    assert_eq!(p.pos[i], old.0[o], "n {n}, slot {i}");
                    let v = match fold {
                        Some(c) => old.1[o] + c * old.2[o],
                        None => old.1[o],
                    };
                    assert_eq!(p.vel[i], v, "n {n}, slot {i}");
                    let f = if fold.is_some() { Vec2::ZERO } else { old.2[o] };
                    assert_eq!(p.force[i], f, "n {n}, slot {i}");
                    assert_eq!((p.group[i], p.color[i]), (old_group[o], old_color[o]));
                    assert_eq!(keys[i], key);
                    assert_eq!(p.slot(hs[o]), Some(i), "n {n}: handle of old slot {o}");
                }
                assert_eq!(p.has_force, fold.is_none());
            }
        }
    }
}
