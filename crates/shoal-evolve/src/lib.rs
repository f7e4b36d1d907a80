//! Evolving shoal's swimmers: genomes and their encodings into swimmers, fitness functions,
//! deterministic parallel batch evaluation, and optimisers (CMA-ES, (μ, λ)) with checkpointed
//! runs. Documented in `docs/evolution.md`.
//!
//! The core call is [`evaluate_batch`]: a pure function of (genomes, evaluation spec, seeds),
//! parallel inside, so any external driver (pycma, EvoTorch, DEAP, Ray) can sit on top of it.

pub mod body;
pub mod cmaes;
pub mod encoding;
pub mod error;
pub mod evaluate;
pub mod fitness;
pub mod jet;
pub mod mu_lambda;
pub mod run;

pub use body::BodyEncoding;
pub use cmaes::CmaEs;
pub use encoding::{
    BodyOscillatorEncoding, CtrnnEncoding, Encoding, GaitEncoding, Gene, SensorControllerEncoding,
};
pub use error::{EvolveError, EvolveResult};
pub use evaluate::{
    evaluate, evaluate_batch, evaluate_batch_seeded, evaluate_swimmer, Evaluation, EvaluationSpec,
    Status, Walls,
};
pub use fitness::{Fitness, Measures, SourceDistance, FAILED_FITNESS};
pub use jet::JetEncoding;
pub use mu_lambda::MuLambda;
pub use run::{evolve, Checkpoint, GenerationRow, Optimiser, RunDef};
