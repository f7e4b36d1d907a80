//! The unstable sort liquidfun's proxies go through (`std::sort` of GCC's libstdc++: introsort
//! with median-of-three pivots, a heapsort fallback and a final insertion sort), written in
//! Rust. Equal keys are common (exact twins always tie, and lattice rows share cells), and their
//! order decides the Gauss–Seidel contact order, so `SolverMode::LiquidfunOrder` sorts with the
//! same algorithm to land ties where liquidfun does.

/// Elements ordered by their first field only.
type Item = (u64, u32);

const THRESHOLD: usize = 16;

#[inline]
fn less(a: &Item, b: &Item) -> bool {
    a.0 < b.0
}

/// Sorts `v` by key exactly as `std::sort` with `operator<` on the key would.
pub(crate) fn std_sort(v: &mut [Item]) {
    let n = v.len();
    if n < 2 {
        return;
    }
    let depth = 2 * (usize::BITS - 1 - n.leading_zeros()) as usize;
    introsort_loop(v, depth);
    final_insertion_sort(v);
}

fn introsort_loop(mut v: &mut [Item], mut depth: usize) {
    while v.len() > THRESHOLD {
        if depth == 0 {
            heap_sort(v);
            return;
        }
        depth -= 1;
        let cut = partition_pivot(v);
        let (left, right) = v.split_at_mut(cut);
        introsort_loop(right, depth);
        v = left;
    }
}

fn partition_pivot(v: &mut [Item]) -> usize {
    let n = v.len();
    let mid = n / 2;
    move_median_to_first(v, 1, mid, n - 1);
    // Unguarded Hoare partition of v[1..] around the pivot now at v[0].
    let mut first = 1;
    let mut last = n;
    loop {
        while less(&v[first], &v[0]) {
            first += 1;
        }
        last -= 1;
        while less(&v[0], &v[last]) {
            last -= 1;
        }
        if first >= last {
            return first;
        }
        v.swap(first, last);
        first += 1;
    }
}

fn move_median_to_first(v: &mut [Item], a: usize, b: usize, c: usize) {
    let pick = if less(&v[a], &v[b]) {
        if less(&v[b], &v[c]) {
            b
        } else if less(&v[a], &v[c]) {
            c
        } else {
            a
        }
    } else if less(&v[a], &v[c]) {
        a
    } else if less(&v[b], &v[c]) {
        c
    } else {
        b
    };
    v.swap(0, pick);
}

fn final_insertion_sort(v: &mut [Item]) {
    if v.len() > THRESHOLD {
        insertion_sort(&mut v[..THRESHOLD]);
        for i in THRESHOLD..v.len() {
            unguarded_linear_insert(v, i);
        }
    } else {
        insertion_sort(v);
    }
}

fn insertion_sort(v: &mut [Item]) {
    for i in 1..v.len() {
        if less(&v[i], &v[0]) {
            let val = v[i];
            v.copy_within(0..i, 1);
            v[0] = val;
        } else {
            unguarded_linear_insert(v, i);
        }
    }
}

fn unguarded_linear_insert(v: &mut [Item], mut last: usize) {
    let val = v[last];
    while less(&val, &v[last - 1]) {
        v[last] = v[last - 1];
        last -= 1;
    }
    v[last] = val;
}

/// `std::__partial_sort(first, last, last)`: make_heap then sort_heap.
fn heap_sort(v: &mut [Item]) {
    let len = v.len();
    if len >= 2 {
        let mut parent = (len - 2) / 2;
        loop {
            let value = v[parent];
            adjust_heap(v, parent, len, value);
            if parent == 0 {
                break;
            }
            parent -= 1;
        }
    }
    let mut last = len;
    while last > 1 {
        last -= 1;
        let value = v[last];
        v[last] = v[0];
        adjust_heap(v, 0, last, value);
    }
}

fn adjust_heap(v: &mut [Item], mut hole: usize, len: usize, value: Item) {
    let top = hole;
    let mut second = hole;
    while second < (len - 1) / 2 {
        second = 2 * (second + 1);
        if less(&v[second], &v[second - 1]) {
            second -= 1;
        }
        v[hole] = v[second];
        hole = second;
    }
    if len & 1 == 0 && second == (len - 2) / 2 {
        second = 2 * (second + 1);
        v[hole] = v[second - 1];
        hole = second - 1;
    }
    // push_heap
    while hole > top {
        let parent = (hole - 1) / 2;
        if !less(&v[parent], &value) {
            break;
        }
        v[hole] = v[parent];
        hole = parent;
    }
    v[hole] = value;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sorts_by_key() {
        let mut x: u64 = 12345;
        let mut v: Vec<Item> = (0..5000)
            .map(|i| {
                x = x
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((x >> 50) % 97, i)
            })
            .collect();
        let mut keys: Vec<u64> = v.iter().map(|e| e.0).collect();
        std_sort(&mut v);
        keys.sort();
        assert_eq!(v.iter().map(|e| e.0).collect::<Vec<_>>(), keys);
        let mut idx: Vec<u32> = v.iter().map(|e| e.1).collect();
        idx.sort();
        assert_eq!(idx, (0..5000).collect::<Vec<_>>(), "a permutation");
    }

    #[test]
    fn heap_fallback_sorts() {
        let mut v: Vec<Item> = (0..100).rev().map(|i| (i as u64 % 7, i)).collect();
        heap_sort(&mut v);
        assert!(v.windows(2).all(|w| w[0].0 <= w[1].0));
    }
}
