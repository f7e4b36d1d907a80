//! A continuous-time recurrent neural network (Beer 1995), the standard controller of
//! evolutionary robotics:
//!
//! `tau_i dy_i/dt = -y_i + sum_j w[j][i] sigma(g_j (y_j + theta_j)) + I_i`, `sigma(x) = 1/(1+e^-x)`,
//!
//! with external input `I_i = sum_k input_weights[i][k] * input(sensor_k) + clock_sin[i] sin(omega t)
//! + clock_cos[i] cos(omega t)`.
//!
//! **Integration rule.** Forward Euler at the physics step: at each step the controller reads
//! the sensors at the step's start time `t`, sets the rest lengths from the current outputs,
//! then advances `y += dt / tau * (-y + sum w sigma + I)` to `t + dt`. Forward Euler is stable
//! and accurate for this system only when `dt` is small against every time constant, so a step
//! with `dt > min(tau) / 10` is refused ([`Ctrnn::check_step`]).
//!
//! **Outputs.** Each actuated edge reads one neuron `j`: `rest = base + amplitude *
//! (2 sigma(g_j (y_j + theta_j)) - 1)`, so the rest length stays within `base ± amplitude`.
//! Before the rhythm's `start_time` rest lengths stay at their base (the network still runs).

use crate::error::{invalid, SwimmerResult};
use crate::modulated::SensorInput;
use serde::{Deserialize, Serialize};

/// Which neuron drives an actuated edge, and how far.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CtrnnOutput {
    /// Index of the neuron read.
    pub neuron: usize,
    /// Largest excursion of the rest length from its base, m.
    pub amplitude: f32,
}

/// A CTRNN controller. Per-neuron vectors all have `n` entries; `weights` is `n × n`
/// (`weights[j][i]` from neuron `j` to neuron `i`); `input_weights` is `n × sensors`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ctrnn {
    /// Time constants, s.
    pub tau: Vec<f32>,
    /// Biases θ.
    pub bias: Vec<f32>,
    /// Gains g.
    pub gain: Vec<f32>,
    /// Connection weights, `weights[from][to]`.
    pub weights: Vec<Vec<f32>>,
    /// Sensor weights, `input_weights[neuron][sensor]`.
    #[serde(default)]
    pub input_weights: Vec<Vec<f32>>,
    /// What each sensor contributes (distance or 1/d²).
    #[serde(default)]
    pub input: SensorInput,
    /// Angular frequency of the clock inputs, rad/s (0: no clock).
    #[serde(default)]
    pub clock_frequency: f32,
    /// Weight of `sin(omega t)` into each neuron (empty: none).
    #[serde(default)]
    pub clock_sin: Vec<f32>,
    /// Weight of `cos(omega t)` into each neuron (empty: none).
    #[serde(default)]
    pub clock_cos: Vec<f32>,
    /// Initial states y(0).
    #[serde(default)]
    pub initial_state: Vec<f32>,
    /// One output per actuated edge, in edge order.
    pub outputs: Vec<CtrnnOutput>,
    /// Time before which rest lengths stay at their base, s.
    #[serde(default)]
    pub start_time: f32,
}

/// The logistic function.
pub fn sigma(x: f32) -> f32 {
    1.0 / (1.0 + (-x).exp())
}

impl Ctrnn {
    /// Number of neurons.
    pub fn size(&self) -> usize {
        self.tau.len()
    }

