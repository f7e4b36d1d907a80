//! liquidfun's `FindContacts` over the sorted keys of [`Grid`]: for each particle, the right
//! neighbours in its row and the neighbours one row up between one diameter left and right,
//! tested with `AddContact`'s exact float operations: sixteen candidates at a time with
//! AVX-512, eight with AVX2, four with SSE2, or one by one in scalar code ([`SearchPath`]).

use crate::config::SearchPath;
use crate::contact::Contact;
use crate::error::invalid;
use crate::grid::{Grid, BOTTOM_LEFT, BOTTOM_RIGHT, RIGHT};
use crate::math::inv_sqrt;
use crate::ParticleResult;
use glam::Vec2;
use rayon::prelude::*;
use std::sync::OnceLock;

#[cfg(target_arch = "x86_64")]
mod avx2;
#[cfg(target_arch = "x86_64")]
mod avx512;

/// Environment variable that overrides every system's [`SearchPath`] (`auto`, `avx512`,
/// `avx2`, `sse2` or `portable`): for timing each path with unchanged programs.
pub const SEARCH_PATH_VAR: &str = "SHOAL_SEARCH_PATH";

impl SearchPath {
    /// Every path, `Auto` first.
    pub const ALL: [SearchPath; 5] = [
        SearchPath::Auto,
        SearchPath::Avx512,
        SearchPath::Avx2,
        SearchPath::Sse2,
        SearchPath::Portable,
    ];

    /// The name used by [`SEARCH_PATH_VAR`] and command-line flags.
    pub fn name(self) -> &'static str {
        match self {
            SearchPath::Auto => "auto",
            SearchPath::Avx512 => "avx512",
            SearchPath::Avx2 => "avx2",
            SearchPath::Sse2 => "sse2",
            SearchPath::Portable => "portable",
        }
    }

    /// Whether this CPU (and OS) can run the path; `Auto` and `Portable` always can.
    pub fn is_supported(self) -> bool {
        #[cfg(target_arch = "x86_64")]
        {
            static CPU: OnceLock<(bool, bool)> = OnceLock::new();
            let (avx512, avx2) = *CPU.get_or_init(|| {
                (
                    is_x86_feature_detected!("avx512f") && is_x86_feature_detected!("popcnt"),
                    is_x86_feature_detected!("avx2"),
                )
            });
            match self {
                SearchPath::Avx512 => avx512,
                SearchPath::Avx2 => avx2,
                SearchPath::Sse2 | SearchPath::Auto | SearchPath::Portable => true,
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            matches!(self, SearchPath::Auto | SearchPath::Portable)
        }
    }

    /// The fastest supported path: AVX-512, else AVX2, else SSE2 on x86_64; scalar elsewhere.
    pub fn best() -> SearchPath {
        [SearchPath::Avx512, SearchPath::Avx2, SearchPath::Sse2]
            .into_iter()
            .find(|p| p.is_supported())
            .unwrap_or(SearchPath::Portable)
    }

    /// The path that runs for this setting: [`SEARCH_PATH_VAR`] if set, else the setting,
    /// with `Auto` made [`SearchPath::best`]. Never `Auto`, and always supported (a setting
    /// this CPU lacks is refused by [`SearchPath::validate`] when the system is made).
    pub fn resolve(self) -> SearchPath {
        let chosen = match env_override() {
            Ok(Some(p)) => p,
            _ => self,
        };
        if chosen == SearchPath::Auto || !chosen.is_supported() {
            SearchPath::best()
        } else {
            chosen
        }
    }

    /// Refuses a path this CPU lacks, and a malformed or unsupported [`SEARCH_PATH_VAR`].
    pub fn validate(self) -> ParticleResult<()> {
        if !self.is_supported() {
            return Err(invalid(
                "ParticleSystemDef.search_path",
                self,
                "this CPU lacks the instructions of this search path (SearchPath::Auto picks \
                 the fastest one it has)",
            ));
        }
        match env_override() {
            Err(value) => Err(invalid(
                "SHOAL_SEARCH_PATH",
                value,
                "must be auto, avx512, avx2, sse2 or portable",
            )),
            Ok(Some(p)) if !p.is_supported() => Err(invalid(
                "SHOAL_SEARCH_PATH",
                p.name(),
                "this CPU lacks the instructions of this search path",
            )),
            Ok(_) => Ok(()),
        }
    }
}

impl std::str::FromStr for SearchPath {
    type Err = String;

    fn from_str(s: &str) -> Result<SearchPath, String> {
        SearchPath::ALL
            .into_iter()
            .find(|p| p.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| {
                format!("unknown search path {s:?}: auto, avx512, avx2, sse2 or portable")
            })
    }
}

