//! Scenario files: every shipped scenario validates; malformed files are reported with file,
//! line, column and the field at fault; seeded starts are reproducible and inside their region.

use glam::Vec2;
use shoal::env::{EnvironmentDef, Scenario, ScenarioError, Starts};
use std::path::Path;

const BASE: &str = r#"(
    description: "test",
    environment: Tank(side: 20.0, center: (1.0, -2.0), groups: 2),
    swimmer: Triangle(control: Chemotaxis(SwimmerB)),
    source: (1.0, -2.0),
    starts: Random(count: 40, side: 16.0),
    duration: 90.0,
    record_interval: 0.05,
    seed: 1,
)
"#;

/// Parses `text` expecting an error; returns (line, column, field, message).
fn error_of(text: &str) -> (usize, usize, Option<String>, String) {
    match Scenario::parse(text, "test.ron") {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(e) => {
            let shown = e.to_string();
            let (line, column) = e.position().expect("parse errors carry a position");
            assert!(
                shown.starts_with(&format!("test.ron:{line}:{column}: ")),
                "message names file and position: {shown}"
            );
            (line, column, e.field().map(str::to_string), shown)
        }
    }
}

#[test]
fn every_shipped_scenario_validates_and_round_trips() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "ron") {
            let s = Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"));
            let back = Scenario::parse(&s.to_ron(), "round trip").unwrap();
            assert_eq!(back, s, "{} does not round-trip", path.display());
            count += 1;
        }
    }
    // The paper's runs the current environments can hold (listed in docs/cli.md).
    assert!(count >= 32, "only {count} scenario files");
}

/// Every shipped tank gait has a `_reduced` twin that differs only in its environment (the
/// default reduced one) and description, so `shoal run` compares the two like for like.
#[test]
fn every_tank_gait_has_a_reduced_twin() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut twins = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        let Some(gait) = name
            .strip_prefix("gait_")
            .and_then(|n| n.strip_suffix("_tank.ron"))
        else {
            continue;
        };
        let tank = Scenario::load(dir.join(&name)).unwrap();
        let reduced_name = format!("gait_{gait}_reduced.ron");
        let mut reduced = Scenario::load(dir.join(&reduced_name))
            .unwrap_or_else(|e| panic!("{name} has no reduced twin: {e}"));
        assert_eq!(
            reduced.environment,
            EnvironmentDef::reduced_default(),
            "{reduced_name}"
        );
        reduced.environment = tank.environment.clone();
        reduced.description = tank.description.clone();
        assert_eq!(reduced, tank, "{reduced_name} differs from {name}");
        twins += 1;
    }
    // Forward, 1 Hz, anti-phase, left and right lead.
    assert_eq!(twins, 5, "tank gaits with a reduced twin");
}

#[test]
fn paper_sets_share_forty_starts() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let b = Scenario::load(dir.join("tank_swimmer_b.ron")).unwrap();
    assert_eq!(b.run_count(), 40);
    assert!(matches!(&b.environment, EnvironmentDef::Tank(t) if t.side == 20.0));
    for other in ["tank_swimmer_a", "tank_swimmer_c", "drag_swimmer_b"] {
        let s = Scenario::load(dir.join(format!("{other}.ron"))).unwrap();
        assert_eq!(
            s.starts(),
            b.starts(),
            "{other} starts differ from tank_swimmer_b"
        );
    }
}

#[test]
fn unknown_field_at_top_and_nested() {
    let (line, col, field, msg) = error_of(&BASE.replace("seed: 1", "sede: 1"));
    assert_eq!((line, field.as_deref()), (9, Some("sede")));
    assert!(col >= 5 && msg.contains("sede"), "{msg}");
    let (line, _, field, msg) = error_of(&BASE.replace("groups: 2", "group: 2"));
    assert_eq!(line, 3);
    assert_eq!(field.as_deref(), Some("environment.group"));
    assert!(msg.contains("expected one of"), "{msg}");
    // Two levels down, inside a defaulted structure.
    let text = BASE.replace(
        "Triangle(control",
        "Triangle(pacemaker: (start_tme: 0.7), control",
    );
    let (line, _, field, _) = error_of(&text);
    assert_eq!(line, 4);
    assert_eq!(field.as_deref(), Some("swimmer.pacemaker.start_tme"));
}

