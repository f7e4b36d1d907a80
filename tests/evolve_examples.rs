//! The `evolve_*` examples' evaluation specs validate, and one genome of each (the centre of
//! its bounds box) evaluates to a finite fitness, over a short duration. This is the check that
//! once would have caught the chemotaxis example refusing its own default encoding.

#[path = "../examples/evolve/specs.rs"]
mod specs;

use shoal::evolve::{evaluate_batch, EvaluationSpec, Status};

/// The centre of the bounds of `spec`'s genes.
fn centre(spec: &EvaluationSpec) -> Vec<f64> {
    spec.encoding
        .genes()
        .iter()
        .map(|g| 0.5 * (g.lo + g.hi))
        .collect()
}

/// Validates `spec` and evaluates the centre genome of its encoding's bounds.
fn check(name: &str, spec: EvaluationSpec) {
    spec.validate()
        .unwrap_or_else(|e| panic!("{name}: the example's spec is refused: {e}"));
    let e = &evaluate_batch(&[centre(&spec)], &spec)[0];
    // A body genome may decode to an invalid body (scored as failed, by design); the others
    // must run.
    if !name.starts_with("evolve_body") {
        assert!(
            matches!(e.status, Status::Ok),
            "{name}: the centre genome failed: {:?}",
            e.status
        );
    }
    assert!(e.fitness.is_finite(), "{name}: fitness {}", e.fitness);
}

#[test]
fn every_example_spec_validates_and_evaluates() {
    // 1 s: the 0.7 s warm-up and a few strokes; the examples' own durations are 5–20 s.
    check("evolve_gait", specs::gait(1.0, 1));
    check("evolve_body", specs::body(5, 1.0, 1));
    check("evolve_chemotaxis", specs::chemotaxis(2, 1.0, 1));
}

#[test]
fn the_chemotaxis_example_starts_from_a_network_that_swims() {
    // 3 s: the warm-up and 2.3 s of strokes. Measured: the seed moves 0.75 and 0.83 m from
    // the two starts (still accelerating; about 0.55 m/s over 20 s), the centre of the bounds
    // 0.009 m. 0.5 m separates the two with a wide margin either way.
    let spec = specs::chemotaxis(2, 3.0, 1);
    let seed = specs::stroking_ctrnn(&spec);
    let e = evaluate_batch(&[seed, centre(&spec)], &spec);
    for (name, ev) in ["seed", "centre"].iter().zip(&e) {
        let d: Vec<f64> = ev.measures.iter().map(|m| m.displacement).collect();
        println!("{name}: displacement {d:?} m");
    }
    for m in &e[0].measures {
        assert!(m.displacement > 0.5, "the seed moved {} m", m.displacement);
    }
    for m in &e[1].measures {
        assert!(
            m.displacement < 0.5,
            "the centre moved {} m",
            m.displacement
        );
    }
}
