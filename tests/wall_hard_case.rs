//! The wall hard case: a swimmer meeting the tank wall must not be shot back by it.
//!
//! The paper's swimmer oscillates internally at tens of m/s (the synchronous 14.32 Hz gait
//! drives its 1 kg front node at about ±28 m/s against the back nodes) while the water
//! (0.005 kg/m²) is far too light to cushion it: its scales reach the wall in both solver
//! modes. The rigid contact then removes the forward momentum of the front part only, and the
//! rest of the swimmer keeps its backward internal momentum: measured, the centroid leaves the
//! wall at up to 12.7 m/s, in `LiquidfunOrder` as in `Parallel` (docs/liquidfun-differences.md,
//! "The wall hard case"). The tests below state the behaviour wanted; they fail on the current
//! code in both modes and are ignored until the contact is fixed. Run them with
//! `cargo test --release --test wall_hard_case -- --ignored` (about a minute each on a free
//! core).
//!
//! Tolerances: 3.5 m/s is two and a half times the gait's free swimming speed (1.4 m/s in the
//! 20 m tank) and far below the measured shots (4.7 – 12.7 m/s); a 3 m rebound is well beyond
//! the 2 m liquidfun-order rebound of the 20 m tank. The modes may differ by 30 % in rebound:
//! their Gauss–Seidel orders differ, and the tank's chaotic water makes single runs scatter.

use glam::Vec2;
use shoal_env::{Simulation, StepSettings, SwimmerSpec, Tank, TankDef};
use shoal_particles::SolverMode;
use shoal_swimmers::jet::{JetController, JetSwimmerDef};
use shoal_swimmers::StrokeShape;

/// Samples per speed window: 0.14 s, one jet stroke (45 rad/s) and two triangle strokes
/// (90 rad/s), so the strokes' own back-and-forth (the jet's centroid swings at 11 m/s within
/// a stroke in open water) averages out and what is left is travel.
const WINDOW: usize = 14;

/// Peak centroid speed (m/s, displacement over [`WINDOW`] 10 ms samples, once the strokes
/// start at 0.7 s), the farthest distance reached along `heading` and the rebound from it (m)
/// of `spec` started at `center` facing `heading` in a `side` m tank in `mode`.
fn wall_run(
    spec: &SwimmerSpec,
    side: f32,
    center: Vec2,
    heading: f32,
    mode: SolverMode,
    seconds: f64,
) -> (f32, f32, f32) {
    let mut def = TankDef {
        side,
        ..TankDef::default()
    };
    def.water.mode = mode;
    let env = Box::new(Tank::new(def).unwrap());
    let settings = StepSettings::default();
    let source = Vec2::new(100.0, 0.0);
    let mut sim = Simulation::new(spec, center, heading, env, source, settings).unwrap();
    let along = Vec2::from_angle(heading);
    let (mut peak, mut far, mut rebound) = (0.0f32, f32::MIN, 0.0f32);
    let mut trail = vec![sim.pose().center; WINDOW];
    let samples = (seconds / 0.01).round() as usize;
    for i in 0..samples {
        sim.run(10).unwrap();
        let c = sim.pose().center;
        if i >= 70 + WINDOW {
            let window = WINDOW as f32 * 0.01;
            peak = peak.max((c - trail[i % WINDOW]).length() / window);
        }
        trail[i % WINDOW] = c;
        let x = c.dot(along);
        far = far.max(x);
        rebound = rebound.max(far - x);
    }
    eprintln!("{mode:?}: peak {peak:.2} m/s, farthest {far:.2} m, rebound {rebound:.2} m");
    (peak, far, rebound)
}

fn sync_gait() -> SwimmerSpec {
    shoal::experiments::open_loop_gait(0.0, 0.0, 90.0, StrokeShape::Sine)
}

/// The synchronous gait from the centre of an 8 m tank meets the wall at about 3.6 s.
#[test]
#[ignore = "fails in both modes: the swimmer is shot back at 4.7-12.7 m/s (see module doc)"]
fn sync_gait_meets_the_wall_without_a_shot() {
    let run = |mode| wall_run(&sync_gait(), 8.0, Vec2::ZERO, 0.0, mode, 5.5);
    let (peak_lf, far_lf, rebound_lf) = run(SolverMode::LiquidfunOrder);
    let (peak_p, far_p, rebound_p) = run(SolverMode::Parallel);
    // It must have reached the wall (the front node is 1.15 m ahead of the centroid; the
    // wall is at 4 m) for the test to mean anything.
    assert!(far_lf > 2.0 && far_p > 2.0, "no wall reached: {far_lf} {far_p}");
    for (peak, rebound) in [(peak_lf, rebound_lf), (peak_p, rebound_p)] {
        assert!(peak <= 3.5, "peak centroid speed {peak} m/s");
        assert!(rebound < 3.0, "rebound {rebound} m");
    }
    let (lo, hi) = (rebound_lf.min(rebound_p), rebound_lf.max(rebound_p));
    assert!(
        hi - lo <= 0.3 * hi.max(0.5),
        "modes disagree: {rebound_lf} m against {rebound_p} m"
    );
}

