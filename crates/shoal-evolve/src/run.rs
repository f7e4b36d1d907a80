//! An evolution run from a file: the evaluation spec (with its encoding), the optimiser, the
//! number of generations and the seed; checkpointed every generation so that a killed run
//! resumes and ends identical to an uninterrupted one.
//!
//! Optimisers work in the unit box: coordinate `u` of gene `[lo, hi]` is the gene
//! `lo + u (hi - lo)`, so one step size suits genes of any units.
//!
//! Files in the output folder: `checkpoint.json` (optimiser state, generator, best genome, the
//! rows; written to a temporary file and renamed, so it is always whole), `generations.csv`
//! (`generation,best,mean,median,worst,evaluations,wall_s`, higher fitness is better; failed
//! evaluations count at [`crate::FAILED_FITNESS`]), `failures.jsonl` (per generation with
//! failures: how many, and the first few distinct reasons) and `best.ron` (a scenario of the best genome
//! so far, runnable with `shoal run`).

use crate::cmaes::CmaEs;
use crate::error::{invalid, io, EvolveError, EvolveResult};
use crate::evaluate::{evaluate_batch, Evaluation, EvaluationSpec};
use crate::mu_lambda::MuLambda;
use rand::SeedableRng;
use rand_pcg::Pcg64;
use ron::extensions::Extensions;
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::time::Instant;

pub(crate) fn ron_options() -> ron::Options {
    ron::Options::default()
        .with_default_extension(Extensions::UNWRAP_VARIANT_NEWTYPES | Extensions::IMPLICIT_SOME)
}

fn default_sigma() -> f64 {
    0.25
}

/// Which optimiser, with its parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Optimiser {
    /// CMA-ES from the centre of the unit box (or the run's `initial` genome).
    CmaEs {
        /// Initial step size (unit-box coordinates).
        #[serde(default = "default_sigma")]
        sigma: f64,
        /// Population λ (the tutorial's `4 + floor(3 ln n)` when omitted).
        #[serde(default)]
        population: Option<usize>,
    },
    /// The (μ, λ) strategy.
    MuLambda {
        /// Parents.
        mu: usize,
        /// Children.
        lambda: usize,
        /// Mutation step (unit-box coordinates).
        sigma: f64,
    },
}

/// An evolution run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunDef {
    /// How genomes are scored (and decoded).
    pub evaluation: EvaluationSpec,
    /// The optimiser.
    pub optimiser: Optimiser,
    /// Generations to run.
    pub generations: u64,
    /// Seed of the optimiser's generator.
    #[serde(default)]
    pub seed: u64,
    /// Starting genome (natural units; the centre of the bounds when omitted).
    #[serde(default)]
    pub initial: Option<Vec<f64>>,
    /// Draw new random starts every generation (seed = evaluation seed + generation) instead
    /// of the same ones throughout.
    #[serde(default)]
    pub resample_starts: bool,
}

/// One line of `generations.csv`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GenerationRow {
    /// Generation, from 0.
    pub generation: u64,
    /// Best fitness of the generation.
    pub best: f64,
    /// Mean fitness.
    pub mean: f64,
    /// Median fitness.
    pub median: f64,
    /// Worst fitness.
    pub worst: f64,
    /// Evaluations so far, this generation included.
    pub evaluations: u64,
    /// Wall-clock time of the generation, s.
    pub wall_s: f64,
    /// Evaluations of the generation that failed.
    #[serde(default)]
    pub failed: u64,
    /// Why: the first few distinct reasons.
    #[serde(default)]
    pub reasons: Vec<String>,
}

/// Distinct failure reasons kept per generation.
const REASONS_KEPT: usize = 3;

/// Optimiser state.
// One per run.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum OptimiserState {
    /// CMA-ES.
    CmaEs(CmaEs),
    /// (μ, λ).
    MuLambda(MuLambda),
}

/// Everything a run needs to resume.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// The run it belongs to (a resumed run must match it).
    pub run: RunDef,
    /// Generations finished.
    pub generation: u64,
    /// Optimiser state after them.
    pub optimiser: OptimiserState,
    /// The generator after them.
    pub rng: Pcg64,
    /// Best genome so far (natural units) and its evaluation.
    pub best: Option<(Vec<f64>, Evaluation)>,
    /// One row per finished generation.
    pub rows: Vec<GenerationRow>,
}

impl RunDef {
    /// Reads and checks a run file.
    pub fn load(path: &Path) -> EvolveResult<RunDef> {
        let text = std::fs::read_to_string(path).map_err(|e| io(path, e))?;
        let run: RunDef = ron_options()
            .from_str(&text)
            .map_err(|e| EvolveError::Parse {
                path: path.display().to_string(),
                message: e.to_string(),
            })?;
        run.validate()?;
        Ok(run)
    }