#[test]
fn wrong_type_and_missing_field() {
    let (line, col, field, msg) = error_of(&BASE.replace("duration: 90.0", "duration: \"long\""));
    assert_eq!((line, col), (7, 15));
    assert_eq!(field.as_deref(), Some("duration"));
    assert!(msg.contains("Expected float"), "{msg}");
    let (_, _, field, msg) = error_of(&BASE.replace("    duration: 90.0,\n", ""));
    assert_eq!(field.as_deref(), Some("duration"));
    assert!(msg.contains("missing field `duration`"), "{msg}");
    let (line, _, field, _) = error_of(&BASE.replace("SwimmerB", "SwimmerD"));
    assert_eq!((line, field.as_deref()), (4, Some("swimmer.control")));
}

#[test]
fn out_of_range_values_point_at_their_field() {
    let (line, col, field, msg) = error_of(&BASE.replace("duration: 90.0", "duration: -1.0"));
    assert_eq!((line, col), (7, 5));
    assert_eq!(field.as_deref(), Some("duration"));
    assert!(msg.contains("-1.0") && msg.contains("> 0"), "{msg}");
    let (line, col, field, msg) = error_of(&BASE.replace("duration: 90.0", "duration: NaN"));
    assert_eq!((line, col), (7, 15));
    assert_eq!(field.as_deref(), Some("duration"));
    assert!(msg.contains("NaN"), "{msg}");
    // NaN deep inside the environment, and an engine-checked value renamed to its file path.
    let (line, _, field, _) = error_of(&BASE.replace("side: 20.0", "side: -inf"));
    assert_eq!((line, field.as_deref()), (3, Some("environment.side")));
    let (line, _, field, _) = error_of(&BASE.replace("groups: 2", "groups: 0"));
    assert_eq!((line, field.as_deref()), (3, Some("environment.groups")));
    let drag = BASE
        .replace(
            "Tank(side: 20.0, center: (1.0, -2.0), groups: 2)",
            "Drag(density: 1.0)",
        )
        .replace("record_interval: 0.05,", "step: (rigid_substeps: 0),");
    assert_ne!(drag, BASE, "the base scenario's environment line changed");
    let (line, _, field, msg) = error_of(&drag);
    assert_eq!((line, field.as_deref()), (8, Some("step.rigid_substeps")));
    assert!(msg.contains('0'), "{msg}");
    // The water's fluid steps once per rigid step: a tank cannot sub-step.
    let text = BASE.replace("record_interval: 0.05,", "step: (rigid_substeps: 2),");
    let (line, _, field, _) = error_of(&text);
    assert_eq!((line, field.as_deref()), (8, Some("step.rigid_substeps")));
    let text = BASE.replace("record_interval: 0.05,", "step: (particle_iterations: 9),");
    let (line, _, field, _) = error_of(&text);
    assert_eq!(
        (line, field.as_deref()),
        (8, Some("step.particle_iterations"))
    );
    let text = BASE.replace(
        "record_interval: 0.05,",
        "step: (time_scaling: Physical(reference_dt: -1.0)),",
    );
    let (_, _, field, _) = error_of(&text);
    assert_eq!(field.as_deref(), Some("step.time_scaling.reference_dt"));
    // The solver settings are the step's, not the water's.
    let text = BASE.replace("groups: 2)", "groups: 2, water: (mode: Parallel))");
    let (_, _, field, _) = error_of(&text);
    assert_eq!(field.as_deref(), Some("environment.water.mode"));
    let text = BASE.replace("record_interval: 0.05,", "step: (dt: 0.5),");
    let (line, _, field, _) = error_of(&text);
    assert_eq!((line, field.as_deref()), (8, Some("step.dt")));
    // A tank too small for the start region: the swimmer (reach about 1.2 m) from a start at
    // a corner of the 16 m square would cross a 17 m tank's wall.
    let (line, _, field, _) = error_of(&BASE.replace("side: 20.0", "side: 17.0"));
    assert_eq!((line, field.as_deref()), (6, Some("starts")));
}

