//! Revolute joint: liquidfun's pendulum traces, the large-amplitude period, anchors held
//! together, the motor under load and at its torque limit, and angle limits.

use glam::Vec2;

use super::tests_support::{dynamic, fixed, joint, read_trace, step};
use super::RevoluteJointDef;
use crate::body::BodyDef;
use crate::fixture::FixtureDef;
use crate::handle::{BodyHandle, JointHandle};
use crate::settings::{ANGULAR_SLOP, LINEAR_SLOP};
use crate::shape::PolygonShape;
use crate::world::World;

const DT: f32 = 0.001;

/// The reference pendulum: static ground at the origin, a 0.2 m square bob of density 1 centred
/// at (1, 0), pinned at the origin; gravity (0, −10).
fn pendulum() -> (World, BodyHandle, JointHandle) {
    let mut world = World::new(Vec2::new(0.0, -10.0));
    let ground = fixed(&mut world, Vec2::ZERO);
    let bob = world
        .create_body(&BodyDef::dynamic(Vec2::new(1.0, 0.0)))
        .unwrap();
    let square = PolygonShape::new_box(0.1, 0.1).unwrap();
    world
        .create_fixture(bob, &FixtureDef::new(square).with_density(1.0))
        .unwrap();
    let (g, b) = (world.body(ground), world.body(bob));
    let def = RevoluteJointDef::initialize(
        ground,
        &g.transform(),
        g.angle(),
        bob,
        &b.transform(),
        b.angle(),
        Vec2::ZERO,
    );
    let j = joint(&mut world, def);
    (world, bob, j)
}

#[test]
fn world_reproduces_liquidfun_pendulum_traces() {
    for (file, iters) in [
        ("trace_pendulum.csv", (8, 3)),
        ("trace_pendulum_1x1.csv", (1, 1)),
    ] {
        let (cols, rows) = read_trace(file);
        assert_eq!(
            cols,
            [
                "step",
                "body_angle",
                "angular_velocity",
                "swing_angle",
                "x",
                "y"
            ]
        );
        let (mut world, bob, _) = pendulum();
        let (mut mismatches, mut worst_swing) = (0, 0.0f64);
        for row in &rows {
            let b = world.body(bob);
            let p = b.position();
            for (ours, theirs) in [
                (b.angle(), row[1]),
                (b.angular_velocity(), row[2]),
                (p.x, row[4]),
                (p.y, row[5]),
            ] {
                // `%.9g` round-trips f32: bit-identical values parse back equal.
                mismatches += usize::from(ours != theirs as f32);
            }
            let swing = (p.x as f64).atan2(-p.y as f64);
            worst_swing = worst_swing.max((swing - row[3]).abs());
            step(&mut world, DT, iters.0, iters.1);
        }
        // Same f32 operations in the same order as Box2D, and the same libm sin/cos: the
        // 1001 steps come out bit-identical.
        assert_eq!(mismatches, 0, "{file}: values differ from liquidfun");
        // The trace's swing angle was taken in f32 from the f32 position: <= 1 ulp of π/2.
        assert!(
            worst_swing < 2.4e-7,
            "{file}: swing angle off by {worst_swing:e}"
        );
    }
}

/// Complete elliptic integral of the first kind K(k) by the arithmetic–geometric mean.
fn elliptic_k(k: f64) -> f64 {
    let (mut a, mut g) = (1.0, (1.0 - k * k).sqrt());
    while (a - g).abs() > 1e-15 {
        (a, g) = (0.5 * (a + g), (a * g).sqrt());
    }
    std::f64::consts::PI / (2.0 * a)
}

/// Period of a physical pendulum of pivot inertia over `m g L` ratio `i_over_mgl` (s²) at
/// amplitude `theta0`: `4 √(I/(m g L)) K(sin(θ0/2))`, exact for any amplitude.
fn pendulum_period(i_over_mgl: f64, theta0: f64) -> f64 {
    4.0 * i_over_mgl.sqrt() * elliptic_k((0.5 * theta0).sin())
}

