//! The central pacemaker that drives a swimmer's actuated sides, and open-loop stroke shapes.

use serde::{Deserialize, Serialize};
use std::f32::consts::{PI, TAU};

/// Amplitude and phase of the two actuated sides for one step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SideDrive {
    /// Left-side stroke amplitude, m.
    pub amplitude_left: f32,
    /// Right-side stroke amplitude, m.
    pub amplitude_right: f32,
    /// Left-side phase, rad.
    pub phase_left: f32,
    /// Right-side phase, rad.
    pub phase_right: f32,
}

/// The periodic waveform of a stroke, a function of phase with values in [-1, 1].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum StrokeShape {
    /// `sin(phase)`: expansion and contraction take equally long (a reciprocal stroke).
    Sine,
    /// A stroke whose contraction (falling half) takes `contraction_fraction` of the cycle and
    /// whose expansion takes the rest, each a half-cosine; `contraction_fraction` < 0.5 makes the
    /// contraction faster than the expansion, which breaks time-reversal symmetry.
    Asymmetric {
        /// Fraction of the cycle spent contracting, in (0, 1).
        contraction_fraction: f32,
    },
}

impl StrokeShape {
    /// Value of the waveform at `phase` (rad). Both shapes peak (+1, end of expansion) at
    /// `phase = pi/2` like the sine; the asymmetric stroke then contracts to -1 over
    /// `contraction_fraction` of the cycle and expands back over the rest.
    /// `Asymmetric { contraction_fraction: 0.5 }` equals `Sine` up to rounding.
    pub fn value(&self, phase: f32) -> f32 {
        match *self {
            StrokeShape::Sine => phase.sin(),
            StrokeShape::Asymmetric {
                contraction_fraction: c,
            } => {
                let u = ((phase - 0.5 * PI) / TAU).rem_euclid(1.0);
                if u < c {
                    (PI * u / c).cos()
                } else {
                    -(PI * (u - c) / (1.0 - c)).cos()
                }
            }
        }
    }
}

/// Rest lengths of the two actuated sides: `rest = base + A * shape(omega * t + phi)`.
///
/// The paper prints `base + A + sin(...)`; docs/model.md reads it as `A * sin(...)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Pacemaker {
    /// Rest length of an actuated side when unactuated, m (the swimmer's side length, 2 m).
    pub base_length: f32,
    /// Angular frequency of the stroke, rad/s (90 rad/s = 14.32 Hz in the paper).
    pub angular_frequency: f32,
    /// Waveform of the stroke.
    pub shape: StrokeShape,
    /// Time before which the pacemaker is gated off (rest = base), s (0.7 s in the paper).
    pub start_time: f32,
}

impl Default for Pacemaker {
    fn default() -> Self {
        Pacemaker {
            base_length: 2.0,
            angular_frequency: 90.0,
            shape: StrokeShape::Sine,
            start_time: 0.7,
        }
    }
}

impl Pacemaker {
    /// Stroke frequency, Hz.
    pub fn frequency_hz(&self) -> f32 {
        self.angular_frequency / TAU
    }

    /// `(left, right)` rest lengths, m, at controller time `t` (s, the time at the start of the
    /// step, on the absolute clock).
    pub fn rest_lengths(&self, t: f32, drive: &SideDrive) -> (f32, f32) {
        if t < self.start_time {
            return (self.base_length, self.base_length);
        }
        let wt = self.angular_frequency * t;
        (
            self.base_length + drive.amplitude_left * self.shape.value(wt + drive.phase_left),
            self.base_length + drive.amplitude_right * self.shape.value(wt + drive.phase_right),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ninety_rad_per_s_is_the_papers_14_32_hz() {
        // The paper states 14.32 Hz; 90 / 2pi = 14.3239.
        assert!((Pacemaker::default().frequency_hz() - 14.32).abs() < 0.005);
    }

    #[test]
    fn gated_off_before_start_time() {
        let p = Pacemaker::default();
        let drive = SideDrive {
            amplitude_left: 0.5,
            amplitude_right: 0.5,
            phase_left: 1.0,
            phase_right: 2.0,
        };
        assert_eq!(p.rest_lengths(0.699, &drive), (2.0, 2.0));
        let (l, r) = p.rest_lengths(0.7, &drive);
        assert!((l - (2.0 + 0.5 * (63.0f32 + 1.0).sin())).abs() < 1e-5);
        assert!((r - (2.0 + 0.5 * (63.0f32 + 2.0).sin())).abs() < 1e-5);
    }

    #[test]
    fn asymmetric_half_equals_sine_and_keeps_extremes() {
        let half = StrokeShape::Asymmetric {
            contraction_fraction: 0.5,
        };
        let fast = StrokeShape::Asymmetric {
            contraction_fraction: 0.25,
        };
        for i in 0..64 {
            let phase = i as f32 * TAU / 64.0;
            // Same function written two ways: agreement to f32 rounding of ~10 operations.
            assert!(
                (half.value(phase) - phase.sin()).abs() < 1e-5,
                "phase {phase}"
            );
            assert!(fast.value(phase).abs() <= 1.0 + 1e-6);
        }
        assert!((fast.value(0.5 * PI) - 1.0).abs() < 1e-5);
        // Trough a quarter cycle after the peak.
        assert!((fast.value(PI) + 1.0).abs() < 1e-5);
        // A quarter-cycle contraction: halfway through it (1/8 cycle after the peak) the stroke
        // is back at 0, whereas a sine is still at cos(pi/4).
        let mid_contraction = 0.5 * PI + TAU / 8.0;
        assert!(fast.value(mid_contraction).abs() < 1e-5);
    }
}
