//! The paper's motion-analysis behaviours, in short CI-sized runs.
//! Every run starts with the paper's 0.7 s unactuated settling; tolerances are stated per test.

use glam::Vec2;
use shoal_env::{
    run_recorded, DragDef, DragEnvironment, Environment, NoFluid, Recorder, RunSummary, Simulation,
    StepSettings, SwimmerSpec, Tank, TankDef,
};
use shoal_swimmers::StrokeShape;

const FRAC_PI_2: f32 = std::f32::consts::FRAC_PI_2;

fn gait(
    phase_left: f32,
    phase_right: f32,
    angular_frequency: f32,
    shape: StrokeShape,
) -> SwimmerSpec {
    shoal::experiments::open_loop_gait(phase_left, phase_right, angular_frequency, shape)
}

fn tank(side: f32) -> Box<dyn Environment> {
    Box::new(
        Tank::new(TankDef {
            side,
            ..TankDef::default()
        })
        .unwrap(),
    )
}

fn run(spec: &SwimmerSpec, env: Box<dyn Environment>, center: Vec2, seconds: f64) -> RunSummary {
    let settings = StepSettings::default();
    let mut sim = Simulation::new(spec, center, 0.0, env, Vec2::new(100.0, 0.0), settings).unwrap();
    let mut rec = Recorder::new(50).unwrap();
    let steps = (seconds / settings.dt as f64).round() as u64;
    run_recorded(&mut sim, steps, &mut rec, |_, _| {}).unwrap()
}

fn forward(s: &RunSummary) -> f32 {
    s.final_center.x - s.start_center.x
}

fn turned(s: &RunSummary) -> f32 {
    s.final_heading - s.start_heading
}

/// Synchronous strokes at 14.32 Hz travel forward in the tank; at 1 Hz, and without fluid,
/// they do not (docs/model.md §5). 10 m tank, 3 s (2.3 s of strokes).
#[test]
fn forward_swimming_needs_water_and_frequency() {
    let fast = run(
        &gait(0.0, 0.0, 90.0, StrokeShape::Sine),
        tank(10.0),
        Vec2::new(-2.5, 0.0),
        3.0,
    );
    let slow = run(
        &gait(0.0, 0.0, std::f32::consts::TAU, StrokeShape::Sine),
        tank(10.0),
        Vec2::new(-2.5, 0.0),
        3.0,
    );
    let dry = run(
        &gait(0.0, 0.0, 90.0, StrokeShape::Sine),
        Box::new(NoFluid),
        Vec2::new(-2.5, 0.0),
        3.0,
    );
    eprintln!(
        "forward: 14.32 Hz {:.3} m, 1 Hz {:.3} m, no fluid {:.3} m",
        forward(&fast),
        forward(&slow),
        forward(&dry)
    );
    // Clear travel: the paper's swimmer covers body lengths in seconds; 1 m in 2.3 s of strokes
    // is half a side length, far above the settling drift (measured: 2.3 m).
    assert!(forward(&fast) > 1.0, "14.32 Hz forward {}", forward(&fast));
    // "Does not travel": a small fraction (< 20 %) of the fast gait's travel.
    assert!(
        forward(&slow).abs() < 0.2 * forward(&fast),
        "1 Hz forward {}",
        forward(&slow)
    );
    // Without fluid momentum is conserved: the centroid can only wobble with the shape (< 2 %).
    assert!(
        dry.displacement < 0.02 * forward(&fast),
        "no-fluid displacement {}",
        dry.displacement
    );
}

/// Anti-phase sides swim backwards in the tank (docs/model.md §5).
#[test]
fn anti_phase_swims_backwards() {
    let s = run(
        &gait(0.0, std::f32::consts::PI, 90.0, StrokeShape::Sine),
        tank(10.0),
        Vec2::new(2.5, 0.0),
        3.0,
    );
    eprintln!("anti-phase forward {:.3} m", forward(&s));
    // Backwards by more than a quarter side length (measured: about -1.5 m).
    assert!(forward(&s) < -0.5, "anti-phase forward {}", forward(&s));
}

