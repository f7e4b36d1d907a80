//! Leaf insertion (surface-area heuristic), removal and AVL-style rebalancing.

use super::{DynamicTree, NULL};

impl<T: Copy> DynamicTree<T> {
    /// Inserts a leaf next to the sibling that grows the total perimeter least, then refits
    /// and rebalances the ancestors.
    pub(super) fn insert_leaf(&mut self, leaf: u32) {
        self.insertion_count += 1;
        if self.root == NULL {
            self.root = leaf;
            self.nodes[leaf as usize].parent_or_next = NULL;
            return;
        }

        // Find the best sibling by descending while it is cheaper to push the leaf down.
        let leaf_aabb = self.nodes[leaf as usize].aabb;
        let mut index = self.root;
        while !self.nodes[index as usize].is_leaf() {
            let node = &self.nodes[index as usize];
            let child1 = node.child1;
            let child2 = node.child2;
            let area = node.aabb.perimeter();
            let combined_area = node.aabb.union(&leaf_aabb).perimeter();
            // Cost of a new parent for this node and the leaf.
            let cost = 2.0 * combined_area;
            // Minimum cost of pushing the leaf further down the tree.
            let inheritance_cost = 2.0 * (combined_area - area);
            let descend_cost = |child: u32| {
                let c = &self.nodes[child as usize];
                let grown = leaf_aabb.union(&c.aabb).perimeter();
                if c.is_leaf() {
                    grown + inheritance_cost
                } else {
                    grown - c.aabb.perimeter() + inheritance_cost
                }
            };
            let cost1 = descend_cost(child1);
            let cost2 = descend_cost(child2);
            if cost < cost1 && cost < cost2 {
                break;
            }
            index = if cost1 < cost2 { child1 } else { child2 };
        }
        let sibling = index;

        // New parent of the sibling and the leaf.
        let old_parent = self.nodes[sibling as usize].parent_or_next;
        let new_parent = self.allocate_node();
        {
            let sib = self.nodes[sibling as usize];
            let np = &mut self.nodes[new_parent as usize];
            np.parent_or_next = old_parent;
            np.user_data = None;
            np.aabb = leaf_aabb.union(&sib.aabb);
            np.height = sib.height + 1;
            np.child1 = sibling;
            np.child2 = leaf;
        }
        if old_parent != NULL {
            let op = &mut self.nodes[old_parent as usize];
            if op.child1 == sibling {
                op.child1 = new_parent;
            } else {
                op.child2 = new_parent;
            }
        } else {
            self.root = new_parent;
        }
        self.nodes[sibling as usize].parent_or_next = new_parent;
        self.nodes[leaf as usize].parent_or_next = new_parent;

        // Walk back up, fixing heights and AABBs.
        let mut index = self.nodes[leaf as usize].parent_or_next;
        while index != NULL {
            index = self.balance(index);
            self.refit(index);
            index = self.nodes[index as usize].parent_or_next;
        }
    }

    /// Height and AABB of an internal node from its children.
    #[inline]
    fn refit(&mut self, index: u32) {
        let n = self.nodes[index as usize];
        let c1 = &self.nodes[n.child1 as usize];
        let c2 = &self.nodes[n.child2 as usize];
        let height = 1 + c1.height.max(c2.height);
        let aabb = c1.aabb.union(&c2.aabb);
        let node = &mut self.nodes[index as usize];
        node.height = height;
        node.aabb = aabb;
    }

    /// Unlinks a leaf; its parent is freed and the sibling takes its place.
    pub(super) fn remove_leaf(&mut self, leaf: u32) {
        if leaf == self.root {
            self.root = NULL;
            return;
        }
        let parent = self.nodes[leaf as usize].parent_or_next;
        let grand_parent = self.nodes[parent as usize].parent_or_next;
        let p = &self.nodes[parent as usize];
        let sibling = if p.child1 == leaf { p.child2 } else { p.child1 };

        if grand_parent != NULL {
            let gp = &mut self.nodes[grand_parent as usize];
            if gp.child1 == parent {
                gp.child1 = sibling;
            } else {
                gp.child2 = sibling;
            }
            self.nodes[sibling as usize].parent_or_next = grand_parent;
            self.free_node(parent);
            let mut index = grand_parent;
            while index != NULL {
                index = self.balance(index);
                self.refit(index);
                index = self.nodes[index as usize].parent_or_next;
            }
        } else {
            self.root = sibling;
            self.nodes[sibling as usize].parent_or_next = NULL;
            self.free_node(parent);
        }
    }

    /// If node `i_a` is unbalanced (child heights differ by more than one), rotates its taller
    /// child up and returns the node now at `i_a`'s place.
    fn balance(&mut self, i_a: u32) -> u32 {
        let a = self.nodes[i_a as usize];
        if a.is_leaf() || a.height < 2 {
            return i_a;
        }
        let i_b = a.child1;
        let i_c = a.child2;
        let balance = self.nodes[i_c as usize].height - self.nodes[i_b as usize].height;
        if balance > 1 {
            self.rotate_up(i_a, i_c, i_b, false)
        } else if balance < -1 {
            self.rotate_up(i_a, i_b, i_c, true)
        } else {
            i_a
        }
    }

    /// Rotates child `i_up` of `i_a` above it; `i_other` is `i_a`'s other child. `up_is_child1`
    /// says which slot of `i_a` `i_up` occupied (B is child1, C is child2 in Box2D's naming):
    /// that slot receives the shorter grandchild.
    fn rotate_up(&mut self, i_a: u32, i_up: u32, i_other: u32, up_is_child1: bool) -> u32 {
        let up = self.nodes[i_up as usize];
        let i_f = up.child1;
        let i_g = up.child2;

        // Swap A and its child.
        let a_parent = self.nodes[i_a as usize].parent_or_next;
        {
            let u = &mut self.nodes[i_up as usize];
            u.child1 = i_a;
            u.parent_or_next = a_parent;
        }
        self.nodes[i_a as usize].parent_or_next = i_up;

        // A's old parent now points to the raised child.
        if a_parent != NULL {
            let p = &mut self.nodes[a_parent as usize];
            if p.child1 == i_a {
                p.child1 = i_up;
            } else {
                p.child2 = i_up;
            }
        } else {
            self.root = i_up;
        }

        // The taller grandchild stays with the raised node; the shorter one moves to A.
        let (keep, give) = if self.nodes[i_f as usize].height > self.nodes[i_g as usize].height {
            (i_f, i_g)
        } else {
            (i_g, i_f)
        };
        self.nodes[i_up as usize].child2 = keep;
        if up_is_child1 {
            self.nodes[i_a as usize].child1 = give;
        } else {
            self.nodes[i_a as usize].child2 = give;
        }
        self.nodes[give as usize].parent_or_next = i_a;

        let other = self.nodes[i_other as usize];
        let given = self.nodes[give as usize];
        let a_aabb = other.aabb.union(&given.aabb);
        let a_height = 1 + other.height.max(given.height);
        {
            let a = &mut self.nodes[i_a as usize];
            a.aabb = a_aabb;
            a.height = a_height;
        }
        let kept = self.nodes[keep as usize];
        let u = &mut self.nodes[i_up as usize];
        u.aabb = a_aabb.union(&kept.aabb);
        u.height = 1 + a_height.max(kept.height);
        i_up
    }
}
