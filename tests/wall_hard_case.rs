//! The wall hard case: a swimmer meeting the tank wall must not be shot back by it.
//!
//! The paper's swimmer oscillates internally at tens of m/s (the synchronous 14.32 Hz gait
//! drives its 1 kg front node at about ±28 m/s against the back nodes) while the water
//! (0.005 kg/m²) is far too light to cushion it: its scales reach the wall in both solver
//! modes. The rigid contact holds the front while the actuated sides push the rest off the
//! wall: measured in the 8 m tank, the centroid leaves the wall at up to 6.6 m/s (0.14 s
//! windows; up to 12.7 m/s mass-centre velocity), in `LiquidfunOrder` as in `Parallel`, and
//! the fluid's share of the kick is about a hundredth (docs/liquidfun-differences.md, "The
//! wall hard case"). The tests that state the wanted behaviour fail on the current code in
//! both modes and are ignored until the model is changed; the two that pin the cause pass.
//! Run them with `cargo test --release --test wall_hard_case -- --ignored --nocapture`
//! (minutes: each tank run is some seconds of simulated time).
//!
//! Tolerances: 3.5 m/s is two and a half times the gait's free swimming speed (1.4 m/s in the
//! 20 m tank; 1.95 m/s peak over 0.14 s windows in the 8 m tank run not shot back); a 3 m rebound is
//! well beyond the 2 m liquidfun-order rebound of the 20 m tank. The modes may differ by 30 %
//! in rebound: their Gauss–Seidel orders differ, and the tank's chaotic water makes single
//! runs scatter.

