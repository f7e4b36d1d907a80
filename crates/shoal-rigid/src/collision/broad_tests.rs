//! Dynamic tree, broad phase and sweep-and-prune against brute force on seeded random scenes.

use super::*;
use crate::aabb::Aabb;
use crate::shape::RayCastInput;
use glam::Vec2;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg32;
use std::collections::BTreeSet;

fn random_aabb(rng: &mut Pcg32, extent: f32) -> Aabb {
    let c = Vec2::new(
        rng.gen_range(-extent..extent),
        rng.gen_range(-extent..extent),
    );
    let h = Vec2::new(rng.gen_range(0.01..1.0), rng.gen_range(0.01..1.0));
    Aabb::new(c - h, c + h)
}

/// A tree with live leaves tracked beside it, driven by random create/move/destroy.
struct Scene {
    tree: DynamicTree<usize>,
    live: Vec<(ProxyId, usize)>,
    next_tag: usize,
}

impl Scene {
    fn step(&mut self, rng: &mut Pcg32) {
        let op = rng.gen_range(0..10);
        if op < 4 || self.live.is_empty() {
            let aabb = random_aabb(rng, 20.0);
            let id = self.tree.create_proxy(aabb, self.next_tag);
            self.live.push((id, self.next_tag));
            self.next_tag += 1;
        } else if op < 8 {
            let k = rng.gen_range(0..self.live.len());
            let id = self.live[k].0;
            let old = self.tree.fat_aabb(id);
            let d = Vec2::new(rng.gen_range(-0.5..0.5), rng.gen_range(-0.5..0.5));
            let tight = old.expanded(-crate::settings::AABB_EXTENSION);
            let moved = Aabb::new(tight.lower + d, tight.upper + d);
            let reinserted = self.tree.move_proxy(id, moved, d);
            // A re-insert happens exactly when the tight box left the fat one.
            assert_eq!(reinserted, !old.contains(&moved));
            assert!(self.tree.fat_aabb(id).contains(&moved));
        } else {
            let k = rng.gen_range(0..self.live.len());
            let (id, _) = self.live.swap_remove(k);
            self.tree.destroy_proxy(id);
        }
    }
}

fn scene(seed: u64, steps: usize) -> (Scene, Pcg32) {
    let mut rng = Pcg32::seed_from_u64(seed);
    let mut s = Scene {
        tree: DynamicTree::new(),
        live: Vec::new(),
        next_tag: 0,
    };
    for i in 0..steps {
        s.step(&mut rng);
        if i % 25 == 0 {
            s.tree.validate();
        }
    }
    s.tree.validate();
    (s, rng)
}

#[test]
fn tree_stays_valid_and_balanced_under_random_edits() {
    for seed in 0..4 {
        let (s, _) = scene(seed, 2000);
        for &(id, tag) in &s.live {
            assert_eq!(s.tree.user_data(id), tag);
        }
        // A balanced tree of n leaves is at most ~1.44 log2(n) + 2 high.
        let n = s.live.len() as f32;
        assert!(
            (s.tree.height() as f32) <= 1.44 * n.log2() + 2.0,
            "height {}",
            s.tree.height()
        );
        assert_eq!(s.tree.proxy_count(), s.live.len());
    }
}

#[test]
fn tree_proxy_ids_follow_box2d_allocation() {
    // Each insert after the first allocates the leaf and then its new parent, so leaves get
    // nodes 0, 1, 3, 5, ... ; destroyed nodes are reused last-freed first.
    let mut tree = DynamicTree::new();
    let b = Aabb::new(Vec2::ZERO, Vec2::ONE);
    let ids: Vec<u32> = (0..20).map(|i| tree.create_proxy(b, i).0).collect();
    let expected: Vec<u32> = std::iter::once(0)
        .chain((0..19).map(|k| 2 * k + 1))
        .collect();
    assert_eq!(ids, expected);
    // Removing the leaf frees its parent first, then the leaf itself, so the next proxy
    // reuses the leaf's node (the free list is last-in first-out).
    tree.destroy_proxy(ProxyId(5));
    assert_eq!(tree.create_proxy(b, 99), ProxyId(5));
    assert_eq!(tree.user_data(ProxyId(5)), 99);
    tree.validate();
}

