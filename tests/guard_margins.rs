//! The runaway guard's margins on the shipped scenarios: run 0 of each file for 90 s (or
//! `SHOAL_GUARD_DURATION` s), printing the largest fraction of each invariant's bound
//! reached (docs/cli.md, "Runaway guard"). Long (the tank files take minutes each), so
//! ignored; run one file with
//! `SHOAL_GUARD_FILES=scenarios/tank_swimmer_a.ron cargo test --release --test guard_margins -- --ignored --nocapture`
//! (without `SHOAL_GUARD_FILES`, every file in `scenarios/`).

use shoal::env::Scenario;
use std::path::{Path, PathBuf};

#[test]
#[ignore = "minutes per tank scenario; see the module documentation"]
fn no_invariant_trips_on_the_shipped_scenarios() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let files: Vec<PathBuf> = match std::env::var("SHOAL_GUARD_FILES") {
        Ok(list) => list.split_whitespace().map(|f| root.join(f)).collect(),
        Err(_) => {
            let mut all: Vec<PathBuf> = std::fs::read_dir(root.join("scenarios"))
                .unwrap()
                .map(|e| e.unwrap().path())
                .filter(|p| p.extension().is_some_and(|e| e == "ron"))
                .collect();
            all.sort();
            all
        }
    };
    let duration: f64 = std::env::var("SHOAL_GUARD_DURATION")
        .map(|d| {
            d.parse()
                .expect("SHOAL_GUARD_DURATION is a number of seconds")
        })
        .unwrap_or(90.0);
    let mut tripped = Vec::new();
    for file in files {
        let mut s = Scenario::load(&file).unwrap_or_else(|e| panic!("{e}"));
        s.duration = duration;
        let mut sim = s.simulation(0).unwrap();
        let result = sim.run(s.steps());
        let p = sim.guard().peaks();
        let name = file.file_name().unwrap().to_string_lossy().into_owned();
        println!(
            "{name}: {} at t = {:.3} s; peaks (fraction of bound): body speed {:.3}, water rms \
             {:.3}, joint separation {:.3}, water held (held fraction / minimum) {}",
            if result.is_ok() { "ok" } else { "TRIPPED" },
            sim.time(),
            p.body_speed,
            p.water_rms,
            p.joint_separation,
            p.water_held.map_or("-".to_string(), |h| format!("{h:.3}")),
        );
        if let Err(e) = result {
            println!("  {e}");
            tripped.push(name);
        }
    }
    assert!(tripped.is_empty(), "the guard tripped on {tripped:?}");
}
