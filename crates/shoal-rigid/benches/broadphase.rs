//! Broad phase: Box2D's dynamic tree (incremental: move proxies, pair only the moved ones)
//! against a sort-and-sweep over every box each step, on (a) the project's scene — 12 swimmers
//! (3 circle nodes + 6 thin 1.5 m x 0.05 m scales each) in a 20 m tank of 4 static walls — and
//! (b) 1000 moving 1 m boxes. One iteration = one step of motion + pair finding.

use criterion::{criterion_group, criterion_main, Criterion};
use glam::Vec2;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg32;
use shoal_rigid::collision::{BroadPhase, ProxyId, SweepAndPrune};
use shoal_rigid::{Aabb, CircleShape, PolygonShape, Shape, Transform};
use std::hint::black_box;

/// Rigid groups of shapes moving and turning at constant rates, bouncing inside a square.
struct Scene {
    /// Per group: shapes in the group frame.
    groups: Vec<Vec<Shape>>,
    pos: Vec<Vec2>,
    vel: Vec<Vec2>,
    angle: Vec<f32>,
    spin: Vec<f32>,
    /// Half side of the square the groups stay in, m.
    half: f32,
    /// Step length, s.
    dt: f32,
    /// Static shapes (tank walls), world frame.
    statics: Vec<Shape>,
    /// Previous tight AABBs of the moving shapes (flattened over groups), for displacements.
    aabbs: Vec<Aabb>,
}

impl Scene {
    fn step(&mut self) {
        self.aabbs.clear();
        for g in 0..self.groups.len() {
            self.pos[g] += self.dt * self.vel[g];
            self.angle[g] += self.dt * self.spin[g];
            for axis in 0..2 {
                if self.pos[g][axis].abs() > self.half
                    && self.pos[g][axis] * self.vel[g][axis] > 0.0
                {
                    self.vel[g][axis] = -self.vel[g][axis];
                }
            }
            let xf = Transform::new(self.pos[g], self.angle[g]);
            for s in &self.groups[g] {
                self.aabbs.push(s.compute_aabb(&xf));
            }
        }
    }

    fn static_aabbs(&self) -> Vec<Aabb> {
        self.statics
            .iter()
            .map(|s| s.compute_aabb(&Transform::IDENTITY))
            .collect()
    }
}

/// The triangular swimmer of SPEC §3 in its own frame (centroid at the origin, heading +x).
fn swimmer() -> Vec<Shape> {
    let r = 2.0 / 3f32.sqrt();
    let nodes: Vec<Vec2> = [0.0f32, 120.0, -120.0]
        .iter()
        .map(|d| r * Vec2::from_angle(d.to_radians()))
        .collect();
    let mut shapes: Vec<Shape> = nodes
        .iter()
        .map(|&p| CircleShape::new(p, 0.005).unwrap().into())
        .collect();
    // Two scales per face, each from its node 0.05 m behind it to 1.45 m along the face.
    for &(i, j) in &[(0usize, 1usize), (0, 2), (1, 2)] {
        for &(from, to) in &[(nodes[i], nodes[j]), (nodes[j], nodes[i])] {
            let dir = (to - from).normalize();
            let center = from + 0.7 * dir;
            let angle = dir.y.atan2(dir.x);
            shapes.push(
                PolygonShape::new_oriented_box(0.75, 0.025, center, angle)
                    .unwrap()
                    .into(),
            );
        }
    }
    shapes
}

fn tank_walls(side: f32) -> Vec<Shape> {
    let h = 0.5 * side;
    let t = 0.25;
    [
        (Vec2::new(0.0, -h - t), h + 2.0 * t, t),
        (Vec2::new(0.0, h + t), h + 2.0 * t, t),
        (Vec2::new(-h - t, 0.0), t, h),
        (Vec2::new(h + t, 0.0), t, h),
    ]
    .iter()
    .map(|&(c, hx, hy)| {
        PolygonShape::new_oriented_box(hx, hy, c, 0.0)
            .unwrap()
            .into()
    })
    .collect()
}

