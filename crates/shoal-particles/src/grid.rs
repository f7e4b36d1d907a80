//! Neighbour search: liquidfun's sorted row-major cell keys, widened to 64 bits.
//!
//! A key holds the row (`floor(y/d)`) in its high 32 bits and `x` in fixed point with 1/256 d
//! resolution in its low 32 bits, both offset by 2³¹. Inside liquidfun's ±2048 d window the
//! fields are computed with liquidfun's exact float expressions, so the sort order (hence the
//! contact order the Gauss–Seidel stages depend on) is liquidfun's; outside it the same layout
//! keeps working (10 km from the origin is 40,000 d), where liquidfun's 32-bit tags wrap.
//! The contact search over the sorted keys is in `search.rs`.

use crate::contact::Contact;
use glam::Vec2;
use rayon::prelude::*;

const X_SCALE: f32 = 256.0;
const FIELD_BIAS: i64 = 1 << 31;
/// Key offset of the neighbour one diameter to the right (liquidfun's `rightTag`).
pub(crate) const RIGHT: u64 = 256;
/// Key offset of the next row, one diameter to the left.
pub(crate) const BOTTOM_LEFT: u64 = (1 << 32) - 256;
/// Key offset of the next row, one diameter to the right.
pub(crate) const BOTTOM_RIGHT: u64 = (1 << 32) + 256;

/// Row of a scaled coordinate (`y/d`), as liquidfun's `(uint32)(y + 2048)` inside its window.
#[inline]
fn row_field(y: f32) -> i64 {
    if y.abs() < 2047.0 {
        // SAFETY: `y + 2048` lies in (1, 4095), so the cast is exact truncation (what `as`
        // gives, without its saturation checks).
        unsafe { (y + 2048.0).to_int_unchecked::<i64>() - 2048 }
    } else {
        y.floor() as i64
    }
}

/// Fixed-point x of a scaled coordinate (`x/d`), as liquidfun's `(uint32)(256 x + 524288)`.
#[inline]
fn x_field(x: f32) -> i64 {
    let sx = X_SCALE * x;
    if sx.abs() < 524_000.0 {
        // SAFETY: `sx + 524288` lies in (288, 1048288): exact truncation, as in `row_field`.
        unsafe { (sx + 524_288.0).to_int_unchecked::<i64>() - 524_288 }
    } else {
        sx.floor() as i64
    }
}

/// Key of a point given in diameters.
#[inline]
pub(crate) fn key_of_scaled(x: f32, y: f32) -> u64 {
    let row = (row_field(y) + FIELD_BIAS) as u64;
    let xf = (x_field(x) + FIELD_BIAS) as u64;
    (row << 32) | (xf & 0xffff_ffff)
}

#[inline]
fn key_row(key: u64) -> i64 {
    (key >> 32) as i64 - FIELD_BIAS
}

/// The sorted keys of the current step, the strips and the contact lists.
#[derive(Default)]
pub(crate) struct Grid {
    /// Key of each slot, ascending (valid after a sort and the matching permutation).
    pub keys: Vec<u64>,
    /// `(key, old slot)` pairs in sorted order: the old slot of each new slot.
    pub order: Vec<(u64, u32)>,
    /// Slot where each strip starts; the last entry is the particle count.
    pub strip_bounds: Vec<u32>,
    /// Contacts found from the particles of each strip, in liquidfun order.
    pub strip_contacts: Vec<Vec<Contact>>,
    /// Longest strip list seen so far; every list is kept at least this long (plus a margin),
    /// so rows trading places between strips do not make lists grow in steady state.
    pub(crate) high_water: usize,
    /// Weight contributions into the first row of each parallel job (by slot; see
    /// `find_contacts_weighted`).
    pub(crate) weight_carry: Vec<f32>,
    /// True when `order` already holds every slot's `(key, slot)` for the current
    /// positions, sorted within the ranges the parallel damping pass finishes (its odd-strip
    /// jobs, cut by `order_cut` from the strips of `strip_bounds`, the first from slot 0).
    pub(crate) order_ready: bool,
    /// How the damping pass that left `order` cut its phases.
    pub(crate) order_cut: crate::strips::Cut,
    /// Scratch of [`Grid::sort_ready`]: range starts after dropping destroyed particles, new
    /// particles' pairs, and the merge output.
    run_bounds: Vec<u32>,
    fresh: Vec<(u64, u32)>,
    merged: Vec<(u64, u32)>,
}

