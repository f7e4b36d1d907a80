//! Running a scenario's set of runs in parallel into an output folder, resumably.
//!
//! The folder holds `scenario.ron` (the effective scenario, overrides applied), one
//! `run_NNN.csv` trajectory per run (streamed while it runs), one `run_NNN.json` per finished
//! run (written atomically: temporary file, then rename, so its presence means the run is
//! complete), and `summary.json`, rebuilt from the `run_NNN.json` files after every call.
//! Calling [`run_set`] again on the same folder keeps the finished runs and redoes the others;
//! a folder holding a different scenario is refused.

use crate::env::{run_recorded, Recorder, RunSummary, Scenario, ScenarioError, Start};
use crate::progress::Progress;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// What stops a set.
#[derive(Debug, Error)]
pub enum RunnerError {
    /// The scenario is invalid or a run could not be built.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A run failed while stepping or recording.
    #[error(transparent)]
    Env(#[from] crate::env::EnvError),
    /// Reading or writing the output folder failed.
    #[error("{path}: {source}")]
    Io {
        /// The file or folder.
        path: String,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// The output folder holds results of another scenario.
    #[error("refusing to resume: {dir} holds results of a different scenario ({reason}); use another --out, or delete the folder to start over")]
    Mismatch {
        /// The output folder.
        dir: String,
        /// What differs.
        reason: String,
    },
    /// A plot could not be drawn or saved.
    #[error(transparent)]
    Render(#[from] shoal_render::RenderError),
    /// The worker pool could not be created.
    #[error("thread pool: {0}")]
    Pool(#[from] rayon::ThreadPoolBuildError),
    /// Some runs failed; the others are saved.
    #[error("{} of {total} runs failed: {}", .failed.len(), describe(.failed))]
    RunsFailed {
        /// Runs in the set.
        total: usize,
        /// Index and error of each failed run.
        failed: Vec<(usize, String)>,
    },
}

/// The failed runs grouped by their error, each error once with the runs it stopped (a setting
/// every run shares fails them all alike: forty copies of one message say less than one).
fn describe(failed: &[(usize, String)]) -> String {
    let mut groups: Vec<(&str, Vec<usize>)> = Vec::new();
    for (i, e) in failed {
        match groups.iter_mut().find(|(g, _)| *g == e.as_str()) {
            Some((_, runs)) => runs.push(*i),
            None => groups.push((e, vec![*i])),
        }
    }
    groups
        .iter()
        .map(|(e, runs)| format!("{}: {e}", name_runs(runs)))
        .collect::<Vec<_>>()
        .join("; ")
}

/// `run 003`, or `runs 000–004, 007` for several (ascending), consecutive ones as a range.
fn name_runs(runs: &[usize]) -> String {
    let mut parts: Vec<String> = Vec::new();
    let mut k = 0;
    while k < runs.len() {
        let mut j = k;
        while j + 1 < runs.len() && runs[j + 1] == runs[j] + 1 {
            j += 1;
        }
        parts.push(if j > k {
            format!("{:03}–{:03}", runs[k], runs[j])
        } else {
            format!("{:03}", runs[k])
        });
        k = j + 1;
    }
    let noun = if runs.len() == 1 { "run" } else { "runs" };
    format!("{noun} {}", parts.join(", "))
}

/// Result alias for sets.
pub type RunnerResult<T> = Result<T, RunnerError>;

/// One finished run, as kept in `run_NNN.json` and listed in `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// Run index in the set.
    pub index: usize,
    /// The start it was given.
    pub start: Start,
    /// Trajectory file, relative to the output folder.
    pub trajectory: String,
    /// Outcome.
    pub summary: RunSummary,
}

/// `summary.json`: the set's finished runs, in index order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SetSummary {
    /// The scenario's description.
    pub description: String,
    /// Runs in the set.
    pub runs_total: usize,
    /// Indices of runs not finished (failed or not yet run).
    pub unfinished: Vec<usize>,
    /// Finished runs.
    pub runs: Vec<RunRecord>,
}

/// How to run a set.
#[derive(Clone, Copy, Debug)]
pub struct SetOptions {
    /// Worker threads: runs go one per task to a pool of this size (results do not depend on
    /// it).
    pub threads: usize,
    /// Show a progress bar on stderr (with the `cli` feature).
    pub progress: bool,
}

/// What a call did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SetReport {
    /// Runs found complete and kept.
    pub kept: Vec<usize>,
    /// Runs simulated by this call.
    pub ran: Vec<usize>,
    /// The rebuilt summary.
    pub summary: Option<SetSummary>,
}

/// Name of run `index`'s files without extension.
pub fn run_stem(index: usize) -> String {
    format!("run_{index:03}")
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> RunnerError + '_ {
    move |source| RunnerError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// Writes `text` to `path` so that readers see the old file or the whole new one, never a part.
pub fn write_atomic(path: &Path, text: &str) -> RunnerResult<()> {
    let name = path
        .file_name()
        .map_or("out".into(), |n| n.to_string_lossy());
    let tmp = path.with_file_name(format!(".{name}.tmp"));
    std::fs::write(&tmp, text).map_err(io_err(&tmp))?;
    std::fs::rename(&tmp, path).map_err(io_err(path))
}

/// A finished run's record in `dir`, if its file and trajectory are there and it belongs to
/// this scenario.
pub fn finished_run(dir: &Path, index: usize, scenario: &Scenario) -> Option<RunRecord> {
    let text = std::fs::read_to_string(dir.join(format!("{}.json", run_stem(index)))).ok()?;
    let record: RunRecord = serde_json::from_str(&text).ok()?;
    // A result without its trajectory is not worth keeping: the run is redone.
    let complete = record.index == index
        && record.summary.steps == scenario.steps()
        && dir.join(&record.trajectory).is_file();
    complete.then_some(record)
}

/// Makes `dir` and records `scenario` in it, or checks it matches the one recorded.
pub fn prepare_dir(scenario: &Scenario, dir: &Path) -> RunnerResult<()> {
    std::fs::create_dir_all(dir).map_err(io_err(dir))?;
    let stored = dir.join("scenario.ron");
    let mismatch = |reason: String| RunnerError::Mismatch {
        dir: dir.display().to_string(),
        reason,
    };
    if stored.exists() {
        let previous = Scenario::load(&stored)
            .map_err(|e| mismatch(format!("its scenario.ron does not load: {e}")))?;
        if previous != *scenario {
            // `--runs` raised on a folder: the stored runs are the longer set's first ones (random
            // starts extend the same sequence), so they are kept and the folder records the
            // longer set.
            if extends(&previous, scenario) {
                return write_atomic(&stored, &scenario.to_ron());
            }
            return Err(mismatch(differences(&previous, scenario)));
        }
        return Ok(());
    }
    let has_runs = std::fs::read_dir(dir)
        .map_err(io_err(dir))?
        .flatten()
        .any(|e| e.file_name().to_string_lossy().starts_with("run_"));
    if has_runs {
        return Err(mismatch("run files without a scenario.ron".into()));
    }
    write_atomic(&stored, &scenario.to_ron())
}

/// True when `longer` is `shorter` with more starts after the same ones.
fn extends(shorter: &Scenario, longer: &Scenario) -> bool {
    let only_starts_differ = Scenario {
        starts: longer.starts.clone(),
        ..shorter.clone()
    } == *longer;
    let (a, b) = (shorter.starts(), longer.starts());
    only_starts_differ && b.len() > a.len() && b[..a.len()] == a[..]
}

/// Names the top-level fields that differ.
fn differences(a: &Scenario, b: &Scenario) -> String {
    let mut d = Vec::new();
    if a.description != b.description {
        d.push("description");
    }
    if a.environment != b.environment {
        d.push("environment");
    }
    if a.swimmer != b.swimmer {
        d.push("swimmer");
    }
    if a.source != b.source {
        d.push("source");
    }
    if a.starts != b.starts {
        d.push("starts (or --runs: a set can be extended with more runs, not cut short)");
    }
    if a.duration != b.duration {
        d.push("duration");
    }
    if a.step != b.step {
        d.push("step");
    }
    if a.record_interval != b.record_interval {
        d.push("record_interval");
    }
    if a.seed != b.seed {
        d.push("seed");
    }
    format!("differs in {}", d.join(", "))
}

/// Rebuilds `summary.json` in `dir` from the `run_NNN.json` files.
pub fn rebuild_summary(scenario: &Scenario, dir: &Path) -> RunnerResult<SetSummary> {
    let n = scenario.run_count();
    let mut runs = Vec::with_capacity(n);
    let mut unfinished = Vec::new();
    for i in 0..n {
        match finished_run(dir, i, scenario) {
            Some(r) => runs.push(r),
            None => unfinished.push(i),
        }
    }
    let summary = SetSummary {
        description: scenario.description.clone(),
        runs_total: n,
        unfinished,
        runs,
    };
    let text = serde_json::to_string_pretty(&summary).expect("summaries serialise");
    write_atomic(&dir.join("summary.json"), &text)?;
    Ok(summary)
}

/// Runs every unfinished run of `scenario` into `dir` (see the module docs).
pub fn run_set(scenario: &Scenario, dir: &Path, options: SetOptions) -> RunnerResult<SetReport> {
    scenario.validate()?;
    prepare_dir(scenario, dir)?;
    let n = scenario.run_count();
    let (kept, todo): (Vec<usize>, Vec<usize>) =
        (0..n).partition(|&i| finished_run(dir, i, scenario).is_some());
    let steps = scenario.steps();
    let bar = Progress::new(
        steps * todo.len() as u64,
        options.progress,
        format!("{} runs", todo.len()),
    );
    let log = |line: String| bar.log(line);
    for &i in &kept {
        log(format!("{}: kept (complete)", run_stem(i)));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads.max(1))
        .build()?;
    let results: Vec<(usize, RunnerResult<RunRecord>)> = pool.install(|| {
        todo.par_iter()
            .map(|&i| {
                let result = run_one(scenario, i, dir, &bar);
                match &result {
                    Ok(r) => log(format!(
                        "{}: done, final distance to source {:.2} m, {:.1} s wall",
                        run_stem(i),
                        r.summary.final_distance_to_source,
                        r.summary.wall_s
                    )),
                    Err(e) => log(format!("{}: FAILED: {e}", run_stem(i))),
                }
                (i, result)
            })
            .collect()
    });
    bar.finish();
    let summary = rebuild_summary(scenario, dir)?;
    let failed: Vec<(usize, String)> = results
        .iter()
        .filter_map(|(i, r)| r.as_ref().err().map(|e| (*i, e.to_string())))
        .collect();
    if !failed.is_empty() {
        return Err(RunnerError::RunsFailed { total: n, failed });
    }
    Ok(SetReport {
        kept,
        ran: todo,
        summary: Some(summary),
    })
}

fn run_one(
    scenario: &Scenario,
    index: usize,
    dir: &Path,
    bar: &Progress,
) -> RunnerResult<RunRecord> {
    let stem = run_stem(index);
    let csv: PathBuf = dir.join(format!("{stem}.csv"));
    let mut sim = scenario.simulation(index)?;
    let start = scenario.starts()[index];
    let mut recorder = Recorder::new(scenario.record_interval_steps())?.with_csv(&csv)?;
    let steps = scenario.steps();
    // Counted in chunks: a shared atomic per step would cost more than the bar is worth.
    const CHUNK: u64 = 100;
    let summary = run_recorded(&mut sim, steps, &mut recorder, |i, _| {
        if i % CHUNK == 0 {
            bar.inc(CHUNK);
        }
    })?;
    bar.inc(steps % CHUNK);
    let record = RunRecord {
        index,
        start,
        trajectory: format!("{stem}.csv"),
        summary,
    };
    let text = serde_json::to_string_pretty(&record).expect("records serialise");
    write_atomic(&dir.join(format!("{stem}.json")), &text)?;
    Ok(record)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failed_runs_are_grouped_by_their_error() {
        let failed: Vec<(usize, String)> = [0, 1, 2, 5, 7, 8]
            .iter()
            .map(|&i| (i, "dt too large".to_string()))
            .chain([(3, "NaN velocity".to_string())])
            .collect();
        assert_eq!(
            describe(&failed),
            "runs 000–002, 005, 007–008: dt too large; run 003: NaN velocity"
        );
        let all = RunnerError::RunsFailed {
            total: 40,
            failed: (0..40).map(|i| (i, "bad dt".to_string())).collect(),
        };
        assert_eq!(
            all.to_string(),
            "40 of 40 runs failed: runs 000–039: bad dt"
        );
    }
}
