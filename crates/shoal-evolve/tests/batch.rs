//! Batch evaluation is a pure function of (genome, spec, seed): the same on 1 and 2 threads and
//! in any batch order; invalid genomes and failed runs are `Failed` at the documented fitness;
//! a killed evolution run resumes to the same end.

use glam::Vec2;
use shoal_env::{DragDef, EnvironmentDef, Starts};
use shoal_evolve::{
    evaluate_batch, evaluate_batch_seeded, evolve, Encoding, EvaluationSpec, Fitness, GaitEncoding,
    Optimiser, RunDef, Status, FAILED_FITNESS,
};

fn spec() -> EvaluationSpec {
    EvaluationSpec {
        encoding: Encoding::Gait(GaitEncoding::default()),
        environment: Some(EnvironmentDef::Drag(DragDef::default())),
        source: Vec2::ZERO,
        starts: Starts::Random {
            count: 2,
            side: 4.0,
            offset: Vec2::ZERO,
            heading: None,
        },
        // 0.7 s warm-up then 0.5 s of strokes: short, but long enough for gaits to differ.
        duration: 1.2,
        step: Default::default(),
        fitness: Fitness::Weighted(vec![
            (1.0, Fitness::Forward),
            (0.01, Fitness::CostOfTransport),
        ]),
        seed: 5,
        walls: Default::default(),
    }
}

#[test]
fn every_default_encoding_validates_under_the_default_step() {
    // The CTRNN's shortest time constant (0.01 s) is exactly ten 1 ms steps, which an f32/f64
    // comparison once refused, so the default chemotaxis spec could not run.
    for encoding in [
        Encoding::Gait(GaitEncoding::default()),
        Encoding::SensorController(Default::default()),
        Encoding::Ctrnn(Default::default()),
        Encoding::BodyAndOscillators(Default::default()),
        Encoding::Jet(Default::default()),
    ] {
        let spec = EvaluationSpec {
            encoding,
            environment: Some(EnvironmentDef::reduced_default()),
            ..spec()
        };
        spec.validate()
            .unwrap_or_else(|e| panic!("{:?}: {e}", spec.encoding));
    }
    // A time constant below ten steps is still refused.
    let mut c = shoal_evolve::CtrnnEncoding::default();
    c.tau.0 = 0.009;
    let spec = EvaluationSpec {
        encoding: Encoding::Ctrnn(c),
        ..spec()
    };
    assert!(spec
        .validate()
        .unwrap_err()
        .to_string()
        .contains("encoding.tau"));
}

fn genomes(spec: &EvaluationSpec, count: usize) -> Vec<Vec<f64>> {
    let genes = spec.encoding.genes();
    (0..count)
        .map(|k| {
            genes
                .iter()
                .enumerate()
                .map(|(i, g)| g.lo + (g.hi - g.lo) * (((k * 7 + i * 3) % 11) as f64 / 10.0))
                .collect()
        })
        .collect()
}

fn bits(e: &shoal_evolve::Evaluation) -> (u64, Vec<u64>, String) {
    (
        e.fitness.to_bits(),
        e.per_start.iter().map(|f| f.to_bits()).collect(),
        format!("{:?}", e.measures),
    )
}

#[test]
fn same_fitness_on_one_and_two_threads_and_in_any_order() {
    let spec = spec();
    spec.validate().unwrap();
    let g = genomes(&spec, 6);
    let on = |threads: usize, g: &[Vec<f64>]| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| evaluate_batch(g, &spec))
    };
    let one = on(1, &g);
    let two = on(2, &g);
    // Shuffled: reversed and rotated.
    let mut order: Vec<usize> = (0..g.len()).rev().collect();
    order.rotate_left(2);
    let shuffled: Vec<Vec<f64>> = order.iter().map(|&k| g[k].clone()).collect();
    let three = on(2, &shuffled);
    for k in 0..g.len() {
        assert_eq!(one[k].status, Status::Ok, "{:?}", one[k].status);
        assert_eq!(bits(&one[k]), bits(&two[k]), "genome {k}: 1 vs 2 threads");
        let at = order.iter().position(|&j| j == k).unwrap();
        assert_eq!(bits(&one[k]), bits(&three[at]), "genome {k}: batch order");
    }
    // The genomes really differ, so equality is not vacuous.
    assert!(one.iter().any(|e| e.fitness != one[0].fitness));
    assert!(one[0].measures[0].actuator_work > 0.0);
    // A genome's seed picks its random starts: another seed, other starts.
    let other = evaluate_batch_seeded(&g[..1], &[6], &spec);
    assert_ne!(other[0].measures[0].start, one[0].measures[0].start);
}

