//! The `evolve_*` examples' evaluation specs validate, and one genome of each (the centre of
//! its bounds box) evaluates to a finite fitness, over a short duration. This is the check that
//! once would have caught the chemotaxis example refusing its own default encoding.

#[path = "../examples/evolve/specs.rs"]
mod specs;

use shoal::evolve::{evaluate_batch, EvaluationSpec, Status};

/// Validates `spec` and evaluates the centre genome of its encoding's bounds.
fn check(name: &str, spec: EvaluationSpec) {
    spec.validate()
        .unwrap_or_else(|e| panic!("{name}: the example's spec is refused: {e}"));
    let centre: Vec<f64> = spec
        .encoding
        .genes()
        .iter()
        .map(|g| 0.5 * (g.lo + g.hi))
        .collect();
    let e = &evaluate_batch(&[centre], &spec)[0];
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