    /// The run as RON text, which [`RunDef::load`] reads back.
    pub fn to_ron(&self) -> String {
        let pretty = ron::ser::PrettyConfig::new().indentor("    ".to_string());
        ron_options()
            .to_string_pretty(self, pretty)
            .expect("runs hold only serialisable values")
    }

    /// Checks the evaluation spec, the optimiser and the initial genome.
    pub fn validate(&self) -> EvolveResult<()> {
        self.evaluation.validate()?;
        let n = self.evaluation.encoding.len();
        if let Some(g) = &self.initial {
            if g.len() != n || g.iter().any(|x| !x.is_finite()) {
                return Err(invalid(
                    "initial",
                    g.len(),
                    format!("must be {n} finite genes"),
                ));
            }
        }
        match self.optimiser {
            Optimiser::CmaEs { sigma, population } => {
                if !(sigma.is_finite() && sigma > 0.0) {
                    return Err(invalid("optimiser.sigma", sigma, "must be finite and > 0"));
                }
                if population.is_some_and(|p| p < 2) {
                    return Err(invalid("optimiser.population", population, "must be >= 2"));
                }
            }
            Optimiser::MuLambda { mu, lambda, sigma } => {
                if mu == 0 || lambda < mu {
                    return Err(invalid(
                        "optimiser",
                        (mu, lambda),
                        "needs 1 <= mu <= lambda",
                    ));
                }
                if !(sigma.is_finite() && sigma > 0.0) {
                    return Err(invalid("optimiser.sigma", sigma, "must be finite and > 0"));
                }
            }
        }
        Ok(())
    }

    fn to_unit(&self, genome: &[f64]) -> Vec<f64> {
        let genes = self.evaluation.encoding.genes();
        genome
            .iter()
            .zip(&genes)
            .map(|(g, b)| {
                if b.hi > b.lo {
                    (g - b.lo) / (b.hi - b.lo)
                } else {
                    0.5
                }
            })
            .collect()
    }

    /// The genome of unit-box point `u` (not clipped: decoding clips).
    pub fn from_unit(&self, u: &[f64]) -> Vec<f64> {
        let genes = self.evaluation.encoding.genes();
        u.iter()
            .zip(&genes)
            .map(|(x, b)| b.lo + x * (b.hi - b.lo))
            .collect()
    }

    /// The state before generation 0.
    pub fn start(&self) -> Checkpoint {
        let mut rng = Pcg64::seed_from_u64(self.seed);
        let initial = self
            .initial
            .clone()
            .unwrap_or_else(|| self.evaluation.encoding.center());
        let x0 = self.to_unit(&initial);
        let optimiser = match self.optimiser {
            Optimiser::CmaEs { sigma, population } => {
                OptimiserState::CmaEs(CmaEs::new(x0, sigma, population))
            }
            Optimiser::MuLambda { mu, lambda, sigma } => {
                let start = self.initial.as_ref().map(|_| x0.as_slice());
                OptimiserState::MuLambda(MuLambda::new(
                    x0.len(),
                    mu,
                    lambda,
                    sigma,
                    start,
                    &mut rng,
                ))
            }
        };
        Checkpoint {
            run: self.clone(),
            generation: 0,
            optimiser,
            rng,
            best: None,
            rows: vec![],
        }
    }
}