#[test]
fn pendulum_period_matches_the_large_amplitude_analytic_period() {
    let (mut world, bob, _) = pendulum();
    let b = world.body(bob);
    // Released from rest at 90°: the small-angle 2π√(I/mgL) would be 15 % short, so the
    // complete elliptic integral it is. I about the pin = I_c + m L², L = 1 m, g = 10 m/s².
    let (m, i_c) = (b.mass() as f64, b.inertia_about_center() as f64);
    let i_over_mgl = (i_c + m) / (m * 10.0);
    let swing = |world: &World| {
        let p = world.body(bob).world_center();
        (p.x as f64).atan2(-p.y as f64)
    };

    // Zero crossings (interpolated) and turning points (largest |swing| between crossings).
    let (mut crossings, mut amplitudes) = (Vec::new(), vec![std::f64::consts::FRAC_PI_2]);
    let (mut prev, mut peak) = (swing(&world), 0.0f64);
    for n in 1..=4000 {
        step(&mut world, DT, 8, 3);
        let s = swing(&world);
        if prev.signum() != s.signum() {
            crossings.push(DT as f64 * ((n - 1) as f64 + prev / (prev - s)));
            if crossings.len() > 1 {
                amplitudes.push(peak);
            }
            peak = 0.0;
        }
        peak = peak.max(s.abs());
        prev = s;
    }
    assert!(crossings.len() >= 3, "crossings {crossings:?}");

    // The first quarter swing, from the exact release amplitude: the bottom is reached at
    // T/4. Box2D's velocity projection and position correction dissipate a little energy
    // (the amplitude drops by ~0.004 rad per quarter swing); with dlnT/dθ ≈ 0.4 /rad that
    // shifts T/4 by < 0.1 % (measured 0.036 %: 0.58805 s vs 0.58826 s).
    let quarter = pendulum_period(i_over_mgl, std::f64::consts::FRAC_PI_2) / 4.0;
    assert!(
        (crossings[0] - quarter).abs() < 1e-3 * quarter,
        "T/4 {} vs {quarter}",
        crossings[0]
    );

    // Later half swings have lost amplitude (0.0077 rad per half swing); each must last half
    // the analytic period at the amplitude it actually reached (its turning point, midway in
    // time, so the loss averages out). Measured agreement ~1e-6; 1e-4 allows for sampling the
    // turning point once per step (≤ ½ θ'' h² = 5e-6 rad, dlnT/dθ ≈ 0.4 /rad at 90°) and for
    // the O(h²) phase error of the integrator.
    for k in 1..crossings.len() {
        let half = crossings[k] - crossings[k - 1];
        let expected = 0.5 * pendulum_period(i_over_mgl, amplitudes[k]);
        assert!(
            (half - expected).abs() < 1e-4 * expected,
            "half swing {k}: {half} s vs {expected} s at amplitude {}",
            amplitudes[k]
        );
    }
}

#[test]
fn double_pendulum_keeps_its_anchors_together() {
    let mut world = World::new(Vec2::new(0.0, -10.0));
    let ground = fixed(&mut world, Vec2::ZERO);
    let l1 = dynamic(&mut world, Vec2::new(0.5, 0.0), 1.0, 1.0 / 12.0);
    let l2 = super::tests_support::body_with_mass(
        &mut world,
        BodyDef {
            angle: std::f32::consts::FRAC_PI_2,
            ..BodyDef::dynamic(Vec2::new(1.0, 0.5))
        },
        0.5,
        0.5 / 12.0,
    );
    let mut joints = Vec::new();
    for (a, b, anchor) in [(ground, l1, Vec2::ZERO), (l1, l2, Vec2::new(1.0, 0.0))] {
        let (ba, bb) = (world.body(a), world.body(b));
        let def = RevoluteJointDef::initialize(
            a,
            &ba.transform(),
            ba.angle(),
            b,
            &bb.transform(),
            bb.angle(),
            anchor,
        );
        joints.push(joint(&mut world, def));
    }
    let mut worst = 0.0f32;
    for _ in 0..3000 {
        step(&mut world, DT, 8, 3);
        for &h in &joints {
            let j = world.joint(h);
            let pa = world.body(j.body_a()).transform().apply(j.local_anchor_a());
            let pb = world.body(j.body_b()).transform().apply(j.local_anchor_b());
            worst = worst.max((pb - pa).length());
        }
    }
    // The point correction solves K⁻¹C in full each position iteration; what remains after a
    // step is the O(h² ω² r) drift of the next linearisation, far below the 5 mm slop that
    // Box2D accepts as "solved". A hundredth of the slop.
    assert!(worst < 0.01 * LINEAR_SLOP, "worst anchor gap {worst:e} m");
}

