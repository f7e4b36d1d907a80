//! The wall hard case: a swimmer meeting the tank wall must not be shot back by it.
//!
//! The paper's swimmer oscillates internally at tens of m/s (the synchronous 14.32 Hz gait
//! drives its 1 kg front node at about ±28 m/s against the back nodes) while the water
//! (0.005 kg/m²) is far too light to cushion it: its scales reach the wall in both solver
//! modes. The rigid contact holds the front while the actuated sides push the rest off the
//! wall: measured in the 8 m tank, the centroid leaves the wall at up to 6.6 m/s (0.14 s
//! windows; up to 12.7 m/s mass-centre velocity), in liquidfun 1.1 itself (its run kept as
//! `trace_swimmer_tank8.csv`), in `LiquidfunOrder` (which reproduces that run bit for bit) as in
//! `Parallel`, and the fluid's share of the kick is about a hundredth (docs/walls.md, "Why it
//! happens"). Whatever stops the front node at the wall takes its stroke momentum, so no
//! contact model removes the push-off; evaluations end a trial at the wall instead
//! (`Walls::EndTrial`, tests/wall_trials.rs). The tests that state the behaviour the model lacks
//! fail in both modes and are ignored (they print what they measure); the three that pin the
//! cause pass.
//! A force limit on the actuated sides (`EdgeSpring::max_force`) does not remove the kick: the
//! actuators push off the wall with no more force than they use in open water (6.2 kN for the
//! sync gait, up to 36.7 kN for the other gaits), so a limit that leaves open water untouched
//! is never reached at the wall, and limits far below it (2 kN, 500 N dry) still leave a kick
//! (`dry_wall_kick_against_the_force_limit`, `open_water_actuator_forces_reach_the_wall_kicks`).
//! Run them with `cargo test --release --test wall_hard_case -- --ignored --nocapture`
//! (minutes: each tank run is some seconds of simulated time).
//!
//! Tolerances: 3.5 m/s is two and a half times the gait's free swimming speed (1.4 m/s in the
//! 20 m tank; 1.95 m/s peak over 0.14 s windows in the 8 m tank run not shot back); a 3 m rebound is
//! well beyond liquidfun's 1.95 m rebound in the 20 m tank (from the centre, which meets the wall
//! at a kind phase; docs/walls.md). The modes may differ by 30 %
//! in rebound: their Gauss–Seidel orders differ, and the tank's chaotic water makes single
//! runs scatter.

mod common;

#[path = "../examples/shared/wall_kick.rs"]
mod wall_kick;

use glam::Vec2;
use shoal_env::{Environment, Simulation, StepSettings, Swimmer, SwimmerSpec, Tank, TankDef};
use shoal_particles::SolverMode;
use shoal_swimmers::jet::{JetController, JetSwimmerDef};
use shoal_swimmers::{Chemotaxis, StrokeShape};
use wall_kick::{actuator_force, WallsOnly};

/// Samples per speed window: 0.14 s, one jet stroke (45 rad/s) and two triangle strokes
/// (90 rad/s), so the strokes' own back-and-forth (the jet's centroid swings at 11 m/s within
/// a stroke in open water) averages out and what is left is travel.
const WINDOW: usize = 14;

/// Peak centroid speed (m/s, displacement over [`WINDOW`] 10 ms samples, once the strokes
/// start at 0.7 s), the farthest distance reached along `heading` and the rebound from it (m),
/// and the peak actuator force once the strokes start (N, every step) of `spec` started at
/// `center` facing `heading` in a `side` m tank in `mode`.
fn wall_run(
    spec: &SwimmerSpec,
    side: f32,
    center: Vec2,
    heading: f32,
    mode: SolverMode,
    seconds: f64,
) -> (f32, f32, f32, f32) {
    tank_run(
        spec,
        side,
        center,
        heading,
        mode,
        seconds,
        Vec2::new(100.0, 0.0),
    )
}

