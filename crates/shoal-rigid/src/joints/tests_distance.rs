//! Distance joint: the soft spring against its exact discrete dynamics and the continuous
//! analytic solution, liquidfun's reference traces, and the rigid rod.

use glam::Vec2;

use super::tests_support::{body_with_mass, dynamic, fixed, joint, read_trace, step};
use super::DistanceJointDef;
use crate::body::BodyDef;
use crate::fixture::FixtureDef;
use crate::handle::{BodyHandle, JointHandle};
use crate::settings::LINEAR_SLOP;
use crate::shape::CircleShape;
use crate::world::World;

const DT: f32 = 0.001;

/// Two 1 kg bodies 2.5 m apart on the x axis, anchors at the centres (so no lever arms), joined
/// by a spring of rest length 2 m: the relative motion is a 1-D oscillator of reduced mass
/// 0.5 kg. No gravity; `with` may change the joint definition before it is created.
fn spring_world_with(
    hz: f32,
    zeta: f32,
    with: impl FnOnce(&mut DistanceJointDef),
) -> (World, BodyHandle, BodyHandle, JointHandle) {
    let mut world = World::new(Vec2::ZERO);
    // The oscillation is followed until it has decayed below rounding: no sleeping (see the
    // module docs of `tests_support`).
    world.set_allow_sleeping(false);
    let a = dynamic(&mut world, Vec2::ZERO, 1.0, 1.25e-5);
    let b = dynamic(&mut world, Vec2::new(2.5, 0.0), 1.0, 1.25e-5);
    let mut def = DistanceJointDef::new(a, b);
    def.length = 2.0;
    def.frequency_hz = hz;
    def.damping_ratio = zeta;
    with(&mut def);
    let j = joint(&mut world, def);
    (world, a, b, j)
}

fn spring_world(hz: f32, zeta: f32) -> (World, BodyHandle, BodyHandle, JointHandle) {
    spring_world_with(hz, zeta, |_| {})
}

/// Separation of the two centres of mass, m.
fn separation(world: &World, a: BodyHandle, b: BodyHandle) -> f32 {
    (world.body(b).world_center() - world.body(a).world_center()).length()
}

/// Separation errors `x_n = |c_B − c_A| − 2` before step 0..=steps.
fn simulate(hz: f32, zeta: f32, steps: usize, iterations: (u32, u32)) -> Vec<f64> {
    let (mut world, a, b, _) = spring_world(hz, zeta);
    let mut xs = Vec::with_capacity(steps + 1);
    for _ in 0..=steps {
        xs.push((separation(&world, a, b) - 2.0) as f64);
        step(&mut world, DT, iterations.0, iterations.1);
    }
    xs
}

/// What the soft joint computes, in f64: per step `λ = −(u + bias)/(K + γ)`, `u += K λ`,
/// `x += h u` with `γ = 1/(h (c + h k))`, `bias = x h k γ`, `K = 2 /kg`. This is backward
/// Euler on `m ẍ = −c ẋ − k x` (one Gauss–Seidel row is solved exactly in one iteration).
fn discrete_spring(hz: f64, zeta: f64, x0: f64, steps: usize) -> Vec<f64> {
    let (k_inv, h) = (2.0, DT as f64);
    let m = 1.0 / k_inv;
    let omega = 2.0 * std::f64::consts::PI * hz;
    let (c, k) = (2.0 * m * zeta * omega, m * omega * omega);
    let gamma = 1.0 / (h * (c + h * k));
    let (mut x, mut u) = (x0, 0.0);
    let mut xs = vec![x];
    for _ in 0..steps {
        let bias = x * h * k * gamma;
        let lambda = -(u + bias) / (k_inv + gamma);
        u += k_inv * lambda;
        x += h * u;
        xs.push(x);
    }
    xs
}

/// Backward Euler's per-step eigenvalue `z = 1/(1 − λh)` for the continuous root
/// `λ = ω(−ζ + i√(1−ζ²))` (ζ ≤ 1), as (re, im).
fn backward_euler_root(hz: f64, zeta: f64) -> (f64, f64) {
    let wh = 2.0 * std::f64::consts::PI * hz * DT as f64;
    let (lr, li) = (-zeta * wh, wh * (1.0 - zeta * zeta).max(0.0).sqrt());
    // 1/(1 − λh) = (1 − lr + i li)/|1 − λh|².
    let (dr, di) = (1.0 - lr, -li);
    let n = dr * dr + di * di;
    (dr / n, -di / n)
}

