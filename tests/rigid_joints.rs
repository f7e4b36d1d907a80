//! Joints inside the World: momentum conservation of free jointed bodies, a revolute motor
//! under load, and frictionless prismatic sliding.

use glam::Vec2;
use shoal_rigid::body::BodyDef;
use shoal_rigid::fixture::FixtureDef;
use shoal_rigid::joints::{
    DistanceJointDef, JointDef, PrismaticJointDef, RevoluteJointDef, WeldJointDef,
};
use shoal_rigid::world::World;
use shoal_rigid::{BodyHandle, CircleShape, JointHandle, PolygonShape};

const DT: f32 = 0.001;

/// Five small discs (r = 0.02 m, so the chain never touches itself) spinning and drifting in
/// zero gravity, joined in a chain. With `all_kinds` the links are soft distance, prismatic,
/// revolute and weld; otherwise soft distance, prismatic, rigid distance and distance.
fn free_chain(all_kinds: bool) -> (World, Vec<BodyHandle>) {
    let mut world = World::new(Vec2::ZERO);
    let centres = [(0.0, 0.0), (1.0, 0.2), (2.1, -0.1), (3.0, 0.4), (4.2, 0.0)].map(Vec2::from);
    let motions = [
        (0.5, -1.0, 2.0),
        (-0.3, 0.8, -1.0),
        (0.2, 0.4, 0.5),
        (1.0, -0.5, 1.5),
        (-0.6, 0.1, -2.0),
    ];
    let mut bodies = Vec::new();
    for (i, (&c, &(vx, vy, w))) in centres.iter().zip(&motions).enumerate() {
        let def = BodyDef {
            linear_velocity: Vec2::new(vx, vy),
            angular_velocity: w,
            allow_sleep: false,
            ..BodyDef::dynamic(c)
        };
        let h = world.create_body(&def).unwrap();
        let disc = CircleShape::new(Vec2::ZERO, 0.02).unwrap();
        world
            .create_fixture(
                h,
                &FixtureDef::new(disc).with_density(500.0 + 200.0 * i as f32),
            )
            .unwrap();
        bodies.push(h);
    }
    let frame = |w: &World, h: BodyHandle| (w.body(h).transform(), w.body(h).angle());
    let mid = |i: usize| 0.5 * (centres[i] + centres[i + 1]);
    let b = &bodies;
    let ((x0, _), (x1, a1), (x2, a2), (x3, a3), (x4, a4)) = (
        frame(&world, b[0]),
        frame(&world, b[1]),
        frame(&world, b[2]),
        frame(&world, b[3]),
        frame(&world, b[4]),
    );
    let mut soft = DistanceJointDef::initialize(
        b[0],
        &x0,
        b[1],
        &x1,
        centres[0] + Vec2::new(0.01, 0.0),
        centres[1],
    );
    soft.frequency_hz = 5.0;
    soft.damping_ratio = 0.3;
    let axis = (centres[2] - centres[1]).normalize();
    let mut defs: Vec<JointDef> = vec![
        soft.into(),
        PrismaticJointDef::initialize(b[1], &x1, a1, b[2], &x2, a2, mid(1), axis).into(),
    ];
    if all_kinds {
        defs.push(RevoluteJointDef::initialize(b[2], &x2, a2, b[3], &x3, a3, mid(2)).into());
        defs.push(WeldJointDef::initialize(b[3], &x3, a3, b[4], &x4, a4, mid(3)).into());
    } else {
        defs.push(
            DistanceJointDef::initialize(b[2], &x2, b[3], &x3, centres[2], centres[3]).into(),
        );
        defs.push(
            DistanceJointDef::initialize(
                b[3],
                &x3,
                b[4],
                &x4,
                centres[3] + Vec2::new(0.0, 0.01),
                centres[4],
            )
            .into(),
        );
    }
    for d in &defs {
        world.create_joint(d).unwrap();
    }
    (world, bodies)
}

/// Steps a free chain, checking that no shapes touch so that only the joints act.
fn step_untouched(world: &mut World, position_iterations: u32) {
    world.step(DT, 8, position_iterations).unwrap();
    assert!(
        world.contacts().all(|c| !c.touching),
        "chain bodies touched"
    );
}

fn linear_momentum(world: &World, bodies: &[BodyHandle]) -> Vec2 {
    bodies
        .iter()
        .map(|&h| world.body(h).mass() * world.body(h).linear_velocity())
        .sum()
}

/// Angular momentum about the world origin, kg m²/s, and its scale Σ(I|ω| + m|c||v|).
fn angular_momentum(world: &World, bodies: &[BodyHandle]) -> (f32, f32) {
    bodies.iter().fold((0.0, 0.0), |(l, s), &h| {
        let b = world.body(h);
        let (c, v, w, m, i) = (
            b.world_center(),
            b.linear_velocity(),
            b.angular_velocity(),
            b.mass(),
            b.inertia_about_center(),
        );
        (
            l + i * w + m * (c.x * v.y - c.y * v.x),
            s + i * w.abs() + m * c.length() * v.length(),
        )
    })
}