#[test]
fn seeded_starts_are_reproducible_and_inside_the_region() {
    let s = Scenario::parse(BASE, "base").unwrap();
    let starts = s.starts();
    assert_eq!(starts.len(), 40);
    assert_eq!(starts, s.starts(), "same seed, same starts");
    let source = Vec2::new(1.0, -2.0);
    for st in &starts {
        let d = st.center - source;
        assert!(
            d.x.abs() <= 8.0 && d.y.abs() <= 8.0,
            "{st:?} outside the 16 m square"
        );
        assert!(st.heading >= -std::f32::consts::PI && st.heading < std::f32::consts::PI);
    }
    // Spread over the square rather than bunched: 40 uniform draws have a standard deviation
    // near 16/sqrt(12) = 4.6 m per axis; below 3 m would be a broken generator.
    let mean = starts.iter().map(|s| s.center).sum::<Vec2>() / 40.0;
    let var = starts
        .iter()
        .map(|s| (s.center - mean).length_squared())
        .sum::<f32>()
        / 40.0;
    assert!(
        var.sqrt() > 3.0 * std::f32::consts::SQRT_2,
        "spread {}",
        var.sqrt()
    );
    // Another seed, other starts; fewer runs keep the first starts.
    let mut other = s.clone();
    other.seed = 2;
    assert_ne!(other.starts()[0], starts[0]);
    let first3 = s.clone().with_runs(3).unwrap();
    assert_eq!(first3.starts(), starts[..3].to_vec());
    assert!(matches!(first3.starts, Starts::Random { count: 3, .. }));
}

#[test]
fn explicit_starts_and_run_building() {
    let text = BASE
        .replace(
            "Tank(side: 20.0, center: (1.0, -2.0), groups: 2)",
            "NoFluid",
        )
        .replace(
            "Random(count: 40, side: 16.0)",
            "List([(center: (3.0, 4.0), heading: 1.5), (center: (-1.0, 0.5))])",
        );
    let s = Scenario::parse(&text, "list").unwrap();
    let starts = s.starts();
    assert_eq!(starts.len(), 2);
    assert_eq!(
        (starts[0].center, starts[0].heading),
        (Vec2::new(3.0, 4.0), 1.5)
    );
    assert_eq!(starts[1].heading, 0.0);
    let sim = s.simulation(0).unwrap();
    let pose = sim.pose();
    // The centre is the node centroid, exact up to f32 rounding of the node positions.
    assert!(
        (pose.center - Vec2::new(3.0, 4.0)).length() < 1e-5,
        "{pose:?}"
    );
    assert!((pose.heading - 1.5).abs() < 1e-5);
    assert!(matches!(
        s.simulation(2),
        Err(ScenarioError::Request(m)) if m.contains("2 runs")
    ));
    assert!(
        s.clone().with_runs(3).is_err(),
        "more runs than listed starts"
    );
}

#[test]
fn the_documented_example_is_a_valid_scenario() {
    let doc =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/cli.md")).unwrap();
    let start = doc
        .find("```ron\n")
        .expect("docs/cli.md has a ```ron example")
        + 7;
    let end = start + doc[start..].find("```").unwrap();
    let s =
        Scenario::parse(&doc[start..end], "docs/cli.md example").unwrap_or_else(|e| panic!("{e}"));
    let shipped =
        Scenario::load(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/tank_swimmer_b.ron"))
            .unwrap();
    // The example spells out tank_swimmer_b with comments: same runs.
    assert_eq!(s.starts(), shipped.starts());
    assert_eq!(s.environment, shipped.environment);
    assert_eq!(s.swimmer, shipped.swimmer);
}
