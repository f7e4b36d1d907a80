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
        environment: Some(EnvironmentDef::reduced_default()),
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

/// A starting genome for [`chemotaxis`] that already swims: every neuron fast (τ = 20 ms,
/// against the 70 ms clock period), unbiased, gain 1, unconnected and blind; the two output
/// neurons (0 and 1, driving the left and right actuated sides) follow `4 sin(ωt)` of the
/// clock, so both sides stroke in phase at the pacemaker's 14.32 Hz — the paper's synchronous
/// gait with a squarer wave. Evolution then has to find the sensor weights that steer it.
pub fn stroking_ctrnn(spec: &EvaluationSpec) -> Vec<f64> {
    let genes = spec.encoding.genes();
    genes
        .iter()
        .map(|g| {
            let v: f64 = match g.name.as_str() {
                n if n.starts_with("tau[") => 0.02,
                n if n.starts_with("gain[") => 1.0,
                "clock_sin[0]" | "clock_sin[1]" => 4.0,
                _ => 0.0,
            };
            v.clamp(g.lo, g.hi)
        })
        .collect()
}
