//! The fast pipeline's passes (`system/fast.rs`): each does several of liquidfun's stages in
//! one sweep over the particles, strip-parallel (`strips`), with every float operation in an
//! order fixed by the particle positions alone, so results are bit-identical for any thread
//! count.

use crate::bodies::{FluidBody, FluidFixture};
use crate::body_split::{self, ByFixture};
use crate::config::StepConsts;
use crate::contact::Contact;
use crate::coupling::{BodyContact, NearFixtures, NearPass};
use crate::grid::{key_of_scaled, nearly_sorted_insertion, Grid};
use crate::stages::{limit_one, pressure_fn, run_list};
use crate::storage::Particles;
use crate::strips::{for_parity, Aux, Cut};
use glam::Vec2;
use shoal_rigid::Aabb;

/// Adds body-contact weights to weights already holding the particle-contact sums, and
/// recomputes the pressures of the particles they touch (the others were computed as the
/// weights were summed, `Grid::find_contacts_weighted`).
pub(crate) fn add_body_weights(parts: &mut Particles, bcs: &[BodyContact], k: &StepConsts) {
    for bc in bcs {
        parts.weight[bc.particle as usize] += bc.weight;
    }
    let pressure_of = pressure_fn(k);
    for bc in bcs {
        let a = bc.particle as usize;
        parts.pressure[a] = pressure_of(parts.weight[a]);
    }
}

/// `SolveGravity`, run alongside the contact search (which does not read velocities).
/// `SolveForce` ran before it, in the renumbering (`Particles::permute`).
pub(crate) fn solve_gravity(vel: &mut [Vec2], k: &StepConsts) {
    let g = k.gravity_dv;
    if g != Vec2::ZERO {
        vel.iter_mut().for_each(|v| *v += g);
    }
}

/// `SolvePressure` with the pressures already computed (see [`add_body_weights`]). A pair's
/// impulse depends on pressures only, never on the velocities, so all rows run at once in
/// fixed `strips::CHUNK`-row jobs (see `for_chunks`): impulses into the next job's first row
/// go to a carry added afterwards, which fixes every velocity's summation order whatever the
/// thread count.
///
/// The body contacts go first (liquidfun's order): the dynamic bodies' side here, each
/// particle's side in its job, before its pairs (`body_split`).
pub(crate) fn solve_pressure(
    parts: &mut Particles,
    grid: &Grid,
    by: ByFixture<'_>,
    bodies: &mut [FluidBody],
    k: &StepConsts,
) {
    body_split::pressure_bodies(parts, by, bodies, k);
    let vpp = k.velocity_per_pressure;
    let h = &parts.pressure[..];
    let bounds = &grid.strip_bounds;
    let strips = grid.strip_count();
    let lists = &grid.strip_contacts;
    let carry = &mut parts.scratch_vec2;
    carry.resize(h.len(), Vec2::ZERO);
    let job = |piece: crate::strips::ChunkPiece<'_, Vec2, (), ()>| {
        let (v, carry, off) = (piece.data, piece.carry, piece.offset);
        body_split::pressure_in_job(by, h, off, v, k);
        let end = off + v.len();
        let last = piece.lists.len() - 1;
        for j in 0..piece.lists.len() {
            let s = piece.strip + j;
            let list = &lists[s][..];
            let push =
                move |c: &Contact, ha: f32| vpp * c.weight * (ha + h[c.b as usize]) * c.normal;
            if j == last && !carry.is_empty() {
                let next = (bounds[(s + 2).min(strips)] as usize) - end;
                carry[..next].fill(Vec2::ZERO);
                run_split(
                    list,
                    off,
                    v,
                    |a| h[a],
                    |c, ha, va, v| {
                        let f = push(c, ha);
                        *va -= f;
                        let b = c.b as usize;
                        if b < end {
                            v[b - off] += f;
                        } else {
                            carry[b - end] += f;
                        }
                    },
                );
            } else {
                run_split(
                    list,
                    off,
                    v,
                    |a| h[a],
                    |c, ha, va, v| {
                        let f = push(c, ha);
                        *va -= f;
                        v[c.b as usize - off] += f;
                    },
                );
            }
        }
    };
    // Unit entries: the jobs only need to know their rows (a `Vec<()>` never allocates).
    let (mut rows, mut units) = (vec![(); strips], vec![(); h.len()]);
    let vel = &mut parts.vel;
    crate::strips::for_chunks(vel, &mut units, carry, &mut rows, bounds, &job);
    let carry = &*carry;
    let add_carry = |lo: usize, v: &mut [Vec2], _: &mut [()]| {
        for (v, c) in v.iter_mut().zip(&carry[lo..]) {
            *v += *c;
        }
    };
    crate::strips::for_carried_strips(vel, &mut units, bounds, &add_carry);
}