#[test]
fn invalid_genomes_and_failed_runs_score_the_documented_worst() {
    let spec = spec();
    let mut g = genomes(&spec, 1);
    let mut nan = g[0].clone();
    nan[0] = f64::NAN;
    let short = g[0][1..].to_vec();
    let out = evaluate_batch(&[nan, short], &spec);
    for e in &out {
        assert_eq!(e.fitness, FAILED_FITNESS);
        assert!(matches!(e.status, Status::Failed { .. }));
    }
    // A run that fails mid-way: a body whose actuated edges an amplitude above the base length
    // would drive to a negative rest length.
    let mut bad = spec.clone();
    if let Encoding::Gait(e) = &mut bad.encoding {
        e.amplitude = (2.5, 3.0);
    }
    g[0][2] = 3.0;
    let e = &evaluate_batch(&g, &bad)[0];
    assert_eq!(e.fitness, FAILED_FITNESS, "{:?}", e.status);
    let Status::Failed { reason } = &e.status else {
        unreachable!()
    };
    assert!(reason.contains("rest"), "{reason}");
}

fn tiny_run() -> RunDef {
    let mut evaluation = spec();
    evaluation.starts = Starts::List(vec![shoal_env::Start {
        center: Vec2::ZERO,
        heading: 0.0,
    }]);
    evaluation.duration = 0.9;
    RunDef {
        evaluation,
        optimiser: Optimiser::CmaEs {
            sigma: 0.3,
            population: Some(4),
        },
        generations: 4,
        seed: 9,
        initial: None,
        resample_starts: true,
    }
}

#[test]
fn a_killed_run_resumes_and_ends_identical() {
    let base = std::env::temp_dir().join(format!("shoal-evolve-resume-{}", std::process::id()));
    let (whole, killed) = (base.join("whole"), base.join("killed"));
    let _ = std::fs::remove_dir_all(&base);
    let run = tiny_run();
    let a = evolve(&run, &whole, |_| {}).unwrap();
    // "Kill" after generation 2: stop there (the checkpoint on disk is all that survives), leave
    // a half-written temporary file as a kill mid-write would, then resume with the full run.
    let mut short = run.clone();
    short.generations = 2;
    // The checkpoint stores its run; a resumed run must match it, so write the stopped state as
    // the full run's.
    let mut stopped = short.start();
    stopped.run = run.clone();
    std::fs::create_dir_all(&killed).unwrap();
    while stopped.generation < 2 {
        stopped.step();
        stopped.save(&killed).unwrap();
    }
    std::fs::write(killed.join("checkpoint.tmp"), b"{\"half").unwrap();
    let b = evolve(&run, &killed, |_| {}).unwrap();
    let strip = |c: &shoal_evolve::Checkpoint| {
        let mut c = c.clone();
        for r in &mut c.rows {
            r.wall_s = 0.0;
        }
        if let Some((_, e)) = &mut c.best {
            e.wall_s = 0.0;
        }
        c
    };
    assert_eq!(strip(&a), strip(&b));
    assert_eq!(a.rows.len(), 4);
    let csv = std::fs::read_to_string(whole.join("generations.csv")).unwrap();
    assert!(csv.starts_with("generation,best,mean,median,worst,evaluations,wall_s\n"));
    assert_eq!(csv.lines().count(), 5);
    // best.ron is a runnable scenario.
    let best = shoal_env::Scenario::load(whole.join("best.ron")).unwrap();
    best.simulation(0).unwrap().run(10).unwrap();
    // Another run in the same folder is refused.
    let mut other = run.clone();
    other.seed = 10;
    assert!(evolve(&other, &whole, |_| {})
        .unwrap_err()
        .to_string()
        .contains("different run"));
    let _ = std::fs::remove_dir_all(&base);
}
