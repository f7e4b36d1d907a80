//! `shoal evolve` and `shoal evaluate` from the command line: a run killed with SIGKILL in the
//! middle and started again with the same command ends identical to an uninterrupted run, and
//! an evaluation whose results file was cut mid-line finishes with the same results.
//! Everything but the wall-clock fields (`wall_s`) must match exactly: each evaluation is a
//! pure function of (genome, spec, seed).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn shoal() -> Command {
    Command::new(env!("CARGO_BIN_EXE_shoal"))
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("shoal-cli-evolve-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A tiny run in drag (no particles): six gait genes, six genomes a generation.
const RUN: &str = r#"(
    evaluation: (
        encoding: Gait(amplitude: (0.0, 0.7)),
        environment: Drag(density: 1.0),
        starts: Random(count: 2, side: 4.0),
        duration: 1.2,
        fitness: Forward,
        seed: 3,
    ),
    optimiser: CmaEs(sigma: 0.25, population: Some(6)),
    generations: 6,
    seed: 11,
)"#;

/// `value` with every `wall_s` field removed (the only field that varies between identical runs).
fn without_wall_time(value: &mut serde_json::Value) {
    match value {
        serde_json::Value::Object(map) => {
            map.remove("wall_s");
            map.values_mut().for_each(without_wall_time);
        }
        serde_json::Value::Array(items) => items.iter_mut().for_each(without_wall_time),
        _ => {}
    }
}

fn checkpoint(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("checkpoint.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    without_wall_time(&mut v);
    v
}

/// Generations finished so far in `dir` (rows of generations.csv), 0 before the first.
fn generations_done(dir: &Path) -> usize {
    std::fs::read_to_string(dir.join("generations.csv"))
        .map(|t| t.lines().count().saturating_sub(1))
        .unwrap_or(0)
}

/// generations.csv without its wall_s column.
fn generations(dir: &Path) -> Vec<String> {
    std::fs::read_to_string(dir.join("generations.csv"))
        .unwrap()
        .lines()
        .map(|l| l.rsplit_once(',').unwrap().0.to_string())
        .collect()
}

fn evolve(run: &Path, out: &Path) -> Command {
    let mut c = shoal();
    c.arg("evolve")
        .arg(run)
        .arg("--out")
        .arg(out)
        .args(["--threads", "1", "--quiet"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    c
}

#[test]
fn a_killed_evolve_run_resumes_to_the_same_end() {
    let dir = temp_dir("evolve");
    let run = dir.join("run.ron");
    std::fs::write(&run, RUN).unwrap();
    let (whole, cut) = (dir.join("whole"), dir.join("cut"));

    let out = evolve(&run, &whole).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(generations_done(&whole), 6);
    // The figures at the end: a fitness curve and an animation of the best swimmer.
    for file in ["fitness.png", "best/animation.gif"] {
        let len = std::fs::metadata(whole.join(file)).map_or(0, |m| m.len());
        assert!(len > 1000, "{file}: {len} bytes");
    }

    // Kill the second run once it has written a few generations.
    let mut child = evolve(&run, &cut).spawn().unwrap();
    let clock = Instant::now();
    while generations_done(&cut) < 2 {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before it could be killed: make it longer"
        );
        assert!(clock.elapsed() < Duration::from_secs(120), "no progress");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap(); // SIGKILL: no chance to tidy up
    child.wait().unwrap();
    let at_kill = generations_done(&cut);
    assert!(at_kill < 6, "killed after the end ({at_kill} generations)");

    let out = evolve(&run, &cut).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(generations(&cut), generations(&whole));
    assert_eq!(checkpoint(&cut), checkpoint(&whole));
    assert_eq!(
        std::fs::read_to_string(cut.join("best.ron")).unwrap(),
        std::fs::read_to_string(whole.join("best.ron")).unwrap()
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_evaluation_cut_mid_line_finishes_with_the_same_results() {
    let dir = temp_dir("evaluate");
    let spec = dir.join("spec.ron");
    std::fs::write(
        &spec,
        "(encoding: Gait(amplitude: (0.0, 0.7)), environment: Drag(density: 1.0), duration: 1.2, seed: 2)",
    )
    .unwrap();
    // Ten genomes in the unit box's corners and middle, one with its own seed and id.
    let mut genomes = String::new();
    for k in 0..10 {
        let genes: Vec<String> = (0..6)
            .map(|i| format!("{}", ((k * 3 + i * 5) % 7) as f64 / 6.0 * 0.6))
            .collect();
        if k == 4 {
            genomes.push_str(&format!(
                "{{\"genes\": [{}], \"seed\": 9, \"id\": \"x\"}}\n",
                genes.join(",")
            ));
        } else {
            genomes.push_str(&format!("[{}]\n", genes.join(",")));
        }
    }
    let genomes_path = dir.join("genomes.jsonl");
    std::fs::write(&genomes_path, genomes).unwrap();
    let evaluate = |out: &Path| {
        let o = shoal()
            .arg("evaluate")
            .arg(&genomes_path)
            .arg("--spec")
            .arg(&spec)
            .arg("--out")
            .arg(out)
            .args(["--threads", "2", "--chunk", "3", "--quiet"])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    let lines = |p: &Path| -> Vec<serde_json::Value> {
        std::fs::read_to_string(p)
            .unwrap()
            .lines()
            .map(|l| {
                let mut v: serde_json::Value = serde_json::from_str(l).unwrap();
                without_wall_time(&mut v);
                v
            })
            .collect()
    };
    let (whole, cut) = (dir.join("whole.jsonl"), dir.join("cut.jsonl"));
    evaluate(&whole);
    let full = std::fs::read_to_string(&whole).unwrap();
    assert_eq!(full.lines().count(), 10);
    // What a kill during the write of line 5 leaves: four whole lines and half of the fifth.
    let keep: usize = full.lines().take(4).map(|l| l.len() + 1).sum();
    let torn = keep + full.lines().nth(4).unwrap().len() / 2;
    std::fs::write(&cut, &full[..torn]).unwrap();
    evaluate(&cut);
    assert_eq!(lines(&cut), lines(&whole));
    let _ = std::fs::remove_dir_all(&dir);
}
