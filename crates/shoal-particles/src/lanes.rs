//! The fast mode's damping over eight contact lists at once, one list per SIMD lane.
//!
//! Damping is Gauss–Seidel: each contact's impulse depends on the velocities the previous
//! contacts of its list left, so one list is a chain of about 40 cycles of latency per contact.
//! The lists of a parity job touch disjoint particles (`strips`), so they are independent
//! chains; eight of them in two SSE vectors of four lanes keep the core busy where four
//! interleaved scalar chains waited on latency. Each lane does exactly the scalar
//! operations of [`damp_pair`] in its list's order, so the result is bit for bit that of the
//! lists run one after another.

use crate::contact::Contact;
use crate::math::{b2_max, b2_min};
use glam::Vec2;

/// Lists handled together by [`damp_lists`].
pub(crate) const LANES: usize = 8;

/// liquidfun's damping of one particle pair (`SolveDamping`'s particle loop), without its
/// branch: a separating pair gets `f = 0`, which can only turn a `-0.0` velocity component
/// into `+0.0`.
#[inline(always)]
pub(crate) fn damp_pair(c: &Contact, va: &mut Vec2, vb: &mut Vec2, lin: f32, quad: f32) {
    let vn = (*vb - *va).dot(c.normal);
    let damping = b2_max(lin * c.weight, b2_min(-quad * vn, 0.5));
    let s = if vn < 0.0 { damping * vn } else { 0.0 };
    let f = s * c.normal;
    *va += f;
    *vb -= f;
}

/// Damps the contacts of `lists` (over disjoint particles; slots from `offset` index `vel`):
/// all eight in step while every list has contacts left, then the rest of each list on its
/// own (`rest` runs a remainder, four lists at a time, as the scalar code does).
pub(crate) fn damp_lists(
    lists: [&[Contact]; LANES],
    offset: usize,
    vel: &mut [Vec2],
    lin: f32,
    quad: f32,
    rest: impl Fn([&[Contact]; 4], usize, &mut [Vec2]),
) {
    let n = lists.iter().map(|l| l.len()).min().unwrap_or(0);
    let mut done = 0;
    #[cfg(target_arch = "x86_64")]
    if n > 0 && !vel.is_empty() {
        // SAFETY: SSE2 is part of the x86_64 baseline; the kernel clamps every slot into
        // `vel` (a no-op for the contacts of a job, whose particles are all in its slots).
        unsafe { sse::damp_in_step(&lists, n, offset, vel, lin, quad) };
        done = n;
    }
    let [l0, l1, l2, l3, l4, l5, l6, l7] = lists.map(|l| &l[done..]);
    rest([l0, l1, l2, l3], offset, vel);
    rest([l4, l5, l6, l7], offset, vel);
}

#[cfg(target_arch = "x86_64")]
mod sse {
    use super::LANES;
    use crate::contact::Contact;
    use glam::Vec2;
    use std::arch::x86_64::*;

    /// Four lanes' velocities as x and y vectors, from slots `s` of `v`.
    ///
    /// # Safety
    /// Every `s[k]` must be inside `v`.
    #[inline(always)]
    unsafe fn load4(v: *const Vec2, s: [usize; 4]) -> (__m128, __m128) {
        unsafe {
            // A Vec2 moved as one 64-bit lane (data movement only, bits kept).
            let p = |k: usize| v.add(s[k]) as *const f64;
            let lo = _mm_castpd_ps(_mm_loadh_pd(_mm_load_sd(p(0)), p(1)));
            let hi = _mm_castpd_ps(_mm_loadh_pd(_mm_load_sd(p(2)), p(3)));
            (
                _mm_shuffle_ps::<0b10_00_10_00>(lo, hi),
                _mm_shuffle_ps::<0b11_01_11_01>(lo, hi),
            )
        }
    }

