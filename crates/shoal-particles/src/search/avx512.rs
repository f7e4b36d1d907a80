//! [`find_range`](super::find_range) with AVX-512, for CPUs that have it (checked at run time):
//! a particle's right and next-row candidates tested sixteen at a time, the kept contacts
//! packed left with `vpcompress` and written as whole `Contact` records by 64-byte stores. The
//! float operations are the scalar `AddContact`'s, in the same order and without FMA, and the
//! weights are summed in the same order, so the contact lists and weights are bit for bit those
//! of the SSE2 and scalar paths (`tests::matches_the_sse2_and_scalar_search`).

use super::{count_up, Sorted, WeightSink, BOTTOM_LEFT, BOTTOM_RIGHT, RIGHT};
use crate::contact::Contact;
use glam::Vec2;
use std::arch::x86_64::*;

const _: () = assert!(std::mem::size_of::<Contact>() == 20);

/// Lane `i` of output register `m` of a 16-record block is dword `16 m + i`, i.e. field
/// `(16 m + i) % 5` of record `(16 m + i) / 5`; fields are `a, b, weight, normal.x, normal.y`.
struct Layout {
    /// Indices into (`b`, `weight`) for the lanes holding fields 1 and 2.
    b_w: [[i32; 16]; 5],
    /// Indices into (`normal.x`, `normal.y`) for the lanes holding fields 3 and 4.
    x_y: [[i32; 16]; 5],
    /// Lanes holding fields 3 and 4.
    is_x_y: [u16; 5],
    /// Lanes holding field 0 (`a`).
    is_a: [u16; 5],
}

const LAYOUT: Layout = {
    let mut l = Layout {
        b_w: [[0; 16]; 5],
        x_y: [[0; 16]; 5],
        is_x_y: [0; 5],
        is_a: [0; 5],
    };
    let mut m = 0;
    while m < 5 {
        let mut i = 0;
        while i < 16 {
            let d = 16 * m + i;
            let (record, field) = ((d / 5) as i32, d % 5);
            // Bit 4 of a `vpermt2d` index picks the second source.
            l.b_w[m][i] = record | if field == 2 { 16 } else { 0 };
            l.x_y[m][i] = record | if field == 4 { 16 } else { 0 };
            if field >= 3 {
                l.is_x_y[m] |= 1 << i;
            }
            if field == 0 {
                l.is_a[m] |= 1 << i;
            }
            i += 1;
        }
        m += 1;
    }
    l
};

