//! The runaway guard stops runs that leave the model, naming the invariant: the cloud with
//! `pressure_strength: 1e30` (which used to finish "done" with 98 % of its water gone) and the
//! cloud of 100 m particles round a 2 m swimmer (refused by validation; built here in code, as
//! a library user could). The shipped scenarios' margins are measured in `guard_margins.rs`.

use glam::Vec2;
use shoal::env::{
    EnvError, EnvironmentDef, ParticleCloudDef, Scenario, Simulation, StepSettings, SwimmerSpec,
};
use shoal::swimmers::Chemotaxis;
use std::path::Path;

const INVARIANTS: [&str; 4] = [
    "body speed",
    "water kinetic energy",
    "water held",
    "joint separation",
];

fn assert_stops_on_an_invariant(result: Result<(), EnvError>) -> String {
    match result {
        Err(EnvError::Unstable { what, .. }) => {
            assert!(
                INVARIANTS.iter().any(|i| what.starts_with(i)),
                "names no invariant: {what}"
            );
            what
        }
        other => panic!("expected Unstable, got {other:?}"),
    }
}

#[test]
fn a_pressure_beyond_the_model_stops_the_run() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/cloud_swimmer_a.ron");
    let text = std::fs::read_to_string(path).unwrap().replacen(
        "        groups: 2,",
        "        groups: 2,\n        water: (pressure_strength: 1e30),",
        1,
    );
    let s = Scenario::parse(&text, "pressure.ron").unwrap();
    let mut sim = s.simulation(0).unwrap();
    // 3 s: it finished "done" with 18 of 1,040 particles left before the guard.
    let what = assert_stops_on_an_invariant(sim.run(3000));
    eprintln!("pressure 1e30: {what} (t = {} s)", sim.time());
}

#[test]
fn particles_larger_than_the_swimmer_stop_the_run() {
    let mut def = ParticleCloudDef::default();
    def.water.radius = 50.0;
    let env = EnvironmentDef::Cloud(def).build().unwrap();
    let mut sim = Simulation::new(
        &SwimmerSpec::chemotaxis(Chemotaxis::SwimmerA),
        Vec2::new(4.0, 3.0),
        0.5,
        env,
        Vec2::ZERO,
        StepSettings::default(),
    )
    .unwrap();
    // 0.3 s: the swimmer was 514 m away, at 1,700 m/s, before the guard.
    let what = assert_stops_on_an_invariant(sim.run(300));
    eprintln!("radius 50: {what} (t = {} s)", sim.time());
}
