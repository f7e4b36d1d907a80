//! [`find_range`](super::find_range) with AVX2, for CPUs that have it but not AVX-512: a
//! particle's right and next-row candidates tested eight at a time, the kept contacts packed
//! left by a permutation from a table indexed by the hit mask, and written as whole `Contact`
//! records. The float operations are the scalar `AddContact`'s, in the same order and without
//! FMA, and the weights are summed in the same order, so the contact lists and weights are bit
//! for bit those of the SSE2 and scalar paths (`tests::matches_the_sse2_and_scalar_search`).

use super::{count_up, Sorted, WeightSink, BOTTOM_LEFT, BOTTOM_RIGHT, RIGHT};
use crate::contact::Contact;
use glam::Vec2;
use std::arch::x86_64::*;

const _: () = assert!(std::mem::size_of::<Contact>() == 20);

/// For each 8-bit hit mask, the lanes of its hits in ascending order (then zeros): the
/// `vpermd` indices that pack the kept lanes to the left.
#[repr(align(32))]
struct CompressTable([[i32; 8]; 256]);

static COMPRESS: CompressTable = {
    let mut t = [[0i32; 8]; 256];
    let mut m = 0;
    while m < 256 {
        let (mut k, mut lane) = (0usize, 0i32);
        while lane < 8 {
            if (m >> lane) & 1 == 1 {
                t[m][k] = lane;
                k += 1;
            }
            lane += 1;
        }
        m += 1;
    }
    CompressTable(t)
};

/// The portable `find_range`, on AVX2. A particle's right and next-row candidates, taken as
/// one list (right ones first), are tested as two vectors when they number at most sixteen
/// (and the right ones at most eight), so the kept contacts come out in the portable order:
/// right ones, then next-row ones.
///
/// # Safety
/// The CPU must support AVX2 (see `super::SearchPath::is_supported`).
#[target_feature(enable = "avx2")]
pub(super) unsafe fn find_range<S: WeightSink>(
    sorted: &Sorted<'_>,
    (start, end): (usize, usize),
    out: &mut Vec<Contact>,
    sink: &mut S,
) {
    if start >= end {
        return;
    }
    let (keys, pos) = (sorted.keys, sorted.pos);
    let mut c = sorted.first_below(start);
    let mut right_end = start + 1;
    let mut bottom_end = c;
    let k = Consts::new(sorted.inv_d, sorted.sq_d);
    for a in start..end {
        let ka = keys[a];
        let pa = Point::new(pos[a], a);
        right_end = count_up(keys, right_end.max(a + 1), ka + RIGHT, false);
        c = count_up(keys, c, ka + BOTTOM_LEFT, true);
        bottom_end = count_up(keys, bottom_end.max(c), ka + BOTTOM_RIGHT, false);
        let mut wa = if S::ON { sink.get(a) } else { 0.0 };
        let (right, below) = (right_end - (a + 1), bottom_end - c);
        // Room for every candidate plus a vector's spare records (`emit` writes eight).
        out.reserve(right + below + 8);
        if right <= 8 && right + below <= 16 {
            // The right candidates and the first next-row ones in one vector, the remaining
            // next-row ones (at most eight) in a second: the portable order.
            let first = below.min(8 - right);
            combined(&k, &pa, pos, a, right, (c, first), out, sink, &mut wa);
            if below > first {
                let rest = (c + first, below - first, true);
                chunk(&k, &pa, pos, rest, out, sink, &mut wa);
            }
        } else {
            add_run(&k, &pa, pos, (a + 1, right_end, false), out, sink, &mut wa);
            add_run(&k, &pa, pos, (c, bottom_end, true), out, sink, &mut wa);
        }
        if S::ON {
            sink.set(a, wa);
        }
    }
}

