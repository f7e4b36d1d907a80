//! The paper's 40-run experiments (its Figures 10–13): sets of runs of scenario files, their
//! outcome tables, endpoint comparisons and trajectory plots. The examples `cloud_swimmers`,
//! `tank_vs_cloud` and `jet_environments` are thin wrappers over this module; every set is run
//! by [`run_set`], so an interrupted experiment resumes and keeps its finished runs.

use crate::runner::{run_set, RunRecord, RunnerError, RunnerResult, SetOptions, SetSummary};
use glam::Vec2;
use shoal_env::{read_trajectory, Scenario};
use shoal_render::figures::{Run, TrajectoryFigure};
use shoal_render::save_png;
use std::path::{Path, PathBuf};

/// Distance from the source within which a swimmer has "reached" it, m (the paper's figures
/// show the swimmers halting or circling within about this of the source).
pub const REACH_RADIUS: f32 = 1.5;

/// Overrides shared by the experiment examples (the `shoal run` flags).
#[derive(Clone, Debug)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct SetArgs {
    /// Output folder; each set goes to a sub-folder.
    #[cfg_attr(feature = "cli", arg(long))]
    pub out: Option<PathBuf>,
    /// Run the first N of the scenario's starts only.
    #[cfg_attr(feature = "cli", arg(long))]
    pub runs: Option<usize>,
    /// Simulated seconds per run, replacing the scenario's.
    #[cfg_attr(feature = "cli", arg(long))]
    pub duration: Option<f64>,
    /// Seed of the random starts, replacing the scenario's (the paper's 40 starts are seed 1).
    #[cfg_attr(feature = "cli", arg(long))]
    pub seed: Option<u64>,
    /// Worker threads (one run per task; results do not depend on it). Default: all cores.
    #[cfg_attr(feature = "cli", arg(long))]
    pub threads: Option<usize>,
    /// Folder of the scenario files.
    #[cfg_attr(feature = "cli", arg(long, default_value = "scenarios"))]
    pub scenarios: PathBuf,
}

impl SetArgs {
    /// The output folder, `default` unless given.
    pub fn out_or(&self, default: &str) -> PathBuf {
        self.out.clone().unwrap_or_else(|| PathBuf::from(default))
    }

    /// Loads `scenarios/<name>.ron` with the overrides applied.
    pub fn scenario(&self, name: &str) -> RunnerResult<Scenario> {
        let mut s = Scenario::load(self.scenarios.join(format!("{name}.ron")))?;
        if let Some(seed) = self.seed {
            s.seed = seed;
        }
        if let Some(d) = self.duration {
            s.duration = d;
        }
        if let Some(n) = self.runs {
            s = s.with_runs(n)?;
        }
        Ok(s)
    }

    /// Runs (or resumes) `scenario` into `dir` with a progress bar, returning its summary.
    pub fn run(&self, scenario: &Scenario, dir: &Path) -> RunnerResult<SetSummary> {
        let threads = self.threads.unwrap_or_else(rayon::current_num_threads);
        eprintln!(
            "{}: {} runs of {} s -> {}",
            scenario.description,
            scenario.run_count(),
            scenario.duration,
            dir.display()
        );
        let report = run_set(
            scenario,
            dir,
            SetOptions {
                threads,
                progress: true,
            },
        )?;
        let summary = report.summary.ok_or_else(|| RunnerError::Mismatch {
            dir: dir.display().to_string(),
            reason: "no summary was written".into(),
        })?;
        if !summary.unfinished.is_empty() {
            eprintln!(
                "warning: {} run(s) did not finish: {:?}",
                summary.unfinished.len(),
                summary.unfinished
            );
        }
        Ok(summary)
    }
}

/// What a set of chemotaxis runs did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outcome {
    /// Finished runs.
    pub runs: usize,
    /// Runs that came within [`REACH_RADIUS`] of the source at some point.
    pub reached: usize,
    /// Runs that ended within [`REACH_RADIUS`] of the source.
    pub ended_within: usize,
    /// Runs that ended farther from the source than they started.
    pub ended_farther: usize,
    /// Median distance to the source at the start, m.
    pub median_initial: f32,
    /// Median distance to the source at the end, m.
    pub median_final: f32,
    /// Largest distance to the source at the end, m.
    pub max_final: f32,
    /// Median wall time per simulated second, s (runs shared the cores with each other).
    pub median_wall_per_simulated_s: f64,
}