/// The portable `find_range`, on AVX-512. A particle's right and next-row candidates usually
/// number at most sixteen together, and are then tested as one vector (right ones in the low
/// lanes), so the kept contacts come out in the portable order: right ones, then next-row ones.
///
/// # Safety
/// The CPU must support AVX-512F and POPCNT (see `super::SearchPath::is_supported`).
#[target_feature(enable = "avx512f,popcnt")]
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
    // The weights of slots `a .. a + 16` (those before `end`), with the right contributions
    // so far, kept in a register rather than read, added to and written back by every particle
    // (2 % faster: a masked store holds up the next particle's overlapping load).
    let mut window = if S::ON {
        load_slots(sink, false, start, (end - start).min(16))
    } else {
        _mm512_setzero_ps()
    };
    for a in start..end {
        let ka = keys[a];
        let pa = Point::new(pos[a], a);
        right_end = count_up(keys, right_end.max(a + 1), ka + RIGHT, false);
        c = count_up(keys, c, ka + BOTTOM_LEFT, true);
        bottom_end = count_up(keys, bottom_end.max(c), ka + BOTTOM_RIGHT, false);
        let mut wa = _mm512_cvtss_f32(window);
        if S::ON {
            // Slide to `a + 1 .. a + 17`; slot `a + 16` enters from memory (its contributions so
            // far are the previous row's and any beyond an earlier window).
            let entering = if a + 16 < end { sink.get(a + 16) } else { 0.0 };
            window = _mm512_castsi512_ps(_mm512_alignr_epi32::<1>(
                _mm512_castps_si512(_mm512_set1_ps(entering)),
                _mm512_castps_si512(window),
            ));
        }
        let (right, below) = (right_end - (a + 1), bottom_end - c);
        if right + below <= 16 {
            let (rx, ry) = load_xy(pos, a + 1, right);
            let (bx, by) = load_xy(pos, c, below);
            let is_right = lanes_below(right);
            // Lane i >= right takes next-row candidate i - right (bit 4: second source).
            let from_below = _mm512_or_si512(
                _mm512_sub_epi32(k.lane, _mm512_set1_epi32(right as i32)),
                _mm512_set1_epi32(16),
            );
            let pick = _mm512_mask_blend_epi32(is_right, from_below, k.lane);
            let xs = _mm512_permutex2var_ps(rx, pick, bx);
            let ys = _mm512_permutex2var_ps(ry, pick, by);
            let t = test(&k, &pa, xs, ys, lanes_below(right + below));
            let b = _mm512_mask_blend_epi32(
                is_right,
                _mm512_add_epi32(
                    _mm512_set1_epi32((c as i32).wrapping_sub(right as i32)),
                    k.lane,
                ),
                _mm512_add_epi32(_mm512_set1_epi32(a as i32 + 1), k.lane),
            );
            emit(out, &pa, &t, b);
            if S::ON {
                sum_own(&t, &mut wa);
                let w = _mm512_maskz_mov_ps(t.hits, t.w);
                window = _mm512_add_ps(window, _mm512_maskz_mov_ps(is_right, w));
                // Lane right + i holds next-row slot c + i.
                let shift = _mm512_add_epi32(k.lane, _mm512_set1_epi32(right as i32));
                let w_below = _mm512_permutex2var_ps(w, shift, _mm512_setzero_ps());
                add_to_slots(sink, true, c, w_below);
            }
        } else {
            let right_run = (a + 1, right_end, false);
            add_run(
                &k,
                &pa,
                pos,
                right_run,
                out,
                sink,
                Some(&mut window),
                &mut wa,
            );
            let below_run = (c, bottom_end, true);
            add_run(&k, &pa, pos, below_run, out, sink, None, &mut wa);
        }
        if S::ON {
            sink.set(a, wa);
        }
    }
}

/// The weights of slots `j .. j + n` (`n <= 16`; zero past `n` and outside the sink).
#[target_feature(enable = "avx512f")]
#[inline]
fn load_slots<S: WeightSink>(sink: &mut S, bottom: bool, j: usize, n: usize) -> __m512 {
    let (slots, first) = sink.slots(bottom);
    let i = j - first;
    if i >= slots.len() {
        return _mm512_setzero_ps();
    }
    let inside = lanes_below((slots.len() - i).min(n));
    // SAFETY: the masked load touches only lanes inside `slots`.
    unsafe { _mm512_maskz_loadu_ps(inside, slots.as_ptr().add(i)) }
}

/// The particle whose contacts are searched.
struct Point {
    x: __m512,
    y: __m512,
    slot: __m512i,
}

impl Point {
    #[target_feature(enable = "avx512f")]
    #[inline]
    fn new(p: Vec2, slot: usize) -> Point {
        Point {
            x: _mm512_set1_ps(p.x),
            y: _mm512_set1_ps(p.y),
            slot: _mm512_set1_epi32(slot as i32),
        }
    }
}

/// One vector of tested candidates.
struct Tested {
    /// Candidates within a diameter.
    hits: u16,
    /// How many: the contacts this vector adds.
    kept: usize,
    /// Each lane's `1 - distance/d` (meaningful in the `hits` lanes).
    w: __m512,
    /// Each lane's normal, x and y (as `w`).
    nx: __m512,
    ny: __m512,
}

/// The lanes below `n` (`n <= 16`).
#[inline(always)]
fn lanes_below(n: usize) -> u16 {
    ((1u32 << n) - 1) as u16
}