    /// Checks shapes and values against the body's sensor and actuated-edge counts.
    pub fn validate(&self, sensors: usize, actuated: usize) -> SwimmerResult<()> {
        let n = self.tau.len();
        if n == 0 {
            return Err(invalid("Ctrnn.tau", n, "needs at least one neuron"));
        }
        let len = |field: &'static str, v: usize, want: usize| {
            if v == want {
                Ok(())
            } else {
                Err(invalid(field, v, "must have one entry per neuron"))
            }
        };
        len("Ctrnn.bias", self.bias.len(), n)?;
        len("Ctrnn.gain", self.gain.len(), n)?;
        len("Ctrnn.weights", self.weights.len(), n)?;
        for row in &self.weights {
            len("Ctrnn.weights", row.len(), n)?;
        }
        if !self.input_weights.is_empty() {
            len("Ctrnn.input_weights", self.input_weights.len(), n)?;
            for row in &self.input_weights {
                if row.len() != sensors {
                    return Err(invalid(
                        "Ctrnn.input_weights",
                        row.len(),
                        "rows must have one weight per sensor",
                    ));
                }
            }
        }
        for (field, v) in [
            ("Ctrnn.clock_sin", &self.clock_sin),
            ("Ctrnn.clock_cos", &self.clock_cos),
            ("Ctrnn.initial_state", &self.initial_state),
        ] {
            if !v.is_empty() {
                len(field, v.len(), n)?;
            }
        }
        if self.tau.iter().any(|t| !(t.is_finite() && *t > 0.0)) {
            return Err(invalid("Ctrnn.tau", &self.tau, "must be finite and > 0"));
        }
        let all_finite = |v: &[f32]| v.iter().all(|x| x.is_finite());
        for (field, ok) in [
            ("Ctrnn.bias", all_finite(&self.bias)),
            ("Ctrnn.gain", all_finite(&self.gain)),
            ("Ctrnn.weights", self.weights.iter().all(|r| all_finite(r))),
            (
                "Ctrnn.input_weights",
                self.input_weights.iter().all(|r| all_finite(r)),
            ),
            ("Ctrnn.clock_sin", all_finite(&self.clock_sin)),
            ("Ctrnn.clock_cos", all_finite(&self.clock_cos)),
            ("Ctrnn.initial_state", all_finite(&self.initial_state)),
            (
                "Ctrnn.clock_frequency",
                self.clock_frequency.is_finite() && self.clock_frequency >= 0.0,
            ),
            (
                "Ctrnn.start_time",
                self.start_time.is_finite() && self.start_time >= 0.0,
            ),
        ] {
            if !ok {
                return Err(invalid(
                    field,
                    "",
                    "must be finite (and >= 0 where a rate or time)",
                ));
            }
        }
        if self.outputs.len() != actuated {
            return Err(invalid(
                "Ctrnn.outputs",
                self.outputs.len(),
                "must have one output per actuated edge",
            ));
        }
        for o in &self.outputs {
            if o.neuron >= n {
                return Err(invalid(
                    "Ctrnn.outputs.neuron",
                    o.neuron,
                    "must be < neuron count",
                ));
            }
            if !(o.amplitude.is_finite() && o.amplitude >= 0.0) {
                return Err(invalid(
                    "Ctrnn.outputs.amplitude",
                    o.amplitude,
                    "must be finite and >= 0",
                ));
            }
        }
        Ok(())
    }

    /// Refuses a step `dt` (s) larger than a tenth of the smallest time constant (the Euler
    /// rule in the module docs).
    pub fn check_step(&self, dt: f32) -> SwimmerResult<()> {
        let min_tau = self.tau.iter().copied().fold(f32::INFINITY, f32::min);
        if dt > 0.1 * min_tau {
            return Err(invalid(
                "Ctrnn.tau",
                min_tau,
                "smallest time constant must be at least 10 time steps (forward Euler)",
            ));
        }
        Ok(())
    }

    /// A fresh state.
    pub fn new_state(&self) -> CtrnnState {
        let n = self.size();
        let y = if self.initial_state.is_empty() {
            vec![0.0; n]
        } else {
            self.initial_state.clone()
        };
        CtrnnState {
            y,
            firing: vec![0.0; n],
        }
    }

    /// Rest lengths for the step starting at `t` (s) from the current state into `out`, then one
    /// Euler step of length `dt` with sensor readings `sensors` (m).
    pub fn step(
        &self,
        state: &mut CtrnnState,
        t: f32,
        dt: f32,
        sensors: &[f32],
        base: &[f32],
        out: &mut [f32],
    ) {
        let n = self.size();
        for j in 0..n {
            state.firing[j] = sigma(self.gain[j] * (state.y[j] + self.bias[j]));
        }
        let on = t >= self.start_time;
        for ((o, &b), output) in out.iter_mut().zip(base).zip(&self.outputs) {
            *o = if on {
                b + output.amplitude * (2.0 * state.firing[output.neuron] - 1.0)
            } else {
                b
            };
        }
        let (s, c) = if self.clock_frequency > 0.0 {
            (self.clock_frequency * t).sin_cos()
        } else {
            (0.0, 1.0)
        };
        for i in 0..n {
            let mut input = 0.0;
            if let Some(row) = self.input_weights.get(i) {
                for (&w, &d) in row.iter().zip(sensors) {
                    if w != 0.0 {
                        input += w * self.input.of(d);
                    }
                }
            }
            if let Some(&w) = self.clock_sin.get(i) {
                input += w * s;
            }
            if let Some(&w) = self.clock_cos.get(i) {
                input += w * c;
            }
            let mut sum = 0.0;
            for j in 0..n {
                sum += self.weights[j][i] * state.firing[j];
            }
            let dy = (-state.y[i] + sum + input) / self.tau[i];
            state.y[i] += dt * dy;
        }
    }
}

