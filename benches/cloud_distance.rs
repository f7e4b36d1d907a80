//! The particle cloud's cost per step does not depend on where in the world the swimmer is:
//! Swimmer C in the cloud at the origin, 100 m and 10 km out (the paper: "for a given swimmer
//! is constant over environments of arbitrary size").
//!
//! `cargo bench --bench cloud_distance`

use criterion::{criterion_group, criterion_main, Criterion};
use glam::Vec2;
use shoal::env::{ParticleCloud, ParticleCloudDef, Simulation, StepSettings, SwimmerSpec};
use shoal::swimmers::Chemotaxis;
use std::time::Duration;

/// A cloud simulation of Swimmer C, translated by `offset`, past its 0.7 s start.
fn warmed_up(offset: Vec2) -> Simulation {
    let cloud = ParticleCloud::new(ParticleCloudDef::default()).expect("default cloud");
    let mut sim = Simulation::new(
        &SwimmerSpec::chemotaxis(Chemotaxis::SwimmerC),
        offset + Vec2::new(-2.0, 1.0),
        0.3,
        Box::new(cloud),
        offset,
        StepSettings::default(),
    )
    .expect("valid scene");
    sim.run(1000).expect("stable");
    sim
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("cloud_distance");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(8));
    for (name, offset) in [
        ("origin", Vec2::ZERO),
        ("100m", Vec2::new(100.0, 0.0)),
        ("10km", Vec2::new(7000.0, -7000.0)),
    ] {
        // One simulation carried on through the measurement: the cloud's steady state is
        // what is timed (the swimmer keeps swimming, a few metres at most).
        let mut sim = warmed_up(offset);
        group.bench_function(format!("{name}_step"), |b| {
            b.iter(|| sim.step().expect("stable"))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
