//! The controllers a soft body can carry, as one serde enum, and their per-run state.

use crate::ctrnn::{Ctrnn, CtrnnState};
use crate::error::SwimmerResult;
use crate::modulated::Modulated;
use crate::oscillators::Oscillators;
use serde::{Deserialize, Serialize};

/// A soft body's controller: it sets the rest lengths of the actuated edges every step.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum SoftController {
    /// Fixed amplitudes and phases on a shared pacemaker.
    Oscillators(Oscillators),
    /// Amplitudes and phases that follow the sensors.
    Modulated(Modulated),
    /// A continuous-time recurrent neural network.
    Ctrnn(Ctrnn),
}

impl SoftController {
    /// Checks the controller against the body's sensor and actuated-edge counts.
    pub fn validate(&self, sensors: usize, actuated: usize) -> SwimmerResult<()> {
        let count = |field: &'static str, n: usize| {
            if n == actuated {
                Ok(())
            } else {
                Err(crate::error::invalid(
                    field,
                    n,
                    "must have one entry per actuated edge",
                ))
            }
        };
        match self {
            SoftController::Oscillators(o) => {
                o.validate()?;
                count("Oscillators.edges", o.edges.len())
            }
            SoftController::Modulated(m) => {
                m.validate(sensors)?;
                count("Modulated.edges", m.edges.len())
            }
            SoftController::Ctrnn(c) => c.validate(sensors, actuated),
        }
    }

    /// Refuses a time step the controller cannot integrate (the CTRNN's Euler rule).
    pub fn check_step(&self, dt: f32) -> SwimmerResult<()> {
        match self {
            SoftController::Ctrnn(c) => c.check_step(dt),
            _ => Ok(()),
        }
    }

    /// A fresh state for a run.
    pub fn new_state(&self) -> ControllerState {
        match self {
            SoftController::Ctrnn(c) => ControllerState::Ctrnn(c.new_state()),
            _ => ControllerState::Stateless,
        }
    }

    /// Rest lengths of the actuated edges for the step `[t, t + dt)` into `out`, from the sensor
    /// readings (m) and the edges' base lengths (m); the amplitude and phase used per edge go to
    /// `drives` (zeros for the CTRNN, which has neither).
    #[allow(clippy::too_many_arguments)]
    pub fn rest_lengths(
        &self,
        state: &mut ControllerState,
        t: f32,
        dt: f32,
        sensors: &[f32],
        base: &[f32],
        out: &mut [f32],
        drives: &mut [(f32, f32)],
    ) {
        match self {
            SoftController::Oscillators(o) => {
                for (d, e) in drives.iter_mut().zip(&o.edges) {
                    *d = (e.amplitude, e.phase);
                }
                o.rest_lengths(t, base, out)
            }
            SoftController::Modulated(m) => m.rest_lengths(t, sensors, base, out, drives),
            SoftController::Ctrnn(c) => {
                if !matches!(state, ControllerState::Ctrnn(_)) {
                    // A state made for another controller: start this network afresh.
                    *state = self.new_state();
                }
                if let ControllerState::Ctrnn(s) = state {
                    c.step(s, t, dt, sensors, base, out)
                }
            }
        }
    }
}

/// What a controller remembers between steps.
#[derive(Clone, Debug, PartialEq)]
pub enum ControllerState {
    /// Oscillators keep nothing (time is given each step).
    Stateless,
    /// The network's neuron states.
    Ctrnn(CtrnnState),
}
