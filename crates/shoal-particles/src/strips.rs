//! Running a contact stage strip by strip, in parallel, without changing its result.
//!
//! A strip is one non-empty row of the grid. A contact found from a particle in strip `s`
//! touches only particles of strips `s` and `s + 1` (neighbours are in the same or the next
//! row). So strips of one parity touch disjoint particles and can run in any order or at the
//! same time: the outcome is that of the sequential order "even strips, then odd strips",
//! whatever the thread count. A job takes [`STREAMS`] strips of the same parity, `s`, `s + 2`,
//! ..., so one thread has that many independent Gauss–Seidel chains to overlap.

/// Strips of one parity handled by one job.
pub(crate) const STREAMS: usize = 4;
const SPAN: usize = 2 * STREAMS;

/// Calls `f(s, first_slot, slots)` for `s = parity, parity + SPAN, ...`, where `slots` is the
/// sub-slice of `data` for slots `[bounds[s], bounds[min(s + SPAN, S)])`; `f` handles strips
/// `s, s + 2, ..., s + SPAN - 2`.
pub(crate) fn for_parity<T, F>(data: &mut [T], bounds: &[u32], parity: usize, f: &F)
where
    T: Send,
    F: Fn(usize, usize, &mut [T]) + Sync,
{
    let strips = bounds.len() - 1;
    if parity >= strips {
        return;
    }
    let jobs = (strips - parity).div_ceil(SPAN);
    run(data, 0, bounds, parity, 0, jobs, f);
}

fn run<T, F>(
    data: &mut [T],
    offset: usize,
    bounds: &[u32],
    parity: usize,
    k0: usize,
    k1: usize,
    f: &F,
) where
    T: Send,
    F: Fn(usize, usize, &mut [T]) + Sync,
{
    let strips = bounds.len() - 1;
    if k1 - k0 == 1 {
        let s = parity + SPAN * k0;
        let lo = bounds[s] as usize;
        let hi = bounds[(s + SPAN).min(strips)] as usize;
        f(s, lo, &mut data[lo - offset..hi - offset]);
        return;
    }
    let km = (k0 + k1) / 2;
    let cut = bounds[parity + SPAN * km] as usize;
    let (left, right) = data.split_at_mut(cut - offset);
    rayon::join(
        || run(left, offset, bounds, parity, k0, km, f),
        || run(right, cut, bounds, parity, km, k1, f),
    );
}

/// [`for_parity`] that also hands each job its strips' entries `lists[s .. s + SPAN]`
/// (clamped), split alongside `data`.
pub(crate) fn for_parity_with<T, L, F>(
    data: &mut [T],
    lists: &mut [L],
    bounds: &[u32],
    parity: usize,
    f: &F,
) where
    T: Send,
    L: Send,
    F: Fn(usize, usize, &mut [T], &mut [L]) + Sync,
{
    let strips = bounds.len() - 1;
    if parity >= strips {
        return;
    }
    let jobs = (strips - parity).div_ceil(SPAN);
    let lists = &mut lists[..strips];
    run_with(data, 0, lists, 0, bounds, parity, (0, jobs), f);
}

#[allow(clippy::too_many_arguments)]
fn run_with<T, L, F>(
    data: &mut [T],
    offset: usize,
    lists: &mut [L],
    list_offset: usize,
    bounds: &[u32],
    parity: usize,
    (k0, k1): (usize, usize),
    f: &F,
) where
    T: Send,
    L: Send,
    F: Fn(usize, usize, &mut [T], &mut [L]) + Sync,
{
    let strips = bounds.len() - 1;
    if k1 - k0 == 1 {
        let s = parity + SPAN * k0;
        let e = (s + SPAN).min(strips);
        let (lo, hi) = (bounds[s] as usize, bounds[e] as usize);
        let piece = &mut data[lo - offset..hi - offset];
        f(s, lo, piece, &mut lists[s - list_offset..e - list_offset]);
        return;
    }
    let km = (k0 + k1) / 2;
    let cut_strip = parity + SPAN * km;
    let cut = bounds[cut_strip] as usize;
    let (left, right) = data.split_at_mut(cut - offset);
    let (lleft, lright) = lists.split_at_mut(cut_strip - list_offset);
    rayon::join(
        || {
            run_with(
                left,
                offset,
                lleft,
                list_offset,
                bounds,
                parity,
                (k0, km),
                f,
            )
        },
        || run_with(right, cut, lright, cut_strip, bounds, parity, (km, k1), f),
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
        let seen = Mutex::new(Vec::new());
        for parity in 0..2 {
            for_parity(&mut data, &bounds, parity, &|s, lo, piece: &mut [u8]| {
                seen.lock().unwrap().push((s, lo, piece.len()));
            });
        }
        let mut seen = seen.into_inner().unwrap();
        seen.sort();
        assert_eq!(seen, vec![(0, 0, 18), (1, 3, 17), (8, 18, 4), (9, 20, 2)]);
    }
}
