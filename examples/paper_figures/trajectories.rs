//! Any `shoal run` output folder as the paper's Figures 10-13: every finished run's centre
//! path, the source as an open circle.

use crate::FigResult;
use glam::Vec2;
use shoal::env::Scenario;
use shoal::render::figures::{Run, TrajectoryFigure};
use shoal::render::save_png_indexed;
use shoal::runner::SetSummary;
use std::path::{Path, PathBuf};

/// Reads the `center_x`, `center_y` columns of a run's trajectory CSV, m.
fn read_centres(path: &Path) -> FigResult<Vec<Vec2>> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines
        .next()
        .unwrap_or("")
        .split(',')
        .map(str::trim)
        .collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or_else(|| format!("{}: no column {name:?}", path.display()))
    };
    let (ix, iy) = (col("center_x")?, col("center_y")?);
    let mut points = Vec::new();
    for (n, line) in lines.enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        let num = |i: usize| -> FigResult<f32> {
            let cell = cells.get(i).ok_or("short row")?.trim();
            cell.parse::<f32>()
                .map_err(|e| format!("{} line {}: {cell:?}: {e}", path.display(), n + 2).into())
        };
        // A run being written may end in a partial line; stop there.
        match (num(ix), num(iy)) {
            (Ok(x), Ok(y)) => points.push(Vec2::new(x, y)),
            _ if n > 0 => break,
            (Err(e), _) | (_, Err(e)) => return Err(e),
        }
    }
    Ok(points)
}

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
        runs.push(Run::from(read_centres(&dir.join(&r.trajectory))?));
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
