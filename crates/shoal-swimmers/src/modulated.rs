//! Sensor-modulated oscillators: each actuated edge's amplitude and phase are affine functions of
//! the sensor readings (distances to the gradient source). The paper's Swimmers A, B and C are
//! special cases ([`Modulated::swimmer`]).

use crate::chemotaxis::{Chemotaxis, BASE_AMPLITUDE};
use crate::error::{invalid, SwimmerResult};
use crate::oscillators::Rhythm;
use serde::{Deserialize, Serialize};

/// What an affine map reads from each sensor.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum SensorInput {
    /// The distance `d` to the source, m.
    #[default]
    Distance,
    /// `1 / d²`, 1/m² (Swimmer B's amplitude law).
    InverseSquare,
}

impl SensorInput {
    /// The input for a reading `d`, m.
    pub fn of(self, d: f32) -> f32 {
        match self {
            SensorInput::Distance => d,
            SensorInput::InverseSquare => 1.0 / (d * d),
        }
    }
}

/// `clamp(bias + sum_k weights[k] * input(sensor_k), min, max)`.
///
/// Sensors with a zero weight are skipped (so `1/d²` at `d = 0` cannot turn a zero weight into
/// NaN), and the sum runs in sensor order, so a weight of 1 on one sensor and 0 elsewhere gives
/// `bias + d` exactly.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Affine {
    /// Constant term.
    pub bias: f32,
    /// One weight per sensor (missing weights are 0).
    pub weights: Vec<f32>,
    /// What is read from each sensor.
    pub input: SensorInput,
    /// Lower clamp (none when omitted).
    pub min: Option<f32>,
    /// Upper clamp (none when omitted).
    pub max: Option<f32>,
}

impl Affine {
    /// A constant.
    pub fn constant(bias: f32) -> Affine {
        Affine {
            bias,
            ..Affine::default()
        }
    }

    /// Value for sensor readings `sensors`, m.
    pub fn value(&self, sensors: &[f32]) -> f32 {
        let mut v = self.bias;
        for (&w, &d) in self.weights.iter().zip(sensors) {
            if w != 0.0 {
                v += w * self.input.of(d);
            }
        }
        if let Some(lo) = self.min {
            v = v.max(lo);
        }
        if let Some(hi) = self.max {
            v = v.min(hi);
        }
        v
    }

    fn validate(&self, field: &'static str, sensors: usize) -> SwimmerResult<()> {
        let finite = |x: Option<f32>| x.is_none_or(f32::is_finite);
        if !(self.bias.is_finite()
            && self.weights.iter().all(|w| w.is_finite())
            && finite(self.min)
            && finite(self.max))
        {
            return Err(invalid(
                field,
                self,
                "bias, weights and clamps must be finite",
            ));
        }
        if self.weights.len() > sensors {
            return Err(invalid(
                field,
                self.weights.len(),
                "has more weights than the body has sensors",
            ));
        }
        if let (Some(lo), Some(hi)) = (self.min, self.max) {
            if lo > hi {
                return Err(invalid(field, (lo, hi), "min must not exceed max"));
            }
        }
        Ok(())
    }
}

/// Amplitude and phase laws of one actuated edge.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ModulatedEdge {
    /// Amplitude, m.
    pub amplitude: Affine,
    /// Phase, rad.
    pub phase: Affine,
}

/// Oscillators whose amplitudes and phases follow the sensors, one law per actuated edge.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Modulated {
    /// The shared pacemaker.
    pub rhythm: Rhythm,
    /// One law per actuated edge, in edge order.
    pub edges: Vec<ModulatedEdge>,
}

