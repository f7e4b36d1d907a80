//! The World with joints against liquidfun 1.1.0's reference traces (tests/data/liquidfun/README.md): the four
//! distance-spring runs and the two pendulum runs, step by step, plus the pendulum period
//! against the exact large-amplitude analytic period.
//!
//! The reference values are f32 printed with `%.9g`, which round-trips: a value that parses back
//! equal to ours is bit-identical. shoal performs the same f32 operations in the same order as
//! Box2D 2.3.0, so we expect (and check) bit-identical traces; the asserted tolerance is a few
//! ulps (2e-7 relative, at least 1e-9 absolute), leaving room only for a libm that rounds
//! sin/cos differently from glibc's.

mod common;

use common::read_trace;
use glam::Vec2;
use shoal_rigid::body::BodyDef;
use shoal_rigid::fixture::FixtureDef;
use shoal_rigid::joints::{DistanceJointDef, JointDef, RevoluteJointDef};
use shoal_rigid::world::World;
use shoal_rigid::{BodyHandle, CircleShape, PolygonShape};

const DT: f32 = 0.001;

/// |ours − theirs| within a few ulps of the reference value.
fn close(ours: f32, theirs: f64) -> bool {
    ((ours as f64) - theirs).abs() <= (2e-7 * theirs.abs()).max(1e-9)
}

/// As liquidfun's reference trace (tests/data/liquidfun/README.md): two dynamic circles r = 0.005 m of density 1/(π r²) (1 kg as liquidfun
/// computes it), at (0,0) and (2.5,0); distance joint at the centres, length 2 m,
/// `frequency_hz`, damping ratio 1; no gravity.
fn spring_world(frequency_hz: f32) -> (World, BodyHandle, BodyHandle) {
    let mut world = World::new(Vec2::ZERO);
    let circle = CircleShape::new(Vec2::ZERO, 0.005).unwrap();
    let body = |world: &mut World, x: f32| {
        let h = world
            .create_body(&BodyDef::dynamic(Vec2::new(x, 0.0)))
            .unwrap();
        world
            .create_fixture(h, &FixtureDef::new(circle).with_density(12732.3955))
            .unwrap();
        h
    };
    let a = body(&mut world, 0.0);
    let b = body(&mut world, 2.5);
    let mut def = DistanceJointDef::initialize(
        a,
        &world.body(a).transform(),
        b,
        &world.body(b).transform(),
        world.body(a).world_center(),
        world.body(b).world_center(),
    );
    def.length = 2.0;
    def.frequency_hz = frequency_hz;
    def.damping_ratio = 1.0;
    world.create_joint(&JointDef::Distance(def)).unwrap();
    (world, a, b)
}

#[test]
fn distance_springs_match_liquidfun_step_by_step() {
    for (file, hz, (vi, pi)) in [
        ("trace_spring_100hz_8x3.csv", 100.0, (8, 3)),
        ("trace_spring_100hz_1x1.csv", 100.0, (1, 1)),
        ("trace_spring_10hz_8x3.csv", 10.0, (8, 3)),
        ("trace_spring_10hz_1x1.csv", 10.0, (1, 1)),
    ] {
        let t = read_trace(file);
        let cols = ["separation", "xA", "xB", "vxA", "vxB"].map(|c| t.col(c));
        let (mut world, a, b) = spring_world(hz);
        let (mut exact, mut total) = (0, 0);
        for (k, row) in t.rows.iter().enumerate() {
            assert_eq!(row[t.col("step")] as usize, k);
            let (ba, bb) = (world.body(a), world.body(b));
            let ours = [
                (bb.position() - ba.position()).length(),
                ba.position().x,
                bb.position().x,
                ba.linear_velocity().x,
                bb.linear_velocity().x,
            ];
            for (&o, &c) in ours.iter().zip(&cols) {
                assert!(
                    close(o, row[c]),
                    "{file} step {k} {}: {o} vs {}",
                    t.columns[c],
                    row[c]
                );
                exact += usize::from(o == row[c] as f32);
                total += 1;
            }
            world.step(DT, vi, pi).unwrap();
        }
        // Bit-identical in practice (see the module docs).
        assert_eq!(exact, total, "{file}: {exact}/{total} values bit-identical");
    }
}

#[test]
fn spring_runs_with_8_and_1_iterations_agree() {
    // One soft row is solved exactly by its first Gauss–Seidel iteration, so extra iterations
    // add only rounding-size impulses: separations agree to the reference's 9 digits.
    for hz in [100.0, 10.0] {
        let (mut w8, a8, b8) = spring_world(hz);
        let (mut w1, a1, b1) = spring_world(hz);
        for _ in 0..300 {
            w8.step(DT, 8, 3).unwrap();
            w1.step(DT, 1, 1).unwrap();
            let s8 = (w8.body(b8).position() - w8.body(a8).position()).length();
            let s1 = (w1.body(b1).position() - w1.body(a1).position()).length();
            assert!((s8 - s1).abs() <= 2.4e-7, "{hz} Hz: {s8} vs {s1}");
        }
    }
}

