//! How the fluid's per-step rules depend on the time step.
//!
//! liquidfun builds pressure, damping and the velocity limit from the sub-step
//! (docs/liquidfun-algorithm.md §0): the pressure kick of a pair is `pressureStrength · (d/dt) · w_ab ·
//! [(w_a − 1)⁺ + (w_b − 1)⁺]` — a velocity change *per step* that does not shrink with `dt` —,
//! the linear damping removes the fraction `dampingStrength · w` of the approach velocity per
//! step, and the speed is capped at `d/dt`. Halving `dt` therefore doubles the fluid's
//! stiffness in physical time and its linear damping rate: the same scene at another time
//! step is another fluid. [`TimeScaling::Physical`] keeps the fluid that liquidfun simulates at
//! `reference_dt` (the paper's 1 ms) and simulates that same fluid at any finer `dt`. With
//! `s = dt / reference_dt` (dt = the particle sub-step):
//!
//! * **Pressure.** Per unit weight excess a pair receives `Δv = ps · ρ(d/dt_c)² · dt/(ρ d)`
//!   per step, where liquidfun takes the critical speed's `dt_c` to be `dt`. The acceleration
//!   `Δv/dt = ps · d / (dt · dt_c)` is independent of `dt` only if `dt_c` is held at
//!   `reference_dt`: so the critical pressure `p_c = ρ (d / reference_dt)²` is used for
//!   `pressurePerWeight = ps · p_c` and for the cap `maxPressure = 0.25 p_c` (the cap stays at
//!   a weight excess of 5, as in liquidfun). `velocityPerPressure = dt/(ρ d)` already
//!   integrates a force over the step and is kept. The same holds for the wall term
//!   `ppw · w` of body contacts, and their impulses are `∝ dt` as a force's must be. Per step
//!   this is liquidfun's kick times `s²`.
//! * **Linear damping.** Removing the fraction `f = strength · w` per step is, in physical
//!   time, a dashpot of rate `f / reference_dt`; the same dashpot at a step `dt` removes
//!   `f · s` (explicit Euler, like every other rule here): `linear_damping = strength · s`.
//! * **Quadratic damping** `min(|v_n| / v_c, 0.5)` with `v_c = d/dt` removes `|v_n| dt / d`
//!   per step: a drag `dv_n/dt ∝ v_n² / d` that is already consistent in physical time, so its
//!   coefficient `dt / d` is kept. Its 0.5 cap (the approach stopped in one step) is the
//!   bound of any drag and is kept too.
//! * **Velocity limit.** `v_c = d/dt` is liquidfun's anti-tunnelling bound: no particle moves
//!   more than a diameter per step, so no neighbour contact (range `d`) is stepped over and no
//!   body contact is missed before the ray-cast clamp. It is also part of the reference fluid
//!   (which clips any particle faster than 250 m/s at 1 ms). Letting it grow to `d/dt` at a
//!   finer step would change that fluid, so it stays at the reference's `d / reference_dt`; since
//!   `dt ≤ reference_dt`, that is never looser than the per-step bound `d/dt`, so tunnelling
//!   stays excluded.
//! * **Gravity, pending forces and the collision clamp** are already written per unit time
//!   (`v += dt · g`, `v += dt · F/m`, a geometric clamp whose removed velocity is returned the
//!   next step) and are not changed.
//!
//! **Only refinement: `dt ≤ reference_dt`.** All rules are explicit, and the reference fluid
//! sits close to its own stability limit at its own step — which is what liquidfun's per-step
//! rules are for: they keep the fluid at the same distance from that limit at every step.
//! Measured in the paper's two-group 5 m tank (kinetic energy after 1.5 s; 0.02 J at 1 ms): at
//! `s` = 1.25 the scaled fluid settles to a noisy 2 J, at `s` = 1.5 and 2 it boils at 800–1400 J
//! with particles pinned at the velocity limit — the coarser step cannot integrate the
//! stiffer-per-step fluid. A sub-step above `reference_dt` is therefore rejected when stepping;
//! for a coarser world step use `iterations` (sub-steps) or a larger `reference_dt` (a softer
//! reference fluid).
//!
//! At `dt = reference_dt` the constants are liquidfun's own (the same inverse step, `s` = 1),
//! so results are bit-identical to [`TimeScaling::PerStep`].

use crate::error::invalid;
use crate::ParticleResult;
use serde::{Deserialize, Serialize};