#[test]
fn jointed_free_bodies_conserve_linear_momentum() {
    let (mut world, bodies) = free_chain(true);
    let p0 = linear_momentum(&world, &bodies);
    let scale: f32 = bodies
        .iter()
        .map(|&h| world.body(h).mass() * world.body(h).linear_velocity().length())
        .sum();
    for _ in 0..2000 {
        step_untouched(&mut world, 3);
    }
    // Impulses act equal and opposite (−m_A⁻¹P on A, +m_B⁻¹P on B); momentum changes only by
    // the rounding of m (m⁻¹ P): ~6e-8 relative per application, 2000 steps × 4 joints × up to
    // 9 applications → random walk ≈ 2e-5 of the momentum scale; 5e-5 allowed.
    let drift = (linear_momentum(&world, &bodies) - p0).length();
    assert!(
        drift < 5e-5 * scale,
        "linear momentum drifted by {drift} (scale {scale})"
    );
}

#[test]
fn jointed_free_bodies_conserve_angular_momentum_about_a_fixed_point() {
    // Distance and prismatic impulses act at a single point on their line for both bodies,
    // and drift (c += h v) leaves Σ c × m v unchanged, so without position correction the
    // angular momentum about the origin changes only by f32 rounding (same budget as above).
    let (mut world, bodies) = free_chain(false);
    let (l0, scale) = angular_momentum(&world, &bodies);
    for _ in 0..2000 {
        step_untouched(&mut world, 0);
    }
    let drift = (angular_momentum(&world, &bodies).0 - l0).abs();
    assert!(
        drift < 5e-5 * scale,
        "angular momentum drifted by {drift} (scale {scale})"
    );

    // With position iterations and every joint kind, the corrections move centres but not
    // velocities; Σ c × m v then shifts at second order, ≲ t h ω_max²/2 = 4e-3 of the scale.
    let (mut world, bodies) = free_chain(true);
    let (l0, scale) = angular_momentum(&world, &bodies);
    for _ in 0..2000 {
        step_untouched(&mut world, 3);
    }
    let drift = (angular_momentum(&world, &bodies).0 - l0).abs();
    assert!(
        drift < 4e-3 * scale,
        "angular momentum drifted by {drift} (scale {scale})"
    );
}

/// A disc of radius 0.5 m and 1 kg (I = 0.125 kg m²) pinned at its centre to the ground, with
/// a motor of target speed 3 rad/s and 5 N m.
fn motor_world() -> (World, BodyHandle, JointHandle) {
    let mut world = World::new(Vec2::ZERO);
    let ground = world.create_body(&BodyDef::fixed(Vec2::ZERO)).unwrap();
    let disc = world
        .create_body(&BodyDef {
            allow_sleep: false,
            ..BodyDef::dynamic(Vec2::new(0.3, 0.2))
        })
        .unwrap();
    let shape = CircleShape::new(Vec2::ZERO, 0.5).unwrap();
    let density = 1.0 / (std::f32::consts::PI * 0.25);
    world
        .create_fixture(disc, &FixtureDef::new(shape).with_density(density))
        .unwrap();
    let mut def = RevoluteJointDef::new(ground, disc);
    def.local_anchor_a = Vec2::new(0.3, 0.2);
    def.enable_motor = true;
    def.motor_speed = 3.0;
    def.max_motor_torque = 5.0;
    let j = world.create_joint(&def.into()).unwrap();
    (world, disc, j)
}

#[test]
fn revolute_motor_reaches_its_speed_under_load_and_respects_its_torque() {
    let (mut world, disc, j) = motor_world();
    let inertia = world.body(disc).inertia_about_center();
    let load = -2.0;
    let mut t_reach = None;
    for n in 1..=1000 {
        world.apply_torque(disc, load, true).unwrap();
        world.step(DT, 8, 3).unwrap();
        let torque = world.joint(j).as_revolute().unwrap().motor_torque(1.0 / DT);
        // Clamped to ±h τ_max per step: never beyond 5 N m (up to the rounding of h τ / h).
        assert!(
            torque.abs() <= 5.0 * (1.0 + 1e-6),
            "step {n}: torque {torque}"
        );
        if t_reach.is_none() && world.body(disc).angular_velocity() >= 3.0 - 1e-4 {
            t_reach = Some(n as f32 * DT);
        }
    }
    // Net (5 − 2) N m accelerates to 3 rad/s in 3 I / 3 s; then the motor holds the load.
    let expected = 3.0 * inertia / (5.0 + load);
    let t = t_reach.expect("motor never reached its speed");
    assert!(
        (t - expected).abs() <= 2.0 * DT,
        "reached speed at {t} s, expected {expected} s"
    );
    assert!((world.body(disc).angular_velocity() - 3.0).abs() < 1e-5);
    let torque = world.joint(j).as_revolute().unwrap().motor_torque(1.0 / DT);
    assert!((torque + load).abs() < 1e-3, "holding torque {torque}");

    // A load beyond the motor's torque wins: −(8 − 5)/I of angular acceleration.
    let w0 = world.body(disc).angular_velocity();
    for _ in 0..500 {
        world.apply_torque(disc, -8.0, true).unwrap();
        world.step(DT, 8, 3).unwrap();
    }
    let w = world.body(disc).angular_velocity();
    let expected = w0 - 3.0 / inertia * 0.5;
    assert!(
        (w - expected).abs() < 1e-3,
        "overloaded motor: w {w}, expected {expected}"
    );
}