/// Right candidates `a + 1 .. a + 1 + right` then next-row candidates `c .. c + below`
/// (`right + below <= 8`) as one vector: right ones in the low lanes.
#[target_feature(enable = "avx2")]
#[inline]
#[allow(clippy::too_many_arguments)]
fn combined<S: WeightSink>(
    k: &Consts,
    pa: &Point,
    pos: &[Vec2],
    a: usize,
    right: usize,
    (c, below): (usize, usize),
    out: &mut Vec<Contact>,
    sink: &mut S,
    wa: &mut f32,
) {
    debug_assert!(right + below <= 8);
    let (rx, ry) = load_xy(pos, a + 1, right);
    let (bx, by) = load_xy(pos, c, below);
    let is_right = lanes_below(k, right);
    // Lane i >= right takes next-row candidate i - right (`vpermd` reads the low three bits
    // of the index, so lanes below `right` read something, then blended away).
    let from_below = _mm256_sub_epi32(k.lane, _mm256_set1_epi32(right as i32));
    let xs = _mm256_blendv_ps(_mm256_permutevar8x32_ps(bx, from_below), rx, is_right);
    let ys = _mm256_blendv_ps(_mm256_permutevar8x32_ps(by, from_below), ry, is_right);
    let t = test(k, pa, xs, ys, lanes_below(k, right + below));
    let b_right = _mm256_add_epi32(_mm256_set1_epi32(a as i32 + 1), k.lane);
    let b_below = _mm256_add_epi32(
        _mm256_set1_epi32((c as i32).wrapping_sub(right as i32)),
        k.lane,
    );
    let b = _mm256_castps_si256(_mm256_blendv_ps(
        _mm256_castsi256_ps(b_below),
        _mm256_castsi256_ps(b_right),
        is_right,
    ));
    emit(out, pa, &t, b);
    if S::ON {
        sum_own(t.w_kept, wa);
        add_to_slots(sink, false, a + 1, _mm256_and_ps(t.w_kept, is_right));
        // Lane i of the next-row weights is lane right + i (zero past the vector).
        let shift = _mm256_add_epi32(k.lane, _mm256_set1_epi32(right as i32));
        let inside = _mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_set1_epi32(8), shift));
        let w_below = _mm256_and_ps(_mm256_permutevar8x32_ps(t.w_kept, shift), inside);
        add_to_slots(sink, true, c, w_below);
    }
}

/// The particle whose contacts are searched.
struct Point {
    x: __m256,
    y: __m256,
    slot: i32,
}

impl Point {
    #[target_feature(enable = "avx2")]
    #[inline]
    fn new(p: Vec2, slot: usize) -> Point {
        Point {
            x: _mm256_set1_ps(p.x),
            y: _mm256_set1_ps(p.y),
            slot: slot as i32,
        }
    }
}

/// Broadcast constants of a search.
struct Consts {
    inv_d: __m256,
    sq_d: __m256,
    lane: __m256i,
}

impl Consts {
    #[target_feature(enable = "avx2")]
    #[inline]
    fn new(inv_d: f32, sq_d: f32) -> Consts {
        Consts {
            inv_d: _mm256_set1_ps(inv_d),
            sq_d: _mm256_set1_ps(sq_d),
            lane: _mm256_set_epi32(7, 6, 5, 4, 3, 2, 1, 0),
        }
    }
}

/// All-ones in the lanes below `n` (`n <= 8`), as a float mask.
#[target_feature(enable = "avx2")]
#[inline]
fn lanes_below(k: &Consts, n: usize) -> __m256 {
    _mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_set1_epi32(n as i32), k.lane))
}

/// Coordinates of candidates `j .. j + n` (`n <= 8`) in separate vectors (lanes past `n` hold
/// other particles' coordinates or zero; the caller masks them).
#[target_feature(enable = "avx2")]
#[inline]
fn load_xy(pos: &[Vec2], j: usize, n: usize) -> (__m256, __m256) {
    debug_assert!(n <= 8 && (n == 0 || j + n <= pos.len()));
    let p = pos.as_ptr().wrapping_add(j) as *const f32;
    let (lo, hi) = if j + 8 <= pos.len() {
        // SAFETY: candidates `j .. j + 8` lie inside `pos`.
        unsafe { (_mm256_loadu_ps(p), _mm256_loadu_ps(p.wrapping_add(8))) }
    } else {
        // Near the end of `pos`: masked loads read only the coordinates of `j .. j + n`.
        let floats = 2 * n as i32;
        let lane = _mm256_set_epi32(7, 6, 5, 4, 3, 2, 1, 0);
        let m_lo = _mm256_cmpgt_epi32(_mm256_set1_epi32(floats), lane);
        let m_hi = _mm256_cmpgt_epi32(_mm256_set1_epi32(floats - 8), lane);
        // SAFETY: masked-off lanes are not accessed; the others are inside `pos`.
        unsafe {
            (
                _mm256_maskload_ps(p, m_lo),
                _mm256_maskload_ps(p.wrapping_add(8), m_hi),
            )
        }
    };
    // Per 128-bit half: x0 x1 x4 x5 | x2 x3 x6 x7, then the 64-bit pairs put in order.
    let xs = _mm256_shuffle_ps::<0b10_00_10_00>(lo, hi);
    let ys = _mm256_shuffle_ps::<0b11_01_11_01>(lo, hi);
    let order =
        |v: __m256| _mm256_castpd_ps(_mm256_permute4x64_pd::<0b11_01_10_00>(_mm256_castps_pd(v)));
    (order(xs), order(ys))
}

