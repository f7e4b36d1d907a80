//! A simple (μ, λ) evolution strategy for comparison with CMA-ES: each child is a uniformly
//! chosen parent plus Gaussian noise of fixed size σ on every coordinate; the best μ children
//! become the next parents (no elitism). Works in the unit box (coordinates clipped to [0, 1]).

use rand::Rng;
use serde::{Deserialize, Serialize};

/// The strategy's state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MuLambda {
    /// Parents kept per generation.
    pub mu: usize,
    /// Children per generation.
    pub lambda: usize,
    /// Mutation standard deviation (unit-box coordinates).
    pub sigma: f64,
    /// Current parents.
    pub parents: Vec<Vec<f64>>,
    /// Generations told so far.
    pub generation: u64,
}

impl MuLambda {
    /// μ parents drawn uniformly in the unit box of dimension `n` (or all at `start` when given).
    pub fn new(
        n: usize,
        mu: usize,
        lambda: usize,
        sigma: f64,
        start: Option<&[f64]>,
        rng: &mut impl Rng,
    ) -> MuLambda {
        let parents = (0..mu.max(1))
            .map(|_| match start {
                Some(s) => s.to_vec(),
                None => (0..n).map(|_| rng.gen::<f64>()).collect(),
            })
            .collect();
        MuLambda {
            mu: mu.max(1),
            lambda: lambda.max(mu.max(1)),
            sigma,
            parents,
            generation: 0,
        }
    }

    /// λ children.
    pub fn ask(&self, rng: &mut impl Rng) -> Vec<Vec<f64>> {
        (0..self.lambda)
            .map(|_| {
                let p = &self.parents[rng.gen_range(0..self.parents.len())];
                p.iter()
                    .map(|&x| (x + self.sigma * crate::cmaes::standard_normal(rng)).clamp(0.0, 1.0))
                    .collect()
            })
            .collect()
    }

    /// Keeps the best μ of `xs` (higher fitness is better; ties keep the asked order).
    pub fn tell(&mut self, xs: &[Vec<f64>], fitness: &[f64]) {
        let mut order: Vec<usize> = (0..xs.len()).collect();
        order.sort_by(|&a, &b| fitness[b].total_cmp(&fitness[a]));
        self.parents = order[..self.mu.min(xs.len())]
            .iter()
            .map(|&k| xs[k].clone())
            .collect();
        self.generation += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn climbs_a_sphere_in_the_unit_box() {
        // Maximise -|x - 0.3|^2 in 5-D: after 100 generations of (5, 20) with sigma 0.02 the
        // best parent is within 0.05 of the optimum per coordinate (the noise floor is about
        // sigma).
        let mut rng = rand_pcg::Pcg64::seed_from_u64(4);
        let mut es = MuLambda::new(5, 5, 20, 0.02, None, &mut rng);
        for _ in 0..100 {
            let xs = es.ask(&mut rng);
            let f: Vec<f64> = xs
                .iter()
                .map(|x| -x.iter().map(|v| (v - 0.3).powi(2)).sum::<f64>())
                .collect();
            es.tell(&xs, &f);
        }
        assert!(
            es.parents[0].iter().all(|v| (v - 0.3).abs() < 0.05),
            "{:?}",
            es.parents[0]
        );
    }
}
