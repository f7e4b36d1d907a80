//! liquidfun's `FindContacts` over the sorted keys of [`Grid`]: for each particle, the right
//! neighbours in its row and the neighbours one row up between one diameter left and right,
//! tested with `AddContact`'s exact float operations (four candidates at a time with SSE2).

use crate::contact::Contact;
use crate::grid::{Grid, BOTTOM_LEFT, BOTTOM_RIGHT, RIGHT};
use crate::math::inv_sqrt;
use glam::Vec2;
use rayon::prelude::*;

#[cfg(target_arch = "x86_64")]
mod avx512;

impl Grid {
    /// liquidfun's `FindContacts` over every strip (in parallel if asked: each strip writes
    /// its own list, so the concatenated list is the same either way).
    pub fn find_contacts(&mut self, pos: &[Vec2], inv_d: f32, sq_d: f32, parallel: bool) {
        let strips = self.strip_count();
        let keys = &self.keys;
        let bounds = &self.strip_bounds;
        let room = self.high_water + self.high_water / 4 + 64;
        let sorted = Sorted {
            keys,
            pos,
            inv_d,
            sq_d,
        };
        let work = |(s, out): (usize, &mut Vec<Contact>)| {
            out.clear();
            out.reserve(room);
            let rows = (bounds[s] as usize, bounds[s + 1] as usize);
            find_range(&sorted, rows, out, &mut NoWeights);
        };
        let lists = &mut self.strip_contacts[..strips];
        if parallel {
            lists.par_iter_mut().enumerate().for_each(work);
        } else {
            lists.iter_mut().enumerate().for_each(work);
        }
        let longest = lists.iter().map(Vec::len).max().unwrap_or(0);
        self.high_water = self.high_water.max(longest);
    }

    /// [`Grid::find_contacts`] that also sums the contact weights into `weight` as the
    /// contacts are found (no second pass over the lists, and no branch at the end of each
    /// particle's run of contacts), all rows at once. Jobs of `strips::CHUNK` rows
    /// run in parallel; a job's contacts reaching into the next job's first row are summed
    /// in a carry buffer and added after the pass. The jobs are fixed by the strips alone, so
    /// the contact lists are `find_contacts`'s and every weight is summed in the same order,
    /// whatever the thread count: a particle gets its previous row's contacts, then its own
    /// row's (in list order), then, if it opens a job, that carry.
    ///
    /// `rows_done(w, aux)` is called on the slots of `weight` and `aux` once their sums are
    /// final (a job's rows after it, the carried rows after the carries), each slot once.
    /// `side(keys)` runs alongside (the body-contact search, which needs only the keys).
    #[allow(clippy::too_many_arguments)]
    pub fn find_contacts_weighted<A: Send>(
        &mut self,
        pos: &[Vec2],
        inv_d: f32,
        sq_d: f32,
        weight: &mut [f32],
        aux: &mut [A],
        rows_done: impl Fn(&[f32], &mut [A]) + Sync,
        side: impl FnOnce(&[u64]) + Send,
    ) {
        let strips = self.strip_count();
        let keys = &self.keys;
        let bounds = &self.strip_bounds;
        let room = self.high_water + self.high_water / 4 + 64;
        self.weight_carry.resize(weight.len(), 0.0);
        let sorted = Sorted {
            keys,
            pos,
            inv_d,
            sq_d,
        };
        let job = |piece: crate::strips::ChunkPiece<'_, f32, A, Vec<Contact>>| {
            let (w, carry, off) = (piece.data, piece.carry, piece.offset);
            w.fill(0.0);
            let end = off + w.len();
            let last = piece.lists.len() - 1;
            for (j, out) in piece.lists.iter_mut().enumerate() {
                out.clear();
                out.reserve(room);
                let s = piece.strip + j;
                let (start, stop) = (bounds[s] as usize, bounds[s + 1] as usize);
                let last_row = j == last && !carry.is_empty();
                if last_row {
                    let next = (bounds[(s + 2).min(strips)] as usize) - end;
                    carry[..next].fill(0.0);
                }
                let mut sink = JobWeights {
                    w: &mut *w,
                    off,
                    carry: &mut *carry,
                    end,
                    bottom_in_carry: last_row,
                };
                find_range(&sorted, (start, stop), out, &mut sink);
            }
            // Only the first row still waits for its carry (none comes into row 0).
            let from = if piece.strip == 0 {
                0
            } else {
                bounds[(piece.strip + 1).min(strips)] as usize - off
            };
            rows_done(&w[from..], &mut piece.aux[from..]);
        };
        let (carry, lists) = (&mut self.weight_carry, &mut self.strip_contacts);
        crate::awake::join(
            || crate::strips::for_chunks(weight, aux, carry, lists, bounds, &job),
            || side(keys),
        );
        let carry = &self.weight_carry;
        let add_carry = |lo: usize, w: &mut [f32], aux: &mut [A]| {
            for (w, c) in w.iter_mut().zip(&carry[lo..]) {
                *w += *c;
            }
            rows_done(w, aux);
        };
        crate::strips::for_carried_strips(weight, aux, bounds, &add_carry);
        let longest = self.strip_contacts[..strips]
            .iter()
            .map(Vec::len)
            .max()
            .unwrap_or(0);
        self.high_water = self.high_water.max(longest);
    }
}

