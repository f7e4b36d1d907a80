//! The jet swimmer as a genome: the paper's genes run the paper's jet bit for bit, every corner
//! of the default bounds box builds and runs, and jet encodings go through evaluation specs,
//! batch evaluation and evolution runs like the others.

use glam::Vec2;
use shoal_env::{EnvironmentDef, Scenario, Simulation, Start, Starts, Swimmer, SwimmerSpec};
use shoal_evolve::{evaluate_batch, evolve, Encoding, EvaluationSpec, JetEncoding, RunDef, Status};
use shoal_swimmers::jet::{JetController, JetSwimmerDef};

fn spec(encoding: Encoding, environment: EnvironmentDef, duration: f64) -> EvaluationSpec {
    EvaluationSpec {
        encoding,
        environment: Some(environment),
        source: Vec2::ZERO,
        starts: Starts::List(vec![Start {
            center: Vec2::new(0.5, -0.25),
            heading: 0.4,
        }]),
        duration,
        step: Default::default(),
        fitness: Default::default(),
        seed: 3,
        walls: Default::default(),
    }
}

/// Every body's position, angle and velocities, as bits.
fn state_bits(sim: &Simulation) -> Vec<u32> {
    let w = sim.world();
    sim.swimmer()
        .bodies()
        .iter()
        .flat_map(|&b| {
            let body = w.body(b);
            let (p, v) = (body.position(), body.linear_velocity());
            [p.x, p.y, body.angle(), v.x, v.y, body.angular_velocity()].map(f32::to_bits)
        })
        .collect()
}

fn simulation(s: &EvaluationSpec, swimmer: SwimmerSpec) -> Simulation {
    let scenario: Scenario = s.scenario(swimmer, s.seed);
    scenario.validate().unwrap();
    scenario.simulation(0).unwrap()
}

#[test]
fn the_papers_genes_run_the_papers_jet_bit_for_bit() {
    let encoding = Encoding::Jet(JetEncoding::paper());
    let by_hand = SwimmerSpec::Jet {
        body: JetSwimmerDef::default(),
        controller: JetController::default(),
    };
    let genes = [
        3.0,
        0.3f32 as f64,
        (std::f32::consts::PI / 12.0) as f64,
        500.0,
        45.0,
        0.9f32 as f64,
    ];
    let decoded = encoding.decode(&genes).unwrap();
    assert_eq!(decoded, by_hand);
    // 1 s under drag (8 rigid sub-steps a step): the warm-up, then 0.3 s of strokes, so the
    // motors and PI controllers act.
    let s = spec(encoding, EnvironmentDef::Drag(Default::default()), 1.0);
    let (mut a, mut b) = (simulation(&s, decoded), simulation(&s, by_hand));
    let mut moved = 0.0f32;
    for _ in 0..1000 {
        a.step().unwrap();
        b.step().unwrap();
        assert_eq!(state_bits(&a), state_bits(&b), "at t = {} s", a.time());
        let Swimmer::Jet { swimmer, .. } = a.swimmer() else {
            unreachable!("a jet")
        };
        moved = moved.max(swimmer.chamber_openings(a.world())[0].abs());
    }
    // The strokes happened (the paper's amplitude is 0.9 pi/12 = 0.24 rad).
    assert!(moved > 0.1, "largest chamber opening {moved} rad");
}

/// The corners of the full bounds box (every gene, `chambers` too), strokes from t = 0 so that
/// 100 steps exercise the motors.
fn corner_spec(environment: EnvironmentDef) -> (EvaluationSpec, Vec<Vec<f64>>) {
    let jet = JetEncoding {
        chambers: true,
        controller: JetController {
            start_time: 0.0,
            ..JetController::default()
        },
        ..JetEncoding::default()
    };
    let corners = jet.corners();
    assert_eq!(corners.len(), 256);
    let s = spec(Encoding::Jet(jet), environment, 0.1);
    s.validate().unwrap();
    (s, corners)
}

fn run_corners(environment: EnvironmentDef) {
    let (s, corners) = corner_spec(environment);
    for corner in &corners {
        let mut sim = simulation(&s, s.encoding.decode(corner).unwrap());
        let mut opened = 0.0f32;
        for _ in 0..100 {
            sim.step()
                .unwrap_or_else(|e| panic!("corner {corner:?}: {e}"));
            let Swimmer::Jet { swimmer, .. } = sim.swimmer() else {
                unreachable!("a jet")
            };
            let o = swimmer.chamber_openings(sim.world());
            opened = opened.max(o[0].abs()).max(o[1].abs());
        }
        if let Some(water) = sim.environment().fluid() {
            assert!(water.live_count() > 100, "open water has its water");
        }
        let pose = sim.pose();
        assert!(
            pose.center.is_finite() && pose.heading.is_finite(),
            "{corner:?}"
        );
        // The driven chambers moved: at least 1e-3 rad within 0.1 s (the smallest reference
        // amplitude, 0.1 x 0.1 rad, is reached within the first quarter stroke at 15 rad/s).
        assert!(
            opened > 1e-3,
            "corner {corner:?}: largest opening {opened} rad"
        );
    }
}