/// [`run_list`] where `f(contact, of_a(a), &mut data[a], data)` updates the `b` side itself
/// (`of_a` is evaluated once per run of contacts sharing `a`).
#[inline(always)]
fn run_split<T: Copy, U: Copy>(
    list: &[Contact],
    offset: usize,
    data: &mut [T],
    of_a: impl Fn(usize) -> U,
    mut f: impl FnMut(&Contact, U, &mut T, &mut [T]),
) {
    let mut i = 0;
    while i < list.len() {
        let a = list[i].a;
        let mut va = data[a as usize - offset];
        let ua = of_a(a as usize);
        while i < list.len() && list[i].a == a {
            f(&list[i], ua, &mut va, data);
            i += 1;
        }
        data[a as usize - offset] = va;
    }
}

/// What the damping pass needs to end the sub-step (see [`damping_pass`]).
pub(crate) struct EndOfStep<'a> {
    pub near: &'a NearFixtures,
    pub fixtures: &'a [FluidFixture],
    pub first_iteration: bool,
    /// Receives `(key, slot)` of every particle at its new position, sorted within each
    /// range `finish` handles; `order_ready` is left true if all of them are.
    pub order: &'a mut [(u64, u32)],
    pub order_ready: &'a mut bool,
    /// How the phases are cut into jobs (`strips::Cut::for_strips`).
    pub cut: Cut,
}