#[test]
fn tree_query_equals_brute_force() {
    let (s, mut rng) = scene(7, 1500);
    for _ in 0..200 {
        let q = random_aabb(&mut rng, 22.0).expanded(rng.gen_range(0.0..3.0));
        let mut got = BTreeSet::new();
        s.tree.query(&q, |id| {
            assert!(got.insert(id), "leaf reported twice");
            true
        });
        let want: BTreeSet<ProxyId> = s
            .live
            .iter()
            .map(|&(id, _)| id)
            .filter(|&id| s.tree.fat_aabb(id).overlaps(&q))
            .collect();
        assert_eq!(got, want);
    }
    // Returning false stops the query after one leaf.
    let mut calls = 0;
    let everything = Aabb::new(Vec2::splat(-100.0), Vec2::splat(100.0));
    s.tree.query(&everything, |_| {
        calls += 1;
        false
    });
    assert_eq!(calls, 1);
}

/// Fraction at which the segment enters `b` (slab test), if it does within `max_fraction`.
fn ray_aabb(input: &RayCastInput, b: &Aabb) -> Option<f32> {
    let d = input.p2 - input.p1;
    let (mut t0, mut t1) = (0.0f32, input.max_fraction);
    for axis in 0..2 {
        let (p, dv, lo, hi) = (input.p1[axis], d[axis], b.lower[axis], b.upper[axis]);
        if dv.abs() < 1e-12 {
            if p < lo || p > hi {
                return None;
            }
        } else {
            let (mut a, mut c) = ((lo - p) / dv, (hi - p) / dv);
            if a > c {
                std::mem::swap(&mut a, &mut c);
            }
            t0 = t0.max(a);
            t1 = t1.min(c);
            if t0 > t1 {
                return None;
            }
        }
    }
    Some(t0)
}

#[test]
fn tree_ray_cast_equals_brute_force() {
    let (s, mut rng) = scene(11, 1500);
    for _ in 0..200 {
        let input = RayCastInput {
            p1: Vec2::new(rng.gen_range(-25.0..25.0), rng.gen_range(-25.0..25.0)),
            p2: Vec2::new(rng.gen_range(-25.0..25.0), rng.gen_range(-25.0..25.0)),
            max_fraction: 1.0,
        };
        let brute: Vec<(ProxyId, f32)> = s
            .live
            .iter()
            .filter_map(|&(id, _)| ray_aabb(&input, &s.tree.fat_aabb(id)).map(|t| (id, t)))
            .collect();

        // All hits: the callback never clips (returns -1), so every hit leaf is visited.
        let mut all = BTreeSet::new();
        s.tree.ray_cast(&input, |sub, id| {
            if ray_aabb(sub, &s.tree.fat_aabb(id)).is_some() {
                all.insert(id);
            }
            -1.0
        });
        let want: BTreeSet<ProxyId> = brute.iter().map(|&(id, _)| id).collect();
        assert_eq!(all, want);

        // Closest hit: clipping the ray as hits come in still finds the nearest one.
        let mut best: Option<(ProxyId, f32)> = None;
        s.tree.ray_cast(&input, |sub, id| {
            match ray_aabb(sub, &s.tree.fat_aabb(id)) {
                Some(t) => {
                    best = Some((id, t));
                    t
                }
                None => -1.0,
            }
        });
        let nearest = brute.iter().copied().min_by(|a, b| a.1.total_cmp(&b.1));
        assert_eq!(best.map(|b| b.1), nearest.map(|b| b.1));
    }
}

/// Brute-force overlapping pairs of proxies, as (min id, max id).
fn brute_pairs(
    bp: &BroadPhase<u32>,
    ids: &[ProxyId],
    moved: &dyn Fn(ProxyId) -> bool,
) -> Vec<(u32, u32)> {
    let mut out = Vec::new();
    for (i, &a) in ids.iter().enumerate() {
        for &b in &ids[i + 1..] {
            if (moved(a) || moved(b)) && bp.test_overlap(a, b) {
                out.push((a.0.min(b.0), a.0.max(b.0)));
            }
        }
    }
    out.sort_unstable();
    out
}

