//! Weld joint (rigid and soft) and momentum conservation of free bodies joined by joints.

use glam::Vec2;

use super::tests_support::{
    angular_momentum, angular_momentum_scale, body_with_mass, dynamic, fixed, joint,
    linear_momentum, step,
};
use super::{DistanceJointDef, JointDef, PrismaticJointDef, RevoluteJointDef, WeldJointDef};
use crate::body::BodyDef;
use crate::handle::{BodyHandle, JointHandle};
use crate::settings::{ANGULAR_SLOP, LINEAR_SLOP};
use crate::world::World;

const DT: f32 = 0.001;

/// A 1 kg, 1 m beam (I_c = 1/12 kg m²) centred at (0.5, 0) welded at the origin to the ground;
/// gravity (0, −10).
fn cantilever(frequency_hz: f32, damping_ratio: f32) -> (World, BodyHandle, JointHandle) {
    let mut world = World::new(Vec2::new(0.0, -10.0));
    let ground = fixed(&mut world, Vec2::ZERO);
    let beam = dynamic(&mut world, Vec2::new(0.5, 0.0), 1.0, 1.0 / 12.0);
    let (g, b) = (world.body(ground), world.body(beam));
    let mut def = WeldJointDef::initialize(
        ground,
        &g.transform(),
        g.angle(),
        beam,
        &b.transform(),
        b.angle(),
        Vec2::ZERO,
    );
    def.frequency_hz = frequency_hz;
    def.damping_ratio = damping_ratio;
    let j = joint(&mut world, def);
    (world, beam, j)
}

#[test]
fn rigid_weld_holds_a_cantilever() {
    let (mut world, beam, j) = cantilever(0.0, 0.0);
    // No sleeping: see the module docs of `tests_support`.
    world.set_allow_sleeping(false);
    for _ in 0..2000 {
        step(&mut world, DT, 8, 3);
        let b = world.body(beam);
        let anchor = b.transform().apply(world.joint(j).local_anchor_b());
        // Gravity pulls the beam by g h² = 1e-5 m per step before the 3x3 block and the
        // position pass take it back: the weld never opens by a hundredth of the slop.
        assert!(
            anchor.length() < 0.01 * LINEAR_SLOP,
            "anchor opened to {anchor}"
        );
        assert!(
            b.angle().abs() < 0.01 * ANGULAR_SLOP,
            "beam sagged to {} rad",
            b.angle()
        );
    }
    // The weld carries the weight (10 N up) and its moment about the anchor (5 N m).
    let force = world.joint(j).reaction_force(1.0 / DT);
    let torque = world.joint(j).reaction_torque(1.0 / DT);
    assert!(
        (force - Vec2::new(0.0, 10.0)).length() < 1e-2,
        "force {force}"
    );
    assert!((torque - 5.0).abs() < 1e-2, "torque {torque}");
}

#[test]
fn soft_weld_settles_at_the_static_deflection_of_its_angular_spring() {
    let (hz, zeta) = (4.0, 0.7);
    let (mut world, beam, j) = cantilever(hz, zeta);
    // No sleeping (see the module docs of `tests_support`): the balance is checked to 1e-3
    // N m, 2e-5 rad of the 52.6 N m/rad spring, and with sleeping allowed the beam falls
    // asleep at an angle 6.3e-3 N m off balance (measured).
    world.set_allow_sleeping(false);
    for _ in 0..5000 {
        step(&mut world, DT, 8, 3);
        let anchor = world
            .body(beam)
            .transform()
            .apply(world.joint(j).local_anchor_b());
        // The point stays rigid while the angle springs.
        assert!(
            anchor.length() < 0.01 * LINEAR_SLOP,
            "anchor opened to {anchor}"
        );
    }
    // The spring's stiffness uses the angular effective mass 1/(iA + iB) = I_c:
    // k = I_c ω². At rest its torque k θ balances the weight's moment m g (L/2) cos θ; in
    // the discrete form the steady impulse is −C h k exactly (bias/γ), so this holds to
    // rounding and the tail of the 4 Hz, ζ = 0.7 decay (e^{−17.6 × 5} ≈ 0).
    let b = world.body(beam);
    let omega = 2.0 * std::f32::consts::PI * hz;
    let k = b.inertia_about_center() * omega * omega;
    let theta = -b.angle();
    let residual = k * theta - 1.0 * 10.0 * 0.5 * theta.cos();
    assert!(
        theta > 0.05,
        "the soft weld should sag visibly, sagged {theta} rad"
    );
    assert!(
        residual.abs() < 1e-3,
        "spring torque off balance by {residual} N m"
    );
    let w = b.angular_velocity();
    assert!(w.abs() < 1e-4, "still swinging at {w} rad/s");
}

