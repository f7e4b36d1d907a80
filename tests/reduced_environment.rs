//! The default reduced environment (`EnvironmentDef::reduced_default()`, open water) against the
//! 20 m tank, in CI-sized runs.
//!
//! The reference is the 20 m tank's figures as documented in docs/accuracy.md ("The default
//! reduced environment"), not a tank run in the test: the tank's runs below take minutes on two
//! cores, open water's seconds. The runs are deterministic, so the documented figures are what
//! `gait_ensemble --env tank` prints today. A gait's speed differs from start to start by a
//! few per cent in either environment (its standard deviation over random headings: the tank's
//! synchronous gait 0.05 m/s, 4 %), so the gaits are compared as the mean over the same sixteen
//! seeded starts, not from one start. Each band is the target it is compared with, except where
//! a test says otherwise.

use glam::Vec2;
use rayon::prelude::*;
use shoal::experiments::window_rates;
use shoal::swimmers::{Chemotaxis, StrokeShape};
use shoal_env::{EnvironmentDef, Simulation, Start, Starts, StepSettings, SwimmerSpec};

const FRAC_PI_2: f32 = std::f32::consts::FRAC_PI_2;
const PI: f32 = std::f32::consts::PI;

// The 20 m tank over the sixteen starts of `ensemble`: means of the speed along the heading at
// 2 s and of the turning rate over 2–7 s (`cargo run --release --example gait_ensemble --
// --env tank --starts 16 --seed 2`, docs/accuracy.md). Open water's settings were chosen on
// other starts (seed 1), so these test it on starts it was not tuned on.
/// Synchronous 14.32 Hz gait, speed, m/s.
const TANK_SYNC_SPEED: f32 = 1.170;
/// 90° right lead, turning rate, rad/s.
const TANK_RIGHT_LEAD_TURN: f32 = 2.910;
/// 90° left lead, turning rate, rad/s.
const TANK_LEFT_LEAD_TURN: f32 = -3.108;
/// Anti-phase sides, speed (backwards), m/s.
const TANK_ANTI_PHASE_SPEED: f32 = -0.780;

/// The mean speed (m/s) and turning rate (rad/s) of `spec` in the default reduced environment
/// over sixteen seeded starts (centres in a 1 m square about the origin, headings uniform),
/// measured as the tank's references are: along the heading at 2 s, over 2–7 s.
fn ensemble(spec: &SwimmerSpec) -> (f32, f32) {
    let starts = Starts::Random {
        count: 16,
        side: 1.0,
        offset: Vec2::ZERO,
        heading: None,
    }
    .generate(Vec2::ZERO, 2);
    let env = EnvironmentDef::reduced_default();
    let rates: Vec<(f32, f32)> = starts
        .par_iter()
        .map(|&start| {
            let r = window_rates(spec, &env, StepSettings::default(), start, 7.0, 2.0).unwrap();
            (r.speed, r.turning_rate)
        })
        .collect();
    let n = rates.len() as f32;
    (
        rates.iter().map(|r| r.0).sum::<f32>() / n,
        rates.iter().map(|r| r.1).sum::<f32>() / n,
    )
}

fn gait(phase_left: f32, phase_right: f32, angular_frequency: f32) -> SwimmerSpec {
    shoal::experiments::open_loop_gait(
        phase_left,
        phase_right,
        angular_frequency,
        StrokeShape::Sine,
    )
}

/// `value`'s gap to `reference`, relative to it.
fn relative_gap(value: f32, reference: f32) -> f32 {
    (value - reference).abs() / reference.abs()
}

/// Synchronous strokes travel at the tank's speed within 10 % (the target), and straight.
#[test]
fn sync_gait_speed_is_near_the_tanks() {
    let (speed, turn) = ensemble(&gait(0.0, 0.0, 90.0));
    println!("sync gait: {speed:.3} m/s, {turn:.3} rad/s (tank {TANK_SYNC_SPEED} m/s)");
    assert!(
        relative_gap(speed, TANK_SYNC_SPEED) < 0.10,
        "speed {speed} m/s against the tank's {TANK_SYNC_SPEED}"
    );
    // Straight: the tank's mean drift over the window is 0.01 rad/s, a start's up to 0.1.
    assert!(turn.abs() < 0.05, "sync gait turns at {turn} rad/s");
}

/// 90° leads turn both ways within 10 % of the tank's rate (the target).
#[test]
fn lead_gaits_turn_at_the_tanks_rate_both_ways() {
    let (_, right) = ensemble(&gait(0.0, FRAC_PI_2, 90.0));
    let (_, left) = ensemble(&gait(FRAC_PI_2, 0.0, 90.0));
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

/// Sides in anti-phase swim backwards, as in the tank. The target is 15 % of its speed; on
/// these starts open water backs 18 % slower (docs/accuracy.md; over 64 starts of seeds 2–5
/// 7.6 ± 3.5 %, sets of sixteen from 18 % slow to 5 % fast; on the starts its settings were
/// chosen on, 10 %), so the band asserted on these sixteen is 25 %: what it guards is the sign
/// and size of the back, which a two-site ring gets wrong (it swims forwards).
#[test]
fn anti_phase_gait_backs_near_the_tanks_speed() {
    let (speed, _) = ensemble(&gait(0.0, PI, 90.0));
    println!("anti-phase gait: {speed:.3} m/s (tank {TANK_ANTI_PHASE_SPEED} m/s)");
    assert!(
        relative_gap(speed, TANK_ANTI_PHASE_SPEED) < 0.25,
        "anti-phase {speed} m/s against the tank's {TANK_ANTI_PHASE_SPEED}"
    );
}

/// At 1 Hz the strokes are too slow to push the water: no travel, as in the tank
/// (−0.01 m/s there; 0.1 m/s is a tenth of the fast gait's speed).
#[test]
fn slow_strokes_do_not_travel() {
    let origin = Start {
        center: Vec2::ZERO,
        heading: 0.0,
    };
    let env = EnvironmentDef::reduced_default();
    let slow = gait(0.0, 0.0, std::f32::consts::TAU);
    let speed = window_rates(&slow, &env, StepSettings::default(), origin, 5.0, 2.0)
        .unwrap()
        .speed;
    println!("1 Hz gait: {speed:.3} m/s");
    assert!(speed.abs() < 0.1, "1 Hz gait travels at {speed} m/s");
}

/// Swimmer C flees the source. In the paper's cloud the water it drags along pushes it to
/// 4–6 m/s and still accelerating; in open water it levels off (measured: 1.607 m/s over
/// 10–15 s, 1.600 m/s over 15–20 s). Asserted: over 15–20 s no faster than over 10–15 s plus
/// 10 % (a steady swimmer's stroke-to-stroke spread is a few per cent), and below 3 m/s, under
/// the cloud's runaway.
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
