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

/// The reference step and three refinements, s (a coarser step is rejected with the scaling).
const STEPS: [f32; 4] = [0.001, 0.0005, 0.00025, 0.000125];

/// Radii after 20 ms at each of [`STEPS`], and the successive differences.
fn radii(scaling: TimeScaling) -> (Vec<f64>, Vec<f64>) {
    let r: Vec<f64> = STEPS
        .iter()
        .map(|&dt| expanded_radius(scaling, dt, 0.02))
        .collect();
    let diffs = r.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    (r, diffs)
}

#[test]
fn the_scaled_fluid_converges_as_the_step_shrinks() {
    // Measured: radii 1.8469, 1.8278, 1.8197, 1.8159 m at 1, 0.5, 0.25, 0.125 ms; differences
    // 0.0190, 0.0082, 0.0038 m (ratios 2.3, 2.15). Explicit Euler is first order, so each
    // halving should about halve the difference: a ratio above 1.5 is asked of each halving
    // (room for float-order changes in the solver), and the last difference must be below
    // 0.5 % of the radius. A rule left per-step would keep a part of the dynamics whose rate
    // doubles at each halving, and differences that do not shrink (as below).
    let (r, d) = radii(TimeScaling::PAPER);
    for w in d.windows(2) {
        assert!(
            w[1] * 1.5 < w[0],
            "radii {r:?}: differences {d:?} do not shrink"
        );
    }
    assert!(d[2] < 0.005 * r[3], "radii {r:?}: differences {d:?}");
}

#[test]
fn liquidfuns_per_step_rules_do_not_converge() {
    // Measured: radii 1.847, 2.995, 5.310, 9.956 m; differences 1.15, 2.32, 4.65 m. The
    // pressure kick per step does not shrink with dt, so in physical time the expansion runs
    // about twice as fast at each halving: asked, each difference is larger than the one
    // before. At the reference step both rule sets are the same fluid, bit for bit.
    let (r, d) = radii(TimeScaling::PerStep);
    for w in d.windows(2) {
        assert!(w[1] > w[0], "radii {r:?}: differences {d:?} shrink");
    }
    let (scaled, _) = radii(TimeScaling::PAPER);
    assert_eq!(r[0], scaled[0], "the 1 ms runs must be the same fluid");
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

/// Energy fractions 30 ms after release at each of [`STEPS`].
fn collision_energies(scaling: TimeScaling) -> Vec<f64> {
    STEPS
        .iter()
        .map(|&dt| collision_energy(scaling, dt, 0.03))
        .collect()
}

#[test]
fn a_collision_dissipates_the_same_energy_at_any_step_when_scaled() {
    // Measured, scaled: 0.3948, 0.4218, 0.4322, 0.4369 of the initial energy left at 1, 0.5,
    // 0.25, 0.125 ms; differences 0.0270, 0.0104, 0.0047 (ratios 2.6, 2.2): first order.
    // Asked: each halving shrinks the difference by more than 1.5, and the last is below 0.01
    // (twice the measured, for float-order changes in the solver).
    // Per step: 0.395, 0.228, 0.125, 0.039 — the linear damping rate doubles with each
    // halving, so the collision ends ever more damped and heads for a fully damped fluid
    // instead of the reference's; asked: at 0.125 ms it is off the scaled value by more than
    // ten times the scaled fluid's last difference.
    let scaled = collision_energies(TimeScaling::PAPER);
    let d: Vec<f64> = scaled.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    for w in d.windows(2) {
        assert!(w[1] * 1.5 < w[0], "energies {scaled:?}: differences {d:?}");
    }
    assert!(d[2] < 0.01, "energies {scaled:?}: differences {d:?}");
    let per_step = collision_energies(TimeScaling::PerStep);
    assert_eq!(
        per_step[0], scaled[0],
        "the 1 ms runs must be the same fluid"
    );
    assert!(
        (per_step[3] - scaled[3]).abs() > 10.0 * d[2],
        "per step {per_step:?} vs scaled {scaled:?}"
    );
}

#[test]
fn a_step_coarser_than_the_reference_is_refused_when_scaled() {
    // The reference fluid is unstable at coarser steps (see time_scaling's documentation), so
    // the step is refused with an error naming it, while liquidfun's rules accept it; a
    // coarse world step sub-stepped down to the reference is fine.
    let def = scenes::paper_def(Vec2::ZERO, SolverMode::LiquidfunOrder);
    let mut bodies = FluidBodies::new();
    let block = ParticleGroupDef::new(PolygonShape::new_box(0.5, 0.5).unwrap(), Vec2::ZERO);
    let mut scaled = ParticleSystem::new(with_scaling(def.clone(), TimeScaling::PAPER)).unwrap();
    scaled.create_group(&block).unwrap();
    let err = scaled.step(0.002, &mut bodies).unwrap_err().to_string();
    assert!(
        err.contains("step.dt") && err.contains("reference_dt"),
        "{err}"
    );
    let sub_stepped = ParticleSystemDef {
        iterations: 2,
        ..with_scaling(def.clone(), TimeScaling::PAPER)
    };
    let mut sub = ParticleSystem::new(sub_stepped).unwrap();
    sub.create_group(&block).unwrap();
    assert!(sub.step(0.002, &mut bodies).is_ok());
    let mut per_step = ParticleSystem::new(def).unwrap();
    per_step.create_group(&block).unwrap();
    assert!(per_step.step(0.002, &mut bodies).is_ok());
}
