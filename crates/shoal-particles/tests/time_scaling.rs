//! The dt-consistent fluid (`TimeScaling::Physical`): liquidfun's fluid at the reference step,
//! and the same fluid — converging as the step shrinks — at other steps.

use glam::Vec2;
use shoal_particles::{
    scenes, FluidBodies, ParticleGroupDef, ParticleSystem, ParticleSystemDef, SolverMode,
    TimeScaling,
};
use shoal_rigid::PolygonShape;

fn with_scaling(def: ParticleSystemDef, time_scaling: TimeScaling) -> ParticleSystemDef {
    ParticleSystemDef {
        time_scaling,
        ..def
    }
}

#[test]
fn the_reference_step_is_bit_identical_to_liquidfuns_rules() {
    // A 3 m two-group tank: twins boiling against static walls exercises pressure, both
    // dampings (body and pair), the velocity limit and the anti-tunnelling clamp.
    for mode in [SolverMode::LiquidfunOrder, SolverMode::Parallel] {
        let mut runs = Vec::new();
        for scaling in [TimeScaling::PerStep, TimeScaling::PAPER] {
            let (system, mut bodies) = scenes::tank(3.0, 2, mode).unwrap();
            let def = with_scaling(system.def().clone(), scaling);
            let mut system = rebuild(system, def);
            for _ in 0..60 {
                system.step(0.001, &mut bodies).unwrap();
            }
            runs.push((system.positions().to_vec(), system.velocities().to_vec()));
        }
        // Exact equality: the scaling must reduce to the same float operations at 1 ms.
        assert!(
            runs[0] == runs[1],
            "{mode:?}: the scaled fluid differs at the reference step"
        );
    }
}

/// The same particles in a system of another definition.
fn rebuild(old: ParticleSystem, def: ParticleSystemDef) -> ParticleSystem {
    let mut system = ParticleSystem::new(def).unwrap();
    for (&p, &v) in old.positions().iter().zip(old.velocities()) {
        system.create_particle(p, v, 0).unwrap();
    }
    system
}

/// A 2 m block compressed to a stride of half a diameter (weight about 3.2: pressure below
/// liquidfun's cap), free in space: it expands under its own pressure. Returns the RMS
/// distance of the particles from the centre after `time` s, m.
fn expanded_radius(scaling: TimeScaling, dt: f32, time: f32) -> f64 {
    let def = with_scaling(
        scenes::paper_def(Vec2::ZERO, SolverMode::LiquidfunOrder),
        scaling,
    );
    let mut system = ParticleSystem::new(def).unwrap();
    let mut group = ParticleGroupDef::new(PolygonShape::new_box(1.0, 1.0).unwrap(), Vec2::ZERO);
    group.stride = 0.125;
    system.create_group(&group).unwrap();
    let mut bodies = FluidBodies::new();
    let steps = (time / dt).round() as usize;
    for _ in 0..steps {
        system.step(dt, &mut bodies).unwrap();
    }
    let n = system.len() as f64;
    let sum: f64 = system
        .positions()
        .iter()
        .map(|p| p.length_squared() as f64)
        .sum();
    (sum / n).sqrt()
}

/// Radii after 20 ms at dt = 2, 1, 0.5, 0.25 ms, and the successive differences.
fn radii(scaling: TimeScaling) -> (Vec<f64>, Vec<f64>) {
    let r: Vec<f64> = [0.002f32, 0.001, 0.0005, 0.00025]
        .iter()
        .map(|&dt| expanded_radius(scaling, dt, 0.02))
        .collect();
    let diffs = r.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    (r, diffs)
}

#[test]
fn the_scaled_fluid_converges_as_the_step_shrinks() {
    // Measured: radii 1.927, 1.847, 1.828, 1.820 m; differences 0.080, 0.019, 0.0082 m
    // (ratios 4.2, 2.3). Explicit Euler is first order, so each halving should at least
    // nearly halve the difference: a ratio above 1.5 is asked of each halving, and the last
    // difference must be below 1 % of the radius. A scaling that left any rule per-step
    // would keep a part of the dynamics whose rate doubles at each halving, and differences
    // that do not shrink (as below).
    let (r, d) = radii(TimeScaling::PAPER);
    for w in d.windows(2) {
        assert!(
            w[1] * 1.5 < w[0],
            "radii {r:?}: differences {d:?} do not shrink"
        );
    }
    assert!(d[2] < 0.01 * r[3], "radii {r:?}: differences {d:?}");
}

