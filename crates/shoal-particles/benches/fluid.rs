//! Fluid benchmarks on liquidfun's reference (tests/data/liquidfun/README.md) scenes (liquidfun 1.1.0: 4.486 ms/step for the 20 m tank
//! with two groups, one thread).
//!
//! `cargo bench -p shoal-particles --bench fluid` — groups:
//! * `tank20`: ms/step of the 20 m two-group tank, both modes, 1 and 2 threads;
//! * `scaling`: the fast mode on 5/10/20/40 m tanks, 1 and 2 threads;
//! * `neighbours`: contact search of the 20 m tank's positions, sorted cell keys vs a spatial
//!   hash (the solver uses the sorted keys).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use glam::Vec2;
use shoal_particles::internals::{find_contacts_sorted, inv_sqrt, NeighbourGrid};
use shoal_particles::{scenes, SolverMode};
use std::time::Duration;

const DT: f32 = 0.001;
const WARMUP_STEPS: usize = 200;

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool")
}

fn bench_tank(c: &mut Criterion, group: &str, side: f32, modes: &[(SolverMode, &str)]) {
    let mut g = c.benchmark_group(group);
    g.sample_size(20).measurement_time(Duration::from_secs(4));
    for &(mode, name) in modes {
        for threads in [1, 2] {
            let pool = pool(threads);
            let (mut system, mut walls) = scenes::tank(side, 2, mode).expect("tank");
            pool.install(|| {
                for _ in 0..WARMUP_STEPS {
                    system.step(DT, &mut walls).expect("step");
                }
            });
            let id = BenchmarkId::new(format!("{name}/side{side}"), format!("{threads}thr"));
            g.bench_function(id, |b| {
                pool.install(|| b.iter(|| system.step(DT, &mut walls).expect("step")))
            });
        }
    }
    g.finish();
}

fn tank20(c: &mut Criterion) {
    bench_tank(
        c,
        "tank20",
        20.0,
        &[
            (SolverMode::LiquidfunOrder, "liquidfun"),
            (SolverMode::Parallel, "fast"),
        ],
    );
}

fn scaling(c: &mut Criterion) {
    for side in [5.0, 10.0, 20.0, 40.0] {
        bench_tank(c, "scaling", side, &[(SolverMode::Parallel, "fast")]);
    }
}

/// A spatial hash of cell size d: cells hashed into a power-of-two table, particles
/// bucketed by a counting sort, each particle tested against its own and the next four cells
/// (right, and the three below-ish) so every pair is found once.
#[derive(Default)]
struct SpatialHash {
    cell_of: Vec<u32>,
    starts: Vec<u32>,
    items: Vec<u32>,
    cells: Vec<(i32, i32)>,
    fill: Vec<u32>,
}

impl SpatialHash {
    fn hash(ix: i32, iy: i32, mask: u32) -> u32 {
        ((ix as u32).wrapping_mul(73_856_093) ^ (iy as u32).wrapping_mul(19_349_663)) & mask
    }

    fn count_contacts(&mut self, pos: &[Vec2], d: f32) -> usize {
        let n = pos.len();
        let size = (2 * n).next_power_of_two();
        let mask = (size - 1) as u32;
        let inv_d = 1.0 / d;
        self.cells.clear();
        self.cells.extend(
            pos.iter()
                .map(|p| ((p.x * inv_d).floor() as i32, (p.y * inv_d).floor() as i32)),
        );
        self.cell_of.clear();
        self.cell_of
            .extend(self.cells.iter().map(|&(x, y)| Self::hash(x, y, mask)));
        self.starts.clear();
        self.starts.resize(size + 1, 0);
        for &h in &self.cell_of {
            self.starts[h as usize + 1] += 1;
        }
        for i in 0..size {
            self.starts[i + 1] += self.starts[i];
        }
        self.items.clear();
        self.items.resize(n, 0);
        self.fill.clear();
        self.fill.extend_from_slice(&self.starts);
        let fill = &mut self.fill;
        for (i, &h) in self.cell_of.iter().enumerate() {
            self.items[fill[h as usize] as usize] = i as u32;
            fill[h as usize] += 1;
        }
        let sq_d = d * d;
        let mut contacts = 0;
        for a in 0..n {
            let (cx, cy) = self.cells[a];
            let pa = pos[a];
            for (dx, dy) in [(0, 0), (1, 0), (-1, 1), (0, 1), (1, 1)] {
                let h = Self::hash(cx + dx, cy + dy, mask) as usize;
                for &b in &self.items[self.starts[h] as usize..self.starts[h + 1] as usize] {
                    let b = b as usize;
                    // Same cell: each pair once. Other cells: skip hash collisions.
                    if (dx, dy) == (0, 0) && b <= a || self.cells[b] != (cx + dx, cy + dy) {
                        continue;
                    }
                    let dd = pos[b] - pa;
                    let q = dd.dot(dd);
                    if q < sq_d {
                        let inv = inv_sqrt(q);
                        std::hint::black_box((1.0 - q * inv * inv_d, inv * dd));
                        contacts += 1;
                    }
                }
            }
        }
        contacts
    }
}

fn neighbours(c: &mut Criterion) {
    let (mut system, mut walls) = scenes::tank(20.0, 2, SolverMode::Parallel).expect("tank");
    for _ in 0..WARMUP_STEPS {
        system.step(DT, &mut walls).expect("step");
    }
    let positions = system.positions().to_vec();
    let d = system.def().diameter();
    let mut grid = NeighbourGrid::default();
    let mut sorted = Vec::new();
    let mut hash = SpatialHash::default();
    let n_sorted = find_contacts_sorted(&positions, d, &mut grid, &mut sorted);
    let n_hash = hash.count_contacts(&positions, d);
    assert_eq!(n_sorted, n_hash, "both searches must find the same pairs");
    let mut g = c.benchmark_group("neighbours");
    g.sample_size(30);
    g.bench_function("sorted_cell_keys", |b| {
        b.iter(|| find_contacts_sorted(&positions, d, &mut grid, &mut sorted))
    });
    g.bench_function("spatial_hash", |b| {
        b.iter(|| hash.count_contacts(&positions, d))
    });
    g.finish();
}

criterion_group!(benches, tank20, scaling, neighbours);
criterion_main!(benches);