/// The jet swimmer driven into a corner of a 6 m tank.
#[test]
#[ignore = "part of the wall hard case (see module doc); not yet measured on fixed code"]
fn jet_swimmer_in_a_corner_stays_bounded() {
    let spec = SwimmerSpec::Jet {
        body: JetSwimmerDef::default(),
        controller: JetController::default(),
    };
    let heading = std::f32::consts::FRAC_PI_4;
    for mode in [SolverMode::Parallel, SolverMode::LiquidfunOrder] {
        let (peak, _, _) = wall_run(&spec, 6.0, Vec2::splat(1.2), heading, mode, 5.0);
        assert!(peak <= 3.5, "{mode:?}: jet peak centroid speed {peak} m/s");
    }
}

/// A 90° phase-lead gait (which turns on the spot) pressed into a corner of a 6 m tank.
#[test]
#[ignore = "part of the wall hard case (see module doc); not yet measured on fixed code"]
fn spinning_swimmer_in_a_corner_stays_bounded() {
    let spec =
        shoal::experiments::open_loop_gait(0.0, std::f32::consts::FRAC_PI_2, 90.0, StrokeShape::Sine);
    let heading = std::f32::consts::FRAC_PI_4;
    for mode in [SolverMode::Parallel, SolverMode::LiquidfunOrder] {
        let (peak, _, _) = wall_run(&spec, 6.0, Vec2::splat(1.6), heading, mode, 5.0);
        assert!(peak <= 3.5, "{mode:?}: spinning peak centroid speed {peak} m/s");
    }
}

/// The cause, measured without any water: the synchronous gait started with its centroid
/// 1.4 m from a wall of the 8 m tank's walls (its front node 0.25 m from it) pushes off the
/// wall with its actuated sides and leaves at about 25 m/s (mass centre; measured 22 – 36 m/s
/// for starts 1.25 – 1.5 m from the wall). So the shot is rigid-body contact of the paper's
/// swimmer, not the particle pipeline: with water it is smaller (4.7 – 12.7 m/s). When the
/// contact is changed so that this fails, update the module doc and un-ignore the tests above.
#[test]
fn the_wall_kick_needs_no_water() {
    let spec = sync_gait();
    let settings = StepSettings::default();
    let env = Box::new(shoal_env::NoFluid);
    let source = Vec2::new(100.0, 0.0);
    let start = Vec2::new(4.0 - 1.4, 0.0);
    let mut sim = Simulation::new(&spec, start, 0.0, env, source, settings).unwrap();
    shoal_env::tank::build_walls(&mut sim.world, Vec2::ZERO, 8.0, 1.0).unwrap();
    let bodies = sim.swimmer.bodies();
    let mut peak = 0.0f32;
    for _ in 0..300 {
        sim.run(10).unwrap();
        let (m, p) = bodies.iter().fold((0.0, Vec2::ZERO), |(m, p), &b| {
            let body = sim.world.body(b);
            (m + body.mass(), p + body.mass() * body.linear_velocity())
        });
        peak = peak.max((p / m).length());
    }
    eprintln!("no water: peak mass-centre speed {peak:.2} m/s");
    // Far above anything the strokes reach in open water (below 2 m/s): 10 m/s.
    assert!(peak > 10.0, "peak mass-centre speed {peak} m/s");
}

#[test]
#[ignore]
fn tmp_baselines() {
    let jet = SwimmerSpec::Jet {
        body: JetSwimmerDef::default(),
        controller: JetController::default(),
    };
    let spin =
        shoal::experiments::open_loop_gait(0.0, std::f32::consts::FRAC_PI_2, 90.0, StrokeShape::Sine);
    let h = std::f32::consts::FRAC_PI_4;
    eprintln!("jet open");
    wall_run(&jet, 8.0, Vec2::new(-1.5, -1.5), h, SolverMode::Parallel, 3.0);
    eprintln!("spin open");
    wall_run(&spin, 8.0, Vec2::ZERO, h, SolverMode::Parallel, 3.0);
}
