//! The water of the particle environments: what the fluid is, apart from how it is stepped
//! (that is [`StepSettings`]).

use crate::error::EnvResult;
use crate::settings::StepSettings;
use glam::Vec2;
use serde::{Deserialize, Serialize};
use shoal_particles::ParticleSystemDef;

/// Particles of one size and density, as in liquidfun's `b2ParticleSystemDef`; defaults are
/// the paper's water (radius 0.125 m, density 0.005 kg/m², no gravity, liquidfun's pressure
/// and damping strengths).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WaterDef {
    /// Particle radius, m. Stride (0.75 d), particle mass (density · stride²) and the velocity
    /// limit follow from the diameter, as in liquidfun.
    pub radius: f32,
    /// Density of the fluid, kg/m².
    pub density: f32,
    /// liquidfun's `pressureStrength`.
    pub pressure_strength: f32,
    /// liquidfun's `dampingStrength`.
    pub damping_strength: f32,
    /// Gravity acting on the particles, m/s².
    pub gravity: Vec2,
    /// Maximum number of particles; 0 = unlimited.
    pub max_count: usize,
}

impl Default for WaterDef {
    fn default() -> Self {
        let liquidfun = ParticleSystemDef::default();
        WaterDef {
            radius: 0.125,
            density: 0.005,
            pressure_strength: liquidfun.pressure_strength,
            damping_strength: liquidfun.damping_strength,
            gravity: liquidfun.gravity,
            max_count: liquidfun.max_count,
        }
    }
}

impl WaterDef {
    /// The particle system of this water, stepped as `step` says.
    // The update covers solver options the particle system may add later, at their defaults.
    #[allow(clippy::needless_update)]
    pub fn particle_def(&self, step: &StepSettings) -> ParticleSystemDef {
        ParticleSystemDef {
            radius: self.radius,
            density: self.density,
            pressure_strength: self.pressure_strength,
            damping_strength: self.damping_strength,
            gravity: self.gravity,
            max_count: self.max_count,
            iterations: step.particle_iterations,
            mode: step.particle_mode,
            time_scaling: step.time_scaling,
            search_path: step.particle_search_path,
            ..ParticleSystemDef::default()
        }
    }

    /// Checks every field; the error names it (`ParticleSystemDef.FIELD`, as the particle
    /// system itself does).
    pub fn validate(&self) -> EnvResult<()> {
        self.particle_def(&StepSettings::default()).validate()?;
        Ok(())
    }

    /// Particle diameter, m.
    pub fn diameter(&self) -> f32 {
        2.0 * self.radius
    }
}