impl std::fmt::Display for SearchPath {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// [`SEARCH_PATH_VAR`], read once: unset (`None`), a path, or the malformed value.
fn env_override() -> Result<Option<SearchPath>, String> {
    static VAR: OnceLock<Result<Option<SearchPath>, String>> = OnceLock::new();
    VAR.get_or_init(|| match std::env::var(SEARCH_PATH_VAR) {
        Err(std::env::VarError::NotPresent) => Ok(None),
        Err(std::env::VarError::NotUnicode(v)) => Err(format!("{v:?}")),
        Ok(v) => v.parse().map(Some).map_err(|_| v),
    })
    .clone()
}

impl Grid {
    /// liquidfun's `FindContacts` over every strip (in parallel if asked: each strip writes
    /// its own list, so the concatenated list is the same either way).
    pub fn find_contacts(
        &mut self,
        pos: &[Vec2],
        inv_d: f32,
        sq_d: f32,
        parallel: bool,
        path: SearchPath,
    ) {
        let path = path.resolve();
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
            find_range(path, &sorted, rows, out, &mut NoWeights);
        };
        let lists = &mut self.strip_contacts[..strips];
        if parallel && !crate::pool::serial() {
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
        path: SearchPath,
        pos: &[Vec2],
        inv_d: f32,
        sq_d: f32,
        weight: &mut [f32],
        aux: &mut [A],
        rows_done: impl Fn(&[f32], &mut [A]) + Sync,
        side: impl FnOnce(&[u64]) + Send,
    ) {
        let path = path.resolve();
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
                find_range(path, &sorted, (start, stop), out, &mut sink);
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
/// `SIMD`: four candidates at a time with SSE2 (x86_64 only), else one by one.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn add_contacts<S: WeightSink, const SIMD: bool>(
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
    if SIMD {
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
/// neighbours in the next row between one diameter left and right, on the resolved `path`
/// (every path gives the same lists and weights bit for bit).
#[inline(always)]
fn find_range<S: WeightSink>(
    path: SearchPath,
    sorted: &Sorted<'_>,
    rows: (usize, usize),
    out: &mut Vec<Contact>,
    sink: &mut S,
) {
    debug_assert!(path != SearchPath::Auto && path.is_supported());
    match path {
        // SAFETY: `resolve` gave a path this CPU supports.
        #[cfg(target_arch = "x86_64")]
        SearchPath::Avx512 => unsafe { avx512::find_range(sorted, rows, out, sink) },
        // SAFETY: as above.
        #[cfg(target_arch = "x86_64")]
        SearchPath::Avx2 => unsafe { avx2::find_range(sorted, rows, out, sink) },
        SearchPath::Sse2 => find_range_lanes::<S, true>(sorted, rows, out, sink),
        _ => find_range_lanes::<S, false>(sorted, rows, out, sink),
    }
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

/// Moves `p` past the keys `<= bound` (`< bound` if `strict`). Two branch-free steps first,
/// then a loop that rarely runs: predicted branches keep the pointers off the critical path,
/// where a vector count (eight keys at once) made them a loop-carried chain (measured 10 %
/// slower).
#[inline(always)]
fn count_up(keys: &[u64], mut p: usize, bound: u64, strict: bool) -> usize {
    let pass = |k: u64| if strict { k < bound } else { k <= bound };
    for _ in 0..2 {
        p += keys.get(p).is_some_and(|&k| pass(k)) as usize;
    }
    while p < keys.len() && pass(keys[p]) {
        p += 1;
    }
    p
}

/// [`find_range`] on SSE2 (`SIMD`, the x86_64 baseline) or scalar code.
fn find_range_lanes<S: WeightSink, const SIMD: bool>(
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
        add_contacts::<S, SIMD>(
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
        add_contacts::<S, SIMD>(
            pa, a, pos, c, bottom_end, inv_d, sq_d, out, sink, true, &mut wa,
        );
        if S::ON {
            sink.set(a, wa);
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::{find_range, JobWeights, NoWeights, SearchPath, Sorted};
    use crate::contact::Contact;
    use crate::grid::key_of_scaled;
    use glam::Vec2;

    /// A sorted cloud: `n` particles in a `side` × `side` square (in diameters) at `origin`,
    /// with every seventh particle duplicated exactly and some placed exactly one diameter
    /// from their predecessor.
    fn cloud(n: usize, side: f32, origin: Vec2, seed: u64) -> (Vec<u64>, Vec<Vec2>) {
        let mut state = seed;
        let mut uniform = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 40) as f32 / (1u64 << 24) as f32
        };
        let mut pts: Vec<Vec2> = Vec::with_capacity(n);
        while pts.len() < n {
            let p = origin + Vec2::new(uniform() * side, uniform() * side);
            pts.push(p);
            match pts.len() % 7 {
                0 => pts.push(p),
                3 => pts.push(p + Vec2::new(1.0, 0.0)),
                _ => {}
            }
        }
        pts.truncate(n);
        let mut keyed: Vec<(u64, Vec2)> =
            pts.iter().map(|p| (key_of_scaled(p.x, p.y), *p)).collect();
        keyed.sort_by_key(|&(k, _)| k);
        keyed.into_iter().unzip()
    }

    /// Row starts of sorted keys (the strips).
    fn rows(keys: &[u64]) -> Vec<usize> {
        let mut bounds = vec![0];
        for i in 1..keys.len() {
            if keys[i] >> 32 != keys[i - 1] >> 32 {
                bounds.push(i);
            }
        }
        bounds.push(keys.len());
        bounds
    }

    fn bits(c: &Contact) -> [u32; 5] {
        [
            c.a,
            c.b,
            c.weight.to_bits(),
            c.normal.x.to_bits(),
            c.normal.y.to_bits(),
        ]
    }

    /// The search on `path` against `reference`, row by row, with and without weights: the
    /// contact lists, weights and carries must be equal bit for bit (every path must be a
    /// drop-in replacement of every other). Positions are in diameters (inv_d = 1, d² = 1);
    /// densities go from sparse (few candidates) to crowded (runs longer than sixteen), near
    /// the origin and 40,000 d away.
    pub(crate) fn compare_with(path: SearchPath, reference: SearchPath) {
        let cases = [
            (400, 20.0, Vec2::ZERO, 1),
            (1500, 20.0, Vec2::ZERO, 2),
            (3000, 12.0, Vec2::new(-5.0, 3.0), 3),
            (900, 4.0, Vec2::ZERO, 4),
            (1200, 16.0, Vec2::new(40_000.0, -40_000.0), 5),
            (2500, 25.0, Vec2::new(0.3, -7.0), 6),
            (37, 3.0, Vec2::ZERO, 7),
        ];
        for (n, side, origin, seed) in cases {
            let (keys, pos) = cloud(n, side, origin, seed);
            let bounds = rows(&keys);
            let (mut fast, mut slow) = (Vec::new(), Vec::new());
            let (mut w_fast, mut w_slow) = (vec![0f32; n], vec![0f32; n]);
            let (mut carry_fast, mut carry_slow) = (vec![0f32; n], vec![0f32; n]);
            for s in 0..bounds.len() - 1 {
                let (start, end) = (bounds[s], bounds[s + 1]);
                // Every third row sends its next-row weights to a carry, as a job's last row.
                let in_carry = s % 3 == 2;
                for (out, w, carry, p) in [
                    (&mut fast, &mut w_fast, &mut carry_fast, path),
                    (&mut slow, &mut w_slow, &mut carry_slow, reference),
                ] {
                    let mut plain = Vec::new();
                    let mut sink = JobWeights {
                        w: &mut w[..],
                        off: 0,
                        carry: &mut carry[end..],
                        end,
                        bottom_in_carry: in_carry,
                    };
                    let sorted = Sorted {
                        keys: &keys,
                        pos: &pos,
                        inv_d: 1.0,
                        sq_d: 1.0,
                    };
                    find_range(p, &sorted, (start, end), out, &mut sink);
                    find_range(p, &sorted, (start, end), &mut plain, &mut NoWeights);
                    let tail = &out[out.len() - plain.len()..];
                    assert!(plain.iter().zip(tail).all(|(p, q)| bits(p) == bits(q)));
                }
            }
            let case = format!("{path} against {reference}, case seed {seed}");
            assert_eq!(fast.len(), slow.len(), "{case}");
            for (i, (f, p)) in fast.iter().zip(&slow).enumerate() {
                assert_eq!(bits(f), bits(p), "{case}, contact {i}");
            }
            let same =
                |x: &[f32], y: &[f32]| x.iter().zip(y).all(|(a, b)| a.to_bits() == b.to_bits());
            assert!(same(&w_fast, &w_slow), "weights, {case}");
            assert!(same(&carry_fast, &carry_slow), "carries, {case}");
            assert!(!fast.is_empty(), "{case}");
        }
    }

    #[test]
    fn sse2_matches_the_scalar_search() {
        compare_with(SearchPath::Sse2, SearchPath::Portable);
    }

    #[test]
    fn auto_is_the_best_supported_path() {
        let best = SearchPath::best();
        assert!(best.is_supported() && best != SearchPath::Auto);
        assert!(SearchPath::Portable.is_supported());
        for p in SearchPath::ALL {
            assert_eq!(p.name().parse::<SearchPath>(), Ok(p));
            assert_eq!(p.validate().is_ok(), p.is_supported());
        }
        assert!("avx3".parse::<SearchPath>().is_err());
    }
}