fn swimmer_scene() -> Scene {
    let mut rng = Pcg32::seed_from_u64(1);
    let n = 12;
    Scene {
        groups: (0..n).map(|_| swimmer()).collect(),
        pos: (0..n)
            .map(|k| Vec2::new(-7.5 + 5.0 * (k % 4) as f32, -5.0 + 5.0 * (k / 4) as f32))
            .collect(),
        vel: (0..n)
            .map(|_| Vec2::new(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0)))
            .collect(),
        angle: (0..n)
            .map(|_| rng.gen_range(0.0..std::f32::consts::TAU))
            .collect(),
        spin: (0..n).map(|_| rng.gen_range(-0.5..0.5)).collect(),
        half: 8.5,
        // The paper's rigid step.
        dt: 0.001,
        statics: tank_walls(20.0),
        aabbs: Vec::new(),
    }
}

fn boxes_scene() -> Scene {
    let mut rng = Pcg32::seed_from_u64(2);
    let n = 1000;
    let half = 50.0;
    Scene {
        groups: (0..n)
            .map(|_| vec![PolygonShape::new_box(0.5, 0.5).unwrap().into()])
            .collect(),
        pos: (0..n)
            .map(|_| Vec2::new(rng.gen_range(-half..half), rng.gen_range(-half..half)))
            .collect(),
        vel: (0..n)
            .map(|_| Vec2::new(rng.gen_range(-3.0..3.0), rng.gen_range(-3.0..3.0)))
            .collect(),
        angle: (0..n)
            .map(|_| rng.gen_range(0.0..std::f32::consts::TAU))
            .collect(),
        spin: (0..n).map(|_| rng.gen_range(-1.0..1.0)).collect(),
        half,
        // Box2D's customary step.
        dt: 1.0 / 60.0,
        statics: Vec::new(),
        aabbs: Vec::new(),
    }
}

/// Tree: every moving proxy is moved each step (most stay inside their fat AABB), then the
/// moved ones are paired — Box2D's per-step work.
fn bench_tree(c: &mut Criterion, name: &str, mut scene: Scene) {
    let mut bp: BroadPhase<u32> = BroadPhase::new();
    for (k, b) in scene.static_aabbs().into_iter().enumerate() {
        bp.create_proxy(b, k as u32);
    }
    scene.step();
    let base = scene.statics.len() as u32;
    let ids: Vec<ProxyId> = scene
        .aabbs
        .clone()
        .into_iter()
        .enumerate()
        .map(|(k, b)| bp.create_proxy(b, base + k as u32))
        .collect();
    bp.update_pairs(|_, _| {});
    let mut prev = scene.aabbs.clone();
    c.bench_function(&format!("{name}/dynamic_tree"), |bencher| {
        bencher.iter(|| {
            scene.step();
            for (k, &id) in ids.iter().enumerate() {
                let b = scene.aabbs[k];
                bp.move_proxy(id, b, b.center() - prev[k].center());
                prev[k] = b;
            }
            let mut count = 0u32;
            bp.update_pairs(|a, b| count = count.wrapping_add(a ^ b));
            black_box(count)
        })
    });
}

/// Sort-and-sweep: all boxes (statics included) swept every step, reporting every overlap.
fn bench_sap(c: &mut Criterion, name: &str, mut scene: Scene) {
    let statics = scene.static_aabbs();
    let mut all = Vec::new();
    let mut sap = SweepAndPrune::new();
    c.bench_function(&format!("{name}/sweep_and_prune"), |bencher| {
        bencher.iter(|| {
            scene.step();
            all.clear();
            all.extend_from_slice(&statics);
            all.extend_from_slice(&scene.aabbs);
            let mut count = 0usize;
            sap.find_pairs(&all, |a, b| count = count.wrapping_add(a ^ b));
            black_box(count)
        })
    });
}

fn broadphase(c: &mut Criterion) {
    bench_tree(c, "swimmers_12_in_tank", swimmer_scene());
    bench_sap(c, "swimmers_12_in_tank", swimmer_scene());
    bench_tree(c, "boxes_1000", boxes_scene());
    bench_sap(c, "boxes_1000", boxes_scene());
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).measurement_time(std::time::Duration::from_secs(3));
    targets = broadphase
}
criterion_main!(benches);
