//! Open-loop oscillators for any soft body: one shared rhythm (the pacemaker), and per actuated
//! edge an amplitude and a phase. The paper's open-loop gaits are the two-edge case.

use crate::error::{invalid, SwimmerResult};
use crate::pacemaker::StrokeShape;
use serde::{Deserialize, Serialize};

/// The shared pacemaker: frequency, stroke shape and the time the actuation starts.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Rhythm {
    /// Angular frequency of the stroke, rad/s (90 rad/s = 14.32 Hz in the paper).
    pub angular_frequency: f32,
    /// Waveform of the stroke.
    pub shape: StrokeShape,
    /// Time before which every actuated edge rests at its base length, s (0.7 s in the paper).
    pub start_time: f32,
}

impl Default for Rhythm {
    fn default() -> Self {
        Rhythm {
            angular_frequency: 90.0,
            shape: StrokeShape::Sine,
            start_time: 0.7,
        }
    }
}

impl Rhythm {
    /// Whether the actuation is on at controller time `t`, s.
    pub fn active(&self, t: f32) -> bool {
        t >= self.start_time
    }

    /// `base + amplitude * shape(omega t + phase)`, written exactly as [`crate::Pacemaker`] does
    /// so that the paper's gaits expressed through it give the same rest lengths bit for bit.
    pub fn rest_length(&self, t: f32, base: f32, amplitude: f32, phase: f32) -> f32 {
        let wt = self.angular_frequency * t;
        base + amplitude * self.shape.value(wt + phase)
    }

    /// Checks the frequency, start time and stroke shape; `field` prefixes the error's field.
    pub fn validate(&self, field: &'static str) -> SwimmerResult<()> {
        if !(self.angular_frequency.is_finite() && self.angular_frequency >= 0.0) {
            return Err(invalid(
                field,
                self.angular_frequency,
                "angular_frequency must be finite and >= 0",
            ));
        }
        if !(self.start_time.is_finite() && self.start_time >= 0.0) {
            return Err(invalid(
                field,
                self.start_time,
                "start_time must be finite and >= 0",
            ));
        }
        if let StrokeShape::Asymmetric {
            contraction_fraction: c,
        } = self.shape
        {
            if !(c > 0.0 && c < 1.0) {
                return Err(invalid(
                    field,
                    c,
                    "shape.contraction_fraction must be in (0, 1)",
                ));
            }
        }
        Ok(())
    }
}

/// Amplitude and phase of one actuated edge.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EdgeDrive {
    /// Stroke amplitude, m (rest length swings by this much either side of its base).
    pub amplitude: f32,
    /// Phase, rad.
    pub phase: f32,
}

/// Fixed amplitudes and phases, one per actuated edge (in the body's edge order).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Oscillators {
    /// The shared pacemaker.
    pub rhythm: Rhythm,
    /// One drive per actuated edge, in edge order.
    pub edges: Vec<EdgeDrive>,
}

impl Oscillators {
    /// Checks the rhythm and that every drive is finite.
    pub fn validate(&self) -> SwimmerResult<()> {
        self.rhythm.validate("Oscillators.rhythm")?;
        for d in &self.edges {
            if !(d.amplitude.is_finite() && d.phase.is_finite()) {
                return Err(invalid("Oscillators.edges", d, "must be finite"));
            }
        }
        Ok(())
    }

    /// Rest lengths of the actuated edges at controller time `t`, s, into `out`.
    pub fn rest_lengths(&self, t: f32, base: &[f32], out: &mut [f32]) {
        for ((o, &b), d) in out.iter_mut().zip(base).zip(&self.edges) {
            *o = if self.rhythm.active(t) {
                self.rhythm.rest_length(t, b, d.amplitude, d.phase)
            } else {
                b
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pacemaker::{Pacemaker, SideDrive};

    #[test]
    fn two_edges_reproduce_the_pacemaker_bit_for_bit() {
        let p = Pacemaker {
            shape: StrokeShape::Asymmetric {
                contraction_fraction: 0.3,
            },
            ..Pacemaker::default()
        };
        let drive = SideDrive {
            amplitude_left: 0.4,
            amplitude_right: 0.3,
            phase_left: 0.2,
            phase_right: 1.7,
        };
        let osc = Oscillators {
            rhythm: Rhythm {
                angular_frequency: p.angular_frequency,
                shape: p.shape,
                start_time: p.start_time,
            },
            edges: vec![
                EdgeDrive {
                    amplitude: 0.4,
                    phase: 0.2,
                },
                EdgeDrive {
                    amplitude: 0.3,
                    phase: 1.7,
                },
            ],
        };
        let mut out = [0.0; 2];
        for i in 0..3000 {
            let t = i as f32 * 1e-3;
            osc.rest_lengths(t, &[2.0, 2.0], &mut out);
            let (l, r) = p.rest_lengths(t, &drive);
            assert_eq!(out, [l, r], "t = {t}");
        }
    }

    #[test]
    fn rejects_bad_fields_by_name() {
        let mut osc = Oscillators::default();
        osc.rhythm.shape = StrokeShape::Asymmetric {
            contraction_fraction: 1.5,
        };
        let e = osc.validate().unwrap_err().to_string();
        assert!(e.contains("Oscillators.rhythm") && e.contains("contraction_fraction"));
        osc.rhythm = Rhythm::default();
        osc.edges.push(EdgeDrive {
            amplitude: f32::NAN,
            phase: 0.0,
        });
        assert!(osc
            .validate()
            .unwrap_err()
            .to_string()
            .contains("Oscillators.edges"));
    }
}