use glam::Vec2;
use shoal_env::{Environment, Simulation, StepSettings, Swimmer, SwimmerSpec, Tank, TankDef};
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
    let def = TankDef {
        side,
        ..TankDef::default()
    };
    let env = Box::new(Tank::new(def).unwrap());
    let settings = StepSettings {
        particle_mode: mode,
        ..StepSettings::default()
    };
    let source = Vec2::new(100.0, 0.0);
    let mut sim = Simulation::new(spec, center, heading, env, source, settings).unwrap();
    let along = Vec2::from_angle(heading);
    let (mut peak, mut far, mut rebound) = (0.0f32, f32::MIN, 0.0f32);
    let mut trail = [sim.pose().center; WINDOW];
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
#[ignore = "fails in both modes: the swimmer is shot back from the wall (see module doc)"]
fn sync_gait_meets_the_wall_without_a_shot() {
    let run = |mode| wall_run(&sync_gait(), 8.0, Vec2::ZERO, 0.0, mode, 5.5);
    let (peak_lf, far_lf, rebound_lf) = run(SolverMode::LiquidfunOrder);
    let (peak_p, far_p, rebound_p) = run(SolverMode::Parallel);
    // It must have reached the wall (the front node is 1.15 m ahead of the centroid; the
    // wall is at 4 m) for the test to mean anything.
    assert!(
        far_lf > 2.0 && far_p > 2.0,
        "no wall reached: {far_lf} {far_p}"
    );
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

/// The same at other stroke phases of arrival: starts 0.2 and 0.4 m either side of the
/// centre. Each mode is shot back from some starts and not others (see module doc); the
/// wanted behaviour is the same bound for every start. About 8 tank runs.
#[test]
#[ignore = "fails in both modes at some starts (see module doc)"]
fn sync_gait_meets_the_wall_at_any_phase() {
    let mut failures = Vec::new();
    for x0 in [-0.4, -0.2, 0.2, 0.4] {
        for mode in [SolverMode::LiquidfunOrder, SolverMode::Parallel] {
            eprint!("start x {x0}: ");
            let (peak, _, rebound) =
                wall_run(&sync_gait(), 8.0, Vec2::new(x0, 0.0), 0.0, mode, 5.5);
            if peak > 3.5 || rebound >= 3.0 {
                failures.push(format!(
                    "{mode:?} from x {x0}: {peak} m/s, rebound {rebound} m"
                ));
            }
        }
    }
    assert!(failures.is_empty(), "shot back: {failures:?}");
}

/// The jet swimmer driven into a corner of a 6 m tank, against the same swimmer in open water
/// (8 m tank, away from the walls): its centroid swings by several m/s within a stroke and at
/// the start of the strokes (open water, parallel mode: 7.85 m/s peak over 0.14 s windows), so
/// the bound is its own open-water peak plus 1 m/s rather than 3.5 m/s. Measured in the
/// parallel mode: 5.61 m/s in the corner. Ignored for its length (about 3 minutes).
#[test]
#[ignore = "long: four tank runs"]
fn jet_swimmer_in_a_corner_stays_bounded() {
    let spec = SwimmerSpec::Jet {
        body: JetSwimmerDef::default(),
        controller: JetController::default(),
    };
    let heading = std::f32::consts::FRAC_PI_4;
    for mode in [SolverMode::Parallel, SolverMode::LiquidfunOrder] {
        let (open, _, _) = wall_run(&spec, 8.0, Vec2::splat(-1.5), heading, mode, 3.0);
        let (peak, _, _) = wall_run(&spec, 6.0, Vec2::splat(1.2), heading, mode, 5.0);
        assert!(
            peak <= open + 1.0,
            "{mode:?}: jet peak centroid speed {peak} m/s in the corner, {open} m/s in open water"
        );
    }
}

/// A 90° phase-lead gait (which turns on the spot) pressed into a corner of a 6 m tank. In
/// open water its centroid's peak speed over 0.14 s windows is 0.42 m/s (parallel mode, 8 m
/// tank centre); measured in the corner: 27.0 m/s.
#[test]
#[ignore = "fails: shot out of the corner at 27 m/s (see module doc)"]
fn spinning_swimmer_in_a_corner_stays_bounded() {
    let spec = shoal::experiments::open_loop_gait(
        0.0,
        std::f32::consts::FRAC_PI_2,
        90.0,
        StrokeShape::Sine,
    );
    let heading = std::f32::consts::FRAC_PI_4;
    for mode in [SolverMode::Parallel, SolverMode::LiquidfunOrder] {
        let (peak, _, _) = wall_run(&spec, 6.0, Vec2::splat(1.6), heading, mode, 5.0);
        assert!(
            peak <= 3.5,
            "{mode:?}: spinning peak centroid speed {peak} m/s"
        );
    }
}

/// The cause, measured without any water: the synchronous gait started with its centroid
/// 1.4 m from a wall of the 8 m tank's walls (its front node 0.25 m from it) pushes off the
/// wall with its actuated sides and leaves at about 25 m/s (mass centre; measured 22 – 36 m/s
/// for starts 1.25 – 1.5 m from the wall). So the shot is rigid-body contact of the paper's
/// swimmer, not the particle pipeline: with water it is smaller (up to 12.7 m/s). When the
/// contact is changed so that this fails, update the module doc and un-ignore the tests above.
#[test]
fn the_wall_kick_needs_no_water() {
    let spec = sync_gait();
    let settings = StepSettings::default();
    let env = Box::new(WallsOnly);
    let source = Vec2::new(100.0, 0.0);
    let start = Vec2::new(4.0 - 1.4, 0.0);
    let mut sim = Simulation::new(&spec, start, 0.0, env, source, settings).unwrap();
    let bodies = sim.swimmer().bodies();
    let mut peak = 0.0f32;
    for _ in 0..300 {
        sim.run(10).unwrap();
        let (m, p) = bodies.iter().fold((0.0, Vec2::ZERO), |(m, p), &b| {
            let body = sim.world().body(b);
            (m + body.mass(), p + body.mass() * body.linear_velocity())
        });
        peak = peak.max((p / m).length());
    }
    eprintln!("no water: peak mass-centre speed {peak:.2} m/s");
    // Far above anything the strokes reach in open water (below 2 m/s): 10 m/s.
    assert!(peak > 10.0, "peak mass-centre speed {peak} m/s");
}

/// Where the kick comes from, step by step (8 m tank, the gait from the centre, both modes):
/// the swimmer's momentum change per step split into the fluid's part (the body velocities the
/// particle step hands back) and the rigid solve's part (contacts with the wall; the joints
/// are internal). Measured, largest per step once the strokes start: fluid 0.094 N s, rigid
/// 7.28 N s (`LiquidfunOrder`); fluid 0.086 N s, rigid 2.98 N s (`Parallel`). Asserted with
/// margins: the fluid's part below 0.5 N s in every step, the rigid part's largest step ten
/// times the fluid's. About 2 tank runs.
#[test]
#[ignore = "long: two tank runs; prints the split"]
fn the_wall_kick_is_the_rigid_contact() {
    use shoal_particles::RigidCoupling;
    for mode in [SolverMode::LiquidfunOrder, SolverMode::Parallel] {
        let def = TankDef {
            side: 8.0,
            ..TankDef::default()
        };
        let mut tank = Tank::new(def).unwrap();
        let s = StepSettings {
            particle_mode: mode,
            ..StepSettings::default()
        };
        let source = Vec2::new(100.0, 0.0);
        // The simulation's parts, to read the momentum between its stages.
        let mut world = shoal_rigid::World::new(Vec2::ZERO);
        let mut swimmer = Swimmer::build(&sync_gait(), &mut world, Vec2::ZERO, 0.0).unwrap();
        tank.setup(&mut world, &swimmer, &s).unwrap();
        let bodies = swimmer.bodies();
        let mut coupling = RigidCoupling::new();
        let momentum = |w: &shoal_rigid::World| -> Vec2 {
            bodies
                .iter()
                .map(|&b| w.body(b).mass() * w.body(b).linear_velocity())
                .sum()
        };
        let (mut fluid_max, mut rigid_max) = (0.0f32, 0.0f32);
        // Same order as `Simulation::step`, with the momentum read between the stages (the
        // time is an f32 product here, a rounding away from `Simulation::time`, which in this
        // chaotic run is enough to move the contact by a few strokes).
        for i in 0..4200u32 {
            let t = i as f32 * s.dt;
            swimmer.control(&mut world, source, t, s.dt).unwrap();
            tank.prepare_step(&mut world, &swimmer, s.dt).unwrap();
            let p0 = momentum(&world);
            let step = world.begin_step(s.dt, 1, 1).unwrap();
            let fluid = tank.fluid_mut().unwrap();
            coupling.gather(&world, fluid);
            fluid.step(s.dt, &mut coupling.bodies).unwrap();
            coupling.write_back(&mut world).unwrap();
            let p1 = momentum(&world);
            world.finish_step(&step);
            let p2 = momentum(&world);
            let (fluid_dp, rigid_dp) = ((p1 - p0).length(), (p2 - p1).length());
            if t > 0.7 {
                fluid_max = fluid_max.max(fluid_dp);
                rigid_max = rigid_max.max(rigid_dp);
            }
            if rigid_dp > 0.5 {
                eprintln!("{mode:?} t {t:.3}: fluid {fluid_dp:.3} N s, rigid {rigid_dp:.3} N s");
            }
        }
        eprintln!("{mode:?}: largest per step: fluid {fluid_max:.3} N s, rigid {rigid_max:.3} N s");
        assert!(
            fluid_max < 0.5,
            "{mode:?}: fluid impulse {fluid_max} N s in a step"
        );
        assert!(
            rigid_max > 10.0 * fluid_max,
            "{mode:?}: rigid impulse {rigid_max} N s against the fluid's {fluid_max} N s"
        );
    }
}

/// The 8 m tank's walls and no water.
struct WallsOnly;

impl Environment for WallsOnly {
    fn name(&self) -> &'static str {
        "walls_only"
    }

    fn setup(
        &mut self,
        world: &mut shoal_rigid::World,
        _swimmer: &Swimmer,
        _step: &StepSettings,
    ) -> shoal_env::EnvResult<()> {
        shoal_env::tank::build_walls(world, Vec2::ZERO, 8.0, 1.0)?;
        Ok(())
    }

    fn prepare_step(
        &mut self,
        _world: &mut shoal_rigid::World,
        _swimmer: &Swimmer,
        _dt: f32,
    ) -> shoal_env::EnvResult<()> {
        Ok(())
    }

    fn fluid(&self) -> Option<&shoal_particles::ParticleSystem> {
        None
    }

    fn fluid_mut(&mut self) -> Option<&mut shoal_particles::ParticleSystem> {
        None
    }
}
