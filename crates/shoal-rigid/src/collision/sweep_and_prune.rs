//! A sort-and-sweep pair finder on the x axis, the alternative to the dynamic tree measured in
//! `benches/broadphase.rs`. It finds the same set of overlapping pairs (in a different order).
//! The sort order is kept between calls, so for coherent motion the insertion sort is nearly
//! linear.

use crate::aabb::Aabb;

/// Reusable buffers of the sweep.
#[derive(Clone, Debug, Default)]
pub struct SweepAndPrune {
    /// Box indices sorted by `lower.x`, kept between calls.
    order: Vec<u32>,
    /// Boxes whose x-interval is still open during the sweep.
    active: Vec<u32>,
}

impl SweepAndPrune {
    /// Empty buffers.
    pub fn new() -> Self {
        Self::default()
    }

    /// Calls `callback(i, j)` with `i < j` once for every pair of overlapping boxes (touching
    /// counts, as [`Aabb::overlaps`]).
    pub fn find_pairs(&mut self, aabbs: &[Aabb], mut callback: impl FnMut(usize, usize)) {
        let n = aabbs.len();
        if self.order.len() != n {
            self.order.clear();
            self.order.extend(0..n as u32);
        }
        // Insertion sort: cheap when the previous order is almost right.
        let key = |i: u32| aabbs[i as usize].lower.x;
        for i in 1..n {
            let item = self.order[i];
            let k = key(item);
            let mut j = i;
            while j > 0 && key(self.order[j - 1]) > k {
                self.order[j] = self.order[j - 1];
                j -= 1;
            }
            self.order[j] = item;
        }

        self.active.clear();
        for &i in &self.order {
            let b = &aabbs[i as usize];
            // Drop boxes that end before this one starts (ordered by start, so never again).
            let mut k = 0;
            while k < self.active.len() {
                let a = &aabbs[self.active[k] as usize];
                if a.upper.x < b.lower.x {
                    self.active.swap_remove(k);
                } else {
                    if a.lower.y <= b.upper.y && b.lower.y <= a.upper.y {
                        let j = self.active[k];
                        callback(i.min(j) as usize, i.max(j) as usize);
                    }
                    k += 1;
                }
            }
            self.active.push(i);
        }
    }
}