/// A 90-degree lead of the right side turns the swimmer left, the reverse turns it right, in
/// the tank and without fluid, and more slowly without fluid (docs/model.md §5).
#[test]
fn phase_lead_turns_towards_the_lagging_side() {
    let right_leads = gait(0.0, FRAC_PI_2, 90.0, StrokeShape::Sine);
    let left_leads = gait(FRAC_PI_2, 0.0, 90.0, StrokeShape::Sine);
    let tank_left = turned(&run(&right_leads, tank(10.0), Vec2::ZERO, 2.0));
    let tank_right = turned(&run(&left_leads, tank(10.0), Vec2::ZERO, 2.0));
    let dry_left = turned(&run(&right_leads, Box::new(NoFluid), Vec2::ZERO, 2.0));
    let dry_right = turned(&run(&left_leads, Box::new(NoFluid), Vec2::ZERO, 2.0));
    eprintln!("turned in 1.3 s of strokes: tank {tank_left:.2} / {tank_right:.2} rad, no fluid {dry_left:.2} / {dry_right:.2} rad");
    // A clear turn: more than 0.5 rad in 1.3 s of strokes.
    assert!(
        tank_left > 0.5 && tank_right < -0.5,
        "tank {tank_left} {tank_right}"
    );
    assert!(
        dry_left > 0.2 && dry_right < -0.2,
        "no fluid {dry_left} {dry_right}"
    );
    assert!(
        tank_left > dry_left && -tank_right > -dry_right,
        "tank must turn faster"
    );
}

fn drag() -> Box<dyn Environment> {
    Box::new(DragEnvironment::new(DragDef::default()))
}

fn light(spec: SwimmerSpec, mass_scale: f32) -> SwimmerSpec {
    match spec {
        SwimmerSpec::Triangle {
            mut body,
            pacemaker,
            control,
        } => {
            body.node_mass *= mass_scale;
            body.scale.mass *= mass_scale;
            SwimmerSpec::Triangle {
                body,
                pacemaker,
                control,
            }
        }
        jet => jet,
    }
}

/// Drag environment. Without inertia a reciprocal stroke cannot swim (Purcell's scallop
/// theorem): quadratic drag is odd in velocity and homogeneous of degree 2, so the force balance
/// is rate-independent and any stroke that retraces its shapes — fast or slow, symmetric or not
/// in time — retraces its path. The paper's swimmer has inertia (1 kg nodes), which breaks that:
/// the asymmetric stroke (slow contraction, fast expansion) then swims, while the symmetric one
/// only creeps. The test shows all three: symmetric creep << asymmetric travel, and both vanish
/// as inertia is removed.
#[test]
fn drag_reciprocal_strokes_need_inertia_and_asymmetry() {
    let symmetric = gait(0.0, 0.0, 90.0, StrokeShape::Sine);
    let asymmetric = gait(
        0.0,
        0.0,
        90.0,
        StrokeShape::Asymmetric {
            contraction_fraction: 0.75,
        },
    );
    // Measure over whole cycles after the start-up transient: from 2 s to 6 s (57 cycles).
    let travel = |spec: &SwimmerSpec| {
        let a = run(spec, drag(), Vec2::ZERO, 2.0);
        let b = run(spec, drag(), Vec2::ZERO, 6.0);
        forward(&b) - forward(&a)
    };
    let sym_heavy = travel(&symmetric);
    let sym_light = travel(&light(symmetric, 0.1));
    let asym_heavy = travel(&asymmetric);
    let asym_light = travel(&light(asymmetric, 0.1));
    eprintln!("drag travel 2-6 s: symmetric {sym_heavy:.3} m (mass x0.1: {sym_light:.3}), asymmetric {asym_heavy:.3} m (x0.1: {asym_light:.3})");
    // With the paper's inertia the asymmetric stroke swims: metres in 4 s (measured 7.3 m).
    assert!(asym_heavy.abs() > 2.0, "asymmetric {asym_heavy}");
    // The symmetric stroke only creeps: under a quarter of that (measured 12 %).
    assert!(
        sym_heavy.abs() < 0.25 * asym_heavy.abs(),
        "symmetric creep {sym_heavy}"
    );
    // A tenth of the mass removes most of both (measured: 1/16 and 1/8): the travel is inertial.
    assert!(
        sym_light.abs() < 0.3 * sym_heavy.abs(),
        "light symmetric {sym_light}"
    );
    assert!(
        asym_light.abs() < 0.3 * asym_heavy.abs(),
        "light asymmetric {asym_light}"
    );
}