/// Where [`find_range`] sums the weights of the contacts it keeps, as they are found: the
/// same additions in the same order as a pass over the finished list (each slot gets the
/// contacts naming it in list order; a particle's own sum stays in a register over its run).
/// Missed candidates add `0.0`, which changes no sum (sums start at `+0.0` and never become
/// `-0.0`).
trait WeightSink {
    /// False for the plain search (no weights).
    const ON: bool;
    /// Weight sum of `a` so far.
    fn get(&self, a: usize) -> f32;
    /// Stores the weight sum of `a`.
    fn set(&mut self, a: usize, w: f32);
    /// Adds `x[k]` to slot `b + k` (`bottom`: the candidates are in the next row); lanes
    /// that lie outside the sink are zero.
    fn add4(&mut self, bottom: bool, b: usize, x: [f32; 4]);
    /// The weights that candidates (`bottom`: in the next row) are summed into, and the slot
    /// of its first entry (candidates outside it are not summed).
    fn slots(&mut self, bottom: bool) -> (&mut [f32], usize);
}

/// The plain search.
struct NoWeights;

impl WeightSink for NoWeights {
    const ON: bool = false;
    #[inline(always)]
    fn get(&self, _: usize) -> f32 {
        0.0
    }
    #[inline(always)]
    fn set(&mut self, _: usize, _: f32) {}
    #[inline(always)]
    fn add4(&mut self, _: bool, _: usize, _: [f32; 4]) {}
    #[inline(always)]
    fn slots(&mut self, _: bool) -> (&mut [f32], usize) {
        (&mut [], 0)
    }
}

/// A [`Grid::find_contacts_weighted`] job's weights (slots from `off`), and the carry into the
/// next job's first row (slots from `end`), which receives the next-row contacts of the job's
/// last row.
struct JobWeights<'a> {
    w: &'a mut [f32],
    off: usize,
    carry: &'a mut [f32],
    end: usize,
    bottom_in_carry: bool,
}

#[inline(always)]
fn add4_into(dst: &mut [f32], i: usize, x: [f32; 4]) {
    if let Some(d) = dst.get_mut(i..i + 4) {
        for (d, x) in d.iter_mut().zip(x) {
            *d += x;
        }
    } else {
        for (d, x) in dst.iter_mut().skip(i).zip(x) {
            *d += x;
        }
    }
}

impl WeightSink for JobWeights<'_> {
    const ON: bool = true;
    #[inline(always)]
    fn get(&self, a: usize) -> f32 {
        self.w[a - self.off]
    }
    #[inline(always)]
    fn set(&mut self, a: usize, w: f32) {
        self.w[a - self.off] = w;
    }
    #[inline(always)]
    fn add4(&mut self, bottom: bool, b: usize, x: [f32; 4]) {
        let (slots, first) = self.slots(bottom);
        add4_into(slots, b - first, x);
    }
    #[inline(always)]
    fn slots(&mut self, bottom: bool) -> (&mut [f32], usize) {
        if bottom && self.bottom_in_carry {
            (&mut *self.carry, self.end)
        } else {
            (&mut *self.w, self.off)
        }
    }
}