impl Checkpoint {
    /// Runs one generation: ask, evaluate (in parallel), tell, record.
    pub fn step(&mut self) {
        let clock = Instant::now();
        let run = &self.run;
        let unit = match &self.optimiser {
            OptimiserState::CmaEs(es) => es.ask(&mut self.rng),
            OptimiserState::MuLambda(es) => es.ask(&mut self.rng),
        };
        let genomes: Vec<Vec<f64>> = unit.iter().map(|u| run.from_unit(u)).collect();
        let mut spec = run.evaluation.clone();
        if run.resample_starts {
            spec.seed = spec.seed.wrapping_add(self.generation);
        }
        let evals = evaluate_batch(&genomes, &spec);
        let fitness: Vec<f64> = evals.iter().map(|e| e.fitness).collect();
        match &mut self.optimiser {
            OptimiserState::CmaEs(es) => es.tell(&unit, &fitness),
            OptimiserState::MuLambda(es) => es.tell(&unit, &fitness),
        }
        let (best_k, _) =
            fitness
                .iter()
                .enumerate()
                .fold((0, f64::NEG_INFINITY), |(bk, bf), (k, &f)| {
                    if f > bf {
                        (k, f)
                    } else {
                        (bk, bf)
                    }
                });
        if self
            .best
            .as_ref()
            .is_none_or(|(_, e)| fitness[best_k] > e.fitness)
        {
            self.best = Some((genomes[best_k].clone(), evals[best_k].clone()));
        }
        let mut sorted = fitness.clone();
        sorted.sort_by(|a, b| b.total_cmp(a));
        let n = sorted.len();
        let median = if n % 2 == 1 {
            sorted[n / 2]
        } else {
            0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
        };
        let evaluations = self.rows.last().map_or(0, |r| r.evaluations) + n as u64;
        let mut reasons: Vec<String> = Vec::new();
        let mut failed = 0;
        for e in &evals {
            if let crate::evaluate::Status::Failed { reason } = &e.status {
                failed += 1;
                if reasons.len() < REASONS_KEPT && !reasons.contains(reason) {
                    reasons.push(reason.clone());
                }
            }
        }
        self.rows.push(GenerationRow {
            generation: self.generation,
            best: sorted[0],
            mean: sorted.iter().sum::<f64>() / n as f64,
            median,
            worst: sorted[n - 1],
            evaluations,
            wall_s: clock.elapsed().as_secs_f64(),
            failed,
            reasons,
        });
        self.generation += 1;
    }

    /// Writes `checkpoint.json`, `generations.csv` and `best.ron` into `dir`, each atomically.
    pub fn save(&self, dir: &Path) -> EvolveResult<()> {
        let json = serde_json::to_string(self).map_err(|e| EvolveError::Parse {
            path: "checkpoint.json".into(),
            message: e.to_string(),
        })?;
        write_atomic(&dir.join("checkpoint.json"), json.as_bytes())?;
        let mut csv = String::from("generation,best,mean,median,worst,evaluations,wall_s\n");
        for r in &self.rows {
            csv.push_str(&format!(
                "{},{},{},{},{},{},{:.3}\n",
                r.generation, r.best, r.mean, r.median, r.worst, r.evaluations, r.wall_s
            ));
        }
        write_atomic(&dir.join("generations.csv"), csv.as_bytes())?;
        let mut failures = String::new();
        for r in self.rows.iter().filter(|r| r.failed > 0) {
            let line = serde_json::json!({
                "generation": r.generation,
                "failed": r.failed,
                "reasons": r.reasons,
            });
            failures.push_str(&line.to_string());
            failures.push('\n');
        }
        write_atomic(&dir.join("failures.jsonl"), failures.as_bytes())?;
        if let Some(scenario) = self.best_scenario() {
            write_atomic(&dir.join("best.ron"), scenario.to_ron().as_bytes())?;
        }
        Ok(())
    }

    /// The scenario of the best genome so far (with the starts it was scored on).
    pub fn best_scenario(&self) -> Option<shoal_env::Scenario> {
        let (genome, eval) = self.best.as_ref()?;
        let swimmer = self.run.evaluation.encoding.decode(genome).ok()?;
        let mut s = self.run.evaluation.scenario(swimmer, eval.seed);
        s.description = format!("best genome of an evolution run: fitness {}", eval.fitness);
        Some(s)
    }

    /// Reads `dir/checkpoint.json`, if there is one.
    pub fn load(dir: &Path) -> EvolveResult<Option<Checkpoint>> {
        let path = dir.join("checkpoint.json");
        match std::fs::read_to_string(&path) {
            Ok(text) => serde_json::from_str(&text)
                .map(Some)
                .map_err(|e| EvolveError::Parse {
                    path: path.display().to_string(),
                    message: e.to_string(),
                }),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
            Err(e) => Err(io(&path, e)),
        }
    }
}

fn write_atomic(path: &Path, bytes: &[u8]) -> EvolveResult<()> {
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, bytes).map_err(|e| io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| io(path, e))
}

/// Runs `run` into `dir` (created if needed), resuming from `dir/checkpoint.json` when present
/// (it must belong to the same run), calling `on_generation` after each generation is saved.
/// Returns the final checkpoint.
pub fn evolve(
    run: &RunDef,
    dir: &Path,
    mut on_generation: impl FnMut(&Checkpoint),
) -> EvolveResult<Checkpoint> {
    run.validate()?;
    std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
    let mut state = match Checkpoint::load(dir)? {
        Some(c) if c.run == *run => c,
        Some(_) => {
            return Err(invalid(
                "checkpoint.json",
                dir.display().to_string(),
                "belongs to a different run: use another --out folder",
            ))
        }
        None => run.start(),
    };
    while state.generation < run.generations {
        state.step();
        state.save(dir)?;
        on_generation(&state);
    }
    Ok(state)
}
