//! Box2D 2.3's `b2DynamicTree`: a bounding-volume hierarchy of fat AABBs.
//!
//! Leaves hold a user AABB grown by [`AABB_EXTENSION`] (and stretched along the predicted
//! displacement), so small motions do not touch the tree. Leaves are inserted by the
//! surface-area (perimeter) heuristic and the tree is kept balanced by AVL-style rotations.
//! Nodes live in one flat array with a free list, so proxy ids are node indices and are
//! allocated exactly in Box2D's order (which fixes the broad phase's pair order).

use crate::aabb::Aabb;
use crate::math::{cross_sv, normalize};
use crate::settings::{AABB_EXTENSION, AABB_MULTIPLIER};
use crate::shape::RayCastInput;
use glam::Vec2;

/// Handle of a leaf of a [`DynamicTree`] (its node index).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ProxyId(pub u32);

const NULL: u32 = u32::MAX;
/// Initial node capacity (Box2D's, so the free-list order matches).
const INITIAL_CAPACITY: usize = 16;

#[derive(Clone, Copy, Debug)]
struct Node<T: Copy> {
    /// Fat AABB, m.
    aabb: Aabb,
    user_data: Option<T>,
    /// Parent, or the next free node while on the free list.
    parent_or_next: u32,
    child1: u32,
    child2: u32,
    /// 0 for leaves, -1 for free nodes.
    height: i32,
}

impl<T: Copy> Node<T> {
    #[inline]
    fn is_leaf(&self) -> bool {
        self.child1 == NULL
    }
}

/// A small DFS stack on the call stack; it spills to the heap only past 256 entries, which a
/// balanced tree never needs (its depth is about 1.44 log2 of the leaf count).
struct Stack {
    inline: [u32; 256],
    len: usize,
    spill: Vec<u32>,
}

impl Stack {
    #[inline]
    fn new(first: u32) -> Stack {
        let mut s = Stack {
            inline: [NULL; 256],
            len: 0,
            spill: Vec::new(),
        };
        s.push(first);
        s
    }

    #[inline]
    fn push(&mut self, v: u32) {
        if self.len < self.inline.len() {
            self.inline[self.len] = v;
            self.len += 1;
        } else {
            self.spill.push(v);
        }
    }

    #[inline]
    fn pop(&mut self) -> Option<u32> {
        if let Some(v) = self.spill.pop() {
            return Some(v);
        }
        if self.len == 0 {
            return None;
        }
        self.len -= 1;
        Some(self.inline[self.len])
    }
}

/// A dynamic AABB tree whose leaves carry a `T` (for example a fixture handle).
#[derive(Clone, Debug)]
pub struct DynamicTree<T: Copy> {
    nodes: Vec<Node<T>>,
    root: u32,
    free_list: u32,
    node_count: usize,
    insertion_count: u64,
}

impl<T: Copy> Default for DynamicTree<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Copy> DynamicTree<T> {
    /// An empty tree.
    pub fn new() -> Self {
        let mut tree = DynamicTree {
            nodes: Vec::with_capacity(INITIAL_CAPACITY),
            root: NULL,
            free_list: NULL,
            node_count: 0,
            insertion_count: 0,
        };
        tree.grow(INITIAL_CAPACITY);
        tree
    }

    /// Appends free nodes up to `capacity`, chained in increasing index order.
    fn grow(&mut self, capacity: usize) {
        let start = self.nodes.len();
        let empty = Aabb::new(Vec2::ZERO, Vec2::ZERO);
        for i in start..capacity {
            let next = if i + 1 < capacity {
                (i + 1) as u32
            } else {
                NULL
            };
            self.nodes.push(Node {
                aabb: empty,
                user_data: None,
                parent_or_next: next,
                child1: NULL,
                child2: NULL,
                height: -1,
            });
        }
        self.free_list = start as u32;
    }

    fn allocate_node(&mut self) -> u32 {
        if self.free_list == NULL {
            // Box2D doubles its node pool when the free list runs dry.
            let capacity = 2 * self.nodes.len();
            self.grow(capacity);
        }
        let id = self.free_list;
        let node = &mut self.nodes[id as usize];
        self.free_list = node.parent_or_next;
        node.parent_or_next = NULL;
        node.child1 = NULL;
        node.child2 = NULL;
        node.height = 0;
        node.user_data = None;
        self.node_count += 1;
        id
    }

    fn free_node(&mut self, id: u32) {
        let node = &mut self.nodes[id as usize];
        node.parent_or_next = self.free_list;
        node.height = -1;
        node.user_data = None;
        self.free_list = id;
        self.node_count -= 1;
    }

    /// Adds a leaf for `aabb` (m), fattened by `AABB_EXTENSION`.
    pub fn create_proxy(&mut self, aabb: Aabb, user_data: T) -> ProxyId {
        let id = self.allocate_node();
        let node = &mut self.nodes[id as usize];
        node.aabb = aabb.expanded(AABB_EXTENSION);
        node.user_data = Some(user_data);
        node.height = 0;
        self.insert_leaf(id);
        ProxyId(id)
    }

