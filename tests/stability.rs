//! Numerical stability of the triangular swimmer in water over the paper's full 90 s run: no
//! NaN, no particle inside a scale, side lengths within their physical range.

use glam::Vec2;
use shoal_env::{Simulation, StepSettings, Swimmer, SwimmerSpec, Tank, TankDef, TriangleControl};
use shoal_swimmers::triangle::TriangleSwimmerDef;
use shoal_swimmers::{Pacemaker, SideDrive};

fn check_run(spec: SwimmerSpec, side: f32, seconds: f64) {
    let tank = Tank::new(TankDef {
        side,
        ..TankDef::default()
    })
    .unwrap();
    let mut sim = Simulation::new(
        &spec,
        Vec2::ZERO,
        0.4,
        Box::new(tank),
        Vec2::ZERO,
        StepSettings::default(),
    )
    .unwrap();
    let steps = (seconds / 1e-3) as u64;
    let (mut min_side, mut max_side) = ([f32::MAX; 3], [f32::MIN; 3]);
    // A scale moves after the fluid step (the rigid solve follows it, as in liquidfun), so at the
    // end of a step it may cover particles by up to its own travel in that step; the next fluid
    // step's anti-tunnelling ray (started from the particle carried along with the body's last
    // motion) puts them back on the surface. Deeper than that means a particle got through.
    let (mut swept, mut deep, mut deepest) = (0usize, 0usize, 0.0f32);
    for step in 1..=steps {
        // Step returns an error (never a silent NaN) if any swimmer state goes non-finite.
        sim.step().unwrap();
        if step % 50 != 0 {
            continue;
        }
        let Swimmer::Triangle { swimmer, .. } = sim.swimmer() else {
            unreachable!()
        };
        let sides = swimmer.side_lengths(sim.world());
        for k in 0..3 {
            min_side[k] = min_side[k].min(sides[k]);
            max_side[k] = max_side[k].max(sides[k]);
        }
        let fluid = sim.environment().fluid().unwrap();
        assert!(
            fluid.positions().iter().all(|p| p.is_finite()),
            "non-finite particle at step {step}"
        );
        for f in &swimmer.body.faces {
            for scale in [f.scale_a, f.scale_b] {
                let body = sim.world().body(scale);
                let xf = body.transform();
                let shape = sim.world().fixture(body.fixtures()[0]).shape();
                for &p in fluid.positions() {
                    if shape.test_point(&xf, p) {
                        let depth = -shape.compute_distance(&xf, p).distance;
                        let travel = body.linear_velocity_from_world_point(p).length() * 1e-3;
                        deepest = deepest.max(depth);
                        if depth > travel + shoal_rigid::settings::LINEAR_SLOP {
                            deep += 1;
                        } else {
                            swept += 1;
                        }
                    }
                }
            }
        }
    }
    eprintln!(
        "sides min {min_side:?} max {max_side:?}; particles inside a scale: {swept} within one step's sweep, {deep} deeper (deepest {deepest:.4} m)"
    );
    // Actuated rest lengths span 1.5..2.5 m; water loads the springs, so allow 0.15 m of lag and
    // overshoot. Every side must keep its two scales overlapping (< 2.9 m, where the face would
    // open) and the body must not collapse (> 1 m, half the rest length).
    for k in 0..2 {
        assert!(
            min_side[k] > 1.35 && max_side[k] < 2.65,
            "side {k}: {} .. {}",
            min_side[k],
            max_side[k]
        );
    }
    assert!(
        min_side[2] > 1.0 && max_side[2] < 2.9,
        "back: {} .. {}",
        min_side[2],
        max_side[2]
    );
    assert_eq!(
        deep, 0,
        "particles deeper inside a scale than its travel in one step"
    );
}

/// 90 s of a turning gait (right side leads by 90 degrees: the body spins on the spot, its
/// scales sweeping the water at over 20 m/s) in a 6 m tank.
#[test]
fn turning_swimmer_90_seconds_in_the_tank() {
    let spec = SwimmerSpec::Triangle {
        body: TriangleSwimmerDef::default(),
        pacemaker: Pacemaker::default(),
        control: TriangleControl::OpenLoop(SideDrive {
            amplitude_left: 0.5,
            amplitude_right: 0.5,
            phase_left: 0.0,
            phase_right: std::f32::consts::FRAC_PI_2,
        }),
    };
    check_run(spec, 6.0, 90.0);
}