    /// Stores four lanes' velocities to slots `s` of `v`, lane 0 first.
    ///
    /// # Safety
    /// Every `s[k]` must be inside `v`.
    #[inline(always)]
    unsafe fn store4(v: *mut Vec2, s: [usize; 4], x: __m128, y: __m128) {
        unsafe {
            let p = |k: usize| v.add(s[k]) as *mut f64;
            let lo = _mm_castps_pd(_mm_unpacklo_ps(x, y));
            let hi = _mm_castps_pd(_mm_unpackhi_ps(x, y));
            _mm_storel_pd(p(0), lo);
            _mm_storeh_pd(p(1), lo);
            _mm_storel_pd(p(2), hi);
            _mm_storeh_pd(p(3), hi);
        }
    }

    /// The first `n` contacts of every list, all lists in step. A lane keeps its particle
    /// `a`'s velocity in a register across the contacts that share it; to change particle
    /// without a branch, every step writes the lane's `a` back and reads the next contact's
    /// (the same value when `a` did not change).
    ///
    /// # Safety
    /// Every list must have `n` contacts and `vel` must not be empty. Slots are clamped into
    /// `vel`, so no access leaves it; the result is damping's only if the `a` and `b` of
    /// those contacts, minus `offset`, are slots of `vel` and the lists name disjoint
    /// particles.
    #[inline(never)]
    #[allow(clippy::needless_range_loop)] // one index walks eight lists in step
    pub(super) unsafe fn damp_in_step(
        lists: &[&[Contact]; LANES],
        n: usize,
        offset: usize,
        vel: &mut [Vec2],
        lin: f32,
        quad: f32,
    ) {
        unsafe {
            let (lin, neg_quad, half, zero) = (
                _mm_set1_ps(lin),
                _mm_set1_ps(-quad),
                _mm_set1_ps(0.5),
                _mm_setzero_ps(),
            );
            let last = vel.len() - 1;
            let v = vel.as_mut_ptr();
            let slot = |c: &Contact, b: bool| {
                let s = (if b { c.b } else { c.a }) as usize;
                debug_assert!(
                    s >= offset && s - offset <= last,
                    "slot {s} outside the job"
                );
                s.wrapping_sub(offset).min(last)
            };
            let mut cur = [[0usize; 4]; 2];
            let mut va = [(zero, zero); 2];
            for g in 0..2 {
                cur[g] = std::array::from_fn(|k| slot(&lists[4 * g + k][0], false));
                va[g] = load4(v, cur[g]);
            }
            for i in 0..n {
                for g in 0..2 {
                    let c: [&Contact; 4] = std::array::from_fn(|k| &lists[4 * g + k][i]);
                    let a: [usize; 4] = std::array::from_fn(|k| slot(c[k], false));
                    let b: [usize; 4] = std::array::from_fn(|k| slot(c[k], true));
                    store4(v, cur[g], va[g].0, va[g].1);
                    cur[g] = a;
                    let (vax, vay) = load4(v, a);
                    let (vbx, vby) = load4(v, b);
                    let w = _mm_set_ps(c[3].weight, c[2].weight, c[1].weight, c[0].weight);
                    let nx = _mm_set_ps(c[3].normal.x, c[2].normal.x, c[1].normal.x, c[0].normal.x);
                    let ny = _mm_set_ps(c[3].normal.y, c[2].normal.y, c[1].normal.y, c[0].normal.y);
                    // vn = (vb - va) · n, then b2Max(lin·w, b2Min(-quad·vn, 0.5)) · vn when
                    // approaching: `maxps`/`minps` pick their second operand unless the
                    // first is larger/smaller, as `b2_max`/`b2_min` do.
                    let vn = _mm_add_ps(
                        _mm_mul_ps(_mm_sub_ps(vbx, vax), nx),
                        _mm_mul_ps(_mm_sub_ps(vby, vay), ny),
                    );
                    let damping = _mm_max_ps(
                        _mm_mul_ps(lin, w),
                        _mm_min_ps(_mm_mul_ps(neg_quad, vn), half),
                    );
                    let s = _mm_and_ps(_mm_cmplt_ps(vn, zero), _mm_mul_ps(damping, vn));
                    let (fx, fy) = (_mm_mul_ps(s, nx), _mm_mul_ps(s, ny));
                    va[g] = (_mm_add_ps(vax, fx), _mm_add_ps(vay, fy));
                    store4(v, b, _mm_sub_ps(vbx, fx), _mm_sub_ps(vby, fy));
                }
            }
            for g in 0..2 {
                store4(v, cur[g], va[g].0, va[g].1);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator (xorshift), so the test needs no crate.
    struct Xs(u64);
    impl Xs {
        fn next(&mut self) -> u64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            self.0
        }
        fn unit(&mut self) -> f32 {
            (self.next() >> 40) as f32 / (1u64 << 24) as f32
        }
    }

    /// Lists over disjoint slot ranges, shaped like a strip's: runs of contacts sharing `a`
    /// (ascending), each with `b > a` inside the list's range, some runs long, some empty.
    fn lists(rng: &mut Xs, per_list: usize) -> Vec<Vec<Contact>> {
        (0..LANES)
            .map(|l| {
                let (lo, hi) = (3 + l * per_list, 3 + (l + 1) * per_list);
                let mut list = Vec::new();
                for a in lo..hi - 1 {
                    let run = (rng.next() % 9) as usize;
                    for _ in 0..run {
                        let b = a + 1 + (rng.next() as usize) % (hi - a - 1);
                        let angle = std::f32::consts::TAU * rng.unit();
                        list.push(Contact {
                            a: a as u32,
                            b: b as u32,
                            weight: rng.unit(),
                            normal: Vec2::new(angle.cos(), angle.sin()),
                        });
                    }
                }
                list
            })
            .collect()
    }

    /// `damp_pair` over each list in order, one list after another (slots from `offset`).
    fn in_order<L: AsRef<[Contact]>>(
        lists: &[L],
        offset: usize,
        v: &mut [Vec2],
        lin: f32,
        quad: f32,
    ) {
        for c in lists.iter().flat_map(|l| l.as_ref()) {
            let (a, b) = (c.a as usize - offset, c.b as usize - offset);
            let (mut va, mut vb) = (v[a], v[b]);
            damp_pair(c, &mut va, &mut vb, lin, quad);
            v[a] = va;
            v[b] = vb;
        }
    }

    #[test]
    fn lanes_give_the_scalar_result_bit_for_bit() {
        let mut rng = Xs(0x9e37_79b9_7f4a_7c15);
        for round in 0..20 {
            let per_list = 5 + round * 3;
            let ls = lists(&mut rng, per_list);
            let n = 3 + LANES * per_list + 2;
            let vel: Vec<Vec2> = (0..n)
                .map(|_| Vec2::new(4.0 * rng.unit() - 2.0, 4.0 * rng.unit() - 2.0))
                .collect();
            let (lin, quad) = (0.5 * rng.unit(), 2.0 * rng.unit());
            // Scalar reference: each list in order, one after another.
            let mut want = vel.clone();
            in_order(&ls, 0, &mut want, lin, quad);
            // The job's slots start at 3 (the offset the kernel subtracts).
            let offset = 3;
            let mut got = vel[offset..].to_vec();
            let refs: [&[Contact]; LANES] = std::array::from_fn(|k| &ls[k][..]);
            damp_lists(refs, offset, &mut got, lin, quad, |rest, off, v| {
                in_order(&rest, off, v, lin, quad)
            });
            let bits = |v: &[Vec2]| -> Vec<(u32, u32)> {
                v.iter().map(|p| (p.x.to_bits(), p.y.to_bits())).collect()
            };
            assert_eq!(bits(&got), bits(&want[offset..]), "round {round}");
            assert_ne!(bits(&got), bits(&vel[offset..]), "nothing was damped");
        }
    }
}
