//! Running a contact stage strip by strip, in parallel, without changing its result.
//!
//! A strip is one non-empty row of the grid. A contact found from a particle in strip `s`
//! touches only particles of strips `s` and `s + 1` (neighbours are in the same or the next
//! row). So strips of one parity touch disjoint particles and can run in any order or at the
//! same time: the outcome is that of the sequential order "even strips, then odd strips",
//! whatever the thread count. A job takes four or eight strips of the same parity, `s`,
//! `s + 2`, ..., so one thread has that many independent Gauss–Seidel chains to overlap (the
//! damping runs eight of them in SIMD lanes, `lanes`). Which strips share a job changes no
//! result.

/// Most strips of one parity handled by one job.
pub(crate) const MAX_STREAMS: usize = crate::lanes::LANES;

/// How [`for_parity`] cuts a phase into jobs: `wide` jobs of `MAX_STREAMS` strips of the
/// phase's parity (spanning `2 · MAX_STREAMS` strips), then jobs of half as many.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Cut {
    pub wide: usize,
}

impl Cut {
    /// The cut for `strips` strips on the current pool: wide jobs (eight chains each, in SIMD
    /// lanes for the damping) where that still leaves two narrow jobs per thread at the end of
    /// a phase, so that the threads end it together; all wide on one thread.
    pub fn for_strips(strips: usize) -> Cut {
        let threads = crate::pool::threads();
        let wide = if threads == 1 {
            strips.div_ceil(2 * MAX_STREAMS)
        } else {
            strips.saturating_sub(2 * threads * MAX_STREAMS) / (2 * MAX_STREAMS)
        };
        Cut { wide }
    }

    /// First strip of job `k` of the phase of `parity`.
    pub fn start(self, parity: usize, k: usize) -> usize {
        let wide = k.min(self.wide);
        parity + 2 * MAX_STREAMS * wide + MAX_STREAMS * (k - wide)
    }

    /// Jobs of the phase of `parity` over `strips` strips.
    fn jobs(self, parity: usize, strips: usize) -> usize {
        let wide_end = self.start(parity, self.wide);
        if strips <= wide_end {
            (strips - parity.min(strips)).div_ceil(2 * MAX_STREAMS)
        } else {
            self.wide + (strips - wide_end).div_ceil(MAX_STREAMS)
        }
    }
}

/// More per-particle arrays cut like the main one by [`for_parity`] (each as long as it).
pub(crate) type Aux<'a, A, B, C> = (&'a mut [A], &'a mut [B], &'a mut [C]);