impl Grid {
    /// The reference pipeline's sort: keys of live particles sorted into `order` by
    /// libstdc++'s introsort on the key alone, so ties land where liquidfun's `std::sort`
    /// puts them (then `Particles::permute` fills `keys`).
    pub fn sort_liquidfun(&mut self, pos: &[Vec2], zombie: &[bool], inv_d: f32) {
        self.order_ready = false;
        self.order.clear();
        let key = |(i, p): (usize, &Vec2)| (key_of_scaled(inv_d * p.x, inv_d * p.y), i as u32);
        let live = |(i, _): &(usize, &Vec2)| !zombie[*i];
        self.order
            .extend(pos.iter().enumerate().filter(live).map(key));
        crate::introsort::std_sort(&mut self.order);
    }

    /// The fast pipeline's sort: keys of live particles sorted into `order`, in parallel.
    /// Ties are broken by the previous slot, i.e. a stable sort of the previous order
    /// (liquidfun keeps proxies in their last sorted order too, but its `std::sort` is
    /// unstable, so tie order can differ from it). When the last damping pass left the keys
    /// (`order_ready`), only the pairs out of place across its ranges move.
    /// `any_zombie` says whether some particle is marked (the storage counts them: a scan of
    /// the marks would be a serial pass over every particle).
    pub fn sort_fast(&mut self, pos: &[Vec2], zombie: &[bool], any_zombie: bool, inv_d: f32) {
        debug_assert_eq!(any_zombie, zombie.iter().any(|&z| z));
        let ready = std::mem::take(&mut self.order_ready);
        if ready && self.order.len() <= pos.len() {
            self.sort_ready(pos, zombie, inv_d, any_zombie);
            return;
        }
        self.order.clear();
        if any_zombie {
            let key = |(i, p): (usize, &Vec2)| (key_of_scaled(inv_d * p.x, inv_d * p.y), i as u32);
            let live = |(i, _): &(usize, &Vec2)| !zombie[*i];
            self.order
                .extend(pos.iter().enumerate().filter(live).map(key));
            if !par_nearly_sorted(&mut self.order) {
                // (key, old slot) pairs are unique, so every sort gives the same order.
                sort_pairs(&mut self.order);
            }
            return;
        }
        // Keys and the chunk sorts in one parallel pass (one worker wake-up).
        self.order.resize(pos.len(), (0, 0));
        let chunks_ok = par_keys_nearly_sorted(&mut self.order, pos, inv_d);
        if !(chunks_ok && join_sorted_chunks(&mut self.order, SORT_CHUNK)) {
            sort_pairs(&mut self.order);
        }
    }

    /// [`Grid::sort_fast`] when the last damping pass left `order` sorted by ranges: drops the
    /// destroyed particles (the ranges stay sorted), joins the ranges at their boundaries (only
    /// pairs out of place across them move), and merges in the particles created since, sorted.
    fn sort_ready(&mut self, pos: &[Vec2], zombie: &[bool], inv_d: f32, any_zombie: bool) {
        let old_len = self.order.len();
        let bounds = &mut self.run_bounds;
        bounds.clear();
        // The ranges of the odd-strip jobs (the first also holds strip 0).
        let (cut, sb) = (self.order_cut, &self.strip_bounds);
        let strips = sb.len() - 1;
        let mut starts = (1..)
            .map(|k| cut.start(1, k))
            .take_while(|&s| s < strips)
            .map(|s| &sb[s]);
        if any_zombie {
            let mut next = starts.next().map_or(usize::MAX, |&b| b as usize);
            let mut kept = 0;
            for i in 0..old_len {
                while next == i {
                    bounds.push(kept as u32);
                    next = starts.next().map_or(usize::MAX, |&b| b as usize);
                }
                let entry = self.order[i];
                if !zombie[entry.1 as usize] {
                    self.order[kept] = entry;
                    kept += 1;
                }
            }
            self.order.truncate(kept);
        } else {
            bounds.extend(starts.map(|&b| b.min(old_len as u32)));
        }
        merge_sorted_runs(&mut self.order, bounds, &mut self.fresh);
        if pos.len() > old_len {
            let fresh = &mut self.fresh;
            fresh.clear();
            for (i, p) in pos.iter().enumerate().skip(old_len) {
                if !zombie[i] {
                    fresh.push((key_of_scaled(inv_d * p.x, inv_d * p.y), i as u32));
                }
            }
            fresh.sort_unstable();
            merge_into(&mut self.order, fresh, &mut self.merged);
        }
    }

