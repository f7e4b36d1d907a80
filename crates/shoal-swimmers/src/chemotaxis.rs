//! The paper's sensor-driven controllers, Swimmers A, B and C (docs/model.md §3).

use crate::pacemaker::SideDrive;
use serde::{Deserialize, Serialize};

/// Readings of the two sensors on the back nodes: distance from the node to the gradient
/// source, m.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SensorReading {
    /// Sensor on the back-left node, m.
    pub left: f32,
    /// Sensor on the back-right node, m.
    pub right: f32,
}

/// Which of the paper's controllers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Chemotaxis {
    /// Uncrossed phases, fixed amplitude: positive chemotaxis that overshoots and circles back.
    SwimmerA,
    /// As A, with amplitudes that fall to zero near the source: halts at the source.
    SwimmerB,
    /// Crossed phases: negative chemotaxis.
    SwimmerC,
}

/// Stroke amplitude of Swimmers A and C, m.
pub const BASE_AMPLITUDE: f32 = 0.5;

impl Chemotaxis {
    /// Amplitudes and phases for the pacemaker from this step's sensor readings (phases in
    /// radians equal the sensor values in metres, as the paper's formulas do).
    pub fn drive(&self, s: SensorReading) -> SideDrive {
        match self {
            Chemotaxis::SwimmerA => SideDrive {
                amplitude_left: BASE_AMPLITUDE,
                amplitude_right: BASE_AMPLITUDE,
                phase_left: s.left,
                phase_right: s.right,
            },
            Chemotaxis::SwimmerB => SideDrive {
                amplitude_left: swimmer_b_amplitude(s.right),
                amplitude_right: swimmer_b_amplitude(s.left),
                phase_left: s.left,
                phase_right: s.right,
            },
            Chemotaxis::SwimmerC => SideDrive {
                amplitude_left: BASE_AMPLITUDE,
                amplitude_right: BASE_AMPLITUDE,
                phase_left: s.right,
                phase_right: s.left,
            },
        }
    }
}

/// Swimmer B's amplitude for a side from the opposite side's sensor: `0.5 - 1/d²` for
/// `d >= sqrt(2)` m, else 0 (continuous at `sqrt(2)`, where `1/d² = 0.5`).
pub fn swimmer_b_amplitude(opposite_sensor: f32) -> f32 {
    if opposite_sensor >= std::f32::consts::SQRT_2 {
        BASE_AMPLITUDE - 1.0 / (opposite_sensor * opposite_sensor)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn swimmer_b_stops_near_the_source_and_is_continuous() {
        assert_eq!(swimmer_b_amplitude(1.0), 0.0);
        assert!(swimmer_b_amplitude(std::f32::consts::SQRT_2).abs() < 1e-6);
        assert!((swimmer_b_amplitude(10.0) - 0.49).abs() < 1e-6);
        let d = Chemotaxis::SwimmerB.drive(SensorReading {
            left: 2.0,
            right: 4.0,
        });
        assert!((d.amplitude_left - (0.5 - 1.0 / 16.0)).abs() < 1e-6);
        assert!((d.amplitude_right - (0.5 - 0.25)).abs() < 1e-6);
        assert_eq!((d.phase_left, d.phase_right), (2.0, 4.0));
    }

    #[test]
    fn swimmer_c_crosses_phases() {
        let s = SensorReading {
            left: 3.0,
            right: 5.0,
        };
        let a = Chemotaxis::SwimmerA.drive(s);
        let c = Chemotaxis::SwimmerC.drive(s);
        assert_eq!((a.phase_left, a.phase_right), (3.0, 5.0));
        assert_eq!((c.phase_left, c.phase_right), (5.0, 3.0));
        assert_eq!(a.amplitude_left, 0.5);
    }
}