/// The network's state: neuron states `y` and a firing-rate buffer (kept to avoid allocating per
/// step).
#[derive(Clone, Debug, PartialEq)]
pub struct CtrnnState {
    /// Neuron states.
    pub y: Vec<f32>,
    firing: Vec<f32>,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn single(tau: f32, input: f32) -> Ctrnn {
        Ctrnn {
            tau: vec![tau],
            bias: vec![0.0],
            gain: vec![1.0],
            weights: vec![vec![0.0]],
            input_weights: vec![vec![input]],
            input: SensorInput::Distance,
            clock_frequency: 0.0,
            clock_sin: vec![],
            clock_cos: vec![],
            initial_state: vec![],
            outputs: vec![CtrnnOutput {
                neuron: 0,
                amplitude: 0.5,
            }],
            start_time: 0.0,
        }
    }

    #[test]
    fn unconnected_neuron_relaxes_exponentially_to_its_input() {
        // tau y' = -y + I: y(t) = I (1 - e^(-t/tau)). Euler with dt = tau/100 over 2 tau
        // (200 steps): (1 - 1/100)^200 = e^-2.0101..., so the error is about
        // I * |e^-2 - 0.99^200| ≈ 0.0036 I. Tolerance 0.005 I.
        let net = single(0.1, 1.0);
        let mut state = net.new_state();
        let mut out = [0.0];
        for i in 0..200 {
            net.step(&mut state, i as f32 * 1e-3, 1e-3, &[3.0], &[2.0], &mut out);
        }
        let exact = 3.0 * (1.0 - (-2.0f32).exp());
        assert!(
            (state.y[0] - exact).abs() < 0.005 * 3.0,
            "{} vs {exact}",
            state.y[0]
        );
        // Output: base + A (2 sigma(y) - 1) from the state before the last update.
        assert!(out[0] > 2.0 && out[0] < 2.5);
    }

    #[test]
    fn refuses_steps_above_a_tenth_of_the_smallest_tau() {
        let net = single(0.01, 1.0);
        assert!(net.check_step(1e-3).is_ok());
        let e = net.check_step(1.1e-3).unwrap_err().to_string();
        assert!(e.contains("Ctrnn.tau"), "{e}");
    }

    #[test]
    fn shapes_are_checked_by_field() {
        let mut net = single(0.1, 1.0);
        assert!(net.validate(1, 1).is_ok());
        assert!(net
            .validate(2, 1)
            .unwrap_err()
            .to_string()
            .contains("Ctrnn.input_weights"));
        assert!(net
            .validate(1, 2)
            .unwrap_err()
            .to_string()
            .contains("Ctrnn.outputs"));
        net.gain.push(1.0);
        assert!(net
            .validate(1, 1)
            .unwrap_err()
            .to_string()
            .contains("Ctrnn.gain"));
    }
}