/// Calls `f((s, e), first_slot, slots, aux)` for the jobs `s .. e` of `cut` (`s` of the phase's
/// parity), where `slots` is the sub-slice of `data` for slots `[bounds[s], bounds[min(e, S)])`
/// and `aux` the same slots of each array of `aux`; `f` handles strips `s, s + 2, ..` below
/// `e`. The first job's slots start at 0: for parity 1 they also hold strip 0, which no
/// odd-strip contact touches (so a job that finishes its particles after its contacts can
/// finish strip 0 too, instead of a serial pass after the phase).
pub(crate) fn for_parity<T, A, B, C, F>(
    data: &mut [T],
    aux: Aux<'_, A, B, C>,
    bounds: &[u32],
    (parity, cut): (usize, Cut),
    f: &F,
) where
    T: Send,
    A: Send,
    B: Send,
    C: Send,
    F: Fn((usize, usize), usize, &mut [T], Aux<'_, A, B, C>) + Sync,
{
    let strips = bounds.len() - 1;
    if parity >= strips {
        return;
    }
    let jobs = cut.jobs(parity, strips);
    run(data, aux, 0, bounds, (parity, cut), (0, jobs), f);
}

fn run<T, A, B, C, F>(
    data: &mut [T],
    (a, b, c): Aux<'_, A, B, C>,
    offset: usize,
    bounds: &[u32],
    (parity, cut): (usize, Cut),
    (k0, k1): (usize, usize),
    f: &F,
) where
    T: Send,
    A: Send,
    B: Send,
    C: Send,
    F: Fn((usize, usize), usize, &mut [T], Aux<'_, A, B, C>) + Sync,
{
    let strips = bounds.len() - 1;
    if k1 - k0 == 1 {
        let (s, e) = (cut.start(parity, k0), cut.start(parity, k0 + 1).min(strips));
        let lo = if k0 == 0 {
            0
        } else {
            bounds[s] as usize - offset
        };
        let hi = bounds[e] as usize - offset;
        let aux = (&mut a[lo..hi], &mut b[lo..hi], &mut c[lo..hi]);
        f((s, e), lo + offset, &mut data[lo..hi], aux);
        return;
    }
    let km = (k0 + k1) / 2;
    let mid = bounds[cut.start(parity, km)] as usize;
    let (left, right) = data.split_at_mut(mid - offset);
    let (a0, a1) = a.split_at_mut(mid - offset);
    let (b0, b1) = b.split_at_mut(mid - offset);
    let (c0, c1) = c.split_at_mut(mid - offset);
    crate::awake::join(
        || {
            run(
                left,
                (a0, b0, c0),
                offset,
                bounds,
                (parity, cut),
                (k0, km),
                f,
            )
        },
        || run(right, (a1, b1, c1), mid, bounds, (parity, cut), (km, k1), f),
    );
}

/// Strips per job of [`for_chunks`]. Fixed (not derived from the thread count), so the
/// results of the jobs and of their carries do not depend on it.
pub(crate) const CHUNK: usize = 4;

/// One piece of a [`for_chunks`] job.
pub(crate) struct ChunkPiece<'a, T, A, L> {
    /// First strip of the job (a multiple of [`CHUNK`]).
    pub strip: usize,
    /// Slot of the first particle of `data`.
    pub offset: usize,
    /// Slots of strips `strip .. strip + CHUNK` (clamped).
    pub data: &'a mut [T],
    /// The same slots of a second per-particle array.
    pub aux: &'a mut [A],
    /// Room for the contributions to the next job's first strip, by slot from
    /// `offset + data.len()` (longer than that strip; empty for the last job).
    pub carry: &'a mut [T],
    /// The job's strips' entries of `lists`.
    pub lists: &'a mut [L],
}

/// Calls `f` once per group of [`CHUNK`] consecutive strips, all jobs at the same time: a job
/// writes its own slots of `data` and, for contacts reaching into the next job's first strip,
/// its `carry`, a piece of `carry` (as long as `data`) lying over the next job's slots. The
/// caller adds the carries in afterwards. `aux` (as long as `data`) is cut like `data`.
pub(crate) fn for_chunks<T, A, L, F>(
    data: &mut [T],
    aux: &mut [A],
    carry: &mut [T],
    lists: &mut [L],
    bounds: &[u32],
    f: &F,
) where
    T: Send,
    A: Send,
    L: Send,
    F: Fn(ChunkPiece<'_, T, A, L>) + Sync,
{
    let strips = bounds.len() - 1;
    if strips == 0 {
        return;
    }
    let jobs = strips.div_ceil(CHUNK);
    let first = bounds[CHUNK.min(strips)] as usize;
    let carry = &mut carry[first..];
    run_chunks(
        data,
        aux,
        0,
        carry,
        &mut lists[..strips],
        bounds,
        (0, jobs),
        f,
    );
}

/// Slot where job `k` starts.
fn chunk_start(bounds: &[u32], k: usize) -> usize {
    bounds[(CHUNK * k).min(bounds.len() - 1)] as usize
}

#[allow(clippy::too_many_arguments)]
fn run_chunks<T, A, L, F>(
    data: &mut [T],
    aux: &mut [A],
    offset: usize,
    carry: &mut [T],
    lists: &mut [L],
    bounds: &[u32],
    (k0, k1): (usize, usize),
    f: &F,
) where
    T: Send,
    A: Send,
    L: Send,
    F: Fn(ChunkPiece<'_, T, A, L>) + Sync,
{
    if k1 - k0 == 1 {
        f(ChunkPiece {
            strip: CHUNK * k0,
            offset,
            data,
            aux,
            carry,
            lists,
        });
        return;
    }
    let km = (k0 + k1) / 2;
    let cut = chunk_start(bounds, km);
    let (left, right) = data.split_at_mut(cut - offset);
    let (aleft, aright) = aux.split_at_mut(cut - offset);
    let carry_cut = chunk_start(bounds, km + 1) - chunk_start(bounds, k0 + 1);
    let (cleft, cright) = carry.split_at_mut(carry_cut);
    let (lleft, lright) = lists.split_at_mut(CHUNK * (km - k0));
    crate::awake::join(
        || run_chunks(left, aleft, offset, cleft, lleft, bounds, (k0, km), f),
        || run_chunks(right, aright, cut, cright, lright, bounds, (km, k1), f),
    );
}

/// Carried strips handled by one job of [`for_carried_strips`].
const CARRIED_PER_JOB: usize = 8;

/// Calls `f(first_slot, slots, aux)` on the first strip of every [`for_chunks`] job but the
/// first (the strips its carries go into), all at once: the slots of one strip each.
pub(crate) fn for_carried_strips<T, A, F>(data: &mut [T], aux: &mut [A], bounds: &[u32], f: &F)
where
    T: Send,
    A: Send,
    F: Fn(usize, &mut [T], &mut [A]) + Sync,
{
    let jobs = (bounds.len() - 1).div_ceil(CHUNK);
    if jobs > 1 {
        let lo = chunk_start(bounds, 1);
        run_carried(&mut data[lo..], &mut aux[lo..], lo, bounds, (1, jobs), f);
    }
}

fn run_carried<T, A, F>(
    data: &mut [T],
    aux: &mut [A],
    offset: usize,
    bounds: &[u32],
    (k0, k1): (usize, usize),
    f: &F,
) where
    T: Send,
    A: Send,
    F: Fn(usize, &mut [T], &mut [A]) + Sync,
{
    if k1 - k0 <= CARRIED_PER_JOB {
        // A carried strip is a few hundred additions: a fork per strip cost more than that.
        for k in k0..k1 {
            let lo = chunk_start(bounds, k) - offset;
            let hi = bounds[CHUNK * k + 1] as usize - offset;
            f(offset + lo, &mut data[lo..hi], &mut aux[lo..hi]);
        }
        return;
    }
    let km = (k0 + k1) / 2;
    let cut = chunk_start(bounds, km) - offset;
    let (left, right) = data.split_at_mut(cut);
    let (aleft, aright) = aux.split_at_mut(cut);
    crate::awake::join(
        || run_carried(left, aleft, offset, bounds, (k0, km), f),
        || run_carried(right, aright, offset + cut, bounds, (km, k1), f),
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    #[test]
    fn pieces_cover_span_strips() {
        let bounds = [0u32, 3, 5, 9, 10, 14, 15, 17, 18, 20, 22];
        let mut data = vec![0u8; 22];
        let mut aux = vec![0u16; 22];
        let mut aux2 = vec![0u32; 22];
        let mut aux3 = vec![0u64; 22];
        let seen = Mutex::new(Vec::new());
        for parity in 0..2 {
            for_parity(
                &mut data,
                (&mut aux, &mut aux2, &mut aux3),
                &bounds,
                (parity, Cut { wide: 0 }),
                &|(s, _), lo, piece: &mut [u8], (a, b, c): Aux<'_, u16, u32, u64>| {
                    assert_eq!(a.len(), piece.len());
                    assert_eq!(b.len(), piece.len());
                    assert_eq!(c.len(), piece.len());
                    seen.lock().unwrap().push((s, lo, piece.len()));
                },
            );
        }
        let mut seen = seen.into_inner().unwrap();
        seen.sort();
        // The first odd job also holds strip 0 (slots 0..3).
        assert_eq!(seen, vec![(0, 0, 18), (1, 0, 20), (8, 18, 4), (9, 20, 2)]);
    }

    #[test]
    fn cuts_cover_every_strip_of_a_parity_once() {
        for strips in [1, 2, 7, 16, 17, 33, 80, 81, 160] {
            for wide in [0, 1, 3, 100] {
                let cut = Cut { wide };
                for parity in 0..2.min(strips) {
                    let jobs = cut.jobs(parity, strips);
                    let starts: Vec<usize> = (0..=jobs).map(|k| cut.start(parity, k)).collect();
                    assert_eq!(starts[0], parity);
                    assert!(
                        starts[jobs - 1] < strips,
                        "{strips} {wide}: a job starts past the end"
                    );
                    assert!(starts[jobs] >= strips, "{strips} {wide}: strips left over");
                    for w in starts.windows(2) {
                        let len = w[1] - w[0];
                        assert!(len == MAX_STREAMS || len == 2 * MAX_STREAMS);
                        assert_eq!(w[0] % 2, parity, "a job starts on the other parity");
                    }
                }
            }
        }
    }

    #[test]
    fn carried_strips_are_the_first_of_each_later_chunk() {
        let bounds = [0u32, 3, 5, 9, 10, 14, 15, 17, 18, 20, 22];
        let (mut data, mut aux) = (vec![0u8; 22], vec![0u16; 22]);
        let seen = Mutex::new(Vec::new());
        for_carried_strips(
            &mut data,
            &mut aux,
            &bounds,
            &|lo, d: &mut [u8], a: &mut [u16]| {
                assert_eq!(d.len(), a.len());
                seen.lock().unwrap().push((lo, d.len()));
            },
        );
        let mut seen = seen.into_inner().unwrap();
        seen.sort();
        // Jobs start at strips 4 (slots 10..14) and 8 (slots 18..20).
        assert_eq!(seen, vec![(10, 4), (18, 2)]);
    }

    #[test]
    fn chunk_carries_lie_over_the_next_chunk() {
        let bounds = [0u32, 3, 5, 9, 10, 14, 15, 17, 18, 20, 22];
        let mut data = vec![0u8; 22];
        let mut carry = vec![0u8; 22];
        let mut lists = vec![0u8; 10];
        let mut aux = vec![(); 22];
        let seen = Mutex::new(Vec::new());
        for_chunks(&mut data, &mut aux, &mut carry, &mut lists, &bounds, &|p| {
            assert_eq!(p.aux.len(), p.data.len());
            let c = p.carry.len();
            seen.lock()
                .unwrap()
                .push((p.strip, p.offset, p.data.len(), c, p.lists.len()));
        });
        let mut seen = seen.into_inner().unwrap();
        seen.sort();
        // Jobs start at strips 0, 4, 8 (slots 0, 10, 18); a carry spans the next job's slots.
        assert_eq!(
            seen,
            vec![(0, 0, 10, 8, 4), (4, 10, 8, 4, 4), (8, 18, 4, 0, 2)]
        );
    }
}