#[test]
fn prismatic_block_slides_frictionlessly_down_an_incline() {
    let mut world = World::new(Vec2::new(0.0, -10.0));
    let ground = world.create_body(&BodyDef::fixed(Vec2::ZERO)).unwrap();
    let start = Vec2::new(0.5, 0.3);
    let axis = Vec2::new(30f32.to_radians().cos(), 30f32.to_radians().sin());
    let v0 = 1.5;
    let block = world
        .create_body(&BodyDef {
            linear_velocity: v0 * axis,
            ..BodyDef::dynamic(start)
        })
        .unwrap();
    let square = PolygonShape::new_box(0.1, 0.1).unwrap();
    world
        .create_fixture(block, &FixtureDef::new(square).with_density(50.0))
        .unwrap();
    let (g, b) = (world.body(ground), world.body(block));
    let def = PrismaticJointDef::initialize(
        ground,
        &g.transform(),
        g.angle(),
        block,
        &b.transform(),
        b.angle(),
        start,
        axis,
    );
    world.create_joint(&def.into()).unwrap();
    let perp = Vec2::new(-axis.y, axis.x);
    let a = 10.0 * 0.5;
    for n in 1..=1000 {
        world.step(DT, 8, 3).unwrap();
        let b = world.body(block);
        let (nf, h) = (n as f32, DT);
        // Symplectic Euler (v then x): s_n = n h v0 − a h² n(n+1)/2, a = g sin 30°.
        let expected = nf * h * v0 - a * h * h * nf * (nf + 1.0) / 2.0;
        let offset = b.world_center() - start;
        // 1000 steps of O(1e-3 m) increments near 1 m: ~1e-6 m of f32 rounding; 1e-5 allowed.
        assert!(
            (offset.dot(axis) - expected).abs() < 1e-5,
            "step {n}: along {}",
            offset.dot(axis)
        );
        assert!(
            offset.dot(perp).abs() < 1e-5,
            "step {n}: left the axis by {}",
            offset.dot(perp)
        );
        assert!(b.angle().abs() < 1e-6, "step {n}: turned to {}", b.angle());
    }
}

#[test]
fn rest_length_changed_every_step_drives_the_spring_as_its_discrete_dynamics_predict() {
    // The swimmers set each distance joint's rest length every step through joint_mut. Two
    // 1 kg discs (reduced mass 0.5 kg) on a 10 Hz, ζ = 0.5 spring with rest length
    // r_n = 2 + 0.2 sin(2π 3 t_n): the separation must follow the backward-Euler recurrence of
    // the soft joint with the rest length read at step n.
    let mut world = World::new(Vec2::ZERO);
    let mut disc = |x: f32| {
        let h = world
            .create_body(&BodyDef {
                allow_sleep: false,
                ..BodyDef::dynamic(Vec2::new(x, 0.0))
            })
            .unwrap();
        let shape = CircleShape::new(Vec2::ZERO, 0.05).unwrap();
        let density = 1.0 / (std::f32::consts::PI * 0.05 * 0.05);
        world
            .create_fixture(h, &FixtureDef::new(shape).with_density(density))
            .unwrap();
        h
    };
    let (a, b) = (disc(0.0), disc(2.0));
    let mut def = DistanceJointDef::new(a, b);
    def.length = 2.0;
    def.frequency_hz = 10.0;
    def.damping_ratio = 0.5;
    let j = world.create_joint(&def.into()).unwrap();

    let (ma, mb) = (world.body(a).mass() as f64, world.body(b).mass() as f64);
    let k_inv = 1.0 / ma + 1.0 / mb;
    let m = 1.0 / k_inv;
    let (h, omega) = (DT as f64, 2.0 * std::f64::consts::PI * 10.0);
    let (c, k) = (2.0 * m * 0.5 * omega, m * omega * omega);
    let gamma = 1.0 / (h * (c + h * k));
    let (mut s, mut u) = (2.0f64, 0.0f64);
    let mut worst = 0.0f64;
    for n in 0..2000 {
        let rest = 2.0 + 0.2 * (2.0 * std::f32::consts::PI * 3.0 * n as f32 * DT).sin();
        world
            .joint_mut(j)
            .as_distance_mut()
            .unwrap()
            .set_length(rest)
            .unwrap();
        world.step(DT, 8, 3).unwrap();
        let lambda = -(u + (s - rest as f64) * h * k * gamma) / (k_inv + gamma);
        u += k_inv * lambda;
        s += h * u;
        let ours = (world.body(b).position() - world.body(a).position()).length() as f64;
        worst = worst.max((ours - s).abs());
    }
    // f32 positions near 1–2 m round at ~1.2e-7 m per step and the damped oscillator forgets
    // errors within ~1/(ζω) = 32 ms; 5e-6 m is ~20 ulps.
    assert!(
        worst < 5e-6,
        "separation strayed {worst:e} m from the recurrence"
    );
}