/// `SolveDamping` (body contacts, then particle contacts in strip parity phases, without the
/// unpredictable branch: a separating pair gets `f = 0`, which can only turn a `-0.0`
/// velocity component into `+0.0`), and in the same pass, on rows no contact touches any
/// more: `LimitVelocity`, the swept box of `SolveCollision` (returned), the position update of
/// the particles not `near` a fixture, and `SolveCollision` and the position update of the
/// others (see `NearPass`; the few it defers are left to `collide_deferred`).
pub(crate) fn damping_pass(
    parts: &mut Particles,
    grid: &Grid,
    by: ByFixture<'_>,
    bodies: &mut [FluidBody],
    k: &StepConsts,
    end: EndOfStep<'_>,
) -> Aabb {
    // Body contacts first: the serial part, then each even-phase job's own (`body_split`).
    let dynamic = body_split::dynamic_bits(end.fixtures, bodies);
    let mask = &end.near.mask[..];
    body_split::damping_serial(parts, by, bodies, mask, dynamic, k);
    let bodies = &*bodies;
    let body_start = |offset: usize, vel: &mut [Vec2], pos: &[Vec2]| {
        body_split::damping_in_job(by, bodies, mask, dynamic, offset, vel, pos, k);
    };
    let (lin, quad) = (k.linear_damping, k.quadratic_damping);
    let cv2 = k.critical_velocity_sq;
    let damp =
        |c: &Contact, va: &mut Vec2, vb: &mut Vec2| crate::lanes::damp_pair(c, va, vb, lin, quad);
    // A job's eight lists in SIMD lanes, then what is left of them four at a time.
    let run = |lists: [&[Contact]; crate::strips::MAX_STREAMS], offset: usize, vel: &mut [Vec2]| {
        let rest =
            |l: [&[Contact]; 4], offset: usize, vel: &mut [Vec2]| run_four(l, offset, vel, &damp);
        crate::lanes::damp_lists(lists, offset, vel, lin, quad, rest);
    };
    // Then the swept box of `SolveCollision`, the position update of every particle
    // `SolveCollision` cannot touch (outside every fixture's search box), and for the
    // others `SolveCollision` itself, then their position update (see `NearPass`).
    let dt = k.dt;
    let swept = std::sync::Mutex::new((Vec2::splat(f32::MAX), Vec2::splat(-f32::MAX)));
    let any_force = std::sync::atomic::AtomicBool::new(false);
    let near = end.near;
    let pass = NearPass {
        mask: &near.mask,
        room: &near.room,
        windows: &near.windows,
        fixtures: end.fixtures,
        bodies,
        keys: &grid.keys,
        first_iteration: end.first_iteration,
        deferred: &near.deferred,
    };
    // The next sort's keys, computed here while the new positions are at hand.
    let (inv_d, unsorted) = (k.inv_diameter, std::sync::atomic::AtomicBool::new(false));
    let finish = |first: usize, vs: &mut [Vec2], aux: Aux<'_, Vec2, Vec2, (u64, u32)>| {
        let (ps, fs, order) = aux;
        let (mut lo, mut hi) = (Vec2::splat(f32::MAX), Vec2::splat(-f32::MAX));
        let (mut forced, mut deferred) = (false, false);
        let flags = &pass.mask[first..first + vs.len()];
        let each = vs.iter_mut().zip(ps.iter_mut()).zip(fs.iter_mut());
        for (i, ((((v, p), f), &mask), o)) in each.zip(flags).zip(order.iter_mut()).enumerate() {
            limit_one(v, cv2);
            let p1 = *p;
            let p2 = p1 + dt * *v;
            lo = lo.min(p1.min(p2));
            hi = hi.max(p1.max(p2));
            if mask == 0 || pass.clear(first + i, p1, *v, k) {
                debug_assert!(
                    mask == 0 || {
                        let (mut v2, mut f2) = (*v, *f);
                        let moved = pass.collide(first + i, p1, &mut v2, &mut f2, k);
                        moved == Some(false) && v2 == *v && f2 == *f
                    }
                );
                *p = p2;
            } else if let Some(any) = pass.collide(first + i, p1, v, f, k) {
                forced |= any;
                *p = p1 + dt * *v;
            } else {
                deferred = true;
            }
            *o = (key_of_scaled(inv_d * p.x, inv_d * p.y), (first + i) as u32);
        }
        if deferred || !nearly_sorted_insertion(order) {
            unsorted.store(true, std::sync::atomic::Ordering::Relaxed);
        }
        if forced {
            any_force.store(true, std::sync::atomic::Ordering::Relaxed);
        }
        // min and max are exact, so the order the jobs arrive in does not matter.
        let mut s = swept.lock().unwrap_or_else(|e| e.into_inner());
        *s = (s.0.min(lo), s.1.max(hi));
    };
    let (vel, pos, force) = (&mut parts.vel, &mut parts.pos, &mut parts.force);
    let aux = (&mut pos[..], &mut force[..], &mut end.order[..]);
    parity_pass_then(grid, vel, aux, end.cut, body_start, run, finish);
    if any_force.into_inner() {
        parts.has_force = true;
    }
    *end.order_ready = !unsorted.into_inner();
    let (lo, hi) = swept.into_inner().unwrap_or_else(|e| e.into_inner());
    Aabb::new(lo, hi)
}