/// Four free bodies in a chain joined by each kind of joint, spinning and drifting, no gravity.
fn free_chain(position_iterations_matter: bool) -> World {
    let mut world = World::new(Vec2::ZERO);
    let centres = [
        Vec2::new(0.0, 0.0),
        Vec2::new(1.0, 0.2),
        Vec2::new(2.1, -0.1),
        Vec2::new(3.0, 0.4),
        Vec2::new(4.2, 0.0),
    ];
    let velocities = [
        (Vec2::new(0.5, -1.0), 2.0),
        (Vec2::new(-0.3, 0.8), -1.0),
        (Vec2::new(0.2, 0.4), 0.5),
        (Vec2::new(1.0, -0.5), 1.5),
        (Vec2::new(-0.6, 0.1), -2.0),
    ];
    let mut handles = Vec::new();
    for (i, (&c, &(v, w))) in centres.iter().zip(&velocities).enumerate() {
        let def = BodyDef {
            linear_velocity: v,
            angular_velocity: w,
            ..BodyDef::dynamic(c)
        };
        let (mass, inertia) = (1.0 + 0.5 * i as f32, 0.05 + 0.02 * i as f32);
        handles.push(body_with_mass(&mut world, def, mass, inertia));
    }
    let xf = |world: &World, h: BodyHandle| (world.body(h).transform(), world.body(h).angle());
    let mid = |i: usize| 0.5 * (centres[i] + centres[i + 1]);
    let (h0, h1, h2, h3, h4) = (handles[0], handles[1], handles[2], handles[3], handles[4]);
    let mut defs: Vec<JointDef> = Vec::new();
    let ((x0, _), (x1, a1)) = (xf(&world, h0), xf(&world, h1));
    let mut soft = DistanceJointDef::initialize(
        h0,
        &x0,
        h1,
        &x1,
        centres[0] + Vec2::new(0.1, 0.0),
        centres[1],
    );
    soft.frequency_hz = 5.0;
    soft.damping_ratio = 0.3;
    defs.push(soft.into());
    let (x2, a2) = xf(&world, h2);
    let dir = (centres[2] - centres[1]).normalize();
    defs.push(PrismaticJointDef::initialize(h1, &x1, a1, h2, &x2, a2, mid(1), dir).into());
    let (x3, a3) = xf(&world, h3);
    if position_iterations_matter {
        defs.push(RevoluteJointDef::initialize(h2, &x2, a2, h3, &x3, a3, mid(2)).into());
        let (x4, a4) = xf(&world, h4);
        defs.push(WeldJointDef::initialize(h3, &x3, a3, h4, &x4, a4, mid(3)).into());
    } else {
        defs.push(DistanceJointDef::initialize(h2, &x2, h3, &x3, centres[2], centres[3]).into());
        let (x4, _) = xf(&world, h4);
        defs.push(
            DistanceJointDef::initialize(h3, &x3, h4, &x4, centres[3] + Vec2::Y * 0.1, centres[4])
                .into(),
        );
    }
    for d in defs {
        joint(&mut world, d);
    }
    world
}

