//! Revolute joint: liquidfun's pendulum traces, the large-amplitude period, anchors held
//! together, the motor under load and at its torque limit, and angle limits.

use glam::Vec2;

use super::harness::{read_trace, Rig, RigBody};
use super::RevoluteJointDef;
use crate::handle::BodyHandle;
use crate::settings::{ANGULAR_SLOP, LINEAR_SLOP};
use crate::shape::{PolygonShape, Shape};

const DT: f32 = 0.001;

/// The reference pendulum: static ground at the origin, a 0.2 m square bob of density 1 centred
/// at (1, 0), pinned at the origin; gravity (0, −10).
fn pendulum() -> (Rig, BodyHandle, BodyHandle) {
    let mut rig = Rig::new(Vec2::new(0.0, -10.0));
    let ground = rig.add_body(RigBody::fixed(Vec2::ZERO));
    let square = Shape::Polygon(PolygonShape::new_box(0.1, 0.1).unwrap());
    let bob = rig.add_body(RigBody::from_shape(Vec2::new(1.0, 0.0), &square, 1.0));
    let (g, b) = (rig.body(ground), rig.body(bob));
    let def = RevoluteJointDef::initialize(
        ground,
        &g.transform(),
        g.a,
        bob,
        &b.transform(),
        b.a,
        Vec2::ZERO,
    );
    rig.add_joint(def);
    (rig, ground, bob)
}

