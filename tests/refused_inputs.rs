//! Inputs refused before anything is allocated or run: copies of the shipped scenarios with
//! one field set to a value that would exhaust memory, never finish, or leave the fluid
//! model's range. `shoal validate` names the file, line, column and field; `shoal run`
//! refuses the same file with exit status 1 and no panic. And a `water` written in part takes
//! the paper's water for the fields left out, in every particle environment.

use shoal::env::water::WaterDef;
use shoal::env::{EnvironmentDef, Scenario};
use std::path::{Path, PathBuf};
use std::process::Command;

/// (shipped scenario, text to find, its replacement, field named, line of the field).
const CASES: &[(&str, &str, &str, &str, usize)] = &[
    // 2.2e9 particles (an 8 GiB allocation before it was refused).
    (
        "tank_swimmer_a",
        "        groups: 2,",
        "        groups: 2,\n        water: (radius: 0.0004),",
        "environment.water.radius",
        10,
    ),
    (
        "tank_swimmer_a",
        "velocity_iterations: 1,",
        "velocity_iterations: 4000000000,",
        "step.velocity_iterations",
        19,
    ),
    (
        "tank_swimmer_a",
        "        groups: 2,",
        "        groups: 1000000,",
        "environment.groups",
        9,
    ),
    (
        "cloud_swimmer_a",
        "exchanges_per_step: 1,",
        "exchanges_per_step: 100000000,",
        "environment.exchanges_per_step",
        13,
    ),
    // 1e33 steps, which an unchecked conversion saturates to u64::MAX.
    (
        "tank_swimmer_a",
        "duration: 90.0,",
        "duration: 1e30,",
        "duration",
        18,
    ),
    (
        "tank_swimmer_a",
        "swimmer: Triangle(control",
        "swimmer: Triangle(body: (side: 0.0), control",
        "swimmer.body.side",
        13,
    ),
    (
        "tank_swimmer_a",
        "swimmer: Triangle(control",
        "swimmer: Triangle(body: (node_radius: 1.5), control",
        "swimmer.body.node_radius",
        13,
    ),
    (
        "tank_swimmer_a",
        "swimmer: Triangle(control",
        "swimmer: Triangle(body: (scale: (length: 2.5)), control",
        "swimmer.body.scale.length",
        13,
    ),
    // Particles far larger than the 2 m swimmer.
    (
        "cloud_swimmer_a",
        "        groups: 2,",
        "        groups: 2,\n        water: (radius: 50.0),",
        "environment.water.radius",
        11,
    ),
    // Found by the fuzz campaign: at 4e9 rad f32 headings are 256 rad apart, and the
    // triangle's three vertices collapsed onto one angle (accepted, then failed to build).
    (
        "gait_forward_no_fluid",
        "heading: 0.0)",
        "heading: 4000000000)",
        "starts.heading",
        11,
    ),
    // Found by the fuzz campaign: the drag force overflowed to a NaN at the first step.
    (
        "gait_drag_symmetric",
        "density: 1.0,",
        "density: 3.4e38,",
        "environment.density",
        6,
    ),
    // Found by the fuzz campaign: the cloud's spring overflowed to a NaN velocity.
    (
        "cloud_confined_swimmer_c",
        "restoring_stiffness: 50000.0,",
        "restoring_stiffness: 3.4e38,",
        "environment.restoring_stiffness",
        15,
    ),
    (
        "jet_tank_straight",
        "            stroke: Both,",
        "            stroke: Both,\n            amplitude_fraction: 1.5,",
        "swimmer.controller.amplitude_fraction",
        16,
    ),
];

fn shipped(name: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(format!("{name}.ron"));
    std::fs::read_to_string(path).unwrap()
}