/// One vector of tested candidates.
struct Tested {
    /// Candidates within a diameter.
    hits: u32,
    /// How many: the contacts this vector adds.
    kept: usize,
    /// Each lane's `1 - distance/d` (meaningful in the `hits` lanes).
    w: __m256,
    /// `w` in the `hits` lanes, `+0.0` elsewhere.
    w_kept: __m256,
    /// Each lane's normal, x and y (as `w`).
    nx: __m256,
    ny: __m256,
}

/// `AddContact`'s distance test, weight and normal for the `live` lanes, as the portable path.
#[target_feature(enable = "avx2")]
#[inline]
fn test(k: &Consts, p: &Point, xs: __m256, ys: __m256, live: __m256) -> Tested {
    let dx = _mm256_sub_ps(xs, p.x);
    let dy = _mm256_sub_ps(ys, p.y);
    let q = _mm256_add_ps(_mm256_mul_ps(dx, dx), _mm256_mul_ps(dy, dy));
    let inside = _mm256_and_ps(_mm256_cmp_ps::<_CMP_LT_OQ>(q, k.sq_d), live);
    let hits = _mm256_movemask_ps(inside) as u32;
    // b2InvSqrt, as `math::inv_sqrt`.
    let xhalf = _mm256_mul_ps(_mm256_set1_ps(0.5), q);
    let bits = _mm256_sub_epi32(
        _mm256_set1_epi32(0x5f37_59df),
        _mm256_srai_epi32::<1>(_mm256_castps_si256(q)),
    );
    let y = _mm256_castsi256_ps(bits);
    let y = _mm256_mul_ps(
        y,
        _mm256_sub_ps(
            _mm256_set1_ps(1.5),
            _mm256_mul_ps(_mm256_mul_ps(xhalf, y), y),
        ),
    );
    let w = _mm256_sub_ps(
        _mm256_set1_ps(1.0),
        _mm256_mul_ps(_mm256_mul_ps(q, y), k.inv_d),
    );
    Tested {
        hits,
        kept: hits.count_ones() as usize,
        w,
        w_kept: _mm256_and_ps(w, inside),
        nx: _mm256_mul_ps(y, dx),
        ny: _mm256_mul_ps(y, dy),
    }
}

/// Appends the kept contacts of `t` (candidate slots in `b`) to `out`, which must have room
/// for eight more records (all eight are written; only the kept ones count).
#[target_feature(enable = "avx2")]
#[inline]
fn emit(out: &mut Vec<Contact>, p: &Point, t: &Tested, b: __m256i) {
    let len = out.len();
    assert!(out.capacity() - len >= 8);
    // SAFETY: `hits < 256`; the table rows are eight aligned i32.
    let idx = unsafe { _mm256_load_si256(COMPRESS.0[t.hits as usize].as_ptr() as *const _) };
    let bs = _mm256_castsi256_ps(_mm256_permutevar8x32_epi32(b, idx));
    let ws = _mm256_permutevar8x32_ps(t.w, idx);
    let xs = _mm256_permutevar8x32_ps(t.nx, idx);
    let ys = _mm256_permutevar8x32_ps(t.ny, idx);
    // Transpose to `(b, weight, normal.x, normal.y)` quads: records r and r + 4 in the two
    // halves of `quads[r]`.
    let bw_lo = _mm256_unpacklo_ps(bs, ws);
    let bw_hi = _mm256_unpackhi_ps(bs, ws);
    let xy_lo = _mm256_unpacklo_ps(xs, ys);
    let xy_hi = _mm256_unpackhi_ps(xs, ys);
    let quads = [
        _mm256_shuffle_ps::<0b01_00_01_00>(bw_lo, xy_lo),
        _mm256_shuffle_ps::<0b11_10_11_10>(bw_lo, xy_lo),
        _mm256_shuffle_ps::<0b01_00_01_00>(bw_hi, xy_hi),
        _mm256_shuffle_ps::<0b11_10_11_10>(bw_hi, xy_hi),
    ];
    // SAFETY: there is room for eight records (forty dwords) from `len` (checked); the records
    // below `len + kept` are all written (the first four always, the rest if kept).
    unsafe {
        let dst = out.as_mut_ptr().add(len) as *mut f32;
        for (r, q) in quads.iter().enumerate() {
            let rec = dst.add(5 * r);
            (rec as *mut i32).write(p.slot);
            _mm_storeu_ps(rec.add(1), _mm256_castps256_ps128(*q));
        }
        if t.kept > 4 {
            for (r, q) in quads.iter().enumerate() {
                let rec = dst.add(5 * (r + 4));
                (rec as *mut i32).write(p.slot);
                _mm_storeu_ps(rec.add(1), _mm256_extractf128_ps::<1>(*q));
            }
        }
        out.set_len(len + t.kept);
    }
}