#[test]
fn joints_only_island_reproduces_liquidfun_pendulum_traces() {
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
        let (mut rig, _, bob) = pendulum();
        let (mut mismatches, mut worst_swing) = (0, 0.0f64);
        for row in &rows {
            let b = rig.body(bob);
            let p = b.transform().p;
            for (ours, theirs) in [(b.a, row[1]), (b.w, row[2]), (p.x, row[4]), (p.y, row[5])] {
                // `%.9g` round-trips f32: bit-identical values parse back equal.
                mismatches += usize::from(ours != theirs as f32);
            }
            let swing = (p.x as f64).atan2(-p.y as f64);
            worst_swing = worst_swing.max((swing - row[3]).abs());
            rig.step(DT, iters.0, iters.1);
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
    let (mut rig, _, bob) = pendulum();
    let b = *rig.body(bob);
    // Released from rest at 90°: the small-angle 2π√(I/mgL) would be 15 % short, so the
    // complete elliptic integral it is. I about the pin = I_c + m L², L = 1 m, g = 10 m/s².
    let (m, i_c) = (b.mass() as f64, b.inertia() as f64);
    let i_over_mgl = (i_c + m) / (m * 10.0);
    let swing = |rig: &Rig| {
        let p = rig.body(bob).c;
        (p.x as f64).atan2(-p.y as f64)
    };

    // Zero crossings (interpolated) and turning points (largest |swing| between crossings).
    let (mut crossings, mut amplitudes) = (Vec::new(), vec![std::f64::consts::FRAC_PI_2]);
    let (mut prev, mut peak) = (swing(&rig), 0.0f64);
    for n in 1..=4000 {
        rig.step(DT, 8, 3);
        let s = swing(&rig);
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
    let mut rig = Rig::new(Vec2::new(0.0, -10.0));
    let ground = rig.add_body(RigBody::fixed(Vec2::ZERO));
    let l1 = rig.add_body(RigBody::dynamic(Vec2::new(0.5, 0.0), 1.0, 1.0 / 12.0));
    let l2 = rig.add_body(RigBody::dynamic(Vec2::new(1.0, 0.5), 0.5, 0.5 / 12.0));
    rig.body_mut(l2).a = std::f32::consts::FRAC_PI_2;
    for (a, b, anchor) in [(ground, l1, Vec2::ZERO), (l1, l2, Vec2::new(1.0, 0.0))] {
        let (ba, bb) = (rig.body(a), rig.body(b));
        rig.add_joint(RevoluteJointDef::initialize(
            a,
            &ba.transform(),
            ba.a,
            b,
            &bb.transform(),
            bb.a,
            anchor,
        ));
    }
    let mut worst = 0.0f32;
    for _ in 0..3000 {
        rig.step(DT, 8, 3);
        for j in &rig.joints {
            let pa = rig.body(j.body_a()).transform().apply(j.local_anchor_a());
            let pb = rig.body(j.body_b()).transform().apply(j.local_anchor_b());
            worst = worst.max((pb - pa).length());
        }
    }
    // The point correction solves K⁻¹C in full each position iteration; what remains after a
    // step is the O(h² ω² r) drift of the next linearisation, far below the 5 mm slop that
    // Box2D accepts as "solved". A hundredth of the slop.
    assert!(worst < 0.01 * LINEAR_SLOP, "worst anchor gap {worst:e} m");
}

/// A 1 kg disc with I = 0.5 kg m² pinned at its centre to the ground, with a motor.
fn motor_rig(load_torque: f32) -> (Rig, BodyHandle) {
    let mut rig = Rig::new(Vec2::ZERO);
    let ground = rig.add_body(RigBody::fixed(Vec2::ZERO));
    let disc = rig.add_body(RigBody::dynamic(Vec2::new(0.3, 0.2), 1.0, 0.5));
    rig.body_mut(disc).torque = load_torque;
    let mut def = RevoluteJointDef::new(ground, disc);
    def.local_anchor_a = Vec2::new(0.3, 0.2);
    def.enable_motor = true;
    def.motor_speed = 3.0;
    def.max_motor_torque = 5.0;
    rig.add_joint(def);
    (rig, disc)
}

#[test]
fn motor_reaches_its_speed_against_a_load() {
    let (mut rig, disc) = motor_rig(-2.0);
    // Net 5 − 2 = 3 N m on 0.5 kg m²: 6 rad/s² until 3 rad/s at t = 0.5 s.
    for _ in 0..250 {
        rig.step(DT, 8, 3);
    }
    let motor = |rig: &Rig| rig.joints[0].as_revolute().unwrap().motor_torque(1.0 / DT);
    // 250 steps of exactly representable increments (±0.004, ±0.01 rad/s): f32 rounding only.
    assert!(
        (rig.body(disc).w - 1.5).abs() < 1e-4,
        "w {}",
        rig.body(disc).w
    );
    assert!((motor(&rig) - 5.0).abs() < 1e-3, "torque {}", motor(&rig));
    for _ in 0..750 {
        rig.step(DT, 8, 3);
    }
    // At speed the motor holds exactly the load.
    assert!(
        (rig.body(disc).w - 3.0).abs() < 1e-5,
        "w {}",
        rig.body(disc).w
    );
    assert!((motor(&rig) - 2.0).abs() < 1e-3, "torque {}", motor(&rig));
    // The centre stays on the pin.
    assert!((rig.body(disc).c - Vec2::new(0.3, 0.2)).length() < 1e-6);
}

#[test]
fn motor_never_exceeds_its_maximum_torque() {
    let (mut rig, disc) = motor_rig(-8.0);
    for _ in 0..1000 {
        rig.step(DT, 8, 3);
        let torque = rig.joints[0].as_revolute().unwrap().motor_torque(1.0 / DT);
        // The accumulated impulse is clamped to ±h τ_max: |τ| <= 5 N m up to the rounding of
        // h τ_max / h.
        assert!(torque.abs() <= 5.0 * (1.0 + 1e-6), "torque {torque}");
    }
    // Overpowered: −8 + 5 = −3 N m on 0.5 kg m², −6 rad/s² for 1 s.
    assert!(
        (rig.body(disc).w + 6.0).abs() < 1e-3,
        "w {}",
        rig.body(disc).w
    );
}

#[test]
fn angle_limits_stop_the_swing_and_carry_the_load() {
    let (mut rig, _, bob) = pendulum();
    let lower = -0.5;
    {
        let j = rig.joints[0].as_revolute_mut().unwrap();
        j.enable_limit(true);
        j.set_limits(lower, 0.25).unwrap();
    }
    let mut min_angle = f32::MAX;
    for _ in 0..4000 {
        rig.step(DT, 8, 3);
        min_angle = min_angle.min(rig.body(bob).a);
    }
    // The velocity block stops the bob in the step it reaches the limit; the position pass
    // tolerates the 2° angular slop, so the angle never passes lower − slop.
    assert!(min_angle >= lower - ANGULAR_SLOP, "min angle {min_angle}");
    let b = *rig.body(bob);
    assert!((b.a - lower).abs() < ANGULAR_SLOP, "rest angle {}", b.a);
    assert!(b.w.abs() < 1e-3, "still turning at {} rad/s", b.w);
    // At rest on the limit the limit torque balances gravity about the pin:
    // m g L cos(θ) with L = 1 m (static balance; 0.1 % for rounding and residual motion).
    let torque = rig.joints[0].reaction_torque(1.0 / DT);
    let expected = b.mass() * 10.0 * b.a.cos();
    assert!(
        (torque - expected).abs() < 1e-3 * expected,
        "limit torque {torque} vs {expected}"
    );
}
