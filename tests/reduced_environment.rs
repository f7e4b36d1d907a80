//! The default reduced environment (`EnvironmentDef::reduced_default()`, open water) against the
//! 20 m tank, in CI-sized runs.
//!
//! The reference is the 20 m tank's figures as documented in docs/accuracy.md ("The default
//! reduced environment"), not a tank run in the test: a 7 s run of the tank's ~22,700 particles
//! takes minutes on two cores, the open-water run seconds. The runs are deterministic, so the
//! documented figures are what `cloud_probe --env tank` prints today. Each band is the one the
//! environment is measured to meet, stated beside the target it is compared with.

use glam::Vec2;
use shoal::swimmers::{Chemotaxis, StrokeShape};
use shoal_env::run::wrap_angle;
use shoal_env::{EnvironmentDef, Simulation, StepSettings, SwimmerSpec};

const FRAC_PI_2: f32 = std::f32::consts::FRAC_PI_2;

/// 20 m tank, synchronous 14.32 Hz gait: speed along the heading over 2–7 s, m/s.
const TANK_SYNC_SPEED: f32 = 1.38;
/// 20 m tank, 90° right-lead gait: turning rate over 2–7 s, rad/s.
const TANK_RIGHT_LEAD_TURN: f32 = 3.017;
/// 20 m tank, 90° left-lead gait: turning rate over 2–7 s, rad/s.
const TANK_LEFT_LEAD_TURN: f32 = -3.22;

/// Speed along the heading at `from` s and turning rate, both over `from`..`to` s.
fn rates(spec: &SwimmerSpec, from: f64, to: f64) -> (f32, f32) {
    let settings = StepSettings::default();
    let env = EnvironmentDef::reduced_default().build().unwrap();
    let mut sim =
        Simulation::new(spec, Vec2::ZERO, 0.0, env, Vec2::new(1.0e3, 0.0), settings).unwrap();
    let dt = settings.dt as f64;
    let (first, last) = ((from / dt).round() as u64, (to / dt).round() as u64);
    sim.run(first).unwrap();
    let (p0, h0) = (sim.pose().center, sim.pose().heading);
    let (mut heading, mut previous) = (h0, h0);
    for _ in first..last {
        sim.step().unwrap();
        let h = sim.pose().heading;
        heading += wrap_angle(h - previous);
        previous = h;
    }
    let span = (to - from) as f32;
    let along = (sim.pose().center - p0).dot(Vec2::from_angle(h0));
    (along / span, (heading - h0) / span)
}

fn gait(phase_left: f32, phase_right: f32, angular_frequency: f32) -> SwimmerSpec {
    shoal::experiments::open_loop_gait(
        phase_left,
        phase_right,
        angular_frequency,
        StrokeShape::Sine,
    )
}

fn relative_gap(value: f32, reference: f32) -> f32 {
    (value - reference).abs() / reference.abs()
}

/// Synchronous strokes travel at the tank's speed within 10 % (the target; measured: 1.275 m/s,
/// −7.5 %, docs/accuracy.md).
#[test]
fn sync_gait_speed_is_near_the_tanks() {
    let (speed, turn) = rates(&gait(0.0, 0.0, 90.0), 2.0, 7.0);
    println!("sync gait: {speed:.3} m/s, {turn:.3} rad/s (tank {TANK_SYNC_SPEED} m/s)");
    assert!(
        relative_gap(speed, TANK_SYNC_SPEED) < 0.10,
        "speed {speed} m/s against the tank's {TANK_SYNC_SPEED}"
    );
    // Straight: the tank's drift over the window is 0.01 rad/s.
    assert!(turn.abs() < 0.1, "sync gait turns at {turn} rad/s");
}

/// 90° leads turn both ways within 10 % of the tank's rate (the target; measured +9.0 % and
/// +7.4 %).
#[test]
fn lead_gaits_turn_at_the_tanks_rate_both_ways() {
    let (_, right) = rates(&gait(0.0, FRAC_PI_2, 90.0), 2.0, 7.0);
    let (_, left) = rates(&gait(FRAC_PI_2, 0.0, 90.0), 2.0, 7.0);
    println!("right lead {right:.3} rad/s, left lead {left:.3} rad/s (tank {TANK_RIGHT_LEAD_TURN}, {TANK_LEFT_LEAD_TURN})");
    assert!(
        relative_gap(right, TANK_RIGHT_LEAD_TURN) < 0.10,
        "right lead {right} rad/s against the tank's {TANK_RIGHT_LEAD_TURN}"
    );
    assert!(
        relative_gap(left, TANK_LEFT_LEAD_TURN) < 0.10,
        "left lead {left} rad/s against the tank's {TANK_LEFT_LEAD_TURN}"
    );
}

/// At 1 Hz the strokes are too slow to push the water: no travel, as in the tank
/// (−0.01 m/s there; 0.1 m/s is a tenth of the fast gait's speed).
#[test]
fn slow_strokes_do_not_travel() {
    let (speed, _) = rates(&gait(0.0, 0.0, std::f32::consts::TAU), 2.0, 5.0);
    println!("1 Hz gait: {speed:.3} m/s");
    assert!(speed.abs() < 0.1, "1 Hz gait travels at {speed} m/s");
}

/// Swimmer C flees the source. In the paper's cloud the water it drags along pushes it to
/// 4–6 m/s and still accelerating; in open water it levels off (measured: 1.96, 1.98, 2.00, 2.03, 2.10, 2.12 m/s over
/// 8–10 … 18–20 s). Asserted: over 15–20 s no faster than over 10–15 s plus 10 % (a
/// steady swimmer's stroke-to-stroke spread is a few per cent), and below 3 m/s, under the
/// cloud's runaway.
#[test]
fn swimmer_c_does_not_run_away() {
    let settings = StepSettings::default();
    let env = EnvironmentDef::reduced_default().build().unwrap();
    let spec = SwimmerSpec::chemotaxis(Chemotaxis::SwimmerC);
    let mut sim =
        Simulation::new(&spec, Vec2::new(2.0, 0.5), 0.3, env, Vec2::ZERO, settings).unwrap();
    let steps = |s: f64| (s / settings.dt as f64).round() as u64;
    sim.run(steps(10.0)).unwrap();
    let a = sim.pose().center;
    sim.run(steps(5.0)).unwrap();
    let b = sim.pose().center;
    sim.run(steps(5.0)).unwrap();
    let c = sim.pose().center;
    let (early, late) = (a.distance(b) / 5.0, b.distance(c) / 5.0);
    println!("Swimmer C: {early:.3} m/s over 10–15 s, {late:.3} m/s over 15–20 s");
    assert!(late < 3.0, "C at {late} m/s");
    assert!(late < 1.1 * early, "C accelerates: {early} then {late} m/s");
}

/// A bad field is refused with its name before anything is built.
#[test]
fn bad_open_water_fields_are_named() {
    use shoal_env::OpenWaterDef;
    let cases = [
        (
            OpenWaterDef {
                fill: 0.0,
                ..OpenWaterDef::default()
            },
            "OpenWaterDef.fill",
        ),
        (
            OpenWaterDef {
                ring_hold_time: f32::NAN,
                ..OpenWaterDef::default()
            },
            "OpenWaterDef.ring_hold_time",
        ),
        (
            OpenWaterDef {
                ring_color: 0,
                ..OpenWaterDef::default()
            },
            "OpenWaterDef.ring_color",
        ),
    ];
    for (def, field) in cases {
        let e = EnvironmentDef::OpenWater(def).build().err().expect(field);
        assert!(e.to_string().contains(field), "{e} should name {field}");
    }
}