    /// Removes a leaf.
    pub fn destroy_proxy(&mut self, id: ProxyId) {
        debug_assert!(self.is_live_leaf(id.0), "destroy of a dead proxy {id:?}");
        self.remove_leaf(id.0);
        self.free_node(id.0);
    }

    /// Updates a leaf for its new tight `aabb` (m) and the displacement since the last update
    /// (m). Nothing changes while the fat AABB still holds `aabb`; otherwise the leaf is
    /// re-inserted with a new fat AABB stretched by `AABB_MULTIPLIER * displacement`, and true
    /// is returned.
    pub fn move_proxy(&mut self, id: ProxyId, aabb: Aabb, displacement: Vec2) -> bool {
        debug_assert!(self.is_live_leaf(id.0), "move of a dead proxy {id:?}");
        if self.nodes[id.0 as usize].aabb.contains(&aabb) {
            return false;
        }
        self.remove_leaf(id.0);
        let mut b = aabb.expanded(AABB_EXTENSION);
        let d = AABB_MULTIPLIER * displacement;
        if d.x < 0.0 {
            b.lower.x += d.x;
        } else {
            b.upper.x += d.x;
        }
        if d.y < 0.0 {
            b.lower.y += d.y;
        } else {
            b.upper.y += d.y;
        }
        self.nodes[id.0 as usize].aabb = b;
        self.insert_leaf(id.0);
        true
    }

    fn is_live_leaf(&self, id: u32) -> bool {
        (id as usize) < self.nodes.len()
            && self.nodes[id as usize].height == 0
            && self.nodes[id as usize].user_data.is_some()
    }

    /// The user data of a leaf.
    #[inline]
    pub fn user_data(&self, id: ProxyId) -> T {
        self.nodes[id.0 as usize]
            .user_data
            .expect("user_data of a dead proxy")
    }

    /// The fat AABB of a leaf, m.
    #[inline]
    pub fn fat_aabb(&self, id: ProxyId) -> Aabb {
        self.nodes[id.0 as usize].aabb
    }

    /// Height of the tree (0 for a single leaf or an empty tree).
    pub fn height(&self) -> i32 {
        if self.root == NULL {
            0
        } else {
            self.nodes[self.root as usize].height
        }
    }

    /// Number of leaves.
    pub fn proxy_count(&self) -> usize {
        // A tree of n leaves has n - 1 internal nodes.
        self.node_count.div_ceil(2)
    }

    /// Leaves re-inserted since creation (diagnostics).
    pub fn insertion_count(&self) -> u64 {
        self.insertion_count
    }

    /// Calls `callback` for every leaf whose fat AABB overlaps `aabb`, until it returns false.
    pub fn query(&self, aabb: &Aabb, mut callback: impl FnMut(ProxyId) -> bool) {
        if self.root == NULL {
            return;
        }
        let mut stack = Stack::new(self.root);
        while let Some(id) = stack.pop() {
            let node = &self.nodes[id as usize];
            if node.aabb.overlaps(aabb) {
                if node.is_leaf() {
                    if !callback(ProxyId(id)) {
                        return;
                    }
                } else {
                    stack.push(node.child1);
                    stack.push(node.child2);
                }
            }
        }
    }

    /// Box2D's `b2DynamicTree::RayCast`: walks the leaves whose fat AABB the ray may cross.
    /// The callback returns the ray's new max fraction: 0 stops, a negative value ignores the
    /// leaf, a positive one clips the ray.
    pub fn ray_cast(
        &self,
        input: &RayCastInput,
        mut callback: impl FnMut(&RayCastInput, ProxyId) -> f32,
    ) {
        if self.root == NULL {
            return;
        }
        let p1 = input.p1;
        let p2 = input.p2;
        let (_, r) = normalize(p2 - p1);
        // Separating axis of the segment (Gino van den Bergen, p. 80).
        let v = cross_sv(1.0, r);
        let abs_v = v.abs();
        let mut max_fraction = input.max_fraction;
        let segment_aabb = |f: f32| {
            let t = p1 + f * (p2 - p1);
            Aabb::new(p1.min(t), p1.max(t))
        };
        let mut seg = segment_aabb(max_fraction);
        let mut stack = Stack::new(self.root);
        while let Some(id) = stack.pop() {
            let node = &self.nodes[id as usize];
            if !node.aabb.overlaps(&seg) {
                continue;
            }
            let c = node.aabb.center();
            let h = 0.5 * (node.aabb.upper - node.aabb.lower);
            let separation = v.dot(p1 - c).abs() - abs_v.dot(h);
            if separation > 0.0 {
                continue;
            }
            if node.is_leaf() {
                let sub_input = RayCastInput {
                    p1,
                    p2,
                    max_fraction,
                };
                let value = callback(&sub_input, ProxyId(id));
                if value == 0.0 {
                    return;
                }
                if value > 0.0 {
                    max_fraction = value;
                    seg = segment_aabb(max_fraction);
                }
            } else {
                stack.push(node.child1);
                stack.push(node.child2);
            }
        }
    }
}

mod insert;
mod validate;