#[test]
fn every_corner_builds_and_runs_without_fluid() {
    run_corners(EnvironmentDef::NoFluid);
}

#[test]
fn every_corner_builds_and_runs_in_open_water() {
    run_corners(EnvironmentDef::reduced_default());
}

#[test]
fn corners_build_and_run_in_the_stepped_mobile_tank() {
    // The jet's default environment, at every 17th corner (15 of 256, the first and last
    // among them) to keep the test short: each tank holds thousands of particles.
    let (s, corners) = corner_spec(EnvironmentDef::MobileTank(Default::default()));
    for corner in corners.iter().step_by(17) {
        let mut sim = simulation(&s, s.encoding.decode(corner).unwrap());
        sim.run(100)
            .unwrap_or_else(|e| panic!("corner {corner:?}: {e}"));
        let water = sim.environment().fluid().expect("the tank's water");
        assert!(
            water.live_count() > 100,
            "corner {corner:?}: the tank has its water"
        );
        let pose = sim.pose();
        assert!(
            pose.center.is_finite() && pose.heading.is_finite(),
            "{corner:?}"
        );
    }
}

/// Without an environment, a spec scores jets in the stepped mobile tank (open water does not
/// swim them like the tank, docs/accuracy.md §6) and every other swimmer in open water; a
/// spec's own environment is used for all.
#[test]
fn a_spec_without_an_environment_scores_jets_in_the_stepped_mobile_tank() {
    use shoal_env::{MobileTankDef, OpenWaterDef};
    let jet =
        EvaluationSpec::parse("(encoding: Jet(chambers: true), duration: 1.0)", "jet").unwrap();
    assert_eq!(jet.environment, None);
    let genome = jet.encoding.center();
    let swimmer = jet.encoding.decode(&genome).unwrap();
    assert_eq!(
        jet.scenario(swimmer, 0).environment,
        EnvironmentDef::MobileTank(MobileTankDef::default())
    );
    let gait = EvaluationSpec::parse("(encoding: Gait(), duration: 1.0)", "gait").unwrap();
    let triangle = gait.encoding.decode(&gait.encoding.center()).unwrap();
    assert_eq!(
        gait.scenario(triangle, 0).environment,
        EnvironmentDef::OpenWater(OpenWaterDef::default())
    );
    let drag = EvaluationSpec::parse(
        "(encoding: Jet(), environment: Drag(density: 1.0), duration: 1.0)",
        "jet in drag",
    )
    .unwrap();
    let paper = drag.encoding.decode(&drag.encoding.center()).unwrap();
    assert!(matches!(
        drag.scenario(paper, 0).environment,
        EnvironmentDef::Drag(_)
    ));
    // The paper's jet scores there without touching the tank's walls: the tank follows it.
    let paper = EvaluationSpec::parse("(encoding: Jet(), duration: 1.5)", "paper's jet").unwrap();
    let e = &evaluate_batch(&[paper.encoding.center()], &paper)[0];
    assert_eq!(e.status, Status::Ok, "{e:?}");
    assert_eq!(e.measures[0].wall_contact_s, None, "{:?}", e.measures[0]);
    assert!(e.fitness.is_finite() && e.fitness > 0.0, "{e:?}");
}