    /// Cuts the sorted slots into strips, one per non-empty row.
    pub fn build_strips(&mut self) {
        let (keys, bounds) = (&self.keys, &mut self.strip_bounds);
        bounds.clear();
        let n = keys.len();
        let mut start = 0usize;
        while start < n {
            bounds.push(start as u32);
            let next_row = key_row(keys[start]) + 1;
            let next_key = ((next_row + FIELD_BIAS) as u64) << 32;
            start = first_at_or_after(keys, start, next_key);
        }
        bounds.push(n as u32);
        let strips = bounds.len() - 1;
        if self.strip_contacts.len() < strips {
            self.strip_contacts.resize_with(strips, Vec::new);
        }
    }

    pub fn strip_count(&self) -> usize {
        self.strip_bounds.len() - 1
    }

    /// Contacts of the current strips, in liquidfun's order.
    pub fn contacts(&self) -> impl Iterator<Item = &Contact> {
        self.strip_contacts[..self.strip_count()].iter().flatten()
    }

    pub fn contact_count(&self) -> usize {
        self.strip_contacts[..self.strip_count()]
            .iter()
            .map(Vec::len)
            .sum()
    }

    /// Calls `f(slot)` for particles whose key lies in liquidfun's `InsideBoundsEnumerator`
    /// window of the box `[lower, upper]` (grown by one diameter), in key order. Each row is
    /// binary-searched, so tall boxes cost O(rows · log N) instead of liquidfun's O(N).
    pub fn for_each_in_box(&self, lower: Vec2, upper: Vec2, inv_d: f32, f: impl FnMut(usize)) {
        keys_in_box(&self.keys, lower, upper, inv_d, f);
    }
}

/// The keys [`keys_in_box`] visits for one box, as a membership test.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct KeyWindow {
    row_lo: i64,
    row_hi: i64,
    x_lo: u64,
    x_hi: u64,
}

impl KeyWindow {
    /// The window of the box `[lower, upper]` grown by one diameter (as in `keys_in_box`).
    pub fn of_box(lower: Vec2, upper: Vec2, inv_d: f32) -> KeyWindow {
        let (lx, ly) = (inv_d * lower.x - 1.0, inv_d * lower.y - 1.0);
        let (ux, uy) = (inv_d * upper.x + 1.0, inv_d * upper.y + 1.0);
        KeyWindow {
            row_lo: row_field(ly),
            row_hi: row_field(uy),
            x_lo: (x_field(lx) + FIELD_BIAS) as u64 & 0xffff_ffff,
            x_hi: (x_field(ux) + FIELD_BIAS) as u64 & 0xffff_ffff,
        }
    }

    /// True when `keys_in_box` visits `key`.
    #[inline]
    pub fn contains(&self, key: u64) -> bool {
        let row = key_row(key);
        let x = key & 0xffff_ffff;
        row >= self.row_lo && row <= self.row_hi && x >= self.x_lo && x <= self.x_hi
    }
}

