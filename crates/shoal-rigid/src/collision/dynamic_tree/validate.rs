//! Structural self-checks of the tree, for tests (Box2D's `Validate`).

use super::{DynamicTree, NULL};

impl<T: Copy> DynamicTree<T> {
    /// Panics unless the tree is consistent: parent links match child links, heights are
    /// 1 + the taller child and children differ by at most 1 (balance), every internal AABB
    /// contains its children's, and the free list plus the reachable nodes cover the pool.
    pub fn validate(&self) {
        let reachable = if self.root == NULL {
            0
        } else {
            assert_eq!(
                self.nodes[self.root as usize].parent_or_next, NULL,
                "root has a parent"
            );
            self.validate_node(self.root)
        };
        assert_eq!(reachable, self.node_count, "reachable nodes vs node count");

        let mut free_count = 0;
        let mut free = self.free_list;
        while free != NULL {
            assert!((free as usize) < self.nodes.len(), "free list out of range");
            assert_eq!(
                self.nodes[free as usize].height, -1,
                "free node with height"
            );
            free = self.nodes[free as usize].parent_or_next;
            free_count += 1;
            assert!(free_count <= self.nodes.len(), "free list has a cycle");
        }
        assert_eq!(
            reachable + free_count,
            self.nodes.len(),
            "nodes neither in the tree nor free"
        );
    }

    /// Checks the subtree at `index` and returns its node count.
    fn validate_node(&self, index: u32) -> usize {
        let node = &self.nodes[index as usize];
        if node.is_leaf() {
            assert_eq!(node.child2, NULL, "leaf {index} has one child");
            assert_eq!(node.height, 0, "leaf {index} height");
            assert!(node.user_data.is_some(), "leaf {index} without user data");
            return 1;
        }
        let (c1, c2) = (node.child1, node.child2);
        assert!(c2 != NULL, "internal node {index} has one child");
        let n1 = &self.nodes[c1 as usize];
        let n2 = &self.nodes[c2 as usize];
        assert_eq!(n1.parent_or_next, index, "child1 parent link of {index}");
        assert_eq!(n2.parent_or_next, index, "child2 parent link of {index}");
        assert_eq!(
            node.height,
            1 + n1.height.max(n2.height),
            "height of {index}"
        );
        assert!(
            (n2.height - n1.height).abs() <= 1,
            "node {index} unbalanced: {} vs {}",
            n1.height,
            n2.height
        );
        assert!(
            node.aabb.contains(&n1.aabb) && node.aabb.contains(&n2.aabb),
            "AABB of {index} does not contain its children"
        );
        1 + self.validate_node(c1) + self.validate_node(c2)
    }
}
