//! CMA-ES, as in Hansen's tutorial "The CMA Evolution Strategy: A Tutorial" (2016): the
//! (μ/μ_w, λ) strategy with positive recombination weights, cumulative step-size adaptation,
//! rank-one and rank-μ covariance updates, and the tutorial's default parameters. It
//! **maximises** (fitness higher is better, as everywhere in shoal-evolve).
//!
//! Ask/tell, and every field serde data, so a run's optimiser state is checkpointed as it stands
//! and resumes bit for bit. The eigendecomposition of C is `nalgebra`'s symmetric one, done
//! every generation (genomes here have tens to hundreds of genes).

// Index loops read as the tutorial's formulas (sums over i and j).
#![allow(clippy::needless_range_loop)]

use nalgebra::DMatrix;
use rand::Rng;
pub(crate) use rand_distr_normal::standard_normal;
use serde::{Deserialize, Serialize};

/// Standard-normal draws from a uniform generator (Box–Muller; two uniforms per draw, the
/// second output discarded so that each draw uses a fixed amount of the stream).
mod rand_distr_normal {
    use rand::Rng;
    pub fn standard_normal(rng: &mut impl Rng) -> f64 {
        // u1 in (0, 1] so that ln(u1) is finite.
        let u1: f64 = 1.0 - rng.gen::<f64>();
        let u2: f64 = rng.gen();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

/// The strategy's state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CmaEs {
    /// Dimension n.
    pub n: usize,
    /// Population size λ.
    pub lambda: usize,
    /// Parents μ.
    pub mu: usize,
    /// Recombination weights (μ, summing to 1).
    pub weights: Vec<f64>,
    /// Variance-effective selection mass μ_eff.
    pub mu_eff: f64,
    /// Cumulation constant of the step size, c_σ.
    pub c_sigma: f64,
    /// Damping of the step size, d_σ.
    pub d_sigma: f64,
    /// Cumulation constant of the rank-one path, c_c.
    pub c_c: f64,
    /// Rank-one learning rate c_1.
    pub c_1: f64,
    /// Rank-μ learning rate c_μ.
    pub c_mu: f64,
    /// E‖N(0, I)‖.
    pub chi_n: f64,
    /// Distribution mean m.
    pub mean: Vec<f64>,
    /// Step size σ.
    pub sigma: f64,
    /// Covariance matrix C, row-major n × n.
    pub c: Vec<f64>,
    /// Eigenvectors B of C (columns), row-major.
    pub b: Vec<f64>,
    /// Square roots of C's eigenvalues (D's diagonal).
    pub d: Vec<f64>,
    /// Evolution path of σ.
    pub p_sigma: Vec<f64>,
    /// Evolution path of C.
    pub p_c: Vec<f64>,
    /// Generations told so far.
    pub generation: u64,
    /// Solutions told so far.
    pub evaluations: u64,
}

impl CmaEs {
    /// A strategy at `mean` with step size `sigma` and population `lambda` (the tutorial's
    /// `4 + floor(3 ln n)` when `None`).
    pub fn new(mean: Vec<f64>, sigma: f64, lambda: Option<usize>) -> CmaEs {
        let n = mean.len();
        let nf = n as f64;
        let lambda = lambda
            .unwrap_or(4 + (3.0 * nf.ln()).floor() as usize)
            .max(2);
        let mu = lambda / 2;
        let raw: Vec<f64> = (1..=mu)
            .map(|i| ((lambda as f64 + 1.0) / 2.0).ln() - (i as f64).ln())
            .collect();
        let sum: f64 = raw.iter().sum();
        let weights: Vec<f64> = raw.iter().map(|w| w / sum).collect();
        let mu_eff = 1.0 / weights.iter().map(|w| w * w).sum::<f64>();
        let c_sigma = (mu_eff + 2.0) / (nf + mu_eff + 5.0);
        let d_sigma = 1.0 + 2.0 * (((mu_eff - 1.0) / (nf + 1.0)).sqrt() - 1.0).max(0.0) + c_sigma;
        let c_c = (4.0 + mu_eff / nf) / (nf + 4.0 + 2.0 * mu_eff / nf);
        let c_1 = 2.0 / ((nf + 1.3).powi(2) + mu_eff);
        let c_mu =
            (1.0 - c_1).min(2.0 * (mu_eff - 2.0 + 1.0 / mu_eff) / ((nf + 2.0).powi(2) + mu_eff));
        let chi_n = nf.sqrt() * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf));
        let identity: Vec<f64> = (0..n * n)
            .map(|k| if k / n == k % n { 1.0 } else { 0.0 })
            .collect();
        CmaEs {
            n,
            lambda,
            mu,
            weights,
            mu_eff,
            c_sigma,
            d_sigma,
            c_c,
            c_1,
            c_mu,
            chi_n,
            mean,
            sigma,
            c: identity.clone(),
            b: identity,
            d: vec![1.0; n],
            p_sigma: vec![0.0; n],
            p_c: vec![0.0; n],
            generation: 0,
            evaluations: 0,
        }
    }

    /// λ new solutions `m + σ B D z`, `z ~ N(0, I)`, drawn from `rng` (n draws per solution, in
    /// order).
    pub fn ask(&self, rng: &mut impl Rng) -> Vec<Vec<f64>> {
        let n = self.n;
        (0..self.lambda)
            .map(|_| {
                let z: Vec<f64> = (0..n).map(|_| standard_normal(rng)).collect();
                (0..n)
                    .map(|i| {
                        let y: f64 = (0..n).map(|j| self.b[i * n + j] * self.d[j] * z[j]).sum();
                        self.mean[i] + self.sigma * y
                    })
                    .collect()
            })
            .collect()
    }

    /// Updates the distribution from the asked solutions `xs` and their fitness (higher is
    /// better; ties keep the asked order).
    pub fn tell(&mut self, xs: &[Vec<f64>], fitness: &[f64]) {
        let n = self.n;
        let mut order: Vec<usize> = (0..xs.len()).collect();
        order.sort_by(|&a, &b| fitness[b].total_cmp(&fitness[a]));
        let ys: Vec<Vec<f64>> = order[..self.mu]
            .iter()
            .map(|&k| {
                (0..n)
                    .map(|i| (xs[k][i] - self.mean[i]) / self.sigma)
                    .collect()
            })
            .collect();
        let mut y_w = vec![0.0; n];
        for (w, y) in self.weights.iter().zip(&ys) {
            for i in 0..n {
                y_w[i] += w * y[i];
            }
        }
        for i in 0..n {
            self.mean[i] += self.sigma * y_w[i];
        }
        // C^(-1/2) y_w = B D^-1 B^T y_w.
        let bt_y: Vec<f64> = (0..n)
            .map(|j| (0..n).map(|i| self.b[i * n + j] * y_w[i]).sum::<f64>() / self.d[j])
            .collect();
        let c_inv_sqrt_y: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| self.b[i * n + j] * bt_y[j]).sum())
            .collect();
        let cs = self.c_sigma;
        let k_sigma = (cs * (2.0 - cs) * self.mu_eff).sqrt();
        for i in 0..n {
            self.p_sigma[i] = (1.0 - cs) * self.p_sigma[i] + k_sigma * c_inv_sqrt_y[i];
        }
        let ps_norm = self.p_sigma.iter().map(|p| p * p).sum::<f64>().sqrt();
        let g = self.generation as f64 + 1.0;
        let h_sigma = ps_norm / (1.0 - (1.0 - cs).powf(2.0 * g)).sqrt()
            < (1.4 + 2.0 / (n as f64 + 1.0)) * self.chi_n;
        let cc = self.c_c;
        let k_c = (cc * (2.0 - cc) * self.mu_eff).sqrt();
        for i in 0..n {
            self.p_c[i] = (1.0 - cc) * self.p_c[i] + if h_sigma { k_c * y_w[i] } else { 0.0 };
        }
        let delta = if h_sigma { 0.0 } else { cc * (2.0 - cc) };
        let (c1, cmu) = (self.c_1, self.c_mu);
        for i in 0..n {
            for j in 0..n {
                let rank_mu: f64 = self
                    .weights
                    .iter()
                    .zip(&ys)
                    .map(|(w, y)| w * y[i] * y[j])
                    .sum();
                let k = i * n + j;
                self.c[k] = (1.0 - c1 - cmu) * self.c[k]
                    + c1 * (self.p_c[i] * self.p_c[j] + delta * self.c[k])
                    + cmu * rank_mu;
            }
        }
        self.sigma *= ((cs / self.d_sigma) * (ps_norm / self.chi_n - 1.0)).exp();
        self.decompose();
        self.generation += 1;
        self.evaluations += xs.len() as u64;
    }

    /// B and D from C (C symmetrised first against rounding).
    fn decompose(&mut self) {
        let n = self.n;
        let m = DMatrix::from_fn(n, n, |i, j| 0.5 * (self.c[i * n + j] + self.c[j * n + i]));
        let eig = m.symmetric_eigen();
        for i in 0..n {
            for j in 0..n {
                self.b[i * n + j] = eig.eigenvectors[(i, j)];
                self.c[i * n + j] = 0.5 * (self.c[i * n + j] + self.c[j * n + i]);
            }
            // Eigenvalues can come out a hair below zero for a near-singular C.
            self.d[i] = eig.eigenvalues[i].max(1e-300).sqrt();
        }
    }

    /// Condition number of C (largest over smallest eigenvalue).
    pub fn condition(&self) -> f64 {
        let max = self.d.iter().copied().fold(0.0, f64::max);
        let min = self.d.iter().copied().fold(f64::INFINITY, f64::min);
        (max / min).powi(2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    /// Evaluations until `f` (minimised) falls below `target`, or `None` within `budget`.
    fn evals_to(
        f: impl Fn(&[f64]) -> f64,
        x0: Vec<f64>,
        sigma: f64,
        lambda: Option<usize>,
        target: f64,
        budget: u64,
        seed: u64,
    ) -> Option<u64> {
        let mut es = CmaEs::new(x0, sigma, lambda);
        let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
        while es.evaluations < budget {
            let xs = es.ask(&mut rng);
            let fit: Vec<f64> = xs.iter().map(|x| -f(x)).collect();
            let best = fit.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            es.tell(&xs, &fit);
            if -best < target {
                return Some(es.evaluations);
            }
        }
        None
    }

    fn sphere(x: &[f64]) -> f64 {
        x.iter().map(|v| v * v).sum()
    }

    fn rosenbrock(x: &[f64]) -> f64 {
        x.windows(2)
            .map(|w| 100.0 * (w[0] * w[0] - w[1]).powi(2) + (1.0 - w[0]).powi(2))
            .sum()
    }

    fn rastrigin(x: &[f64]) -> f64 {
        10.0 * x.len() as f64
            + x.iter()
                .map(|v| v * v - 10.0 * (std::f64::consts::TAU * v).cos())
                .sum::<f64>()
    }

    fn median(mut v: Vec<u64>) -> u64 {
        v.sort_unstable();
        v[v.len() / 2]
    }

    #[test]
    fn default_parameters_are_the_tutorials() {
        let es = CmaEs::new(vec![0.0; 10], 1.0, None);
        // lambda = 4 + floor(3 ln 10) = 10, mu = 5, mu_eff ≈ 3.17 (tutorial Table 1).
        assert_eq!((es.lambda, es.mu), (10, 5));
        assert!((es.mu_eff - 3.1672).abs() < 1e-3, "{}", es.mu_eff);
        assert!((es.weights.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn solves_sphere_in_10_and_20_dimensions() {
        // Target 1e-10 from x0 = 1, sigma 0.5 (a distance of sqrt(n) from the optimum). The
        // (mu/mu_w, lambda)-CMA-ES converges linearly on the sphere at about 0.1-0.2 n
        // evaluations per e-fold of f: here ~ 1,000-2,000 evaluations in 10-D and ~ 3,000-5,000
        // in 20-D. Bounds of 3,000 and 8,000 on the median of 5 seeds.
        for (n, bound) in [(10, 3_000), (20, 8_000)] {
            let runs: Vec<u64> = (0..5)
                .map(|s| evals_to(sphere, vec![1.0; n], 0.5, None, 1e-10, 50_000, s).unwrap())
                .collect();
            let m = median(runs.clone());
            assert!(m < bound, "sphere {n}-D: {runs:?}");
        }
    }

    #[test]
    fn solves_rosenbrock_in_10_dimensions() {
        // Target 1e-10 from x0 = 0, sigma 0.5. Hansen's runs of the default CMA-ES on 10-D
        // Rosenbrock take several thousand evaluations (one local-minimum trap in a few runs);
        // bound 12,000 on the median of 5 seeds, budget 50,000 each.
        let runs: Vec<u64> = (0..5)
            .map(|s| {
                evals_to(rosenbrock, vec![0.0; 10], 0.5, None, 1e-10, 50_000, s).unwrap_or(u64::MAX)
            })
            .collect();
        assert!(median(runs.clone()) < 12_000, "rosenbrock: {runs:?}");
    }

    #[test]
    fn a_large_population_finds_rastrigins_global_basin_more_often() {
        // Rastrigin 10-D from x0 uniform in [-5, 5] (seeded), sigma 2, 100,000 evaluations per
        // run, target f < 1e-6 (the global basin). The default population (10) stalls in local
        // minima; a large one (200) smooths the landscape (Hansen & Kern 2004). Measured with
        // these seeds: 0 of 5 runs at lambda 10, 2 of 5 at lambda 200. Asserted: the large
        // population succeeds at least twice and more often than the default.
        let successes = |lambda: Option<usize>| {
            (0..5)
                .filter(|&s| {
                    let mut rng = rand_pcg::Pcg64::seed_from_u64(100 + s);
                    let x0: Vec<f64> = (0..10).map(|_| rng.gen_range(-5.0..5.0)).collect();
                    evals_to(rastrigin, x0, 2.0, lambda, 1e-6, 100_000, s).is_some()
                })
                .count()
        };
        let (small, large) = (successes(None), successes(Some(200)));
        assert!(
            large >= 2 && large > small,
            "lambda 10: {small}/5, lambda 200: {large}/5"
        );
    }

    #[test]
    fn state_survives_json_and_resumes_identically() {
        let mut es = CmaEs::new(vec![0.3; 6], 0.4, None);
        let mut rng = rand_pcg::Pcg64::seed_from_u64(1);
        for _ in 0..5 {
            let xs = es.ask(&mut rng);
            let f: Vec<f64> = xs.iter().map(|x| -rosenbrock(x)).collect();
            es.tell(&xs, &f);
        }
        let saved = serde_json::to_string(&(&es, &rng)).unwrap();
        let (mut es2, mut rng2): (CmaEs, rand_pcg::Pcg64) = serde_json::from_str(&saved).unwrap();
        for _ in 0..5 {
            for (e, r) in [(&mut es, &mut rng), (&mut es2, &mut rng2)] {
                let xs = e.ask(r);
                let f: Vec<f64> = xs.iter().map(|x| -rosenbrock(x)).collect();
                e.tell(&xs, &f);
            }
        }
        assert_eq!(es, es2);
    }
}