/// A 1 kg disc with I = 0.5 kg m² pinned at its centre to the ground, with a motor; no
/// gravity.
fn motor_world() -> (World, BodyHandle, JointHandle) {
    let mut world = World::new(Vec2::ZERO);
    let ground = fixed(&mut world, Vec2::ZERO);
    let disc = dynamic(&mut world, Vec2::new(0.3, 0.2), 1.0, 0.5);
    let mut def = RevoluteJointDef::new(ground, disc);
    def.local_anchor_a = Vec2::new(0.3, 0.2);
    def.enable_motor = true;
    def.motor_speed = 3.0;
    def.max_motor_torque = 5.0;
    let j = joint(&mut world, def);
    (world, disc, j)
}

/// One step with the constant `load` torque (N m) on the disc (forces are cleared each step).
fn loaded_step(world: &mut World, disc: BodyHandle, load: f32) {
    world.apply_torque(disc, load, true).unwrap();
    step(world, DT, 8, 3);
}

#[test]
fn motor_reaches_its_speed_against_a_load() {
    let (mut world, disc, j) = motor_world();
    // Net 5 − 2 = 3 N m on 0.5 kg m²: 6 rad/s² until 3 rad/s at t = 0.5 s.
    for _ in 0..250 {
        loaded_step(&mut world, disc, -2.0);
    }
    let motor = |world: &World| world.joint(j).as_revolute().unwrap().motor_torque(1.0 / DT);
    let w = |world: &World| world.body(disc).angular_velocity();
    // 250 steps of exactly representable increments (±0.004, ±0.01 rad/s): f32 rounding only.
    assert!((w(&world) - 1.5).abs() < 1e-4, "w {}", w(&world));
    assert!(
        (motor(&world) - 5.0).abs() < 1e-3,
        "torque {}",
        motor(&world)
    );
    for _ in 0..750 {
        loaded_step(&mut world, disc, -2.0);
    }
    // At speed the motor holds exactly the load.
    assert!((w(&world) - 3.0).abs() < 1e-5, "w {}", w(&world));
    assert!(
        (motor(&world) - 2.0).abs() < 1e-3,
        "torque {}",
        motor(&world)
    );
    // The centre stays on the pin.
    assert!((world.body(disc).world_center() - Vec2::new(0.3, 0.2)).length() < 1e-6);
}

#[test]
fn motor_never_exceeds_its_maximum_torque() {
    let (mut world, disc, j) = motor_world();
    for _ in 0..1000 {
        loaded_step(&mut world, disc, -8.0);
        let torque = world.joint(j).as_revolute().unwrap().motor_torque(1.0 / DT);
        // The accumulated impulse is clamped to ±h τ_max: |τ| <= 5 N m up to the rounding of
        // h τ_max / h.
        assert!(torque.abs() <= 5.0 * (1.0 + 1e-6), "torque {torque}");
    }
    // Overpowered: −8 + 5 = −3 N m on 0.5 kg m², −6 rad/s² for 1 s.
    let w = world.body(disc).angular_velocity();
    assert!((w + 6.0).abs() < 1e-3, "w {w}");
}

#[test]
fn angle_limits_stop_the_swing_and_carry_the_load() {
    let (mut world, bob, j) = pendulum();
    // No sleeping: see the module docs of `tests_support`.
    world.set_allow_sleeping(false);
    let lower = -0.5;
    {
        let limited = world.joint_mut(j).as_revolute_mut().unwrap();
        limited.enable_limit(true);
        limited.set_limits(lower, 0.25).unwrap();
    }
    let mut min_angle = f32::MAX;
    for _ in 0..4000 {
        step(&mut world, DT, 8, 3);
        min_angle = min_angle.min(world.body(bob).angle());
    }
    // The velocity block stops the bob in the step it reaches the limit; the position pass
    // tolerates the 2° angular slop, so the angle never passes lower − slop.
    assert!(min_angle >= lower - ANGULAR_SLOP, "min angle {min_angle}");
    let b = world.body(bob);
    let (a, w) = (b.angle(), b.angular_velocity());
    assert!((a - lower).abs() < ANGULAR_SLOP, "rest angle {a}");
    assert!(w.abs() < 1e-3, "still turning at {w} rad/s");
    // At rest on the limit the limit torque balances gravity about the pin:
    // m g L cos(θ) with L = 1 m (static balance; 0.1 % for rounding and residual motion).
    let torque = world.joint(j).reaction_torque(1.0 / DT);
    let expected = b.mass() * 10.0 * a.cos();
    assert!(
        (torque - expected).abs() < 1e-3 * expected,
        "limit torque {torque} vs {expected}"
    );
}
