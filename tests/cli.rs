//! The `shoal` program end to end: a tiny drag-environment set run by the built binary,
//! resumed after one run's result is deleted, refused against a different scenario, and
//! extended with more runs.

use std::path::{Path, PathBuf};
use std::process::Command;

const TINY: &str = r#"(
    description: "CLI test: three 0.2 s drag runs",
    environment: Drag(),
    swimmer: Triangle(control: Chemotaxis(SwimmerA), pacemaker: (start_time: 0.05)),
    starts: Random(count: 3, side: 16.0),
    duration: 0.2,
    record_interval: 0.01,
    seed: 7,
)
"#;

fn shoal(args: &[&str]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_shoal"))
        .args(args)
        .output()
        .expect("the shoal binary runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// A run's record without its wall-clock time, the one field that may differ between runs.
fn without_wall(mut v: serde_json::Value) -> serde_json::Value {
    v["summary"]
        .as_object_mut()
        .expect("record has a summary")
        .remove("wall_s");
    v
}

/// The run records `summary.json` lists, without their wall-clock times.
fn summary_runs(out: &Path) -> Vec<serde_json::Value> {
    let summary = json(&out.join("summary.json"));
    summary["runs"]
        .as_array()
        .unwrap()
        .iter()
        .cloned()
        .map(without_wall)
        .collect()
}

fn mtime(path: &Path) -> std::time::SystemTime {
    std::fs::metadata(path).unwrap().modified().unwrap()
}

#[test]
fn runs_resumes_and_refuses_a_different_scenario() {
    let dir = scratch("cli_resume");
    let scenario = dir.join("tiny.ron");
    std::fs::write(&scenario, TINY).unwrap();
    let out = dir.join("out");
    let (s, o) = (scenario.to_str().unwrap(), out.to_str().unwrap());

    let (ok, log) = shoal(&["run", s, "--out", o, "--threads", "2", "--quiet"]);
    assert!(ok, "first run failed: {log}");
    for i in 0..3 {
        let csv = std::fs::read_to_string(out.join(format!("run_{i:03}.csv"))).unwrap();
        // Header, the t = 0 sample, then one every 10 steps of 200.
        assert_eq!(csv.lines().count(), 1 + 1 + 20, "run {i} csv rows");
        let rec = json(&out.join(format!("run_{i:03}.json")));
        assert_eq!(rec["index"], i);
        assert_eq!(rec["summary"]["steps"], 200);
        assert!(rec["summary"]["final_distance_to_source"].as_f64().unwrap() > 0.0);
    }
    let summary = json(&out.join("summary.json"));
    assert_eq!(summary["runs"].as_array().unwrap().len(), 3);
    assert_eq!(summary["unfinished"].as_array().unwrap().len(), 0);
    assert!(out.join("scenario.ron").exists());

    let first: Vec<_> = (0..3)
        .map(|i| without_wall(json(&out.join(format!("run_{i:03}.json")))))
        .collect();
    let first_csv = std::fs::read(out.join("run_001.csv")).unwrap();
    let kept_times: Vec<_> = [0, 2]
        .iter()
        .flat_map(|i| {
            [
                mtime(&out.join(format!("run_{i:03}.json"))),
                mtime(&out.join(format!("run_{i:03}.csv"))),
            ]
        })
        .collect();

    // Lose run 1's result, as if interrupted, and resume on one thread.
    std::fs::remove_file(out.join("run_001.json")).unwrap();
    let (ok, log) = shoal(&["run", s, "--out", o, "--threads", "1", "--quiet"]);
    assert!(ok, "resumed run failed: {log}");
    assert!(log.contains("run_000: kept"), "{log}");
    assert!(log.contains("run_002: kept"), "{log}");
    assert!(log.contains("run_001: done"), "{log}");
    assert!(
        !log.contains("run_000: done") && !log.contains("run_002: done"),
        "{log}"
    );
    let again_times: Vec<_> = [0, 2]
        .iter()
        .flat_map(|i| {
            [
                mtime(&out.join(format!("run_{i:03}.json"))),
                mtime(&out.join(format!("run_{i:03}.csv"))),
            ]
        })
        .collect();
    assert_eq!(kept_times, again_times, "kept runs' files were rewritten");
    // Determinism across thread counts: the redone run equals the first, bit for bit.
    assert_eq!(
        without_wall(json(&out.join("run_001.json"))),
        first[1],
        "redone run differs"
    );
    assert_eq!(std::fs::read(out.join("run_001.csv")).unwrap(), first_csv);
    let runs = summary_runs(&out);
    assert_eq!(runs, first);

    // Another seed is another scenario: refused, and nothing is touched.
    let (ok, log) = shoal(&["run", s, "--out", o, "--seed", "8", "--quiet"]);
    assert!(!ok);
    assert!(
        log.contains("refusing to resume") && log.contains("seed"),
        "{log}"
    );
    assert_eq!(
        without_wall(json(&out.join("run_000.json"))),
        first[0],
        "refused call changed results"
    );

    // More runs extend the set: random starts draw the same first three, which are kept.
    let (ok, log) = shoal(&["run", s, "--out", o, "--runs", "5", "--quiet"]);
    assert!(ok, "extended run failed: {log}");
    for i in 0..3 {
        assert!(log.contains(&format!("run_{i:03}: kept")), "{log}");
    }
    assert!(
        log.contains("run_003: done") && log.contains("run_004: done"),
        "{log}"
    );
    let runs = summary_runs(&out);
    assert_eq!(runs.len(), 5);
    assert_eq!(runs[..3], first[..], "the kept runs");
    // Drawing five afresh gives the same five runs.
    let fresh = dir.join("fresh");
    let f = fresh.to_str().unwrap();
    let (ok, log) = shoal(&["run", s, "--out", f, "--runs", "5", "--quiet"]);
    assert!(ok, "{log}");
    for (i, run) in runs.iter().enumerate() {
        assert_eq!(
            &without_wall(json(&fresh.join(format!("run_{i:03}.json")))),
            run,
            "run {i}"
        );
    }
    // Fewer runs would leave results the folder's set no longer holds: refused.
    let (ok, log) = shoal(&["run", s, "--out", o, "--runs", "2", "--quiet"]);
    assert!(!ok);
    assert!(log.contains("not cut short"), "{log}");
}

#[test]
fn validate_reports_position_and_field() {
    let dir = scratch("cli_validate");
    let good = dir.join("good.ron");
    std::fs::write(&good, TINY).unwrap();
    let bad = dir.join("bad.ron");
    std::fs::write(&bad, TINY.replace("duration: 0.2", "duration: -0.2")).unwrap();
    let (ok, log) = shoal(&["validate", good.to_str().unwrap()]);
    assert!(ok, "{log}");
    let (ok, log) = shoal(&["validate", bad.to_str().unwrap()]);
    assert!(!ok);
    // `duration` is on line 6, column 5 of the file.
    assert!(log.contains("bad.ron:6:5: field `duration`"), "{log}");
}

#[test]
fn refuses_a_folder_of_unknown_results() {
    let dir = scratch("cli_unknown");
    let scenario = dir.join("tiny.ron");
    std::fs::write(&scenario, TINY).unwrap();
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("run_000.json"), "{}").unwrap();
    let (ok, log) = shoal(&[
        "run",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(!ok);
    assert!(log.contains("without a scenario.ron"), "{log}");
    // A bad scenario file stops `run` before anything is written.
    let bad = dir.join("bad.ron");
    std::fs::write(&bad, TINY.replace("seed: 7", "seed: -7")).unwrap();
    let fresh = dir.join("fresh");
    let (ok, log) = shoal(&[
        "run",
        bad.to_str().unwrap(),
        "--out",
        fresh.to_str().unwrap(),
    ]);
    assert!(!ok);
    assert!(log.contains("bad.ron:8:11: field `seed`"), "{log}");
    assert!(!fresh.exists());
}
