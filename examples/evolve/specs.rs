//! The evaluation specs of the `evolve_*` examples, shared with `tests/evolve_examples.rs` so
//! that every example's spec is checked (validated and one genome evaluated) in the suite.

// Each example uses one of these.
#![allow(dead_code)]

use shoal::env::{EnvironmentDef, Start, Starts};
use shoal::evolve::fitness::SourceDistance;
use shoal::evolve::{
    BodyEncoding, BodyOscillatorEncoding, CtrnnEncoding, Encoding, EvaluationSpec, Fitness,
    GaitEncoding,
};

/// One start at the origin facing +x, in the default reduced environment.
fn forward(encoding: Encoding, fitness: Fitness, duration: f64, seed: u64) -> EvaluationSpec {
    EvaluationSpec {
        encoding,
        environment: EnvironmentDef::reduced_default(),
        source: glam::Vec2::ZERO,
        starts: Starts::List(vec![Start {
            center: glam::Vec2::ZERO,
            heading: 0.0,
        }]),
        duration,
        step: Default::default(),
        fitness,
        seed,
        walls: Default::default(),
    }
}

/// `evolve_gait`: the triangle's gait genes, for speed.
pub fn gait(duration: f64, seed: u64) -> EvaluationSpec {
    forward(
        Encoding::Gait(GaitEncoding::default()),
        Fitness::Speed,
        duration,
        seed,
    )
}

/// `evolve_body`: a body of `vertices` nodes and its oscillators, for distance.
pub fn body(vertices: usize, duration: f64, seed: u64) -> EvaluationSpec {
    let encoding = Encoding::BodyAndOscillators(BodyOscillatorEncoding {
        body: BodyEncoding {
            vertices,
            ..BodyEncoding::default()
        },
        ..BodyOscillatorEncoding::default()
    });
    forward(
        encoding,
        Fitness::Distance { direction: None },
        duration,
        seed,
    )
}

/// `evolve_chemotaxis`: a CTRNN for the triangle, for approaching the source from `starts`
/// random starts (the paper's set-up: uniform in a 16 m square around the source, any heading).
pub fn chemotaxis(starts: usize, duration: f64, seed: u64) -> EvaluationSpec {
    EvaluationSpec {
        starts: Starts::Random {
            count: starts.max(1),
            side: 16.0,
            offset: glam::Vec2::ZERO,
            heading: None,
        },
        ..forward(
            Encoding::Ctrnn(CtrnnEncoding::default()),
            Fitness::Chemotaxis(SourceDistance::Mean),
            duration,
            seed,
        )
    }
}
