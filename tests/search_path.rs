//! The contact-search path is a step setting (`StepSettings::particle_search_path`) that reaches
//! the particle solver, and no path changes a result: a swimming gait in the default reduced
//! environment ends in the same state, bit for bit, on every path this CPU has, in both solver
//! modes. (The unit tests in `shoal-particles` compare the paths' contact lists directly; this
//! checks the setting's route from a run's settings to the solver.)

use glam::Vec2;
use shoal::particles::{SearchPath, SolverMode};
use shoal::swimmers::StrokeShape;
use shoal_env::{EnvironmentDef, Simulation, StepSettings};

/// Steps of each run: enough for the strokes to stir the water near the swimmer.
const STEPS: u64 = 200;

/// FNV-1a over the bits of the swimmer's pose and every particle's position and velocity.
fn state_of(path: SearchPath, mode: SolverMode) -> u64 {
    let settings = StepSettings {
        particle_search_path: path,
        particle_mode: mode,
        ..StepSettings::default()
    };
    let spec = shoal::experiments::open_loop_gait(
        0.0,
        0.0,
        2.0 * std::f32::consts::PI * 14.32,
        StrokeShape::Sine,
    );
    let env = EnvironmentDef::reduced_default().build().unwrap();
    let mut sim =
        Simulation::new(&spec, Vec2::ZERO, 0.3, env, Vec2::new(1.0e3, 0.0), settings).unwrap();
    sim.run(STEPS).unwrap();
    let fluid = sim.environment().fluid().expect("open water has particles");
    assert_eq!(
        fluid.def().search_path,
        path,
        "the setting reaches the solver"
    );
    let pose = sim.pose();
    let words = [pose.center.x, pose.center.y, pose.heading]
        .into_iter()
        .chain(
            fluid
                .positions()
                .iter()
                .chain(fluid.velocities())
                .flat_map(|v| [v.x, v.y]),
        );
    words.fold(0xcbf2_9ce4_8422_2325, |h: u64, w| {
        (h ^ u64::from(w.to_bits())).wrapping_mul(0x0100_0000_01b3)
    })
}

#[test]
fn every_search_path_gives_the_same_run() {
    for mode in [SolverMode::Parallel, SolverMode::LiquidfunOrder] {
        let reference = state_of(SearchPath::Portable, mode);
        let mut compared = 0;
        for path in SearchPath::ALL {
            if path.is_supported() && path != SearchPath::Portable {
                assert_eq!(
                    state_of(path, mode),
                    reference,
                    "{path} against portable, {mode:?}"
                );
                compared += 1;
            }
        }
        // Auto and SSE2 exist on every x86_64 CPU; elsewhere only Auto.
        assert!(compared >= 1);
    }
}

#[test]
fn validation_follows_the_cpu() {
    for path in SearchPath::ALL {
        let settings = StepSettings {
            particle_search_path: path,
            ..StepSettings::default()
        };
        match settings.validate() {
            Ok(()) => assert!(path.is_supported(), "{path} accepted but unsupported"),
            Err(e) => {
                assert!(!path.is_supported(), "{path} refused but supported: {e}");
                assert!(
                    e.to_string().contains("StepSettings.particle_search_path"),
                    "{e}"
                );
            }
        }
    }
}
