//! Swimmers A and B approach the gradient source and C leaves it, from fixed starts, in a tank
//! small enough for CI (docs/model.md §3 controllers, §5 results).

use glam::Vec2;
use shoal_env::{
    run_recorded, Recorder, RunSummary, Simulation, StepSettings, SwimmerSpec, Tank, TankDef,
};
use shoal_swimmers::Chemotaxis;

/// 12 m tank (about 8,000 particles), source at its centre.
fn run(kind: Chemotaxis, center: Vec2, heading: f32, seconds: f64) -> RunSummary {
    let tank = Tank::new(TankDef {
        side: 12.0,
        ..TankDef::default()
    })
    .unwrap();
    let settings = StepSettings::default();
    let mut sim = Simulation::new(
        &SwimmerSpec::chemotaxis(kind),
        center,
        heading,
        Box::new(tank),
        Vec2::ZERO,
        settings,
    )
    .unwrap();
    let mut rec = Recorder::new(100).unwrap();
    let steps = (seconds / settings.dt as f64).round() as u64;
    let s = run_recorded(&mut sim, steps, &mut rec, |_, _| {}).unwrap();
    eprintln!(
        "{kind:?} from {center} heading {heading}: distance {:.2} -> {:.2} m (closest {:.2})",
        s.initial_distance_to_source, s.final_distance_to_source, s.min_distance_to_source
    );
    s
}

/// Starts 3.5 m from the source, facing away from it and sideways: the swimmer must turn.
const STARTS: [(Vec2, f32); 2] = [(Vec2::new(-3.5, 0.5), 2.5), (Vec2::new(1.0, 3.4), 0.0)];

#[test]
fn swimmer_a_approaches_the_source() {
    for (c, h) in STARTS {
        let s = run(Chemotaxis::SwimmerA, c, h, 10.0);
        // "Reaches the source": within 1.5 m at some point (the paper's criterion).
        assert!(
            s.min_distance_to_source < 1.5,
            "closest {}",
            s.min_distance_to_source
        );
    }
}

#[test]
fn swimmer_b_approaches_and_stays() {
    for (c, h) in STARTS {
        let s = run(Chemotaxis::SwimmerB, c, h, 10.0);
        assert!(
            s.min_distance_to_source < 1.5,
            "closest {}",
            s.min_distance_to_source
        );
        // B halts near the source (its amplitudes vanish inside sqrt(2) m of a sensor).
        assert!(
            s.final_distance_to_source < 2.0,
            "final {}",
            s.final_distance_to_source
        );
    }
}

#[test]
fn swimmer_c_leaves_the_source() {
    for (c, h) in [(Vec2::new(-1.5, 0.5), 0.0), (Vec2::new(0.5, 1.5), -1.5)] {
        let s = run(Chemotaxis::SwimmerC, c, h, 6.0);
        // Negative taxis: ends farther away than it started, by more than half a side length.
        assert!(
            s.final_distance_to_source > s.initial_distance_to_source + 1.0,
            "{} -> {}",
            s.initial_distance_to_source,
            s.final_distance_to_source
        );
    }
}