/// Coordinates of candidates `j .. j + n` (`n <= 16`) in separate vectors (zero past `n`).
#[target_feature(enable = "avx512f")]
#[inline]
fn load_xy(pos: &[Vec2], j: usize, n: usize) -> (__m512, __m512) {
    debug_assert!(n <= 16 && (n == 0 || j + n <= pos.len()));
    let pairs: u32 = if n == 16 {
        u32::MAX
    } else {
        (1u32 << (2 * n)) - 1
    };
    let p = pos.as_ptr().wrapping_add(j) as *const f32;
    // SAFETY: the masked loads read only the coordinates of candidates `j .. j + n`, inside
    // `pos`; masked-off lanes are not accessed.
    let (lo, hi) = unsafe {
        (
            _mm512_maskz_loadu_ps(pairs as u16, p),
            _mm512_maskz_loadu_ps((pairs >> 16) as u16, p.wrapping_add(16)),
        )
    };
    let even = _mm512_set_epi32(30, 28, 26, 24, 22, 20, 18, 16, 14, 12, 10, 8, 6, 4, 2, 0);
    let odd = _mm512_add_epi32(even, _mm512_set1_epi32(1));
    (
        _mm512_permutex2var_ps(lo, even, hi),
        _mm512_permutex2var_ps(lo, odd, hi),
    )
}

/// `AddContact`'s distance test, weight and normal for the `live` lanes, as the portable path.
#[target_feature(enable = "avx512f,popcnt")]
#[inline]
fn test(k: &Consts, p: &Point, xs: __m512, ys: __m512, live: u16) -> Tested {
    let dx = _mm512_sub_ps(xs, p.x);
    let dy = _mm512_sub_ps(ys, p.y);
    let q = _mm512_add_ps(_mm512_mul_ps(dx, dx), _mm512_mul_ps(dy, dy));
    let hits = _mm512_mask_cmplt_ps_mask(live, q, k.sq_d);
    // b2InvSqrt, as `math::inv_sqrt`.
    let xhalf = _mm512_mul_ps(_mm512_set1_ps(0.5), q);
    let bits = _mm512_sub_epi32(
        _mm512_set1_epi32(0x5f37_59df),
        _mm512_srai_epi32::<1>(_mm512_castps_si512(q)),
    );
    let y = _mm512_castsi512_ps(bits);
    let y = _mm512_mul_ps(
        y,
        _mm512_sub_ps(
            _mm512_set1_ps(1.5),
            _mm512_mul_ps(_mm512_mul_ps(xhalf, y), y),
        ),
    );
    let w = _mm512_sub_ps(
        _mm512_set1_ps(1.0),
        _mm512_mul_ps(_mm512_mul_ps(q, y), k.inv_d),
    );
    Tested {
        hits,
        kept: hits.count_ones() as usize,
        w,
        nx: _mm512_mul_ps(y, dx),
        ny: _mm512_mul_ps(y, dy),
    }
}

/// Appends the kept contacts of `t` (candidate slots in `b`) to `out`.
#[target_feature(enable = "avx512f")]
#[inline]
fn emit(out: &mut Vec<Contact>, p: &Point, t: &Tested, b: __m512i) {
    // Every block writes sixteen records' room; only the kept ones count.
    out.reserve(16);
    let len = out.len();
    let hits = t.hits;
    let packed = [
        _mm512_maskz_compress_epi32(hits, b),
        _mm512_castps_si512(_mm512_maskz_compress_ps(hits, t.w)),
        _mm512_castps_si512(_mm512_maskz_compress_ps(hits, t.nx)),
        _mm512_castps_si512(_mm512_maskz_compress_ps(hits, t.ny)),
    ];
    // SAFETY: `reserve` left room for sixteen records (eighty dwords) from `len`; the
    // records below `len + kept` are all written (three stores hold nine records).
    unsafe {
        let dst = out.as_mut_ptr().add(len) as *mut i32;
        for m in 0..3 {
            store_records(dst, p.slot, &packed, m);
        }
        if t.kept > 9 {
            store_records(dst, p.slot, &packed, 3);
            store_records(dst, p.slot, &packed, 4);
        }
        out.set_len(len + t.kept);
    }
}

/// Adds the kept weights of `t` one by one, in lane order, to `a`'s running sum `wa` (the
/// missed lanes would add `+0.0`, which changes nothing).
#[target_feature(enable = "avx512f")]
#[inline]
fn sum_own(t: &Tested, wa: &mut f32) {
    let mut in_order = [0f32; 16];
    // SAFETY: a store to a local array of sixteen f32.
    unsafe { _mm512_storeu_ps(in_order.as_mut_ptr(), _mm512_maskz_compress_ps(t.hits, t.w)) };
    // A fixed count of additions: a count that follows `kept` costs a mispredicted branch.
    let upto = if t.kept > 8 { 16 } else { 8 };
    for x in &in_order[..upto] {
        *wa += *x;
    }
}