/// [`wall_run`] with the chemical source at `source`.
fn tank_run(
    spec: &SwimmerSpec,
    side: f32,
    center: Vec2,
    heading: f32,
    mode: SolverMode,
    seconds: f64,
    source: Vec2,
) -> (f32, f32, f32, f32) {
    let def = TankDef {
        side,
        ..TankDef::default()
    };
    let env = Box::new(Tank::new(def).unwrap());
    let settings = StepSettings {
        particle_mode: mode,
        ..StepSettings::default()
    };
    let mut sim = Simulation::new(spec, center, heading, env, source, settings).unwrap();
    let along = Vec2::from_angle(heading);
    let (mut peak, mut far, mut rebound, mut force) = (0.0f32, f32::MIN, 0.0f32, 0.0f32);
    let mut trail = [sim.pose().center; WINDOW];
    let samples = (seconds / 0.01).round() as usize;
    for i in 0..samples {
        for _ in 0..10 {
            sim.run(1).unwrap();
            if i >= 70 {
                force = force.max(actuator_force(&sim));
            }
        }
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
    eprintln!(
        "{mode:?}: peak {peak:.2} m/s, farthest {far:.2} m, rebound {rebound:.2} m, \
         actuator force {force:.0} N"
    );
    (peak, far, rebound, force)
}

fn sync_gait() -> SwimmerSpec {
    shoal::experiments::open_loop_gait(0.0, 0.0, 90.0, StrokeShape::Sine)
}

/// The synchronous gait from the centre of an 8 m tank meets the wall at about 3.6 s.
#[test]
#[ignore = "fails in both modes: the swimmer is shot back from the wall (see module doc)"]
fn sync_gait_meets_the_wall_without_a_shot() {
    let run = |mode| wall_run(&sync_gait(), 8.0, Vec2::ZERO, 0.0, mode, 5.5);
    let (peak_lf, far_lf, rebound_lf, _) = run(SolverMode::LiquidfunOrder);
    let (peak_p, far_p, rebound_p, _) = run(SolverMode::Parallel);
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
            let (peak, _, rebound, _) =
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
        let (open, _, _, _) = wall_run(&spec, 8.0, Vec2::splat(-1.5), heading, mode, 3.0);
        let (peak, _, _, _) = wall_run(&spec, 6.0, Vec2::splat(1.2), heading, mode, 5.0);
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
        let (peak, _, _, _) = wall_run(&spec, 6.0, Vec2::splat(1.6), heading, mode, 5.0);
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
    let (peak, force) = dry_wall_kick(&sync_gait());
    eprintln!("no water: peak mass-centre speed {peak:.2} m/s, actuator force {force:.0} N");
    // Far above anything the strokes reach in open water (below 2 m/s): 10 m/s.
    assert!(peak > 10.0, "peak mass-centre speed {peak} m/s");
}

/// liquidfun itself is shot back, and `LiquidfunOrder` is liquidfun here: the sync gait from
/// the centre of the 8 m tank as liquidfun 1.1 ran it (`trace_swimmer_tank8.csv`, printed by
/// tools/liquidfun-bench/swimmer.cpp: centroid, mass centre and its velocity, live particles
/// every 10 steps to 5.5 s, through the wall contact at 3.7 s and the rebound) is reproduced
/// with zero differing values, and the file's own centroid samples (those of `tank_run`, every
/// 10 ms) give liquidfun's peak and rebound: 6.57 m/s and 5.55 m, beyond the bounds the
/// ignored tests above ask for (3.5 m/s, 3 m). Some seconds (5,500 steps of 3,666 particles).
#[test]
fn liquidfun_is_shot_back_and_liquidfun_order_reproduces_it() {
    let table = common::read_trace("trace_swimmer_tank8.csv");
    let def = TankDef {
        side: 8.0,
        ..TankDef::default()
    };
    let env = Box::new(Tank::new(def).unwrap());
    let settings = StepSettings {
        particle_mode: SolverMode::LiquidfunOrder,
        ..StepSettings::default()
    };
    let source = Vec2::new(100.0, 0.0);
    let mut sim = Simulation::new(&sync_gait(), Vec2::ZERO, 0.0, env, source, settings).unwrap();
    let bodies = sim.swimmer().bodies();
    let mut centroids = Vec::with_capacity(table.rows.len());
    for row in &table.rows {
        let step = row[table.col("step")] as u64;
        sim.run(step - sim.steps()).unwrap();
        let (mut m, mut c, mut p) = (0.0f32, Vec2::ZERO, Vec2::ZERO);
        for &b in &bodies {
            let body = sim.world().body(b);
            m += body.mass();
            c += body.mass() * body.world_center();
            p += body.mass() * body.linear_velocity();
        }
        let (centroid, mc, mv) = (sim.pose().center, c / m, p / m);
        let particles = sim.environment().fluid().unwrap().live_count();
        let ours = [
            centroid.x,
            centroid.y,
            mc.x,
            mc.y,
            mv.x,
            mv.y,
            particles as f32,
        ];
        let names = ["cx", "cy", "mx", "my", "mvx", "mvy", "particles"];
        for (name, value) in names.iter().zip(ours) {
            // %.9g round-trips an f32 exactly, so equality is bit for bit.
            let reference = row[table.col(name)] as f32;
            assert_eq!(value, reference, "step {step}: {name}");
        }
        let i = table.col("cx");
        centroids.push(Vec2::new(row[i] as f32, row[i + 1] as f32));
    }
    // tank_run's measures, on liquidfun's samples (row k + 1 is tank_run's sample k).
    let (mut peak, mut far, mut rebound) = (0.0f32, f32::MIN, 0.0f32);
    let mut trail = [centroids[0]; WINDOW];
    for (i, &c) in centroids[1..].iter().enumerate() {
        if i >= 70 + WINDOW {
            peak = peak.max((c - trail[i % WINDOW]).length() / (WINDOW as f32 * 0.01));
        }
        trail[i % WINDOW] = c;
        far = far.max(c.x);
        rebound = rebound.max(far - c.x);
    }
    eprintln!("liquidfun: peak {peak:.2} m/s, farthest {far:.2} m, rebound {rebound:.2} m");
    assert!(far > 2.0, "no wall reached: farthest {far} m");
    assert!(
        peak > 3.5 && rebound >= 3.0,
        "liquidfun not shot back: {peak} m/s, rebound {rebound} m"
    );
}

/// The sync gait with its actuated sides limited to `max_force` (N).
fn limited_sync_gait(max_force: f32) -> SwimmerSpec {
    let mut spec = sync_gait();
    if let SwimmerSpec::Triangle { body, .. } = &mut spec {
        body.actuated_spring.max_force = max_force;
    }
    spec
}

/// Peak mass-centre speed (m/s) and peak actuator force (N, after 0.7 s) of `spec` started
/// with its centroid 1.4 m from a wall of the 8 m tank's walls, without water, over 3 s.
fn dry_wall_kick(spec: &SwimmerSpec) -> (f32, f32) {
    let settings = StepSettings::default();
    let env = Box::new(WallsOnly);
    let source = Vec2::new(100.0, 0.0);
    let start = Vec2::new(4.0 - 1.4, 0.0);
    let mut sim = Simulation::new(spec, start, 0.0, env, source, settings).unwrap();
    let bodies = sim.swimmer().bodies();
    let (mut peak, mut force) = (0.0f32, 0.0f32);
    for i in 0..3000 {
        sim.run(1).unwrap();
        if i >= 700 {
            force = force.max(actuator_force(&sim));
        }
        let (m, p) = bodies.iter().fold((0.0, Vec2::ZERO), |(m, p), &b| {
            let body = sim.world().body(b);
            (m + body.mass(), p + body.mass() * body.linear_velocity())
        });
        peak = peak.max((p / m).length());
    }
    (peak, force)
}

/// The dry wall kick against the actuator force limit: prints the peak mass-centre speed for
/// a range of limits (the figures in docs/walls.md).
#[test]
#[ignore = "a scan that prints figures"]
fn dry_wall_kick_against_the_force_limit() {
    for limit in [
        f32::INFINITY,
        40000.0,
        20000.0,
        10000.0,
        7000.0,
        5000.0,
        3000.0,
        2000.0,
        1000.0,
        500.0,
    ] {
        let (peak, force) = dry_wall_kick(&limited_sync_gait(limit));
        eprintln!(
            "limit {limit} N: peak mass-centre speed {peak:.2} m/s, actuator force {force:.0} N"
        );
    }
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

/// Why an actuator force limit cannot remove the kick: the actuated sides' peak force in open
/// water (10 m tank, started 2 m behind the centre so that no scale comes near a wall in 3 s,
/// default mode, unlimited actuators), for the shipped gaits and Swimmers A, B and C, reaches
/// the actuator force of the dry wall kick. Measured: sync 90 rad/s 6,219 N, sync 1 Hz
/// 35,413 N, anti-phase 9,356 N, right lead 36,688 N, A 36,448 N, B 29,507 N, C 35,475 N;
/// the dry kick 9,543 N, and with water, in the 8 m tank, 6,231 N (sync gait). So any limit
/// that leaves open water untouched is above the wall forces. About 10 minutes (7 tank runs).
#[test]
#[ignore = "long: seven tank runs; prints the open-water actuator forces"]
fn open_water_actuator_forces_reach_the_wall_kicks() {
    use std::f32::consts::{FRAC_PI_2, PI, TAU};
    let gait = shoal::experiments::open_loop_gait;
    let source = Vec2::new(0.0, 3.0);
    let cases = [
        ("sync 90 rad/s", gait(0.0, 0.0, 90.0, StrokeShape::Sine)),
        ("sync 1 Hz", gait(0.0, 0.0, TAU, StrokeShape::Sine)),
        ("anti-phase", gait(0.0, PI, 90.0, StrokeShape::Sine)),
        ("right lead", gait(0.0, FRAC_PI_2, 90.0, StrokeShape::Sine)),
        ("Swimmer A", SwimmerSpec::chemotaxis(Chemotaxis::SwimmerA)),
        ("Swimmer B", SwimmerSpec::chemotaxis(Chemotaxis::SwimmerB)),
        ("Swimmer C", SwimmerSpec::chemotaxis(Chemotaxis::SwimmerC)),
    ];
    let start = Vec2::new(-2.0, 0.0);
    let mut worst = 0.0f32;
    for (name, spec) in cases {
        eprint!("{name}: ");
        let mode = SolverMode::Parallel;
        let (_, _, _, force) = tank_run(&spec, 10.0, start, 0.0, mode, 3.0, source);
        worst = worst.max(force);
    }
    let (_, kick) = dry_wall_kick(&sync_gait());
    eprintln!("open water: peak actuator force {worst:.0} N; dry wall kick {kick:.0} N");
    assert!(
        worst >= kick,
        "open water {worst} N below the wall kick's {kick} N: a limit between them would do"
    );
}

/// The limit read from `SHOAL_SCAN_LIMIT` (N; infinite when unset), for the two scans below,
/// which are run one process per limit.
fn scan_limit() -> f32 {
    std::env::var("SHOAL_SCAN_LIMIT").map_or(f32::INFINITY, |v| v.parse().unwrap())
}

/// The sync gait from the centre of the 8 m tank (`LiquidfunOrder`, where this start is shot
/// back) with the actuator limit `SHOAL_SCAN_LIMIT`: prints peak, rebound and the actuator
/// force. One tank run.
#[test]
#[ignore = "a scan that prints figures"]
fn sync_gait_at_the_wall_against_the_force_limit() {
    let limit = scan_limit();
    eprint!("limit {limit} N: ");
    let spec = limited_sync_gait(limit);
    wall_run(&spec, 8.0, Vec2::ZERO, 0.0, SolverMode::LiquidfunOrder, 5.5);
}

/// The sync gait's open-water speed with the actuator limit `SHOAL_SCAN_LIMIT`: centroid
/// displacement along +x from 2 s to 5 s over 3 s, 10 m tank, started 3.5 m behind the
/// centre (the front stays 1 m from the wall), default mode. One tank run.
#[test]
#[ignore = "a scan that prints figures"]
fn sync_gait_speed_against_the_force_limit() {
    let limit = scan_limit();
    let def = TankDef {
        side: 10.0,
        ..TankDef::default()
    };
    let env = Box::new(Tank::new(def).unwrap());
    let source = Vec2::new(100.0, 0.0);
    let spec = limited_sync_gait(limit);
    let start = Vec2::new(-3.5, 0.0);
    let s = StepSettings {
        particle_mode: SolverMode::Parallel,
        ..StepSettings::default()
    };
    let mut sim = Simulation::new(&spec, start, 0.0, env, source, s).unwrap();
    sim.run(2000).unwrap();
    let x2 = sim.pose().center.x;
    sim.run(3000).unwrap();
    let x5 = sim.pose().center.x;
    eprintln!(
        "limit {limit} N: x {x2:.3} m at 2 s, {x5:.3} m at 5 s, speed {:.3} m/s",
        (x5 - x2) / 3.0
    );
}