impl Modulated {
    /// The paper's Swimmer A, B or C for the triangle (actuated edges left then right; sensors
    /// back-left then back-right), with the paper's pacemaker.
    pub fn swimmer(kind: Chemotaxis) -> Modulated {
        let distance = |left: f32, right: f32| Affine {
            weights: vec![left, right],
            ..Affine::default()
        };
        let amplitude = |opposite: usize| match kind {
            // 0.5 - 1/d² of the opposite side's sensor, floored at 0: equal to the paper's
            // piecewise law, which switches to 0 where 0.5 - 1/d² crosses 0 (d = sqrt 2).
            Chemotaxis::SwimmerB => {
                let mut weights = vec![0.0, 0.0];
                weights[opposite] = -1.0;
                Affine {
                    bias: BASE_AMPLITUDE,
                    weights,
                    input: SensorInput::InverseSquare,
                    min: Some(0.0),
                    max: None,
                }
            }
            _ => Affine::constant(BASE_AMPLITUDE),
        };
        let (phase_left, phase_right) = match kind {
            Chemotaxis::SwimmerC => (distance(0.0, 1.0), distance(1.0, 0.0)),
            _ => (distance(1.0, 0.0), distance(0.0, 1.0)),
        };
        Modulated {
            rhythm: Rhythm::default(),
            edges: vec![
                ModulatedEdge {
                    amplitude: amplitude(1),
                    phase: phase_left,
                },
                ModulatedEdge {
                    amplitude: amplitude(0),
                    phase: phase_right,
                },
            ],
        }
    }

    /// Checks the rhythm and every law against the body's sensor count.
    pub fn validate(&self, sensors: usize) -> SwimmerResult<()> {
        self.rhythm.validate("Modulated.rhythm")?;
        for e in &self.edges {
            e.amplitude.validate("Modulated.edges.amplitude", sensors)?;
            e.phase.validate("Modulated.edges.phase", sensors)?;
        }
        Ok(())
    }

    /// Rest lengths of the actuated edges at controller time `t`, s, from `sensors`, into `out`;
    /// the amplitudes and phases used go to `drives` (for the record).
    pub fn rest_lengths(
        &self,
        t: f32,
        sensors: &[f32],
        base: &[f32],
        out: &mut [f32],
        drives: &mut [(f32, f32)],
    ) {
        for (((o, &b), law), drive) in out.iter_mut().zip(base).zip(&self.edges).zip(drives) {
            let (a, p) = (law.amplitude.value(sensors), law.phase.value(sensors));
            *drive = (a, p);
            *o = if self.rhythm.active(t) {
                self.rhythm.rest_length(t, b, a, p)
            } else {
                b
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chemotaxis::SensorReading;

    #[test]
    fn swimmers_a_b_c_give_the_papers_drives_bit_for_bit() {
        for kind in [
            Chemotaxis::SwimmerA,
            Chemotaxis::SwimmerB,
            Chemotaxis::SwimmerC,
        ] {
            let m = Modulated::swimmer(kind);
            for i in 0..400 {
                // Readings from 0 (at the source) through sqrt 2 to 20 m, unequal sides.
                let l = i as f32 * 0.05;
                let r = (i as f32 * 0.037 + 0.3) % 20.0;
                let paper = kind.drive(SensorReading { left: l, right: r });
                let s = [l, r];
                let got = [
                    m.edges[0].amplitude.value(&s),
                    m.edges[1].amplitude.value(&s),
                    m.edges[0].phase.value(&s),
                    m.edges[1].phase.value(&s),
                ];
                let want = [
                    paper.amplitude_left,
                    paper.amplitude_right,
                    paper.phase_left,
                    paper.phase_right,
                ];
                assert_eq!(
                    got.map(f32::to_bits),
                    want.map(f32::to_bits),
                    "{kind:?} l {l} r {r}"
                );
            }
        }
    }

    #[test]
    fn too_many_weights_name_the_field() {
        let mut m = Modulated::swimmer(Chemotaxis::SwimmerA);
        m.edges[0].phase.weights.push(1.0);
        let e = m.validate(2).unwrap_err().to_string();
        assert!(e.contains("Modulated.edges.phase"), "{e}");
        assert!(Modulated::swimmer(Chemotaxis::SwimmerB).validate(2).is_ok());
    }
}
