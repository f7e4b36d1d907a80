//! Property test of scenario validation: scenarios with every numeric field drawn from wide
//! ranges (zero, negatives, NaN, infinities, huge and tiny values, and values near the
//! defaults) are either refused by `Scenario::validate` with an error naming a field, or build
//! and run 200 steps without a panic, ending with a finite swimmer or a reported `Unstable`.
//!
//! Work is bounded by the scenario's own limits (the test lowers the particle limit to 4,000
//! so that an accepted scenario's 200 steps take a fraction of a second), and the seed is
//! fixed, so the same cases run every time.

use glam::Vec2;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use shoal::env::{
    DragDef, EnvError, EnvironmentDef, MobileTankDef, ParticleCloudDef, Scenario, ScenarioError,
    Start, Starts, StepSettings, SwimmerSpec, TankDef, TriangleControl,
};
use shoal_swimmers::jet::{JetController, JetSwimmerDef};
use shoal_swimmers::triangle::TriangleSwimmerDef;
use shoal_swimmers::{Chemotaxis, Pacemaker, SideDrive};

/// A float from the whole range a careless file or an optimiser might write.
fn wild_f32() -> impl Strategy<Value = f32> {
    prop_oneof![
        3 => (-3.0f32..3.0).prop_map(|e| 10f32.powf(e)),
        1 => (-3.0f32..3.0).prop_map(|e| -(10f32.powf(e))),
        1 => Just(0.0f32),
        1 => Just(-0.0f32),
        1 => Just(f32::NAN),
        1 => Just(f32::INFINITY),
        1 => Just(f32::NEG_INFINITY),
        1 => Just(1e30f32),
        1 => Just(1e-30f32),
        1 => Just(f32::MIN_POSITIVE),
        1 => Just(f32::MAX),
        1 => any::<f32>(),
    ]
}

/// A count: zero, small, typical, huge.
fn wild_u32() -> impl Strategy<Value = u32> {
    prop_oneof![
        Just(0u32),
        1u32..4,
        1u32..100,
        Just(1_000_000u32),
        Just(u32::MAX),
        any::<u32>(),
    ]
}

/// Each field keeps its default with probability one half, else takes a wild value, so that
/// cases near the valid region (one or two odd fields) are common.
#[derive(Clone, Debug)]
struct Knobs {
    floats: Vec<Option<f32>>,
    counts: Vec<Option<u32>>,
    environment: u8,
    swimmer: u8,
    starts_random: bool,
    duration: f64,
}

fn knobs() -> impl Strategy<Value = Knobs> {
    (
        prop::collection::vec(prop::option::weighted(0.15, wild_f32()), 40),
        prop::collection::vec(prop::option::weighted(0.15, wild_u32()), 12),
        0u8..5,
        0u8..3,
        any::<bool>(),
        prop_oneof![
            Just(0.2f64),
            Just(0.0),
            Just(-1.0),
            Just(f64::NAN),
            Just(1e30),
            1e-6f64..10.0
        ],
    )
        .prop_map(
            |(floats, counts, environment, swimmer, starts_random, duration)| Knobs {
                floats,
                counts,
                environment,
                swimmer,
                starts_random,
                duration,
            },
        )
}