/// Adds lane `i` of `x` to the weight of candidate slot `j + i`, as the portable path's
/// `add4` (lanes outside the sink are dropped).
#[target_feature(enable = "avx512f")]
#[inline]
fn add_to_slots<S: WeightSink>(sink: &mut S, bottom: bool, j: usize, x: __m512) {
    let (slots, first) = sink.slots(bottom);
    let i = j - first;
    if i >= slots.len() {
        return;
    }
    let inside = lanes_below((slots.len() - i).min(16));
    // SAFETY: the masked load and store touch only lanes inside `slots`.
    unsafe {
        let p = slots.as_mut_ptr().add(i);
        let old = _mm512_maskz_loadu_ps(inside, p);
        _mm512_mask_storeu_ps(p, inside, _mm512_add_ps(old, x));
    }
}

/// Candidates `first..end` of one kind (`bottom`: next row), sixteen at a time: the path for
/// the few particles with more than sixteen candidates in all. The right run's first block
/// (slots `a + 1 .. a + 17`) is summed into `window`.
#[target_feature(enable = "avx512f,popcnt")]
#[allow(clippy::too_many_arguments)]
fn add_run<S: WeightSink>(
    k: &Consts,
    p: &Point,
    pos: &[Vec2],
    (first, end, bottom): (usize, usize, bool),
    out: &mut Vec<Contact>,
    sink: &mut S,
    mut window: Option<&mut __m512>,
    wa: &mut f32,
) {
    let mut j = first;
    while j < end {
        let n = (end - j).min(16);
        let (xs, ys) = load_xy(pos, j, n);
        let t = test(k, p, xs, ys, lanes_below(n));
        emit(
            out,
            p,
            &t,
            _mm512_add_epi32(_mm512_set1_epi32(j as i32), k.lane),
        );
        if S::ON {
            sum_own(&t, wa);
            let w = _mm512_maskz_mov_ps(t.hits, t.w);
            match window.take() {
                Some(win) => *win = _mm512_add_ps(*win, w),
                None => add_to_slots(sink, bottom, j, w),
            }
        }
        j += n;
    }
}

/// Broadcast constants of a search.
struct Consts {
    inv_d: __m512,
    sq_d: __m512,
    lane: __m512i,
}

impl Consts {
    #[target_feature(enable = "avx512f")]
    #[inline]
    fn new(inv_d: f32, sq_d: f32) -> Consts {
        Consts {
            inv_d: _mm512_set1_ps(inv_d),
            sq_d: _mm512_set1_ps(sq_d),
            lane: _mm512_set_epi32(15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0),
        }
    }
}

/// Writes dwords `16 m .. 16 m + 16` of the records whose fields `b, weight, normal.x,
/// normal.y` are packed in `packed` (and whose `a` is in every lane of `a_lanes`).
///
/// # Safety
/// `dst` must have room for `16 (m + 1)` dwords.
#[target_feature(enable = "avx512f")]
#[inline]
unsafe fn store_records(dst: *mut i32, a_lanes: __m512i, packed: &[__m512i; 4], m: usize) {
    let l = &LAYOUT;
    // SAFETY: the index tables are sixteen i32 each; the store stays inside `dst`'s room.
    unsafe {
        let b_w = _mm512_loadu_si512(l.b_w[m].as_ptr() as *const _);
        let x_y = _mm512_loadu_si512(l.x_y[m].as_ptr() as *const _);
        let low = _mm512_permutex2var_epi32(packed[0], b_w, packed[1]);
        let high = _mm512_permutex2var_epi32(packed[2], x_y, packed[3]);
        let v = _mm512_mask_blend_epi32(l.is_x_y[m], low, high);
        let v = _mm512_mask_mov_epi32(v, l.is_a[m], a_lanes);
        _mm512_storeu_si512(dst.add(16 * m) as *mut _, v);
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::compare_with;
    use super::super::SearchPath;

    #[test]
    fn matches_the_sse2_and_scalar_search() {
        if !SearchPath::Avx512.is_supported() {
            eprintln!("skipped: this CPU has no AVX-512F");
            return;
        }
        compare_with(SearchPath::Avx512, SearchPath::Sse2);
        compare_with(SearchPath::Avx512, SearchPath::Portable);
    }
}