/// Adds the lanes of `w` (the kept weights, `+0.0` elsewhere) one by one, in lane order, to
/// `a`'s running sum `wa`: the missed lanes add `+0.0`, which changes nothing, so this is the
/// portable path's sum.
#[target_feature(enable = "avx2")]
#[inline]
fn sum_own(w: __m256, wa: &mut f32) {
    let mut in_order = [0f32; 8];
    // SAFETY: a store to a local array of eight f32.
    unsafe { _mm256_storeu_ps(in_order.as_mut_ptr(), w) };
    for x in in_order {
        *wa += x;
    }
}

/// Adds lane `i` of `x` to the weight of candidate slot `j + i`, as the portable path's
/// `add4` (lanes outside the sink are dropped).
#[target_feature(enable = "avx2")]
#[inline]
fn add_to_slots<S: WeightSink>(sink: &mut S, bottom: bool, j: usize, x: __m256) {
    let (slots, first) = sink.slots(bottom);
    let i = j - first;
    if i >= slots.len() {
        return;
    }
    if let Some(d) = slots.get_mut(i..i + 8) {
        // A whole (unmasked) load and store: the next particle's load of its own slot from
        // it is then forwarded from the store.
        // SAFETY: `d` holds eight f32.
        unsafe {
            let p = d.as_mut_ptr();
            _mm256_storeu_ps(p, _mm256_add_ps(_mm256_loadu_ps(p), x));
        }
    } else {
        let mut lanes = [0f32; 8];
        // SAFETY: a store to a local array of eight f32.
        unsafe { _mm256_storeu_ps(lanes.as_mut_ptr(), x) };
        for (d, x) in slots[i..].iter_mut().zip(lanes) {
            *d += x;
        }
    }
}

/// Candidates `first..end` of one kind (`bottom`: next row), eight at a time: the path for
/// the particles with more than sixteen candidates in all.
#[target_feature(enable = "avx2")]
fn add_run<S: WeightSink>(
    k: &Consts,
    p: &Point,
    pos: &[Vec2],
    (first, end, bottom): (usize, usize, bool),
    out: &mut Vec<Contact>,
    sink: &mut S,
    wa: &mut f32,
) {
    out.reserve(end - first + 8);
    let mut j = first;
    while j < end {
        let n = (end - j).min(8);
        chunk(k, p, pos, (j, n, bottom), out, sink, wa);
        j += n;
    }
}

/// Candidates `j .. j + n` (`n <= 8`) of one kind (`bottom`: next row) as one vector.
#[target_feature(enable = "avx2")]
#[inline]
fn chunk<S: WeightSink>(
    k: &Consts,
    p: &Point,
    pos: &[Vec2],
    (j, n, bottom): (usize, usize, bool),
    out: &mut Vec<Contact>,
    sink: &mut S,
    wa: &mut f32,
) {
    let (xs, ys) = load_xy(pos, j, n);
    let t = test(k, p, xs, ys, lanes_below(k, n));
    let b = _mm256_add_epi32(_mm256_set1_epi32(j as i32), k.lane);
    emit(out, p, &t, b);
    if S::ON {
        sum_own(t.w_kept, wa);
        add_to_slots(sink, bottom, j, t.w_kept);
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::compare_with;
    use super::super::SearchPath;

    #[test]
    fn matches_the_sse2_and_scalar_search() {
        if !SearchPath::Avx2.is_supported() {
            eprintln!("skipped: this CPU has no AVX2");
            return;
        }
        compare_with(SearchPath::Avx2, SearchPath::Sse2);
        compare_with(SearchPath::Avx2, SearchPath::Portable);
    }
}
