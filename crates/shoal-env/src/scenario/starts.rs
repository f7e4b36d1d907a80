//! Initial conditions of a set of runs: an explicit list, or seeded random starts in a square.

use glam::Vec2;
use rand::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};
use std::f32::consts::PI;

/// Where and which way a run's swimmer starts.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Start {
    /// Swimmer centre, m.
    pub center: Vec2,
    /// Heading, rad (0 = facing +x; left turns positive).
    #[serde(default)]
    pub heading: f32,
}

/// The starts of a set.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Starts {
    /// These starts, one run each.
    List(Vec<Start>),
    /// `count` starts drawn uniformly in a square of side `side` centred on the source plus
    /// `offset`, with headings uniform in [-pi, pi) unless `heading` fixes them. The draws come
    /// from a PCG64 generator seeded with the scenario's seed, three numbers per start (x, y,
    /// heading, in that order), so run `i`'s start depends only on the seed and `i`.
    Random {
        /// Number of starts (runs).
        count: usize,
        /// Side of the square, m (16 in the paper).
        side: f32,
        /// Centre of the square relative to the source, m.
        #[serde(default)]
        offset: Vec2,
        /// A fixed heading for every start, rad; uniform when omitted.
        #[serde(default)]
        heading: Option<f32>,
    },
}

impl Starts {
    /// Number of runs.
    pub fn count(&self) -> usize {
        match self {
            Starts::List(list) => list.len(),
            Starts::Random { count, .. } => *count,
        }
    }

    /// The starts, with the gradient source at `source` (m) and generator seed `seed`.
    pub fn generate(&self, source: Vec2, seed: u64) -> Vec<Start> {
        match self {
            Starts::List(list) => list.clone(),
            Starts::Random {
                count,
                side,
                offset,
                heading,
            } => {
                let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
                let h = 0.5 * side;
                let centre = source + *offset;
                (0..*count)
                    .map(|_| {
                        let x: f32 = rng.gen_range(-h..h);
                        let y: f32 = rng.gen_range(-h..h);
                        // Always drawn, so positions do not depend on whether headings are fixed.
                        let drawn: f32 = rng.gen_range(-PI..PI);
                        Start {
                            center: centre + Vec2::new(x, y),
                            heading: heading.unwrap_or(drawn),
                        }
                    })
                    .collect()
            }
        }
    }
}