/// The exact continuous per-step factor `e^{λh}`, as (re, im).
fn continuous_root(hz: f64, zeta: f64) -> (f64, f64) {
    let wh = 2.0 * std::f64::consts::PI * hz * DT as f64;
    let (lr, li) = (-zeta * wh, wh * (1.0 - zeta * zeta).max(0.0).sqrt());
    (lr.exp() * li.cos(), lr.exp() * li.sin())
}

/// Least-squares fit of `x_{n+2} = T x_{n+1} − Δ x_n` (any 2nd-order linear recurrence) over
/// the samples with |x| above `floor`; returns (T, Δ).
fn fit_recurrence(xs: &[f64], floor: f64) -> (f64, f64) {
    let (mut s11, mut s12, mut s22, mut r1, mut r2) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for w in xs.windows(3) {
        if w[0].abs().max(w[1].abs()) < floor {
            continue;
        }
        let (p, q, y) = (w[1], -w[0], w[2]);
        s11 += p * p;
        s12 += p * q;
        s22 += q * q;
        r1 += p * y;
        r2 += q * y;
    }
    let det = s11 * s22 - s12 * s12;
    ((s22 * r1 - s12 * r2) / det, (s11 * r2 - s12 * r1) / det)
}

const CASES: [(f32, f32); 4] = [(100.0, 1.0), (100.0, 0.1), (10.0, 1.0), (10.0, 0.1)];

#[test]
fn soft_spring_follows_its_discrete_dynamics_step_by_step() {
    for (hz, zeta) in CASES {
        let sim = simulate(hz, zeta, 300, (8, 3));
        let exact = discrete_spring(hz as f64, zeta as f64, 0.5, 300);
        let worst = sim
            .iter()
            .zip(&exact)
            .map(|(s, e)| (s - e).abs())
            .fold(0.0, f64::max);
        eprintln!("{hz} Hz zeta {zeta}: worst step deviation {worst:e}");
        // Positions near 2 m carry 2.4e-7 m of f32 rounding each step; the oscillator is
        // contractive, so the error stays a few tens of ulps at most (about 1 ulp of the
        // step-0 value per time constant). 5e-6 m = 20 ulps.
        assert!(
            worst < 5e-6,
            "{hz} Hz, zeta {zeta}: worst deviation {worst:e} m"
        );
    }
}

#[test]
fn soft_spring_frequency_and_decay_match_backward_euler_and_the_analytic_solution() {
    for (hz, zeta) in CASES {
        let sim = simulate(hz, zeta, 1000, (1, 1));
        // Samples well above the 2.4e-7 m rounding of the separation.
        let (t, delta) = fit_recurrence(&sim, 1e-4);
        let (zr, zi) = backward_euler_root(hz as f64, zeta as f64);
        let (t_d, delta_d) = (2.0 * zr, zr * zr + zi * zi);
        // Fit from f32 samples whose relative rounding is <= 2.4e-7/1e-4 = 2.4e-3 at the
        // smallest and ~1e-6 for most: T and Δ come out to ~1e-5.
        assert!((t - t_d).abs() < 1e-4, "{hz} Hz {zeta}: T {t} vs {t_d}");
        assert!(
            (delta - delta_d).abs() < 1e-4,
            "{hz} Hz {zeta}: Δ {delta} vs {delta_d}"
        );

        // Decay rate and frequency per second, from the discrete root.
        let h = DT as f64;
        let sigma_d = -0.5 * delta_d.ln() / h;
        let omega = 2.0 * std::f64::consts::PI * hz as f64;
        let sigma_c = zeta as f64 * omega;
        // Backward Euler: |z|² = 1/(1 + 2ζωh + ω²h²), so σ_d = ln(1 + 2ζωh + ω²h²)/(2h),
        // not ζω: at 100 Hz 209.5/s instead of 62.8/s for ζ = 0.1 (numerical damping) and
        // 487.9/s instead of 628.3/s for ζ = 1. Check the measured decay is the discrete one.
        let sigma_fit = -0.5 * delta.ln() / h;
        assert!(
            (sigma_fit - sigma_d).abs() < 0.01 * sigma_d,
            "{hz} Hz {zeta}: σ {sigma_fit} vs {sigma_d} (continuous {sigma_c})"
        );
        eprintln!("{hz} Hz zeta {zeta}: sigma fit {sigma_fit:.4} discrete {sigma_d:.4} continuous {sigma_c:.4}; T {t:.7} vs {t_d:.7}, delta {delta:.7} vs {delta_d:.7}");

        // Against the continuous solution: z = 1/(1 − λh) differs from e^{λh} by
        // Σ_{n≥2} (λh)^n (1 − 1/n!), bounded by |λh|²/(1 − |λh|) with |λh| = ωh.
        let (cr, ci) = continuous_root(hz as f64, zeta as f64);
        let wh = omega * h;
        let gap = ((zr - cr).powi(2) + (zi - ci).powi(2)).sqrt();
        assert!(
            gap <= wh * wh / (1.0 - wh),
            "{hz} Hz {zeta}: |z_d − z_c| = {gap}"
        );
        if zeta < 1.0 {
            // Frequency: arg z / h against ω√(1 − ζ²).
            let omega_fit = (0.25 * (4.0 * delta - t * t)).sqrt().atan2(0.5 * t) / h;
            let omega_d = zi.atan2(zr) / h;
            let omega_c = omega * (1.0 - (zeta as f64).powi(2)).sqrt();
            assert!(
                (omega_fit - omega_d).abs() < 0.01 * omega_d,
                "{hz} Hz {zeta}: ω {omega_fit} vs {omega_d}"
            );
            // arg z_d = atan(ωh√(1−ζ²)/(1 + ζωh)) against ωh√(1−ζ²): since
            // atan t ≥ t − t³/3 and 1/(1 + a) ≥ 1 − a, the relative lag is at most
            // ζωh + (ωh)²/3 (0.76 % at 10 Hz, 19 % at 100 Hz; measured 0.75 % and 15 %).
            let shift = (omega_d - omega_c).abs() / omega_c;
            eprintln!("  omega fit {omega_fit:.4} discrete {omega_d:.4} continuous {omega_c:.4}");
            let bound = zeta as f64 * wh + wh * wh / 3.0;
            assert!(
                shift <= bound,
                "{hz} Hz {zeta}: frequency shift {shift} > {bound}"
            );
        }
    }
}