/// Builds the scenario the knobs describe, from the defaults.
fn scenario(k: &Knobs) -> Scenario {
    let mut fi = k.floats.iter();
    let mut f = |default: f32| fi.next().copied().flatten().unwrap_or(default);
    let mut ci = k.counts.iter();
    let mut c = |default: u32| ci.next().copied().flatten().unwrap_or(default);
    let water = |f: &mut dyn FnMut(f32) -> f32| {
        let mut w = shoal::env::water::WaterDef::default();
        w.radius = f(w.radius);
        w.density = f(w.density);
        w.pressure_strength = f(w.pressure_strength);
        w.damping_strength = f(w.damping_strength);
        w.gravity = Vec2::new(f(0.0), f(0.0));
        w
    };
    let environment = match k.environment {
        0 => {
            let mut d = TankDef {
                side: 8.0,
                ..TankDef::default()
            };
            d.side = f(d.side);
            d.wall_thickness = f(d.wall_thickness);
            d.center = Vec2::new(f(0.0), f(0.0));
            d.water = water(&mut f);
            d.groups = c(d.groups);
            EnvironmentDef::Tank(d)
        }
        1 => {
            let mut d = ParticleCloudDef::default();
            d.reach_body_lengths = f(d.reach_body_lengths);
            d.creation_area_ratio = f(d.creation_area_ratio);
            d.restoring_stiffness = f(d.restoring_stiffness);
            d.max_restoring_acceleration = f(d.max_restoring_acceleration);
            d.restoring_damping = f(d.restoring_damping);
            d.injection_offset = f(d.injection_offset);
            d.velocity_time_constant = f(d.velocity_time_constant);
            d.stray_margin = f(d.stray_margin);
            d.water = water(&mut f);
            d.groups = c(d.groups);
            d.exchanges_per_step = c(d.exchanges_per_step);
            d.max_refill_per_step = c(d.max_refill_per_step);
            d.band_injections = c(d.band_injections);
            EnvironmentDef::Cloud(d)
        }
        2 => {
            let mut d = MobileTankDef::default();
            d.reach_body_lengths = f(d.reach_body_lengths);
            d.wall_thickness = f(d.wall_thickness);
            d.follow_time_constant = f(d.follow_time_constant);
            d.max_step_displacement = f(d.max_step_displacement);
            d.step = f(d.step);
            d.stray_margin = f(d.stray_margin);
            d.water = water(&mut f);
            d.groups = c(d.groups);
            EnvironmentDef::MobileTank(d)
        }
        3 => {
            let mut d = DragDef::default();
            d.density = f(d.density);
            d.shape_coefficient = f(d.shape_coefficient);
            d.normal_to_tangential = f(d.normal_to_tangential);
            EnvironmentDef::Drag(d)
        }
        _ => EnvironmentDef::NoFluid,
    };
    let swimmer = match k.swimmer {
        0 | 1 => {
            let mut body = TriangleSwimmerDef::default();
            body.side = f(body.side);
            body.node_radius = f(body.node_radius);
            body.node_mass = f(body.node_mass);
            body.scale.length = f(body.scale.length);
            body.scale.thickness = f(body.scale.thickness);
            body.scale.mass = f(body.scale.mass);
            body.scale.overhang = f(body.scale.overhang);
            body.actuated_spring.frequency_hz = f(body.actuated_spring.frequency_hz);
            body.passive_spring.damping_ratio = f(body.passive_spring.damping_ratio);
            let mut pacemaker = Pacemaker::default();
            pacemaker.base_length = f(pacemaker.base_length);
            pacemaker.angular_frequency = f(pacemaker.angular_frequency);
            // An early stroke, so that 200 steps see the swimmer actuated.
            pacemaker.start_time = f(0.05);
            let control = if k.swimmer == 0 {
                TriangleControl::Chemotaxis(Chemotaxis::SwimmerB)
            } else {
                TriangleControl::OpenLoop(SideDrive {
                    amplitude_left: f(0.5),
                    amplitude_right: f(0.5),
                    phase_left: f(0.0),
                    phase_right: f(1.0),
                })
            };
            SwimmerSpec::Triangle {
                body,
                pacemaker,
                control,
            }
        }
        _ => {
            let mut body = JetSwimmerDef::default();
            body.long_side = f(body.long_side);
            body.base_width = f(body.base_width);
            body.triangle_mass = f(body.triangle_mass);
            body.rest_spacing = f(body.rest_spacing);
            body.vertex_diameter = f(body.vertex_diameter);
            body.max_motor_torque = f(body.max_motor_torque);
            let mut controller = JetController::default();
            controller.amplitude_fraction = f(controller.amplitude_fraction);
            controller.angular_frequency = f(controller.angular_frequency);
            controller.start_time = f(0.05);
            controller.pi[0].kp = f(controller.pi[0].kp);
            controller.pi[1].max_output = f(controller.pi[1].max_output);
            SwimmerSpec::Jet { body, controller }
        }
    };
    let starts = if k.starts_random {
        Starts::Random {
            count: c(1) as usize,
            side: f(2.0),
            offset: Vec2::new(f(0.0), f(0.0)),
            heading: Some(f(0.0)),
        }
    } else {
        Starts::List(vec![Start {
            center: Vec2::new(f(0.0), f(0.0)),
            heading: f(0.0),
        }])
    };
    let mut s = Scenario::parse(
        "(environment: NoFluid, swimmer: Triangle(control: Chemotaxis(SwimmerA)), \
         starts: List([(center: (0.0, 0.0))]), duration: 1.0)",
        "base",
    )
    .expect("the base scenario is valid");
    s.environment = environment;
    s.swimmer = swimmer;
    s.starts = starts;
    s.duration = k.duration;
    s.source = Vec2::new(f(0.0), f(0.0));
    s.step = StepSettings {
        dt: f(1e-3),
        velocity_iterations: c(1),
        position_iterations: c(1),
        rigid_substeps: (k.environment == 3).then(|| c(8)),
        particle_iterations: c(1),
        ..StepSettings::default()
    };
    s.record_interval = f(0.05) as f64;
    s.limits.max_particles = 4_000;
    s
}

/// The property: refused naming a field, or 200 steps ending finite or `Unstable`.
fn check(s: &Scenario) -> Result<(), TestCaseError> {
    if let Err(e) = s.validate() {
        prop_assert!(
            e.field().is_some_and(|f| !f.is_empty()),
            "refused without naming a field: {e}"
        );
        return Ok(());
    }
    let mut sim = match s.simulation(0) {
        Ok(sim) => sim,
        Err(e) => {
            return Err(TestCaseError::fail(format!(
                "valid, but does not build: {e}"
            )))
        }
    };
    match sim.run(s.steps().min(200)) {
        Ok(()) => {
            let pose = sim.pose();
            prop_assert!(
                pose.center.is_finite() && pose.heading.is_finite(),
                "finished with a non-finite pose {pose:?}"
            );
            Ok(())
        }
        Err(EnvError::Unstable { .. }) => Ok(()),
        Err(e) => Err(TestCaseError::fail(format!(
            "valid, but the run failed: {e}"
        ))),
    }
}

#[test]
fn scenarios_are_refused_naming_a_field_or_run() {
    let config = Config {
        cases: 160,
        failure_persistence: None,
        ..Config::default()
    };
    let seed = *b"shoal: scenario fuzzing, seed 1.";
    let mut runner =
        TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &seed));
    let result = runner.run(&knobs(), |k| check(&scenario(&k)));
    if let Err(e) = result {
        panic!("{e}");
    }
}

#[test]
fn an_invalid_field_is_named_in_the_error() {
    // The property's refusal branch must be reachable and meaningful: one known bad field.
    let mut s = scenario(&Knobs {
        floats: vec![],
        counts: vec![],
        environment: 4,
        swimmer: 0,
        starts_random: false,
        duration: 0.2,
    });
    s.step.dt = f32::NAN;
    let e = s.validate().unwrap_err();
    assert_eq!(e.field(), Some("step.dt"), "{e}");
    assert!(matches!(e, ScenarioError::Invalid { .. }));
}
