//! World step cost: (a) Box2D's testbed pyramid of 20 rows (210 boxes) kept awake, 60 Hz, 8/3
//! iterations; (b) a chain of 100 boxes hanging from revolute joints, 60 Hz, 8/3; (c) the
//! triangular swimmer rig of docs/model.md §3 (3 nodes, 6 scales, 3 distance springs, 6 revolute and
//! 3 prismatic joints), 1 ms, 1/1 iterations, with the pacemaker driving both actuated sides.
//! One criterion iteration is one `World::step` of an already running scene.

use criterion::{criterion_group, criterion_main, Criterion};
use shoal_rigid::joints::{DistanceJointDef, JointDef, PrismaticJointDef, RevoluteJointDef};
use shoal_rigid::{
    BodyDef, BodyHandle, BodyType, CircleShape, EdgeShape, Filter, FixtureDef, JointHandle,
    PolygonShape, Vec2, World,
};
use std::hint::black_box;

fn pyramid(rows: usize) -> World {
    let mut world = World::new(Vec2::new(0.0, -10.0));
    world.set_allow_sleeping(false);
    let ground = world.create_body(&BodyDef::default()).unwrap();
    world
        .create_fixture(
            ground,
            &FixtureDef::new(EdgeShape::new(Vec2::new(-40.0, 0.0), Vec2::new(40.0, 0.0)).unwrap()),
        )
        .unwrap();
    let shape = PolygonShape::new_box(0.5, 0.5).unwrap();
    let mut x = Vec2::new(-7.0, 0.75);
    let (dx, dy) = (Vec2::new(0.5625, 1.25), Vec2::new(1.125, 0.0));
    for i in 0..rows {
        let mut y = x;
        for _ in i..rows {
            let b = world.create_body(&BodyDef::dynamic(y)).unwrap();
            world
                .create_fixture(b, &FixtureDef::new(shape).with_density(5.0))
                .unwrap();
            y += dy;
        }
        x += dx;
    }
    world
}

fn chain(links: usize) -> World {
    let mut world = World::new(Vec2::new(0.0, -10.0));
    world.set_allow_sleeping(false);
    let ground = world.create_body(&BodyDef::default()).unwrap();
    let shape = PolygonShape::new_box(0.6, 0.125).unwrap();
    let mut prev = ground;
    for i in 0..links {
        let b = world
            .create_body(&BodyDef::dynamic(Vec2::new(0.5 + i as f32, 20.0)))
            .unwrap();
        world
            .create_fixture(
                b,
                &FixtureDef::new(shape).with_density(20.0).with_friction(0.2),
            )
            .unwrap();
        let anchor = Vec2::new(i as f32, 20.0);
        let (pa, pb) = (world.body(prev), world.body(b));
        let def = RevoluteJointDef::initialize(
            prev,
            &pa.transform(),
            pa.angle(),
            b,
            &pb.transform(),
            pb.angle(),
            anchor,
        );
        world.create_joint(&JointDef::Revolute(def)).unwrap();
        prev = b;
    }
    world
}