#[test]
fn critically_damped_spring_does_not_overshoot() {
    for hz in [100.0, 10.0] {
        let sim = simulate(hz, 1.0, 1000, (8, 3));
        // Backward Euler keeps the double root real and positive (T² = 4Δ), so the error keeps
        // its sign; rounding (2.4e-7 m) may flip it only once it is that small.
        assert!(sim.iter().all(|&x| x > -1e-6), "{hz} Hz overshoots");
        assert!(sim.last().unwrap().abs() < 1e-5, "{hz} Hz has not settled");
    }
}

/// The reference set-up: circles r = 0.005 m at density 1/(π r²) (mass 1 kg as liquidfun
/// computes it), at (0,0) and (2.5,0), rest length 2 m, dt 1 ms, no gravity.
fn trace_world(hz: f32) -> (World, BodyHandle, BodyHandle) {
    let circle = CircleShape::new(Vec2::ZERO, 0.005).unwrap();
    let density = 12732.3955;
    let mut world = World::new(Vec2::ZERO);
    let mut body = |x: f32| {
        let h = world
            .create_body(&BodyDef::dynamic(Vec2::new(x, 0.0)))
            .unwrap();
        world
            .create_fixture(h, &FixtureDef::new(circle).with_density(density))
            .unwrap();
        h
    };
    let (a, b) = (body(0.0), body(2.5));
    let mut def = DistanceJointDef::new(a, b);
    def.length = 2.0;
    def.frequency_hz = hz;
    def.damping_ratio = 1.0;
    joint(&mut world, def);
    (world, a, b)
}

