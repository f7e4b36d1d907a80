//! The `shoal evaluate` and `shoal evolve` commands: batch evaluation of a JSON-lines file of
//! genomes for any external driver, and evolution runs from a RON file with a progress bar and,
//! at the end, a fitness curve and an animation of the best swimmer.

use crate::evolve::{
    evaluate_batch_seeded, evolve, Checkpoint, Evaluation, EvaluationSpec, RunDef,
};
use indicatif::{ProgressBar, ProgressStyle};
use serde::{Deserialize, Serialize};
use std::io::{BufRead, Write};
use std::path::Path;

type Error = Box<dyn std::error::Error>;

/// One line of a genomes file: a bare array of genes, or an object with the genes and an
/// optional seed (the spec's seed when omitted) and id (the line number when omitted).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum GenomeLine {
    /// `[g0, g1, ...]`
    Genes(Vec<f64>),
    /// `{"genes": [...], "seed": 3, "id": "a7"}`
    Keyed {
        /// The genes.
        genes: Vec<f64>,
        /// Seed of the random starts.
        #[serde(default)]
        seed: Option<u64>,
        /// The driver's name for it, echoed in the result.
        #[serde(default)]
        id: Option<serde_json::Value>,
    },
}

/// One line of a results file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ResultLine {
    /// Line number of the genome in the genomes file, from 0.
    pub line: usize,
    /// The genome's id, when it had one.
    #[serde(default)]
    pub id: Option<serde_json::Value>,
    /// Its evaluation.
    pub evaluation: Evaluation,
}