/// Median of `v` (the mean of the middle two for an even count; NaN when empty).
pub fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Ranks of `v` from 1 (smallest), ties sharing the mean of their ranks.
pub fn ranks(v: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..v.len()).collect();
    order.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut r = vec![0.0; v.len()];
    let mut i = 0;
    while i < order.len() {
        let mut j = i;
        while j + 1 < order.len() && v[order[j + 1]] == v[order[i]] {
            j += 1;
        }
        let mean = (i + j) as f64 / 2.0 + 1.0;
        for &k in &order[i..=j] {
            r[k] = mean;
        }
        i = j + 1;
    }
    r
}

/// Spearman's rank correlation of `a` and `b` (Pearson's correlation of their ranks; NaN for
/// fewer than two pairs, unequal lengths or a constant side).
pub fn spearman(a: &[f64], b: &[f64]) -> f64 {
    if a.len() != b.len() || a.len() < 2 {
        return f64::NAN;
    }
    let (ra, rb) = (ranks(a), ranks(b));
    let n = a.len() as f64;
    let (ma, mb) = (ra.iter().sum::<f64>() / n, rb.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in ra.iter().zip(&rb) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    sab / (saa * sbb).sqrt()
}

/// The outcome of `summary`'s finished runs.
pub fn outcome(summary: &SetSummary) -> Outcome {
    let s: Vec<_> = summary.runs.iter().map(|r| r.summary).collect();
    let col = |f: &dyn Fn(&shoal_env::run::RunSummary) -> f64| s.iter().map(f).collect::<Vec<_>>();
    Outcome {
        runs: s.len(),
        reached: s
            .iter()
            .filter(|r| r.min_distance_to_source <= REACH_RADIUS)
            .count(),
        ended_within: s
            .iter()
            .filter(|r| r.final_distance_to_source <= REACH_RADIUS)
            .count(),
        ended_farther: s
            .iter()
            .filter(|r| r.final_distance_to_source > r.initial_distance_to_source)
            .count(),
        median_initial: median(col(&|r| r.initial_distance_to_source as f64)) as f32,
        median_final: median(col(&|r| r.final_distance_to_source as f64)) as f32,
        max_final: s
            .iter()
            .map(|r| r.final_distance_to_source)
            .fold(0.0, f32::max),
        median_wall_per_simulated_s: median(col(&|r| r.wall_s / r.simulated_s)),
    }
}

/// A Markdown table of outcomes, one row per labelled set.
pub fn outcome_table(rows: &[(String, Outcome)]) -> String {
    let mut t = String::from(
        "| set | runs | reached (min < 1.5 m) | ended within 1.5 m | ended farther than it started \
         | median start distance (m) | median final distance (m) | largest final distance (m) \
         | wall s per simulated s |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    for (label, o) in rows {
        t += &format!(
            "| {label} | {} | {} | {} | {} | {:.2} | {:.2} | {:.2} | {:.3} |\n",
            o.runs,
            o.reached,
            o.ended_within,
            o.ended_farther,
            o.median_initial,
            o.median_final,
            o.max_final,
            o.median_wall_per_simulated_s
        );
    }
    t
}

/// Per run present in both sets (matched by index): the distance between their end points, m.
pub fn endpoint_divergence(a: &SetSummary, b: &SetSummary) -> Vec<(usize, f32)> {
    a.runs
        .iter()
        .filter_map(|ra| {
            let rb = b.runs.iter().find(|rb| rb.index == ra.index)?;
            Some((
                ra.index,
                ra.summary.final_center.distance(rb.summary.final_center),
            ))
        })
        .collect()
}

/// The centre's path of a finished run, from its trajectory CSV in `dir`.
pub fn read_path(dir: &Path, record: &RunRecord) -> RunnerResult<Vec<Vec2>> {
    read_csv_path(&dir.join(&record.trajectory))
}

/// The centre's path in a trajectory CSV written by [`shoal_env::Recorder`].
pub fn read_csv_path(path: &Path) -> RunnerResult<Vec<Vec2>> {
    Ok(read_trajectory(path)?
        .iter()
        .map(|s| s.pose.center)
        .collect())
}

/// Draws every finished run of the set in `dir` on one plot with the source marked, like the
/// paper's Figures 10–13, into `png`.
pub fn plot_set(
    dir: &Path,
    summary: &SetSummary,
    source: Vec2,
    title: &str,
    png: &Path,
) -> RunnerResult<()> {
    let runs = summary
        .runs
        .iter()
        .map(|r| {
            Ok(Run {
                points: read_path(dir, r)?,
                colour: None,
            })
        })
        .collect::<RunnerResult<Vec<_>>>()?;
    plot_runs(&runs, source, title, png)
}

/// Draws `runs` on one trajectory plot into `png`.
pub fn plot_runs(runs: &[Run], source: Vec2, title: &str, png: &Path) -> RunnerResult<()> {
    let figure = TrajectoryFigure {
        title: Some(title.to_string()),
        source: Some(source),
        ..Default::default()
    }
    .draw(runs)?;
    save_png(&figure.image, png)?;
    Ok(())
}

/// How a set's live particle count moved (the trajectories' `particles` column).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParticleBand {
    /// Smallest count recorded in any run.
    pub lowest: u64,
    /// Largest count recorded in any run.
    pub highest: u64,
    /// Largest fall below a run's own starting count, as a fraction of it (≤ 0).
    pub largest_fall: f64,
    /// Largest rise above a run's own starting count, as a fraction of it (≥ 0).
    pub largest_rise: f64,
}