#[test]
fn world_reproduces_liquidfun_spring_traces() {
    for (file, hz, iters) in [
        ("trace_spring_100hz_8x3.csv", 100.0, (8, 3)),
        ("trace_spring_100hz_1x1.csv", 100.0, (1, 1)),
        ("trace_spring_10hz_8x3.csv", 10.0, (8, 3)),
        ("trace_spring_10hz_1x1.csv", 10.0, (1, 1)),
    ] {
        let (_, rows) = read_trace(file);
        let (mut world, a, b) = trace_world(hz);
        let mut worst = [0.0f64; 5];
        let mut mismatches = 0;
        for row in &rows {
            let (pa, pb) = (world.body(a), world.body(b));
            let ours = [
                separation(&world, a, b) as f64,
                pa.world_center().x as f64,
                pb.world_center().x as f64,
                pa.linear_velocity().x as f64,
                pb.linear_velocity().x as f64,
            ];
            for k in 0..5 {
                // `%.9g` round-trips f32, so bit-identical results parse back equal.
                mismatches += usize::from(ours[k] as f32 != row[k + 1] as f32);
                let scale = row[k + 1].abs().max(1.0);
                worst[k] = worst[k].max((ours[k] - row[k + 1]).abs() / scale);
            }
            step(&mut world, DT, iters.0, iters.1);
        }
        // Same f32 operations in the same order as Box2D: bit-identical here (the soft joint
        // has no transcendental calls besides sin/cos of 0); if a libm ever rounded
        // differently we would still expect a few ulps (1 ulp = 1.2e-7 relative).
        eprintln!("{file}: worst relative deviations {worst:?}, {mismatches} inexact values");
        assert_eq!(
            mismatches, 0,
            "{file}: values not bit-identical to liquidfun"
        );
        for (k, w) in worst.iter().enumerate() {
            assert!(*w < 1e-6, "{file}: column {} deviates by {w:e}", k + 1);
        }
    }
}

#[test]
fn rigid_rod_keeps_its_length_while_the_pair_spins() {
    let mut world = World::new(Vec2::ZERO);
    let a = body_with_mass(
        &mut world,
        BodyDef {
            linear_velocity: Vec2::new(0.0, -6.0),
            ..BodyDef::dynamic(Vec2::ZERO)
        },
        1.0,
        0.02,
    );
    let b = body_with_mass(
        &mut world,
        BodyDef {
            linear_velocity: Vec2::new(1.0, 2.0),
            angular_velocity: 4.0,
            ..BodyDef::dynamic(Vec2::new(1.0, 0.2))
        },
        3.0,
        0.05,
    );
    // Off-centre anchors, so the rod also torques the bodies.
    let def = DistanceJointDef::initialize(
        a,
        &world.body(a).transform(),
        b,
        &world.body(b).transform(),
        Vec2::new(0.1, 0.05),
        Vec2::new(0.9, 0.1),
    );
    let rest = def.length;
    let j = joint(&mut world, def);
    for _ in 0..2000 {
        step(&mut world, DT, 8, 3);
        let rod = world.joint(j).as_distance().unwrap();
        let pa = world.body(a).transform().apply(rod.local_anchor_a());
        let pb = world.body(b).transform().apply(rod.local_anchor_b());
        // Position iterations stop once |C| < linear slop; the velocity solve keeps the drift
        // per step far below that, so the rod never strays beyond the slop.
        assert!(((pb - pa).length() - rest).abs() < LINEAR_SLOP);
    }
}

#[test]
fn changing_the_rest_length_every_step_is_followed() {
    let (mut world, a, b, j) = spring_world(10.0, 1.0);
    world
        .joint_mut(j)
        .as_distance_mut()
        .unwrap()
        .set_length(2.5)
        .unwrap();
    // Starting at rest at the new rest length: nothing moves.
    for _ in 0..10 {
        step(&mut world, DT, 8, 3);
    }
    let gap = world.body(b).world_center() - world.body(a).world_center();
    assert!((gap - Vec2::new(2.5, 0.0)).length() < 1e-6);
    // A slow ramp: the critically damped 10 Hz spring lags the target by about 2ζ/ω × rate.
    for i in 0..2000 {
        let target = 2.5 - 0.25 * (i as f32 * DT);
        world
            .joint_mut(j)
            .as_distance_mut()
            .unwrap()
            .set_length(target)
            .unwrap();
        step(&mut world, DT, 8, 3);
    }
    let sep = separation(&world, a, b);
    let target = 2.5 - 0.25 * 2.0;
    let lag = 2.0 / (2.0 * std::f32::consts::PI * 10.0) * 0.25;
    // Within 20 % of the steady ramp lag (the discrete lag is slightly larger; see the
    // backward-Euler analysis above).
    assert!(
        (sep - (target + lag)).abs() < 0.2 * lag,
        "sep {sep}, target {target}, lag {lag}"
    );
    let err = world
        .joint_mut(j)
        .as_distance_mut()
        .unwrap()
        .set_length(-1.0);
    assert_eq!(
        err.unwrap_err().to_string(),
        "invalid DistanceJoint.length = -1.0: must be finite and >= 0"
    );
}