#[test]
fn joint_impulses_conserve_linear_momentum() {
    let mut world = free_chain(true);
    let p0 = linear_momentum(&world);
    let scale: f32 = world
        .bodies()
        .map(|h| world.body(h).mass() * world.body(h).linear_velocity().length())
        .sum();
    for _ in 0..2000 {
        step(&mut world, DT, 8, 3);
    }
    // Every impulse is applied equal and opposite (−m_A⁻¹P, +m_B⁻¹P); the momentum changes
    // only by the rounding of m (m⁻¹ P): ~1e-7 relative per application, 2000 steps × 4
    // joints × 9 applications, random-walk ≈ 3e-5 of the momentum scale.
    let drift = (linear_momentum(&world) - p0).length();
    assert!(
        drift < 3e-5 * scale,
        "linear momentum drifted by {drift} (scale {scale})"
    );
}

#[test]
fn velocity_impulses_conserve_angular_momentum_about_a_fixed_point() {
    // Distance and prismatic impulses act at one point on their line for both bodies, and
    // drifting positions (c += h v) leave Σ c × m v unchanged: without position correction
    // the angular momentum about the origin is conserved up to f32 rounding.
    let mut world = free_chain(false);
    let l0 = angular_momentum(&world);
    let scale = angular_momentum_scale(&world);
    for _ in 0..2000 {
        step(&mut world, DT, 8, 0);
    }
    let drift = (angular_momentum(&world) - l0).abs();
    // Same rounding budget as the linear momentum, on a scale of Σ(I|ω| + m|c||v|).
    assert!(
        drift < 3e-5 * scale,
        "angular momentum drifted by {drift} (scale {scale})"
    );
}

#[test]
fn position_correction_changes_angular_momentum_only_at_second_order() {
    // With position iterations, the correction moves centres (not velocities), which shifts
    // Σ c × m v by O(h² ω² r) per step: a truncation error of the method, not rounding. The
    // bound: |ΔL|/scale ≲ t h ω_max²/2 with ω_max = 2 rad/s, t = 2 s: 4e-3.
    let mut world = free_chain(true);
    let l0 = angular_momentum(&world);
    let scale = angular_momentum_scale(&world);
    for _ in 0..2000 {
        step(&mut world, DT, 8, 3);
    }
    let drift = (angular_momentum(&world) - l0).abs();
    assert!(
        drift < 4e-3 * scale,
        "angular momentum drifted by {drift} (scale {scale})"
    );
}

#[test]
fn warm_start_scales_impulses_by_the_dt_ratio() {
    // A hanging pendulum at rest: its joint impulse per step is m g h. Halving dt halves the
    // impulse needed; the warm start scaled by dt_ratio = 1/2 supplies exactly that, so the
    // first velocity iteration finds nothing left to do and the bob stays at rest.
    let mut world = World::new(Vec2::new(0.0, -10.0));
    let ground = fixed(&mut world, Vec2::ZERO);
    let bob = dynamic(&mut world, Vec2::new(0.0, -1.0), 2.0, 0.1);
    let mut def = RevoluteJointDef::new(ground, bob);
    def.local_anchor_b = Vec2::new(0.0, 1.0);
    let j = joint(&mut world, def);
    for _ in 0..50 {
        step(&mut world, DT, 1, 1);
    }
    let before = world.joint(j).reaction_force(1.0 / DT);
    step(&mut world, 0.5 * DT, 1, 1);
    let after = world.joint(j).reaction_force(2.0 / DT);
    // The reaction force (impulse / dt) is the weight in both cases, 20 N, to rounding.
    assert!(
        (before.y - 20.0).abs() < 1e-3 && (after.y - 20.0).abs() < 1e-3,
        "{before} {after}"
    );
    let v = world.body(bob).linear_velocity();
    assert!(v.length() < 1e-6, "bob moved: {v}");
    // Without warm starting the impulse is rebuilt from zero each step; one velocity iteration
    // still solves the single point constraint exactly, so the result is the same force.
    world.set_warm_starting(false);
    step(&mut world, DT, 1, 1);
    assert!((world.joint(j).reaction_force(1.0 / DT).y - 20.0).abs() < 1e-3);
}
