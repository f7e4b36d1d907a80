//! The jet swimmer under Sfakiotakis–Tsakiris drag. The paper says a
//! symmetric stroke cannot travel there and a faster close than open does. What the drag model
//! gives with the paper's masses (0.47 kg triangles): both strokes travel, the fast close about
//! twice as fast, and both travels are inertial — they vanish as the masses do, as Purcell's
//! scallop theorem requires of a reciprocal stroke without inertia (quadratic drag is odd and
//! homogeneous in velocity, so without inertia the path is rate-independent). The paper's
//! "cannot travel" is that inertia-free limit. Numbers: docs/reproduction.md.

use shoal::experiments::gait_rates;
use shoal_env::{DragDef, EnvironmentDef, StepSettings, SwimmerSpec};
use shoal_swimmers::jet::{JetController, JetStroke, JetSwimmerDef};
use shoal_swimmers::StrokeShape;

/// Stroke period, s (45 rad/s).
const PERIOD: f64 = std::f64::consts::TAU / 45.0;

/// Torque limit that lets the PI controller track both strokes under drag (the drag resists a
/// chamber with about 34 ω² N m; the fast close peaks near 15 kN m).
const TRACKING_TORQUE: f32 = 1.0e5;

fn jet(shape: StrokeShape, mass_scale: f32) -> SwimmerSpec {
    let d = JetSwimmerDef::default();
    SwimmerSpec::Jet {
        body: JetSwimmerDef {
            max_motor_torque: TRACKING_TORQUE,
            triangle_mass: d.triangle_mass * mass_scale,
            vertex_density: d.vertex_density * mass_scale,
            ..d
        },
        controller: JetController {
            stroke: JetStroke::Both,
            shape,
            ..JetController::default()
        },
    }
}

const FAST_CLOSE: StrokeShape = StrokeShape::Asymmetric {
    contraction_fraction: 0.25,
};

/// Forward speed (m/s) over 20 whole strokes after the 0.7 s start.
fn speed(spec: &SwimmerSpec, substeps: u32) -> f32 {
    let env = EnvironmentDef::Drag(DragDef::default());
    let settings = StepSettings {
        rigid_substeps: Some(substeps),
        ..StepSettings::default()
    };
    let duration = 0.7 + 20.0 * PERIOD;
    gait_rates(spec, &env, settings, duration, 0.7, None)
        .unwrap()
        .forward_speed
}

#[test]
fn jet_travel_under_drag_is_inertial_and_a_fast_close_travels_farther() {
    let sym = speed(&jet(StrokeShape::Sine, 1.0), 8);
    let fast = speed(&jet(FAST_CLOSE, 1.0), 8);
    // A tenth of the masses makes the sub-steps' stiffness ten times higher (λ|v|dt/m), hence
    // 64 sub-steps there (measured converged: 0.095 m/s at 64, 0.114 at 8).
    let sym_light = speed(&jet(StrokeShape::Sine, 0.1), 64);
    eprintln!("jet under drag: symmetric {sym:.3} m/s, fast close {fast:.3}, symmetric at mass x0.1 {sym_light:.3}");
    // Measured 1.146 m/s against 0.537: the fast close travels clearly farther (1.5x leaves
    // room for solver changes while failing if the strokes tie, as they did unsub-stepped).
    assert!(fast > 1.5 * sym, "fast close {fast} vs symmetric {sym}");
    assert!(sym > 0.0, "the symmetric stroke creeps forwards: {sym}");
    // Inertial: a tenth of the mass leaves under 0.3 of the travel (measured 0.18).
    assert!(
        sym_light.abs() < 0.3 * sym,
        "light symmetric {sym_light} vs {sym}"
    );
}

/// Why the drag environment sub-steps: at one rigid step per ms the one-iteration solve cannot
/// resolve the arms' drag impulses and the two strokes come out nearly tied; at 8 sub-steps
/// the result agrees with 16 to about 1 %.
#[test]
fn drag_substeps_converge_the_jet_stroke() {
    let spec = jet(FAST_CLOSE, 1.0);
    let (one, eight, sixteen) = (speed(&spec, 1), speed(&spec, 8), speed(&spec, 16));
    eprintln!("fast close under drag: 1 sub-step {one:.3} m/s, 8: {eight:.3}, 16: {sixteen:.3}");
    // Measured 1.146 and 1.142 (0.4 %); 3 % allows for solver changes.
    assert!(
        (eight - sixteen).abs() < 0.03 * sixteen,
        "8 vs 16 sub-steps: {eight} vs {sixteen}"
    );
    // Measured 0.642 at one sub-step: 44 % low.
    assert!(one < 0.8 * sixteen, "one sub-step {one} vs {sixteen}");
}
