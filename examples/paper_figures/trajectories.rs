//! Any `shoal run` output folder as the paper's Figures 10-13: every finished run's centre
//! path, the source as an open circle.

use crate::FigResult;
use glam::Vec2;
use shoal::env::Scenario;
use shoal::render::figures::{Run, TrajectoryFigure};
use shoal::render::save_png_indexed;
use shoal::runner::SetSummary;
use shoal::sets::read_csv_path;
use std::path::{Path, PathBuf};

/// Draws `dir`'s finished runs into `out/trajectories_<dir name>.png`, titled with the set's
/// description; the source is read from `dir/scenario.ron`.
pub fn draw_runs_dir(dir: &Path, out: &Path) -> FigResult<PathBuf> {
    let summary_path = dir.join("summary.json");
    let text = std::fs::read_to_string(&summary_path)
        .map_err(|e| format!("{}: {e}", summary_path.display()))?;
    let summary: SetSummary =
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", summary_path.display()))?;
    let source = Scenario::load(dir.join("scenario.ron"))
        .map(|s| s.source)
        .unwrap_or(Vec2::ZERO);
    let mut runs = Vec::with_capacity(summary.runs.len());
    for r in &summary.runs {
        runs.push(Run::from(read_csv_path(&dir.join(&r.trajectory))?));
    }
    if runs.is_empty() {
        return Err(format!("{}: no finished runs", summary_path.display()).into());
    }
    let title = format!("{} ({} runs)", summary.description, runs.len());
    let fig = TrajectoryFigure {
        title: Some(title),
        source: Some(source),
        ..TrajectoryFigure::default()
    }
    .draw(&runs)?;
    let name = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "runs".into());
    let path = out.join(format!("trajectories_{name}.png"));
    save_png_indexed(&fig.image, &path)?;
    Ok(path)
}