/// As liquidfun's reference trace (tests/data/liquidfun/README.md): static ground at the origin; a `SetAsBox(0.1, 0.1)` bob of density 1 centred at
/// (1,0); `b2RevoluteJointDef::Initialize(ground, bob, (0,0))`; gravity (0,−10).
fn pendulum_world() -> (World, BodyHandle) {
    let mut world = World::new(Vec2::new(0.0, -10.0));
    let ground = world.create_body(&BodyDef::fixed(Vec2::ZERO)).unwrap();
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
    world.create_joint(&JointDef::Revolute(def)).unwrap();
    (world, bob)
}

fn swing_angle(world: &World, bob: BodyHandle) -> f32 {
    let p = world.body(bob).position();
    p.x.atan2(-p.y)
}

#[test]
fn pendulums_match_liquidfun_step_by_step() {
    for (file, (vi, pi)) in [
        ("trace_pendulum.csv", (8, 3)),
        ("trace_pendulum_1x1.csv", (1, 1)),
    ] {
        let t = read_trace(file);
        let cols = ["body_angle", "angular_velocity", "swing_angle", "x", "y"].map(|c| t.col(c));
        let (mut world, bob) = pendulum_world();
        let (mut exact, mut total) = (0, 0);
        for (k, row) in t.rows.iter().enumerate() {
            assert_eq!(row[t.col("step")] as usize, k);
            let b = world.body(bob);
            let ours = [
                b.angle(),
                b.angular_velocity(),
                swing_angle(&world, bob),
                b.position().x,
                b.position().y,
            ];
            for (&o, &c) in ours.iter().zip(&cols) {
                assert!(
                    close(o, row[c]),
                    "{file} step {k} {}: {o} vs {}",
                    t.columns[c],
                    row[c]
                );
                exact += usize::from(o == row[c] as f32);
                total += 1;
            }
            world.step(DT, vi, pi).unwrap();
        }
        assert_eq!(exact, total, "{file}: {exact}/{total} values bit-identical");
    }
}

/// Complete elliptic integral of the first kind K(k), by the arithmetic–geometric mean.
fn elliptic_k(k: f64) -> f64 {
    let (mut a, mut g) = (1.0f64, (1.0 - k * k).sqrt());
    while (a - g).abs() > 1e-15 {
        (a, g) = (0.5 * (a + g), (a * g).sqrt());
    }
    std::f64::consts::PI / (2.0 * a)
}

#[test]
fn pendulum_period_matches_the_exact_large_amplitude_period() {
    // Released from rest at 90° the small-angle period 2π√(I/(m g L)) is 15 % short; the exact
    // period of a physical pendulum is T(θ0) = 4 √(I_pivot/(m g L)) K(sin(θ0/2)).
    let (mut world, bob) = pendulum_world();
    let b = world.body(bob);
    let (m, i_c) = (b.mass() as f64, b.inertia_about_center() as f64);
    let i_over_mgl = (i_c + m * 1.0) / (m * 10.0 * 1.0);
    let period = |theta0: f64| 4.0 * i_over_mgl.sqrt() * elliptic_k((0.5 * theta0).sin());

    let (mut crossings, mut amplitudes) = (Vec::new(), vec![std::f64::consts::FRAC_PI_2]);
    let (mut prev, mut peak) = (swing_angle(&world, bob) as f64, 0.0f64);
    for n in 1..=4000 {
        world.step(DT, 8, 3).unwrap();
        let s = swing_angle(&world, bob) as f64;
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
    // First bottom crossing at T(90°)/4 = 0.58826 s (reference: between steps 588 and 589).
    // The velocity projection and position correction dissipate a little energy (amplitude
    // −0.004 rad per quarter swing, dlnT/dθ ≈ 0.4 /rad), < 0.1 % on T/4.
    let quarter = period(std::f64::consts::FRAC_PI_2) / 4.0;
    assert!(
        (crossings[0] - quarter).abs() < 1e-3 * quarter,
        "T/4 {} vs {quarter}",
        crossings[0]
    );
    // Each later half swing lasts half the exact period at the amplitude it reached (its
    // turning point, midway in time). 1e-4 covers sampling the turning point once per step
    // (≤ 5e-6 rad) and the integrator's O(h²) phase error; measured ~1e-6.
    for k in 1..crossings.len() {
        let (half, expected) = (crossings[k] - crossings[k - 1], 0.5 * period(amplitudes[k]));
        assert!(
            (half - expected).abs() < 1e-4 * expected,
            "half swing {k}: {half} s vs {expected} s at amplitude {} rad",
            amplitudes[k]
        );
    }
}