#[test]
fn update_pairs_equals_brute_force_sorted_without_duplicates() {
    let mut rng = Pcg32::seed_from_u64(3);
    let mut bp: BroadPhase<u32> = BroadPhase::new();
    let mut tight: Vec<Aabb> = (0..300).map(|_| random_aabb(&mut rng, 15.0)).collect();
    // User data = proxy id (ids are deterministic: see the allocation test), so the reported
    // order can be checked against the ids.
    let ids: Vec<ProxyId> = (0..300u32)
        .map(|k| {
            let expected = if k == 0 { 0 } else { 2 * k - 1 };
            let id = bp.create_proxy(tight[k as usize], expected);
            assert_eq!(id, ProxyId(expected));
            id
        })
        .collect();
    assert_eq!(bp.proxy_count(), 300);

    // Every proxy is freshly created, hence buffered as moved.
    let mut moved_now: BTreeSet<ProxyId> = ids.iter().copied().collect();
    for round in 0..5 {
        let mut got = Vec::new();
        bp.update_pairs(|a, b| got.push((a, b)));
        let want = brute_pairs(&bp, &ids, &|id| moved_now.contains(&id));
        assert_eq!(got, want, "round {round}");
        assert!(got.windows(2).all(|w| w[0] < w[1]), "sorted, no duplicates");

        // Move a random third of the proxies; remember which ones left their fat AABB.
        let mut moved = BTreeSet::new();
        for k in 0..ids.len() {
            if rng.gen_range(0..3) == 0 {
                let d = Vec2::new(rng.gen_range(-0.4..0.4), rng.gen_range(-0.4..0.4));
                tight[k] = Aabb::new(tight[k].lower + d, tight[k].upper + d);
                let before = bp.fat_aabb(ids[k]);
                bp.move_proxy(ids[k], tight[k], d);
                if bp.fat_aabb(ids[k]) != before {
                    moved.insert(ids[k]);
                }
            }
        }
        // Touching forces a re-pair even without motion.
        bp.touch_proxy(ids[0]);
        moved.insert(ids[0]);
        moved_now = moved;
    }

    // A destroyed proxy's pending move is dropped.
    let victim = ids[1];
    bp.touch_proxy(victim);
    bp.destroy_proxy(victim);
    let mut got = Vec::new();
    bp.update_pairs(|a, b| got.push((a, b)));
    assert!(got.iter().all(|&(a, b)| a != victim.0 && b != victim.0));
    assert_eq!(bp.proxy_count(), 299);
}

#[test]
fn sweep_and_prune_equals_tree_pairs() {
    let mut rng = Pcg32::seed_from_u64(5);
    let mut bp: BroadPhase<u32> = BroadPhase::new();
    let mut tight: Vec<Aabb> = (0..400).map(|_| random_aabb(&mut rng, 18.0)).collect();
    let ids: Vec<ProxyId> = tight
        .iter()
        .enumerate()
        .map(|(k, b)| bp.create_proxy(*b, k as u32))
        .collect();
    let mut sap = SweepAndPrune::new();
    for round in 0..4 {
        let mut tree_pairs = BTreeSet::new();
        bp.update_pairs(|a, b| {
            tree_pairs.insert((a.min(b), a.max(b)));
        });
        // SAP over the same fat boxes; every proxy touched so the tree reports all pairs.
        let fat: Vec<Aabb> = ids.iter().map(|&id| bp.fat_aabb(id)).collect();
        let mut sap_pairs = BTreeSet::new();
        let mut count = 0;
        sap.find_pairs(&fat, |i, j| {
            assert!(i < j);
            sap_pairs.insert((i as u32, j as u32));
            count += 1;
        });
        assert_eq!(count, sap_pairs.len(), "SAP reported a duplicate");
        assert_eq!(sap_pairs, tree_pairs, "round {round}");

        for k in 0..tight.len() {
            let d = Vec2::new(rng.gen_range(-0.3..0.3), rng.gen_range(-0.3..0.3));
            tight[k] = Aabb::new(tight[k].lower + d, tight[k].upper + d);
            bp.move_proxy(ids[k], tight[k], d);
            bp.touch_proxy(ids[k]);
        }
    }
}
