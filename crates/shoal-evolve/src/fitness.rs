//! Fitness functions (higher is better) and the measures they are made of.

use crate::error::{invalid, EvolveResult};
use glam::Vec2;
use serde::{Deserialize, Serialize};

/// Fitness of a failed evaluation (an invalid genome, or a run stopped as unstable or by any
/// other error): below every finished run's fitness, which is clamped to at least
/// [`FLOOR_FITNESS`]. Finite so that it survives JSON.
pub const FAILED_FITNESS: f64 = -1.0e9;

/// Lowest fitness a finished run can have (see [`FAILED_FITNESS`]).
pub const FLOOR_FITNESS: f64 = -1.0e8;

/// Which distance to the source a chemotaxis fitness uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum SourceDistance {
    /// Mean over every step of the run (rewards getting there early and staying).
    Mean,
    /// At the end of the run.
    Final,
}

/// What is maximised. Every term is computed per start and then averaged over the starts.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum Fitness {
    /// Net displacement of the centre, m; along `direction` (world frame, normalised) when given.
    Distance {
        /// Direction to measure along (net displacement, any direction, when `None`).
        #[serde(default)]
        direction: Option<Vec2>,
    },
    /// Displacement along the start heading, m (forward swimming from any start).
    #[default]
    Forward,
    /// Net displacement over the whole duration, m/s.
    Speed,
    /// Minus the distance from the centre to the source, m.
    Chemotaxis(SourceDistance),
    /// Minus the cost of transport: positive actuator work over (swimmer mass × net
    /// displacement), J/(kg m); the displacement is floored at 1 mm.
    CostOfTransport,
    /// `sum weight × term`.
    Weighted(Vec<(f64, Fitness)>),
}

/// What a run measured of one start, from which any fitness is computed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Measures {
    /// Start centre, m.
    pub start: Vec2,
    /// Final centre, m.
    pub end: Vec2,
    /// Start heading, rad.
    pub start_heading: f32,
    /// Net displacement, m.
    pub displacement: f64,
    /// Displacement along the start heading, m.
    pub forward: f64,
    /// Net displacement over the duration, m/s.
    pub speed: f64,
    /// Mean distance from the centre to the source over the steps, m.
    pub mean_source_distance: f64,
    /// Final distance from the centre to the source, m.
    pub final_source_distance: f64,
    /// Positive work of the actuators (actuated springs, the jet's chamber motors), J (see
    /// `docs/evolution.md`).
    pub actuator_work: f64,
    /// Mass of the swimmer, kg.
    pub mass: f64,
    /// Simulated time, s (the whole duration, also when the trial ended at a wall).
    pub simulated_s: f64,
    /// Time of the swimmer's first contact with a wall, s (`None`: it never touched one).
    #[serde(default)]
    pub wall_contact_s: Option<f64>,
}

impl Measures {
    /// Cost of transport, J/(kg m), with the displacement floored at 1 mm.
    pub fn cost_of_transport(&self) -> f64 {
        self.actuator_work / (self.mass.max(1e-9) * self.displacement.max(1e-3))
    }
}

impl Fitness {
    /// Checks directions and weights.
    pub fn validate(&self) -> EvolveResult<()> {
        match self {
            Fitness::Distance { direction: Some(d) } if !(d.is_finite() && d.length() > 0.0) => {
                Err(invalid(
                    "fitness.direction",
                    d,
                    "must be finite and non-zero",
                ))
            }
            Fitness::Weighted(terms) => {
                if terms.is_empty() {
                    return Err(invalid(
                        "fitness",
                        "Weighted([])",
                        "needs at least one term",
                    ));
                }
                for (w, f) in terms {
                    if !w.is_finite() {
                        return Err(invalid("fitness.weight", w, "must be finite"));
                    }
                    f.validate()?;
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }

    /// The fitness of one start's measures (before the floor clamp).
    pub fn value(&self, m: &Measures) -> f64 {
        match self {
            Fitness::Distance { direction: None } => m.displacement,
            Fitness::Distance { direction: Some(d) } => {
                let d = d.normalize();
                ((m.end - m.start).dot(d)) as f64
            }
            Fitness::Forward => m.forward,
            Fitness::Speed => m.speed,
            Fitness::Chemotaxis(SourceDistance::Mean) => -m.mean_source_distance,
            Fitness::Chemotaxis(SourceDistance::Final) => -m.final_source_distance,
            Fitness::CostOfTransport => -m.cost_of_transport(),
            Fitness::Weighted(terms) => terms.iter().map(|(w, f)| w * f.value(m)).sum(),
        }
    }

    /// Whether the fitness needs the actuator work (it costs a little per step).
    pub fn needs_work(&self) -> bool {
        match self {
            Fitness::CostOfTransport => true,
            Fitness::Weighted(terms) => terms.iter().any(|(_, f)| f.needs_work()),
            _ => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn terms_and_weighted_sums() {
        let m = Measures {
            start: Vec2::ZERO,
            end: Vec2::new(3.0, 4.0),
            start_heading: 0.0,
            displacement: 5.0,
            forward: 3.0,
            speed: 0.5,
            mean_source_distance: 7.0,
            final_source_distance: 2.0,
            actuator_work: 100.0,
            mass: 4.0,
            simulated_s: 10.0,
            wall_contact_s: None,
        };
        assert_eq!(Fitness::Distance { direction: None }.value(&m), 5.0);
        let along_y = Fitness::Distance {
            direction: Some(Vec2::new(0.0, 2.0)),
        };
        assert_eq!(along_y.value(&m), 4.0);
        assert_eq!(Fitness::Chemotaxis(SourceDistance::Mean).value(&m), -7.0);
        assert_eq!(Fitness::CostOfTransport.value(&m), -5.0);
        let w = Fitness::Weighted(vec![(1.0, Fitness::Speed), (0.1, Fitness::CostOfTransport)]);
        assert!((w.value(&m) - 0.0).abs() < 1e-12);
        assert!(w.needs_work());
    }
}