#[test]
fn hanging_mass_stretches_the_spring_by_g_over_omega_squared() {
    // Box2D's stiffness is k = m_eff ω² with m_eff = 1/K; hanging from a static anchor through
    // its centre, m_eff is the body's mass, so the static stretch is m g / k = g / ω²
    // whatever the mass, and the joint carries the weight.
    for (hz, mass) in [(2.0f32, 3.0f32), (5.0, 0.2)] {
        let mut world = World::new(Vec2::new(0.0, -10.0));
        // No sleeping: see the module docs of `tests_support`.
        world.set_allow_sleeping(false);
        let ground = fixed(&mut world, Vec2::ZERO);
        let bob = dynamic(&mut world, Vec2::new(0.0, -1.0), mass, 0.01);
        let mut def = DistanceJointDef::new(ground, bob);
        def.length = 1.0;
        def.frequency_hz = hz;
        def.damping_ratio = 1.0;
        let j = joint(&mut world, def);
        for _ in 0..5000 {
            step(&mut world, DT, 8, 3);
        }
        let omega = 2.0 * std::f32::consts::PI * hz;
        let stretch = -world.body(bob).world_center().y - 1.0;
        // The discrete steady state is exact (bias/γ = C h k), so only rounding and the
        // remains of the critically damped transient (e^{−ωt}, t = 5 s: < 1e-20) are left.
        assert!(
            (stretch - 10.0 / (omega * omega)).abs() < 1e-5,
            "{hz} Hz: stretch {stretch}"
        );
        let f = world.joint(j).reaction_force(1.0 / DT);
        // The reaction is the force on B: up, balancing the weight.
        assert!(
            (f.y - mass * 10.0).abs() < 1e-3 * mass * 10.0,
            "{hz} Hz: force {f}"
        );
    }
}

/// A force-limited spring far from its rest length (0.5 m stretch at 100 Hz: about 99 kN
/// unlimited) pulls with exactly its limit: each 1 kg body gains `F dt / m` per step, so after
/// 100 steps of 10 N both move towards each other at 1 m/s. Tolerance: f32 sums of 100 terms.
#[test]
fn a_force_limited_spring_pulls_with_its_limit() {
    let limit = 10.0;
    let (mut world, a, b, j) = spring_world_with(100.0, 1.0, |def| def.max_force = limit);
    for _ in 0..100 {
        step(&mut world, DT, 8, 3);
        let impulse = world.joint(j).as_distance().unwrap().impulse();
        assert!((impulse + limit * DT).abs() < 1e-9, "impulse {impulse} N s");
    }
    let (va, vb) = (
        world.body(a).linear_velocity(),
        world.body(b).linear_velocity(),
    );
    assert!(
        (va.x - 1.0).abs() < 1e-4 && (vb.x + 1.0).abs() < 1e-4,
        "{va} {vb}"
    );
    assert_eq!((va.y, vb.y), (0.0, 0.0));
}

/// A limit the spring never reaches changes no bit of its motion (the clamp applies only
/// above the limit), and the unlimited joint is Box2D's.
#[test]
fn an_unreached_force_limit_changes_no_bit() {
    let run = |limit: f32| {
        let (mut world, a, b, j) = spring_world(4.0, 0.3);
        world
            .joint_mut(j)
            .as_distance_mut()
            .unwrap()
            .set_max_force(limit)
            .unwrap();
        let mut trace = Vec::new();
        for _ in 0..500 {
            step(&mut world, DT, 8, 3);
            let (ba, bb) = (world.body(a), world.body(b));
            trace.push((
                ba.world_center(),
                bb.world_center(),
                ba.linear_velocity(),
                bb.linear_velocity(),
            ));
        }
        trace
    };
    // The 4 Hz spring stretched 0.5 m pulls with at most 0.5 kg (2π 4 Hz)² 0.5 m ≈ 158 N.
    assert_eq!(run(f32::INFINITY), run(200.0));
    assert_ne!(run(f32::INFINITY), run(100.0));
}

#[test]
fn spring_runs_with_8_and_1_iterations_agree() {
    // One soft row is solved exactly by its first Gauss–Seidel iteration, so extra iterations
    // add only rounding-size impulses: separations agree to the reference's 9 digits.
    for hz in [100.0, 10.0] {
        let (mut w8, a8, b8) = trace_world(hz);
        let (mut w1, a1, b1) = trace_world(hz);
        for _ in 0..300 {
            step(&mut w8, DT, 8, 3);
            step(&mut w1, DT, 1, 1);
            let (s8, s1) = (separation(&w8, a8, b8), separation(&w1, a1, b1));
            assert!((s8 - s1).abs() <= 2.4e-7, "{hz} Hz: {s8} vs {s1}");
        }
    }
}