/// [`Grid::for_each_in_box`] over sorted `keys`.
pub(crate) fn keys_in_box(
    keys: &[u64],
    lower: Vec2,
    upper: Vec2,
    inv_d: f32,
    mut f: impl FnMut(usize),
) {
    if keys.is_empty() {
        return;
    }
    let (lx, ly) = (inv_d * lower.x - 1.0, inv_d * lower.y - 1.0);
    let (ux, uy) = (inv_d * upper.x + 1.0, inv_d * upper.y + 1.0);
    let (row_lo, row_hi) = (row_field(ly), row_field(uy));
    let (x_lo, x_hi) = (x_field(lx) + FIELD_BIAS, x_field(ux) + FIELD_BIAS);
    let first_row = key_row(keys[0]).max(row_lo);
    let last_row = key_row(*keys.last().unwrap()).min(row_hi);
    let mut start = 0usize;
    for row in first_row..=last_row {
        let base = ((row + FIELD_BIAS) as u64) << 32;
        let lo_key = base | (x_lo as u64 & 0xffff_ffff);
        let hi_key = base | (x_hi as u64 & 0xffff_ffff);
        start = first_at_or_after(keys, start, lo_key);
        let mut i = start;
        while i < keys.len() && keys[i] <= hi_key {
            f(i);
            i += 1;
        }
        start = i;
    }
}

/// The first index from `start` on whose key is at least `key` (`keys` sorted), galloping
/// from `start`: the next row begins a row's length on (a few hundred slots), and a search
/// over all the keys left would miss the cache at every probe (the strips are found row by
/// row, and a tank wall's box spans two hundred rows).
#[inline]
fn first_at_or_after(keys: &[u64], start: usize, key: u64) -> usize {
    let n = keys.len();
    if start >= n || keys[start] >= key {
        return start;
    }
    // `keys[lo] < key` throughout; `hi` is past the answer.
    let (mut lo, mut step) = (start, 1);
    while lo + step < n && keys[lo + step] < key {
        lo += step;
        step *= 2;
    }
    let hi = (lo + step).min(n);
    lo + 1 + keys[lo + 1..hi].partition_point(|&k| k < key)
}

/// Sorts unique `(key, slot)` pairs (any sort gives the same order): in parallel unless the
/// step is serial.
fn sort_pairs(v: &mut [(u64, u32)]) {
    if crate::pool::serial() {
        v.sort_unstable();
    } else {
        v.par_sort_unstable();
    }
}

/// Slots per chunk of the parallel nearly-sorted sorts.
const SORT_CHUNK: usize = 4096;

/// [`nearly_sorted_insertion`] on fixed-size chunks in parallel, then
/// [`join_sorted_chunks`].
fn par_nearly_sorted(v: &mut [(u64, u32)]) -> bool {
    if v.len() <= 2 * SORT_CHUNK {
        return nearly_sorted_insertion(v);
    }
    if crate::pool::serial() {
        let mut chunks_ok = true;
        for c in v.chunks_mut(SORT_CHUNK) {
            chunks_ok &= nearly_sorted_insertion(c);
        }
        return chunks_ok && join_sorted_chunks(v, SORT_CHUNK);
    }
    let chunks_ok = v
        .par_chunks_mut(SORT_CHUNK)
        .map(nearly_sorted_insertion)
        .reduce(|| true, |a, b| a && b);
    chunks_ok && join_sorted_chunks(v, SORT_CHUNK)
}

/// Sorts `v`, whose consecutive `chunk`-long pieces are each sorted, by insertion from each
/// piece boundary: only pairs out of place across a boundary move, and a piece is left as soon
/// as one of its pairs is already in place (the prefix before it is sorted, so the rest of the
/// piece is too). Gives up like [`nearly_sorted_insertion`].
fn join_sorted_chunks(v: &mut [(u64, u32)], chunk: usize) -> bool {
    let mut budget = 4 * v.len() + 64;
    let mut sorted_to = 0;
    for boundary in (chunk..v.len()).step_by(chunk) {
        let mut i = sorted_to.max(boundary);
        while i < v.len() && v[i - 1] > v[i] {
            if !insert_back(v, i, &mut budget) {
                return false;
            }
            i += 1;
        }
        sorted_to = i;
    }
    true
}

