//! Box2D 2.3's `b2BroadPhase`: a dynamic tree plus a buffer of moved proxies and a buffer of
//! candidate pairs. Only moved proxies are queried, and the pairs are reported sorted by
//! (smaller proxy id, larger proxy id) — the order in which Box2D creates contacts.

use super::dynamic_tree::{DynamicTree, ProxyId};
use crate::aabb::Aabb;
use crate::shape::RayCastInput;
use glam::Vec2;

/// A candidate pair of overlapping fat AABBs, `a < b`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
struct Pair {
    a: ProxyId,
    b: ProxyId,
}

/// The broad phase over leaves carrying a `T`.
#[derive(Clone, Debug)]
pub struct BroadPhase<T: Copy> {
    tree: DynamicTree<T>,
    proxy_count: usize,
    /// Proxies created, moved out of their fat AABB or touched since the last `update_pairs`;
    /// `None` marks a destroyed one.
    move_buffer: Vec<Option<ProxyId>>,
    pair_buffer: Vec<Pair>,
}

impl<T: Copy> Default for BroadPhase<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Copy> BroadPhase<T> {
    /// An empty broad phase.
    pub fn new() -> Self {
        BroadPhase {
            tree: DynamicTree::new(),
            proxy_count: 0,
            move_buffer: Vec::with_capacity(16),
            pair_buffer: Vec::with_capacity(16),
        }
    }

    /// Adds a proxy for the tight `aabb` (m); it will be paired at the next `update_pairs`.
    pub fn create_proxy(&mut self, aabb: Aabb, user_data: T) -> ProxyId {
        let id = self.tree.create_proxy(aabb, user_data);
        self.proxy_count += 1;
        self.move_buffer.push(Some(id));
        id
    }

    /// Removes a proxy (and forgets any pending move of it).
    pub fn destroy_proxy(&mut self, id: ProxyId) {
        for m in self.move_buffer.iter_mut() {
            if *m == Some(id) {
                *m = None;
            }
        }
        self.proxy_count -= 1;
        self.tree.destroy_proxy(id);
    }

    /// Updates a proxy for its new tight `aabb` (m) after moving by `displacement` (m). It is
    /// re-paired only if it left its fat AABB.
    pub fn move_proxy(&mut self, id: ProxyId, aabb: Aabb, displacement: Vec2) {
        if self.tree.move_proxy(id, aabb, displacement) {
            self.move_buffer.push(Some(id));
        }
    }

    /// Forces a proxy to be re-paired at the next `update_pairs` (e.g. after a filter change).
    pub fn touch_proxy(&mut self, id: ProxyId) {
        self.move_buffer.push(Some(id));
    }

    /// True when the fat AABBs of two proxies overlap.
    #[inline]
    pub fn test_overlap(&self, a: ProxyId, b: ProxyId) -> bool {
        self.tree.fat_aabb(a).overlaps(&self.tree.fat_aabb(b))
    }

    /// Fat AABB of a proxy, m.
    #[inline]
    pub fn fat_aabb(&self, id: ProxyId) -> Aabb {
        self.tree.fat_aabb(id)
    }

    /// User data of a proxy.
    #[inline]
    pub fn user_data(&self, id: ProxyId) -> T {
        self.tree.user_data(id)
    }

    /// Number of live proxies.
    #[inline]
    pub fn proxy_count(&self) -> usize {
        self.proxy_count
    }

    /// Height of the underlying tree.
    pub fn tree_height(&self) -> i32 {
        self.tree.height()
    }

    /// The underlying tree (read-only).
    pub fn tree(&self) -> &DynamicTree<T> {
        &self.tree
    }

    /// Box2D 2.3's `UpdatePairs`: queries the tree with the fat AABB of every moved proxy,
    /// collects the overlapping pairs as (min id, max id), sorts them, drops duplicates and
    /// calls `callback(user_data(min), user_data(max))` for each, in that order. Then the move
    /// buffer is cleared. The buffers keep their capacity, so steady state does not allocate.
    pub fn update_pairs(&mut self, mut callback: impl FnMut(T, T)) {
        self.pair_buffer.clear();
        let tree = &self.tree;
        let pairs = &mut self.pair_buffer;
        for query_id in self.move_buffer.iter().flatten().copied() {
            let fat = tree.fat_aabb(query_id);
            tree.query(&fat, |id| {
                // A proxy cannot form a pair with itself.
                if id != query_id {
                    pairs.push(Pair {
                        a: id.min(query_id),
                        b: id.max(query_id),
                    });
                }
                true
            });
        }
        self.move_buffer.clear();

        // Order by (a, b); equal pairs are identical so an unstable sort gives Box2D's order.
        self.pair_buffer.sort_unstable();
        let mut i = 0;
        while i < self.pair_buffer.len() {
            let primary = self.pair_buffer[i];
            callback(
                self.tree.user_data(primary.a),
                self.tree.user_data(primary.b),
            );
            i += 1;
            while i < self.pair_buffer.len() && self.pair_buffer[i] == primary {
                i += 1;
            }
        }
    }

    /// Calls `callback` for every proxy whose fat AABB overlaps `aabb` until it returns false.
    #[inline]
    pub fn query(&self, aabb: &Aabb, callback: impl FnMut(ProxyId) -> bool) {
        self.tree.query(aabb, callback);
    }

    /// Ray cast against the fat AABBs; see [`DynamicTree::ray_cast`].
    #[inline]
    pub fn ray_cast(
        &self,
        input: &RayCastInput,
        callback: impl FnMut(&RayCastInput, ProxyId) -> f32,
    ) {
        self.tree.ray_cast(input, callback);
    }
}