#[test]
fn liquidfuns_per_step_rules_do_not_converge() {
    // Measured: radii 1.283, 1.847, 2.995, 5.310 m; differences 0.56, 1.15, 2.32 m. The
    // pressure kick per step does not shrink with dt, so in physical time the expansion
    // runs about twice as fast at each halving: the differences grow (asked: each is larger
    // than the one before), and the 2 ms and 1 ms radii are the same as the scaled ones' only
    // at 1 ms (bit-identical there).
    let (r, d) = radii(TimeScaling::PerStep);
    for w in d.windows(2) {
        assert!(w[1] > w[0], "radii {r:?}: differences {d:?} shrink");
    }
    let (scaled, _) = radii(TimeScaling::PAPER);
    assert_eq!(r[1], scaled[1], "the 1 ms runs must be the same fluid");
}

/// Two 1 m blocks of uncompressed water meeting head-on at 2 × 10 m/s: damping of the
/// approaching pairs and pressure turn the collision's kinetic energy into a splash. Returns the
/// kinetic energy left after `time` s as a fraction of the initial one.
fn collision_energy(scaling: TimeScaling, dt: f32, time: f32) -> f64 {
    let def = with_scaling(
        scenes::paper_def(Vec2::ZERO, SolverMode::LiquidfunOrder),
        scaling,
    );
    let mut system = ParticleSystem::new(def).unwrap();
    for side in [-1.0f32, 1.0] {
        let block = PolygonShape::new_box(0.5, 0.5).unwrap();
        let mut group = ParticleGroupDef::new(block, Vec2::new(0.7 * side, 0.0));
        group.linear_velocity = Vec2::new(-10.0 * side, 0.0);
        system.create_group(&group).unwrap();
    }
    let e0 = system.kinetic_energy();
    let mut bodies = FluidBodies::new();
    for _ in 0..(time / dt).round() as usize {
        system.step(dt, &mut bodies).unwrap();
    }
    system.kinetic_energy() / e0
}

/// Energy fractions 30 ms after release at dt = 2, 1, 0.5, 0.25 ms.
fn collision_energies(scaling: TimeScaling) -> Vec<f64> {
    [0.002f32, 0.001, 0.0005, 0.00025]
        .iter()
        .map(|&dt| collision_energy(scaling, dt, 0.03))
        .collect()
}

#[test]
fn a_collision_dissipates_the_same_energy_at_any_step_when_scaled() {
    // Measured, scaled: 0.326, 0.395, 0.422, 0.432 of the initial energy left; differences
    // 0.068, 0.027, 0.010 (ratios 2.5, 2.6; 0.0047 at 0.125 ms, ratio 2.2): first order.
    // Asked: each halving shrinks the difference by more than 1.5, and the last is below 0.02
    // (twice the measured, for float-order changes in the solver).
    // Per step: 0.578, 0.395, 0.228, 0.125 — the linear damping rate doubles with each
    // halving, so the collision ends ever more damped (0.039 at 0.125 ms) and heads for a
    // fully damped fluid instead of the reference; asked: at 0.25 ms it is off the scaled
    // value by more than ten times the scaled fluid's last difference.
    let scaled = collision_energies(TimeScaling::PAPER);
    let d: Vec<f64> = scaled.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    for w in d.windows(2) {
        assert!(w[1] * 1.5 < w[0], "energies {scaled:?}: differences {d:?}");
    }
    assert!(d[2] < 0.02, "energies {scaled:?}: differences {d:?}");
    let per_step = collision_energies(TimeScaling::PerStep);
    assert_eq!(
        per_step[1], scaled[1],
        "the 1 ms runs must be the same fluid"
    );
    assert!(
        (per_step[3] - scaled[3]).abs() > 10.0 * d[2],
        "per step {per_step:?} vs scaled {scaled:?}"
    );
}