/// Whether pressure, damping and the velocity limit follow the time step (liquidfun) or keep
/// the fluid of a reference step at any finer step. See the module documentation for the
/// scalings.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum TimeScaling {
    /// liquidfun's per-step rules: the fluid's stiffness in physical time changes with `dt`.
    #[default]
    PerStep,
    /// The fluid liquidfun simulates at `reference_dt`, at any sub-step up to `reference_dt`
    /// (a coarser one is refused when stepping).
    Physical {
        /// The particle sub-step at which the fluid is liquidfun's, s (the paper's 0.001).
        reference_dt: f32,
    },
}

impl TimeScaling {
    /// The paper's fluid at any step up to 1 ms: [`TimeScaling::Physical`] with a 1 ms
    /// reference.
    pub const PAPER: TimeScaling = TimeScaling::Physical {
        reference_dt: 0.001,
    };

    /// Checks the reference step.
    pub fn validate(&self) -> ParticleResult<()> {
        match *self {
            TimeScaling::PerStep => Ok(()),
            TimeScaling::Physical { reference_dt } => {
                if reference_dt.is_finite() && reference_dt > 0.0 {
                    Ok(())
                } else {
                    Err(invalid(
                        "ParticleSystemDef.time_scaling.reference_dt",
                        reference_dt,
                        "must be finite and > 0",
                    ))
                }
            }
        }
    }

    /// The step-dependent factors for a sub-step `dt` whose inverse (as liquidfun computes it)
    /// is `inv_dt`. Rejects a sub-step above the reference (see the module documentation).
    pub(crate) fn rules(&self, dt: f32, inv_dt: f32) -> ParticleResult<StepRules> {
        let per_step = StepRules {
            pressure_inv_dt: inv_dt,
            limit_inv_dt: inv_dt,
            damping_scale: 1.0,
        };
        match *self {
            TimeScaling::PerStep => Ok(per_step),
            // At the reference step the fluid *is* liquidfun's: the same constants, whatever
            // rounding `1 / reference_dt` would give beside the sub-stepped `inv_dt`.
            TimeScaling::Physical { reference_dt } if dt == reference_dt => Ok(per_step),
            TimeScaling::Physical { reference_dt } if dt > reference_dt => Err(invalid(
                "ParticleSystem::step.dt",
                format!("{dt} s (particle sub-step), reference_dt {reference_dt} s"),
                "with TimeScaling::Physical the sub-step must not exceed reference_dt: the \
                 reference fluid is unstable at coarser steps; sub-step with \
                 ParticleSystemDef.iterations or choose a larger reference_dt",
            )),
            TimeScaling::Physical { reference_dt } => {
                let inv_ref = 1.0 / reference_dt;
                Ok(StepRules {
                    pressure_inv_dt: inv_ref,
                    limit_inv_dt: inv_ref,
                    damping_scale: dt / reference_dt,
                })
            }
        }
    }
}

/// The factors by which the time step enters the per-step rules.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct StepRules {
    /// Inverse step of the critical pressure `ρ (d · inv)²`, 1/s.
    pub pressure_inv_dt: f32,
    /// Inverse step of the velocity limit `d · inv`, 1/s.
    pub limit_inv_dt: f32,
    /// Factor on the linear damping strength, dimensionless.
    pub damping_scale: f32,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reference_step_gives_liquidfuns_factors_exactly() {
        let dt = 0.001_f32;
        let inv_dt = (1.0 / dt) * 1.0;
        assert_eq!(
            TimeScaling::PAPER.rules(dt, inv_dt),
            TimeScaling::PerStep.rules(dt, inv_dt)
        );
    }

    #[test]
    fn a_finer_step_keeps_the_reference_pressure_and_speed_limit() {
        let fine = TimeScaling::PAPER.rules(0.0005, 2000.0).unwrap();
        // Exact: both are 1/0.001f, the limit the reference's 250 m/s (below d/dt = 500 m/s).
        assert_eq!(fine.pressure_inv_dt, 1.0 / 0.001);
        assert_eq!(fine.limit_inv_dt, 1.0 / 0.001);
        assert_eq!(fine.damping_scale, 0.5);
    }

    #[test]
    fn a_coarser_step_is_rejected_naming_the_step() {
        let err = TimeScaling::PAPER
            .rules(0.002, 500.0)
            .unwrap_err()
            .to_string();
        assert!(err.contains("step.dt") && err.contains("0.002"), "{err}");
        assert!(TimeScaling::PerStep.rules(0.002, 500.0).is_ok());
    }

    #[test]
    fn a_bad_reference_step_is_rejected_by_name() {
        let bad = TimeScaling::Physical { reference_dt: 0.0 };
        let msg = bad.validate().unwrap_err().to_string();
        assert!(msg.contains("time_scaling.reference_dt"), "{msg}");
    }
}