/// Appends liquidfun's `AddContact` for `a` against candidates `first..end` of `pos`, without
/// a data-dependent branch: each candidate is written past the end of the list and kept only if
/// it passed (`q < d²`), so the list equals liquidfun's exactly.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn add_contacts<S: WeightSink>(
    pa: Vec2,
    a: usize,
    pos: &[Vec2],
    first: usize,
    end: usize,
    inv_d: f32,
    sq_d: f32,
    out: &mut Vec<Contact>,
    sink: &mut S,
    bottom: bool,
    wa: &mut f32,
) {
    if first >= end {
        return;
    }
    let count = end - first;
    // Room for whole groups of four (the SIMD path writes every lane, then keeps the hits).
    out.reserve(count + 4);
    let mut len = out.len();
    let base = len;
    let spare = out.spare_capacity_mut().as_mut_ptr();
    let mut j = first;
    #[cfg(target_arch = "x86_64")]
    {
        // SAFETY: SSE2 is part of the x86_64 baseline; loads stay inside `pos` (checked), and
        // stores stay inside the reserved spare capacity: at most `j - first + 4 <= count + 4`.
        unsafe {
            while j + 4 <= pos.len() && j < end {
                let lanes = (end - j).min(4);
                let (kept, wm) =
                    simd4::contacts(pa, a, pos, j, lanes, inv_d, sq_d, spare.add(len - base));
                if S::ON {
                    for x in wm {
                        *wa += x;
                    }
                    sink.add4(bottom, j, wm);
                }
                len += kept;
                j += lanes;
            }
        }
    }
    while j < end {
        let pb = pos[j];
        let d = pb - pa;
        let q = d.x * d.x + d.y * d.y;
        let inv = inv_sqrt(q);
        let contact = Contact {
            a: a as u32,
            b: j as u32,
            weight: 1.0 - q * inv * inv_d,
            normal: inv * d,
        };
        // SAFETY: at most `j - first` contacts were kept so far, inside the reserved room.
        unsafe {
            spare
                .add(len - base)
                .write(std::mem::MaybeUninit::new(contact))
        };
        let hit = q < sq_d;
        if S::ON && hit {
            *wa += contact.weight;
            sink.add4(bottom, j, [contact.weight, 0.0, 0.0, 0.0]);
        }
        len += hit as usize;
        j += 1;
    }
    // SAFETY: every contact below `len` was written above (or was already initialised).
    unsafe { out.set_len(len) };
}

/// Four candidates at once with SSE2, operation for operation the scalar `AddContact` (same
/// IEEE single-precision operations in the same order, no FMA), so results are bit-identical.
#[cfg(target_arch = "x86_64")]
mod simd4 {
    use super::Contact;
    use glam::Vec2;
    use std::arch::x86_64::*;
    use std::mem::MaybeUninit;

    /// Tests candidates `j .. j + lanes` (`lanes <= 4`; `pos[j .. j + 4]` must exist) and
    /// writes the kept ones, in order, from `dst`. Returns how many were kept.
    ///
    /// # Safety
    /// `dst` must have room for 4 contacts.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) unsafe fn contacts(
        pa: Vec2,
        a: usize,
        pos: &[Vec2],
        j: usize,
        lanes: usize,
        inv_d: f32,
        sq_d: f32,
        dst: *mut MaybeUninit<Contact>,
    ) -> (usize, [f32; 4]) {
        debug_assert!(j + 4 <= pos.len() && lanes <= 4);
        unsafe {
            let p = pos.as_ptr().add(j) as *const f32;
            let lo = _mm_loadu_ps(p);
            let hi = _mm_loadu_ps(p.add(4));
            let xs = _mm_shuffle_ps::<0b10_00_10_00>(lo, hi);
            let ys = _mm_shuffle_ps::<0b11_01_11_01>(lo, hi);
            let dx = _mm_sub_ps(xs, _mm_set1_ps(pa.x));
            let dy = _mm_sub_ps(ys, _mm_set1_ps(pa.y));
            let q = _mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy));
            let inside = _mm_cmplt_ps(q, _mm_set1_ps(sq_d));
            let hits = _mm_movemask_ps(inside) & ((1 << lanes) - 1);
            let xhalf = _mm_mul_ps(_mm_set1_ps(0.5), q);
            let bits = _mm_sub_epi32(
                _mm_set1_epi32(0x5f37_59df),
                _mm_srai_epi32::<1>(_mm_castps_si128(q)),
            );
            let y = _mm_castsi128_ps(bits);
            let y = _mm_mul_ps(
                y,
                _mm_sub_ps(_mm_set1_ps(1.5), _mm_mul_ps(_mm_mul_ps(xhalf, y), y)),
            );
            let w = _mm_sub_ps(
                _mm_set1_ps(1.0),
                _mm_mul_ps(_mm_mul_ps(q, y), _mm_set1_ps(inv_d)),
            );
            // The weights of the kept lanes, zero elsewhere (dropped by the plain search).
            let mut wm = [0f32; 4];
            let lane = _mm_set_epi32(3, 2, 1, 0);
            let live = _mm_cmplt_epi32(lane, _mm_set1_epi32(lanes as i32));
            let keep = _mm_and_ps(inside, _mm_castsi128_ps(live));
            _mm_storeu_ps(wm.as_mut_ptr(), _mm_and_ps(w, keep));
            let nx = _mm_mul_ps(y, dx);
            let ny = _mm_mul_ps(y, dy);
            let (mut wv, mut xv, mut yv) = ([0f32; 4], [0f32; 4], [0f32; 4]);
            _mm_storeu_ps(wv.as_mut_ptr(), w);
            _mm_storeu_ps(xv.as_mut_ptr(), nx);
            _mm_storeu_ps(yv.as_mut_ptr(), ny);
            let mut kept = 0;
            for lane in 0..4 {
                let c = Contact {
                    a: a as u32,
                    b: (j + lane) as u32,
                    weight: wv[lane],
                    normal: Vec2::new(xv[lane], yv[lane]),
                };
                dst.add(kept).write(MaybeUninit::new(c));
                kept += ((hits >> lane) & 1) as usize;
            }
            (kept, wm)
        }
    }
}