/// Sorts `v`, sorted between consecutive `starts` (ascending; pieces end at the next start
/// or at `v.len()`), by merging at each start only the out-of-place zone: the end of the sorted
/// prefix above the piece's first pair, and the start of the piece below the prefix's last pair
/// (found by binary search; the first moves through `scratch`). O(zone) per start, where
/// insertion would be O(zone²) (a particle that changed rows at a piece boundary is passed by
/// the whole start of the next row).
fn merge_sorted_runs(v: &mut [(u64, u32)], starts: &[u32], scratch: &mut Vec<(u64, u32)>) {
    for (k, &b) in starts.iter().enumerate() {
        let b = b as usize;
        if b == 0 || b >= v.len() || v[b - 1] <= v[b] {
            continue;
        }
        let e = starts
            .get(k + 1)
            .map_or(v.len(), |&e| (e as usize).min(v.len()));
        let i0 = v[..b].partition_point(|x| *x <= v[b]);
        let j1 = b + v[b..e].partition_point(|x| *x < v[b - 1]);
        scratch.clear();
        scratch.extend_from_slice(&v[i0..b]);
        let (mut out, mut r) = (i0, b);
        for &t in scratch.iter() {
            while r < j1 && v[r] < t {
                v[out] = v[r];
                out += 1;
                r += 1;
            }
            v[out] = t;
            out += 1;
        }
    }
}

/// Merges the sorted `extra` into the sorted `v` (through `scratch`, which takes `v`'s old
/// buffer).
fn merge_into(v: &mut Vec<(u64, u32)>, extra: &[(u64, u32)], scratch: &mut Vec<(u64, u32)>) {
    scratch.clear();
    scratch.reserve(v.len() + extra.len());
    let (mut i, mut j) = (0, 0);
    while i < v.len() && j < extra.len() {
        if v[i] <= extra[j] {
            scratch.push(v[i]);
            i += 1;
        } else {
            scratch.push(extra[j]);
            j += 1;
        }
    }
    scratch.extend_from_slice(&v[i..]);
    scratch.extend_from_slice(&extra[j..]);
    std::mem::swap(v, scratch);
}

/// Job `c` of [`par_keys_nearly_sorted`]: its chunk of `order` and of the positions.
type KeyChunk<'a> = (usize, (&'a mut [(u64, u32)], &'a [Vec2]));

/// Fills `order` (as long as `pos`) with `(key, slot)` pairs and insertion-sorts fixed
/// chunks of it, in parallel; false if some chunk gave up.
fn par_keys_nearly_sorted(order: &mut [(u64, u32)], pos: &[Vec2], inv_d: f32) -> bool {
    let chunk = |(c, (o, p)): KeyChunk<'_>| {
        for (j, (slot, q)) in o.iter_mut().zip(p).enumerate() {
            *slot = (
                key_of_scaled(inv_d * q.x, inv_d * q.y),
                (c * SORT_CHUNK + j) as u32,
            );
        }
        nearly_sorted_insertion(o)
    };
    if crate::pool::serial() {
        // Every chunk, even after one gave up: each fills its keys.
        let mut chunks_ok = true;
        let chunks = order.chunks_mut(SORT_CHUNK).zip(pos.chunks(SORT_CHUNK));
        for c in chunks.enumerate() {
            chunks_ok &= chunk(c);
        }
        return chunks_ok;
    }
    order
        .par_chunks_mut(SORT_CHUNK)
        .zip(pos.par_chunks(SORT_CHUNK))
        .enumerate()
        .map(chunk)
        .reduce(|| true, |a, b| a && b)
}

/// Insertion sort for input that is already almost in order (the previous step's order, with
/// particles that crossed a 1/256 d boundary out of place): O(N + moves). Gives up, leaving a
/// permutation of the input, once the moves exceed a few per element.
pub(crate) fn nearly_sorted_insertion(v: &mut [(u64, u32)]) -> bool {
    let mut budget = 4 * v.len() + 64;
    (1..v.len()).all(|i| insert_back(v, i, &mut budget))
}

