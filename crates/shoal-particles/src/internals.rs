//! Internals exposed to the crate's benchmarks (cargo feature `bench-internals`; not a
//! stable API).

use crate::contact::Contact;
use crate::grid::{key_of_scaled, nearly_sorted_insertion, Grid};
use glam::Vec2;

pub use crate::awake::{hand_offs_taken, steps_with_awake_worker};
pub use crate::math::inv_sqrt;

/// Stand-alone neighbour search with sorted cell keys (for benchmarks and tools): every pair
/// closer than `diameter`, in liquidfun's order over the key-sorted particles; `a` and `b` of
/// the returned contacts index `sorted`, which receives the positions in key order.
pub fn find_contacts_sorted(
    positions: &[Vec2],
    diameter: f32,
    grid: &mut NeighbourGrid,
    sorted: &mut Vec<Vec2>,
) -> usize {
    let inv_d = 1.0 / diameter;
    let g = &mut grid.0;
    g.order.clear();
    g.order.extend(
        positions
            .iter()
            .enumerate()
            .map(|(i, p)| (key_of_scaled(inv_d * p.x, inv_d * p.y), i as u32)),
    );
    if !nearly_sorted_insertion(&mut g.order) {
        g.order.sort_unstable();
    }
    g.keys.clear();
    g.keys.extend(g.order.iter().map(|&(k, _)| k));
    sorted.clear();
    sorted.extend(g.order.iter().map(|&(_, i)| positions[i as usize]));
    g.build_strips();
    g.find_contacts(
        sorted,
        inv_d,
        diameter * diameter,
        false,
        crate::SearchPath::Auto,
    );
    g.contact_count()
}

/// Reusable buffers of [`find_contacts_sorted`].
#[derive(Default)]
pub struct NeighbourGrid(Grid);

impl NeighbourGrid {
    /// The contacts of the last search.
    pub fn contacts(&self) -> impl Iterator<Item = &Contact> {
        self.0.contacts()
    }
}