/// `FindContacts` for particles `a` in `[start, end)`: right neighbours in the same row, then
/// neighbours in the next row between one diameter left and right. On AVX-512 CPUs this is
/// `avx512::find_range`, which gives the same lists and weights bit for bit.
#[inline(always)]
fn find_range<S: WeightSink>(
    sorted: &Sorted<'_>,
    (start, end): (usize, usize),
    out: &mut Vec<Contact>,
    sink: &mut S,
) {
    #[cfg(target_arch = "x86_64")]
    if avx512::enabled() {
        // SAFETY: `enabled` checked that the CPU has AVX-512F.
        unsafe { avx512::find_range(sorted, (start, end), out, sink) };
        return;
    }
    find_range_portable(sorted, (start, end), out, sink);
}

/// The sorted particles a search reads: keys and positions by slot, the inverse diameter
/// (1/m) and the squared diameter (m²).
#[derive(Clone, Copy)]
struct Sorted<'a> {
    keys: &'a [u64],
    pos: &'a [Vec2],
    inv_d: f32,
    sq_d: f32,
}

impl Sorted<'_> {
    /// First slot of the next row's candidates of slot `start` (one diameter left of it).
    fn first_below(&self, start: usize) -> usize {
        let from = self.keys[start] + BOTTOM_LEFT;
        self.keys.partition_point(|&k| k < from)
    }
}

/// [`find_range`] on SSE2 (the x86_64 baseline) or scalar code.
fn find_range_portable<S: WeightSink>(
    sorted: &Sorted<'_>,
    (start, end): (usize, usize),
    out: &mut Vec<Contact>,
    sink: &mut S,
) {
    let Sorted {
        keys,
        pos,
        inv_d,
        sq_d,
    } = *sorted;
    let n = keys.len();
    if start >= end {
        return;
    }
    let mut c = sorted.first_below(start);
    let mut right_end = start + 1;
    let mut bottom_end = c;
    for a in start..end {
        let ka = keys[a];
        let pa = pos[a];
        let right = ka + RIGHT;
        right_end = right_end.max(a + 1);
        // The pointers advance about once per particle: two branch-free steps first, so the
        // loop exit is rarely mispredicted.
        for _ in 0..2 {
            right_end += keys.get(right_end).is_some_and(|&k| k <= right) as usize;
        }
        while right_end < n && keys[right_end] <= right {
            right_end += 1;
        }
        let mut wa = sink.get(a);
        add_contacts(
            pa,
            a,
            pos,
            a + 1,
            right_end,
            inv_d,
            sq_d,
            out,
            sink,
            false,
            &mut wa,
        );
        let bottom_left = ka + BOTTOM_LEFT;
        for _ in 0..2 {
            c += keys.get(c).is_some_and(|&k| k < bottom_left) as usize;
        }
        while c < n && keys[c] < bottom_left {
            c += 1;
        }
        let bottom_right = ka + BOTTOM_RIGHT;
        bottom_end = bottom_end.max(c);
        for _ in 0..2 {
            bottom_end += keys.get(bottom_end).is_some_and(|&k| k <= bottom_right) as usize;
        }
        while bottom_end < n && keys[bottom_end] <= bottom_right {
            bottom_end += 1;
        }
        add_contacts(
            pa, a, pos, c, bottom_end, inv_d, sq_d, out, sink, true, &mut wa,
        );
        if S::ON {
            sink.set(a, wa);
        }
    }
}