#[test]
fn jet_specs_parse_evaluate_and_evolve() {
    let text = r#"(
        encoding: Jet(chambers: true, controller: (start_time: 0.1)),
        environment: Drag(density: 1.0),
        duration: 0.4,
        fitness: Weighted([(1.0, Forward), (0.001, CostOfTransport)]),
        seed: 2,
    )"#;
    let s = EvaluationSpec::parse(text, "jet spec").unwrap();
    assert_eq!(s.encoding.len(), 8);
    let lo: Vec<f64> = s.encoding.genes().iter().map(|g| g.lo).collect();
    let genomes = vec![s.encoding.center(), lo, vec![1.0; 3]];
    let out = evaluate_batch(&genomes, &s);
    for e in &out[..2] {
        assert_eq!(e.status, Status::Ok);
        // The chamber motors' work is counted (positive whenever they drive the stroke).
        assert!(e.measures[0].actuator_work > 0.0, "{:?}", e.measures[0]);
    }
    assert!(out[2].is_failed(), "a genome of the wrong length fails");
    // The same genomes score the same again (deterministic).
    let again = evaluate_batch(&genomes[..2], &s);
    assert_eq!(again[0].fitness.to_bits(), out[0].fitness.to_bits());
    assert_eq!(again[1].fitness.to_bits(), out[1].fitness.to_bits());

    // An evolution run file with a jet encoding.
    let dir = std::env::temp_dir().join(format!("shoal-evolve-jet-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let run_text = format!(
        "(evaluation: {text}, optimiser: CmaEs(sigma: 0.3, population: Some(3)), generations: 2, seed: 4)"
    );
    let path = dir.join("run.ron");
    std::fs::write(&path, run_text).unwrap();
    let run = RunDef::load(&path).unwrap();
    let done = evolve(&run, &dir.join("out"), |_| {}).unwrap();
    assert_eq!(done.rows.len(), 2);
    assert_eq!(done.rows.iter().map(|r| r.failed).sum::<u64>(), 0);
    let best = Scenario::load(dir.join("out").join("best.ron")).unwrap();
    assert!(matches!(best.swimmer, SwimmerSpec::Jet { .. }));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bounds_the_scenario_refuses_are_caught_by_the_spec() {
    // 400 rad/s is above pi / dt at a 10 ms step.
    let text = r#"(
        encoding: Jet(frequency: (15.0, 400.0)),
        environment: NoFluid,
        step: (dt: 0.01),
        duration: 1.0,
    )"#;
    let err = EvaluationSpec::parse(text, "jet spec")
        .unwrap_err()
        .to_string();
    assert!(err.contains("angular_frequency"), "{err}");
}

#[test]
fn the_documented_example_parses() {
    // docs/evolution.md, the jet encoding.
    let text = r#"(
        encoding: Jet(
            long_side: (2.5, 3.5),
            max_motor_torque: None,               // the paper's 500 N m
            asymmetry: None,                      // keep the sine stroke
            chambers: true,
            body: (triangle_mass: 0.47),          // the fixed parts (the paper's when omitted)
            controller: (start_time: 0.7),
        ),
    )"#;
    let s = EvaluationSpec::parse(text, "docs example").unwrap();
    let names: Vec<String> = s.encoding.genes().into_iter().map(|g| g.name).collect();
    assert_eq!(
        names,
        [
            "long_side",
            "base_width",
            "rest_spacing",
            "angular_frequency",
            "amplitude_fraction",
            "chambers"
        ]
    );
}

#[test]
fn the_chamber_motors_work_is_the_kinetic_energy_they_give() {
    // Without fluid, from rest, over the stroke's first 20 steps the reference opens the
    // chambers faster than 500 N m can follow: both motors push at their limit, and nothing
    // else acts. The measured work, the torque times each step's rotation (the velocity after
    // the step: semi-implicit Euler), is then (n + 1) / n of the kinetic energy after n steps
    // (constant torque: ω_k = k Δω, Σ τ h ω_k = τ h Δω n (n + 1) / 2, against n² τ h Δω / 2).
    // The hinges' position correction of the vertex circles keeps it from exact: 0.5 %.
    let jet = JetEncoding {
        controller: JetController {
            start_time: 0.0,
            ..JetController::default()
        },
        ..JetEncoding::paper()
    };
    let paper = SwimmerSpec::Jet {
        body: JetSwimmerDef::default(),
        controller: jet.controller,
    };
    let n = 20;
    let mut s = spec(Encoding::Jet(jet), EnvironmentDef::NoFluid, n as f64 * 1e-3);
    s.fitness = shoal_evolve::Fitness::CostOfTransport;
    let g = s.encoding.encode(&paper).unwrap();
    let work = evaluate_batch(&[g], &s)[0].measures[0].actuator_work;
    let mut sim = simulation(&s, paper);
    sim.run(n).unwrap();
    let kinetic: f64 = sim
        .swimmer()
        .bodies()
        .iter()
        .map(|&b| {
            let b = sim.world().body(b);
            0.5 * (b.mass() * b.linear_velocity().length_squared()
                + b.inertia_about_center() * b.angular_velocity().powi(2)) as f64
        })
        .sum();
    let expected = kinetic * (n + 1) as f64 / n as f64;
    assert!(
        kinetic > 10.0,
        "the motors accelerated the chambers: {kinetic} J"
    );
    assert!(
        (work - expected).abs() <= 5e-3 * expected,
        "work {work} J, kinetic energy {kinetic} J"
    );
}