/// The triangular swimmer of docs/model.md §3 at the origin, heading +x. Returns the world and the
/// left and right (actuated) distance joints.
fn swimmer() -> (World, JointHandle, JointHandle) {
    let mut world = World::new(Vec2::ZERO);
    let group = Filter {
        group_index: -1,
        ..Filter::default()
    };
    let radius = 2.0 / 3.0f32.sqrt();
    let dir = |deg: f32| Vec2::new(deg.to_radians().cos(), deg.to_radians().sin());
    let node_pos = [radius * dir(0.0), radius * dir(120.0), radius * dir(-120.0)];
    let node_r = 0.005f32;
    let node_density = 1.0 / (std::f32::consts::PI * node_r * node_r);
    let awake = |body_type, position, angle| BodyDef {
        body_type,
        position,
        angle,
        allow_sleep: false,
        ..BodyDef::default()
    };
    let nodes: Vec<BodyHandle> = node_pos
        .iter()
        .map(|&p| {
            let b = world
                .create_body(&awake(BodyType::Dynamic, p, 0.0))
                .unwrap();
            world
                .create_fixture(
                    b,
                    &FixtureDef::new(CircleShape::new(Vec2::ZERO, node_r).unwrap())
                        .with_density(node_density)
                        .with_filter(group),
                )
                .unwrap();
            b
        })
        .collect();
    let faces = [(0usize, 1usize, 100.0f32), (0, 2, 100.0), (1, 2, 10.0)];
    // Scales: 1.5 m x 0.05 m, 0.25 kg, origin at the node, reaching 0.05 m behind it.
    let scale_shape =
        PolygonShape::new_oriented_box(0.75, 0.025, Vec2::new(0.7, 0.0), 0.0).unwrap();
    let scale_density = 0.25 / (1.5 * 0.05);
    let mut scales = Vec::new();
    for &(i, j, _) in &faces {
        for (from, to) in [(i, j), (j, i)] {
            let d = node_pos[to] - node_pos[from];
            let b = world
                .create_body(&awake(BodyType::Dynamic, node_pos[from], d.y.atan2(d.x)))
                .unwrap();
            world
                .create_fixture(
                    b,
                    &FixtureDef::new(scale_shape)
                        .with_density(scale_density)
                        .with_filter(group),
                )
                .unwrap();
            scales.push(b);
        }
    }
    let mut springs = Vec::new();
    for &(i, j, hz) in &faces {
        let (a, b) = (nodes[i], nodes[j]);
        let mut def = DistanceJointDef::initialize(
            a,
            &world.body(a).transform(),
            b,
            &world.body(b).transform(),
            node_pos[i],
            node_pos[j],
        );
        def.frequency_hz = hz;
        def.damping_ratio = 1.0;
        springs.push(world.create_joint(&JointDef::Distance(def)).unwrap());
    }
    for (f, &(i, j, _)) in faces.iter().enumerate() {
        let (s1, s2) = (scales[2 * f], scales[2 * f + 1]);
        for (node, scale) in [(nodes[i], s1), (nodes[j], s2)] {
            let (bn, bs) = (world.body(node), world.body(scale));
            let def = RevoluteJointDef::initialize(
                node,
                &bn.transform(),
                bn.angle(),
                scale,
                &bs.transform(),
                bs.angle(),
                bn.position(),
            );
            world.create_joint(&JointDef::Revolute(def)).unwrap();
        }
        let (b1, b2) = (world.body(s1), world.body(s2));
        let axis = (node_pos[j] - node_pos[i]).normalize();
        let def = PrismaticJointDef::initialize(
            s1,
            &b1.transform(),
            b1.angle(),
            s2,
            &b2.transform(),
            b2.angle(),
            0.5 * (node_pos[i] + node_pos[j]),
            axis,
        );
        world.create_joint(&JointDef::Prismatic(def)).unwrap();
    }
    (world, springs[0], springs[1])
}

fn bench(c: &mut Criterion) {
    let mut world = pyramid(20);
    for _ in 0..60 {
        world.step(1.0 / 60.0, 8, 3).unwrap();
    }
    c.bench_function("pyramid_20_rows_step", |b| {
        b.iter(|| world.step(black_box(1.0 / 60.0), 8, 3).unwrap())
    });

    let mut world = chain(100);
    for _ in 0..60 {
        world.step(1.0 / 60.0, 8, 3).unwrap();
    }
    c.bench_function("revolute_chain_100_step", |b| {
        b.iter(|| world.step(black_box(1.0 / 60.0), 8, 3).unwrap())
    });

    let (mut world, left, right) = swimmer();
    let mut t = 0.0f32;
    c.bench_function("triangle_swimmer_rig_step", |b| {
        b.iter(|| {
            // The pacemaker: rest = base + 0.5 sin(90 t), the sides in quadrature.
            let rest_l = 2.0 + 0.5 * (90.0 * t).sin();
            let rest_r = 2.0 + 0.5 * (90.0 * t + 1.0).sin();
            for (j, rest) in [(left, rest_l), (right, rest_r)] {
                if let Some(d) = world.joint_mut(j).as_distance_mut() {
                    d.set_length(rest).unwrap();
                }
            }
            world.step(black_box(0.001), 1, 1).unwrap();
            t += 0.001;
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