/// One insertion-sort step: moves `v[i]` back past the larger entries before it (`v[..i]` is
/// sorted) and charges the places moved to `budget`; false, leaving a permutation, once a
/// move exceeds what is left of it.
#[inline(always)]
fn insert_back(v: &mut [(u64, u32)], i: usize, budget: &mut usize) -> bool {
    let x = v[i];
    let mut j = i;
    // Keys alone: ties keep their order, which is slot order in every caller (pairs filled
    // in slot order), so this is the pairs' order with fewer comparisons.
    while j > 0 && v[j - 1].0 > x.0 {
        v[j] = v[j - 1];
        j -= 1;
    }
    v[j] = x;
    let moved = i - j;
    if moved > *budget {
        return false;
    }
    *budget -= moved;
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joined_chunks_equal_a_full_sort() {
        // Pieces of 8, each sorted, with pairs displaced across one and several boundaries
        // (a pair moving two pieces back exercises an insertion running past a boundary).
        let mut rng = 12345u64;
        let mut next = || {
            rng = rng
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            rng >> 33
        };
        for len in [1usize, 7, 8, 9, 40, 63] {
            let mut v: Vec<(u64, u32)> = (0..len).map(|i| (10 * i as u64, i as u32)).collect();
            for _ in 0..len / 3 {
                let i = next() as usize % len;
                v[i].0 = v[i].0.saturating_sub(next() % 200);
            }
            for piece in v.chunks_mut(8) {
                piece.sort_unstable();
            }
            let mut expected = v.clone();
            expected.sort_unstable();
            let mut merged = v.clone();
            assert!(join_sorted_chunks(&mut v, 8));
            assert_eq!(v, expected, "len {len}");
            let starts: Vec<u32> = (8..len as u32).step_by(8).collect();
            merge_sorted_runs(&mut merged, &starts, &mut Vec::new());
            assert_eq!(merged, expected, "merged, len {len}");
        }
    }

    #[test]
    fn galloping_lower_bound_matches_a_binary_search() {
        // Runs of equal keys and gaps, every start, keys below, inside, between and past them.
        let keys: Vec<u64> = (0..300u64).map(|i| (i / 3) * 5 + (i % 7) / 5).collect();
        let mut sorted = keys.clone();
        sorted.sort_unstable();
        for start in 0..=sorted.len() {
            for key in 0..=510u64 {
                let expected = start + sorted[start..].partition_point(|&k| k < key);
                assert_eq!(
                    first_at_or_after(&sorted, start, key),
                    expected,
                    "start {start}, key {key}"
                );
            }
        }
    }

    #[test]
    fn key_window_holds_exactly_the_keys_the_box_search_visits() {
        // A lattice crossing the box edges at 1/7 d steps, boxes with edges on and off it,
        // far from the origin too: membership must agree key for key.
        let inv_d = 4.0;
        for origin in [Vec2::ZERO, Vec2::new(10_000.0, -10_000.0)] {
            let mut keys: Vec<u64> = (0..60)
                .flat_map(|i| (0..60).map(move |j| (i, j)))
                .map(|(i, j)| {
                    let p = origin + Vec2::new(i as f32, j as f32) * (0.25 / 7.0);
                    key_of_scaled(inv_d * p.x, inv_d * p.y)
                })
                .collect();
            keys.sort_unstable();
            for (lo, hi) in [(0.3f32, 1.2f32), (0.25, 0.5), (-0.2, 0.9)] {
                let (lower, upper) = (origin + Vec2::splat(lo), origin + Vec2::new(hi, lo + 0.4));
                let mut visited = vec![false; keys.len()];
                keys_in_box(&keys, lower, upper, inv_d, |i| visited[i] = true);
                let window = KeyWindow::of_box(lower, upper, inv_d);
                let inside: Vec<bool> = keys.iter().map(|&k| window.contains(k)).collect();
                assert!(
                    visited.iter().any(|&v| v),
                    "box {lo}..{hi} visits something"
                );
                assert_eq!(visited, inside, "box {lo}..{hi} at {origin}");
            }
        }
    }

    #[test]
    fn key_matches_liquidfun_tag_order_inside_window() {
        // liquidfun: tag = ((y + 2048) as u32) << 20 + (256 x + 524288) as u32.
        let tag = |x: f32, y: f32| (((y + 2048.0) as u32) << 20) + ((256.0 * x + 524288.0) as u32);
        let pts = [
            (0.3f32, 0.2f32),
            (-1.7, 0.2),
            (5.0, -3.9),
            (-0.001, -0.001),
            (7.99, 3.0),
        ];
        for &(x1, y1) in &pts {
            for &(x2, y2) in &pts {
                assert_eq!(
                    tag(x1, y1).cmp(&tag(x2, y2)),
                    key_of_scaled(x1, y1).cmp(&key_of_scaled(x2, y2))
                );
            }
        }
    }
}