fn scratch() -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("refused_inputs");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn shoal(args: &[&str]) -> (Option<i32>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_shoal"))
        .args(args)
        .output()
        .expect("the shoal binary runs");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn validate_and_run_refuse_each_case_naming_the_field() {
    let dir = scratch();
    for (k, &(base, find, replace, field, line)) in CASES.iter().enumerate() {
        let text = shipped(base);
        assert!(
            text.contains(find),
            "{base}.ron no longer contains {find:?}"
        );
        let file = dir.join(format!("case_{k}.ron"));
        std::fs::write(&file, text.replacen(find, replace, 1)).unwrap();
        let f = file.to_str().unwrap();
        let (code, log) = shoal(&["validate", f]);
        assert_eq!(code, Some(1), "validate accepted case {k} ({field}): {log}");
        let prefix = format!("{f}:{line}:");
        assert!(
            log.contains(&prefix) && log.contains(&format!("field `{field}`")),
            "case {k}: expected {prefix}COL and field `{field}` in: {log}"
        );
        let out = dir.join(format!("out_{k}"));
        let (code, log) = shoal(&["run", f, "--out", out.to_str().unwrap(), "--quiet"]);
        assert_eq!(code, Some(1), "run did not refuse case {k}: {log}");
        assert!(
            log.contains(&format!("field `{field}`")) && !log.contains("panicked"),
            "case {k}: {log}"
        );
        assert!(!out.join("run_000.csv").exists(), "case {k} started a run");
    }
}

#[test]
fn the_particle_and_step_limits_are_settable() {
    // A 20 m tank of 0.03 m particles is about 199,000 particles per group: refused below
    // that limit, accepted above it (validation only: nothing is built).
    let text = shipped("tank_swimmer_a").replacen(
        "        groups: 2,",
        "        groups: 1,\n        water: (radius: 0.03),",
        1,
    );
    let low = text.replacen(
        "    seed: 1,\n)",
        "    seed: 1,\n    limits: (max_particles: 150000),\n)",
        1,
    );
    let e = Scenario::parse(&low, "low.ron").unwrap_err().to_string();
    assert!(e.contains("above the limit of 150000"), "{e}");
    let high = text.replacen(
        "    seed: 1,\n)",
        "    seed: 1,\n    limits: (max_particles: 250000),\n)",
        1,
    );
    Scenario::parse(&high, "high.ron").unwrap();
    let long = shipped("drag_swimmer_a").replacen(
        "    seed: 1,\n)",
        "    seed: 1,\n    limits: (max_steps: 1000),\n)",
        1,
    );
    let e = Scenario::parse(&long, "long.ron").unwrap_err().to_string();
    assert!(
        e.contains("field `duration`") && e.contains("limit of 1000 steps"),
        "{e}"
    );
}

fn water_of(s: &Scenario) -> &WaterDef {
    match &s.environment {
        EnvironmentDef::Tank(d) => &d.water,
        EnvironmentDef::Cloud(d) => &d.water,
        EnvironmentDef::MobileTank(d) => &d.water,
        _ => panic!("not a particle environment"),
    }
}

#[test]
fn a_partial_water_takes_the_paper_water_in_every_environment() {
    for (base, anchor) in [
        ("tank_swimmer_a", "        groups: 2,"),
        ("cloud_swimmer_a", "        groups: 2,"),
        ("mobile_tank_swimmer_b", "MobileTank("),
    ] {
        let text = shipped(base);
        assert!(text.contains(anchor), "{base}: {anchor:?}");
        let partial = text.replacen(
            anchor,
            &format!("{anchor}\n        water: (radius: 0.2),"),
            1,
        );
        let s = Scenario::parse(&partial, base).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            *water_of(&s),
            WaterDef {
                radius: 0.2,
                ..WaterDef::default()
            },
            "{base}"
        );
        assert_eq!(water_of(&s).radius, 0.2);
        assert_eq!(water_of(&s).density, 0.005);
        // And the round trip keeps it.
        assert_eq!(Scenario::parse(&s.to_ron(), base).unwrap(), s);
    }
}