/// Evaluates every genome of `genomes` (JSON lines) under `spec`, appending one JSON line per
/// genome to `out`, in genome order. Lines already in `out` are kept and their genomes skipped,
/// so an interrupted command resumes; results are written in chunks of `chunk` genomes.
pub fn evaluate_file(
    genomes: &Path,
    spec: &Path,
    out: &Path,
    threads: usize,
    chunk: usize,
    progress: bool,
) -> Result<usize, Error> {
    let text = std::fs::read_to_string(spec).map_err(|e| format!("{}: {e}", spec.display()))?;
    let spec = EvaluationSpec::parse(&text, &spec.display().to_string())?;
    let file = std::fs::File::open(genomes).map_err(|e| format!("{}: {e}", genomes.display()))?;
    let mut lines = Vec::new();
    for (i, line) in std::io::BufReader::new(file).lines().enumerate() {
        let line = line?;
        if line.trim().is_empty() {
            continue;
        }
        let g: GenomeLine = serde_json::from_str(&line)
            .map_err(|e| format!("{}:{}: not a genome: {e}", genomes.display(), i + 1))?;
        lines.push((i, g));
    }
    // Resume: keep the whole lines already written (a torn last line is dropped and redone).
    let mut done = 0usize;
    let mut kept = String::new();
    if let Ok(existing) = std::fs::read_to_string(out) {
        for l in existing.lines() {
            if serde_json::from_str::<ResultLine>(l).is_ok() {
                kept.push_str(l);
                kept.push('\n');
                done += 1;
            } else {
                break;
            }
        }
    }
    std::fs::write(out, &kept)?;
    let mut file = std::fs::OpenOptions::new().append(true).open(out)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?;
    let bar = if progress {
        ProgressBar::new(lines.len() as u64)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(ProgressStyle::with_template(
        "{bar:40} {pos}/{len} genomes, eta {eta}",
    )?);
    bar.set_position(done as u64);
    for batch in lines[done.min(lines.len())..].chunks(chunk.max(1)) {
        let (genes, seeds): (Vec<Vec<f64>>, Vec<u64>) = batch
            .iter()
            .map(|(_, g)| match g {
                GenomeLine::Genes(genes) => (genes.clone(), spec.seed),
                GenomeLine::Keyed { genes, seed, .. } => (genes.clone(), seed.unwrap_or(spec.seed)),
            })
            .unzip();
        let evals = pool.install(|| evaluate_batch_seeded(&genes, &seeds, &spec));
        let mut buf = String::new();
        for ((line, g), evaluation) in batch.iter().zip(evals) {
            let id = match g {
                GenomeLine::Keyed { id, .. } => id.clone(),
                GenomeLine::Genes(_) => None,
            };
            buf.push_str(&serde_json::to_string(&ResultLine {
                line: *line,
                id,
                evaluation,
            })?);
            buf.push('\n');
        }
        file.write_all(buf.as_bytes())?;
        file.flush()?;
        bar.inc(batch.len() as u64);
    }
    bar.finish_and_clear();
    Ok(lines.len() - done.min(lines.len()))
}

/// Runs (or resumes) the evolution run in `run` into `out`, with a progress bar.
pub fn evolve_file(
    run: &Path,
    out: &Path,
    threads: usize,
    progress: bool,
) -> Result<Checkpoint, Error> {
    let def = RunDef::load(run)?;
    evolve_run(&def, out, threads, progress)
}

/// Runs (or resumes) `def` into `out` on `threads` threads, with a progress bar.
pub fn evolve_run(
    def: &RunDef,
    out: &Path,
    threads: usize,
    progress: bool,
) -> Result<Checkpoint, Error> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?;
    let bar = if progress {
        ProgressBar::new(def.generations)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(ProgressStyle::with_template(
        "{bar:40} generation {pos}/{len}, eta {eta} {msg}",
    )?);
    let state = pool.install(|| {
        evolve(def, out, |c| {
            bar.set_position(c.generation);
            if let Some(r) = c.rows.last() {
                bar.set_message(format!("best {:.4} mean {:.4}", r.best, r.mean));
            }
        })
    })?;
    bar.finish_and_clear();
    pool.install(|| write_figures(&state, out).map_err(|e| e.to_string()))?;
    Ok(state)
}

/// Fitness a generation's mean is plotted from: a mean dragged below the floor of finished
/// runs by failed evaluations (`FAILED_FITNESS` = −1e9) would flatten the curve.
const PLOTTED_FLOOR: f64 = -1.0e8;

/// Writes `out/fitness.png` (best, median and mean fitness of every generation; the mean only of
/// generations without a failed evaluation) and, when there is a best genome, `out/best/`
/// (frames and `animation.gif` of its first start, the whole duration, ten frames a simulated
/// second).
pub fn write_figures(state: &Checkpoint, out: &Path) -> Result<(), Error> {
    use crate::render::figures::{LineFigure, Series};
    use crate::render::Rgba;
    let column = |f: fn(&crate::evolve::GenerationRow) -> f64| -> Vec<(f64, f64)> {
        state
            .rows
            .iter()
            .map(|r| {
                let v = f(r);
                (
                    r.generation as f64,
                    if v > PLOTTED_FLOOR { v } else { f64::NAN },
                )
            })
            .collect()
    };
    let figure = LineFigure {
        title: Some("fitness (higher is better)".into()),
        x_label: "generation".into(),
        ..LineFigure::default()
    };
    let image = figure.draw(&[
        Series {
            label: "best".into(),
            colour: Rgba::rgb(200, 30, 30),
            points: column(|r| r.best),
        },
        Series {
            label: "median".into(),
            colour: Rgba::rgb(40, 70, 160),
            points: column(|r| r.median),
        },
        Series {
            label: "mean".into(),
            colour: Rgba::rgb(120, 120, 120),
            // A mean over a failed evaluation is no fitness: one failure in twelve still sits
            // above the floor (-1e9 / 12) and would swamp the curve.
            points: column(|r| r.mean)
                .into_iter()
                .zip(&state.rows)
                .map(|((g, v), r)| (g, if r.failed == 0 { v } else { f64::NAN }))
                .collect(),
        },
    ])?;
    crate::render::save_png(&image, out.join("fitness.png"))?;
    if let Some(scenario) = state.best_scenario() {
        let dt = scenario.step.dt as f64;
        let options = crate::frames::RenderOptions {
            run: 0,
            every: ((0.1 / dt).round() as u64).max(1),
            from: 0.0,
            to: scenario.duration,
            view_m: 8.0,
            pixels: (400, 400),
            gif: true,
            mp4: false,
        };
        crate::frames::render_scenario(&scenario, &out.join("best"), &options)?;
    }
    Ok(())
}