/// The particle-count band of the runs of the set in `dir`; `None` if no run recorded counts.
/// Runs start from different counts (the water removed from inside the swimmer depends on its
/// pose), so falls and rises are taken against each run's own start.
pub fn particle_band(dir: &Path, summary: &SetSummary) -> RunnerResult<Option<ParticleBand>> {
    let mut band: Option<ParticleBand> = None;
    for r in &summary.runs {
        let mut start = None;
        for sample in read_trajectory(dir.join(&r.trajectory))? {
            let n = sample.particles as u64;
            let n0 = *start.get_or_insert(n);
            let change = (n as f64 - n0 as f64) / n0.max(1) as f64;
            let b = band.get_or_insert(ParticleBand {
                lowest: n,
                highest: n,
                largest_fall: 0.0,
                largest_rise: 0.0,
            });
            b.lowest = b.lowest.min(n);
            b.highest = b.highest.max(n);
            b.largest_fall = b.largest_fall.min(change);
            b.largest_rise = b.largest_rise.max(change);
        }
    }
    Ok(band)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranks_share_ties() {
        assert_eq!(ranks(&[3.0, 1.0, 3.0, 2.0]), vec![3.5, 1.0, 3.5, 2.0]);
    }

    #[test]
    fn spearman_of_known_pairs() {
        // Monotone, in either direction, whatever the scale: ±1 exactly.
        let a = [1.0, 2.0, 3.0, 4.0, 5.0];
        let b = [0.1, 4.0, 9.0, 50.0, 51.0];
        assert_eq!(spearman(&a, &b), 1.0);
        let c: Vec<f64> = b.iter().map(|x| -x).collect();
        assert_eq!(spearman(&a, &c), -1.0);
        // Without ties ρ = 1 − 6 Σd² / (n(n² − 1)): one swap, Σd² = 2, ρ = 1 − 12/120 = 0.9.
        let d = [1.0, 3.0, 2.0, 4.0, 5.0];
        let e = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert!((spearman(&d, &e) - 0.9).abs() < 1e-12);
        assert!(spearman(&a, &[1.0; 5]).is_nan());
        assert!(spearman(&a[..1], &b[..1]).is_nan());
    }
}