/// The fast pipeline's contact pass: `run(lists, first_slot, slots)` runs the contact lists
/// of one parity job's strips (over disjoint particles; `slots` holds them all) in strip
/// parity phases cut by `cut`, then `finish(first_slot, data, aux)` runs on every particle
/// once no contact touches it any more, while its rows are still in cache (`aux` holds more
/// per-particle arrays as long as `data`, cut like it). `finish` must treat particles
/// independently; it is called on the slots of each odd-strip job. `start(first_slot, data,
/// a)` runs first on the slots of each even-strip job (which together hold every slot once),
/// before any contact touches them.
fn parity_pass_then<T, A, B, C, S, R, G>(
    grid: &Grid,
    data: &mut [T],
    (a, b, c): Aux<'_, A, B, C>,
    cut: Cut,
    start: S,
    run: R,
    finish: G,
) where
    T: Send,
    A: Send,
    B: Send,
    C: Send,
    S: Fn(usize, &mut [T], &[A]) + Sync,
    R: Fn([&[Contact]; crate::strips::MAX_STREAMS], usize, &mut [T]) + Sync,
    G: Fn(usize, &mut [T], Aux<'_, A, B, C>) + Sync,
{
    let strips = grid.strip_count();
    let lists = &grid.strip_contacts;
    let job = |(s, e): (usize, usize), offset: usize, piece: &mut [T]| {
        let list = |j: usize| {
            let t = s + 2 * j;
            if t < e {
                &lists[t][..]
            } else {
                &[][..]
            }
        };
        run(std::array::from_fn(list), offset, piece);
    };
    let bounds = &grid.strip_bounds;
    let even = |se, offset: usize, piece: &mut [T], aux: Aux<'_, A, B, C>| {
        start(offset, piece, aux.0);
        job(se, offset, piece)
    };
    for_parity(data, (&mut *a, &mut *b, &mut *c), bounds, (0, cut), &even);
    // A job of odd rows `s, s + 2, ..` holds rows `s .. e`: the even ones were done in the
    // first phase and their last contacts (from the row below) are in this job, so all of
    // them are final when it ends. The first job also holds row 0, final since the first
    // phase.
    let odd = |se, offset: usize, piece: &mut [T], aux: Aux<'_, A, B, C>| {
        job(se, offset, piece);
        finish(offset, piece, aux);
    };
    if strips < 2 {
        finish(0, data, (a, b, c));
        return;
    }
    for_parity(data, (&mut *a, &mut *b, &mut *c), bounds, (1, cut), &odd);
}

/// Two contact lists over disjoint particles, interleaved so their dependency chains overlap.
/// Because no particle appears in both, the result equals running one list after the other.
#[inline(always)]
fn run_two<T: Copy, F: Fn(&Contact, &mut T, &mut T)>(
    l1: &[Contact],
    l2: &[Contact],
    offset: usize,
    data: &mut [T],
    f: &F,
) {
    let n = l1.len().min(l2.len());
    if n > 0 {
        let (mut a1, mut a2) = (l1[0].a as usize - offset, l2[0].a as usize - offset);
        let (mut v1, mut v2) = (data[a1], data[a2]);
        for (c1, c2) in l1[..n].iter().zip(&l2[..n]) {
            let n1 = c1.a as usize - offset;
            if n1 != a1 {
                data[a1] = v1;
                a1 = n1;
                v1 = data[a1];
            }
            f(c1, &mut v1, &mut data[c1.b as usize - offset]);
            let n2 = c2.a as usize - offset;
            if n2 != a2 {
                data[a2] = v2;
                a2 = n2;
                v2 = data[a2];
            }
            f(c2, &mut v2, &mut data[c2.b as usize - offset]);
        }
        data[a1] = v1;
        data[a2] = v2;
    }
    run_list(&l1[n..], offset, data, f);
    run_list(&l2[n..], offset, data, f);
}

/// Four contact lists over disjoint particles, interleaved (see [`run_two`]); the lists left
/// over once the shortest ends go on two at a time, longest first.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // one index walks four lists in step
fn run_four<T: Copy, F: Fn(&Contact, &mut T, &mut T)>(
    l: [&[Contact]; 4],
    offset: usize,
    data: &mut [T],
    f: &F,
) {
    let n = l.iter().map(|x| x.len()).min().unwrap_or(0);
    if n > 0 {
        let mut a = l.map(|x| x[0].a as usize - offset);
        let mut v = a.map(|i| data[i]);
        for i in 0..n {
            let c = [&l[0][i], &l[1][i], &l[2][i], &l[3][i]];
            for k in 0..4 {
                let next = c[k].a as usize - offset;
                if next != a[k] {
                    data[a[k]] = v[k];
                    a[k] = next;
                    v[k] = data[next];
                }
                f(c[k], &mut v[k], &mut data[c[k].b as usize - offset]);
            }
        }
        for k in 0..4 {
            data[a[k]] = v[k];
        }
    }
    let mut rest = l.map(|x| &x[n..]);
    rest.sort_unstable_by_key(|x| std::cmp::Reverse(x.len()));
    run_two(rest[0], rest[1], offset, data, f);
    run_two(rest[2], rest[3], offset, data, f);
}
