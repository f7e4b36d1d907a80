//! The particle system definition and the per-step constants liquidfun derives from it.

use crate::error::{check_finite, check_finite_vec, check_non_negative, check_positive, invalid};
use crate::time_scaling::TimeScaling;
use crate::ParticleResult;
use glam::Vec2;
use serde::{Deserialize, Serialize};

/// liquidfun's `b2_particleStride`: lattice spacing of filled groups, in diameters.
pub const PARTICLE_STRIDE: f32 = 0.75;
/// liquidfun's `b2_minParticleWeight`: weight below which a particle feels no pressure.
pub const MIN_PARTICLE_WEIGHT: f32 = 1.0;
/// liquidfun's `b2_maxParticlePressure`: pressure cap, in units of the critical pressure.
pub const MAX_PARTICLE_PRESSURE: f32 = 0.25;

/// How the contact stages are ordered.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum SolverMode {
    /// Sequential Gauss–Seidel in liquidfun's contact order (row-major tag order): matches the
    /// reference traces as closely as float order allows. Single-threaded.
    LiquidfunOrder,
    /// Each non-empty row of the neighbour grid is a strip; even strips are solved in parallel,
    /// then odd strips. The strips depend only on the particle positions, so results are
    /// bit-identical for any number of threads. Only the Gauss–Seidel order of damping (and
    /// float summation order) differs from liquidfun.
    #[default]
    Parallel,
}

/// Which implementation of the particle–particle contact search runs. Every path finds the
/// same contacts with the same weights, bit for bit (so results never depend on it); they
/// differ only in speed and in the CPUs that can run them. The environment variable
/// `SHOAL_SEARCH_PATH` (same names, lower case) overrides the setting of every system, for
/// timing each path with unchanged programs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum SearchPath {
    /// The fastest this CPU has: AVX-512, else AVX2, else SSE2 (x86_64), else `Portable`.
    #[default]
    Auto,
    /// Sixteen candidates at a time (x86_64 with AVX-512F).
    Avx512,
    /// Eight candidates at a time (x86_64 with AVX2).
    Avx2,
    /// Four candidates at a time (every x86_64 CPU).
    Sse2,
    /// Scalar code without intrinsics, for any architecture.
    Portable,
}

/// A particle system: water particles of one size and density (liquidfun's
/// `b2ParticleSystemDef`, plain water only).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ParticleSystemDef {
    /// Particle radius, m (liquidfun default 1.0; the paper uses 0.125).
    pub radius: f32,
    /// Density of the fluid, kg/m² (liquidfun default 1.0; the paper uses 0.005). Only matters
    /// for particle–body exchanges: particle mass is `density · (0.75 · 2 · radius)²`.
    pub density: f32,
    /// Pressure response to weight excess, dimensionless (default 0.05).
    pub pressure_strength: f32,
    /// Linear damping of approaching pairs, dimensionless (default 1.0).
    pub damping_strength: f32,
    /// Gravity acting on the particles (world gravity × gravity scale), m/s². The stage is
    /// skipped when zero.
    pub gravity: Vec2,
    /// Maximum number of particles; 0 = unlimited.
    pub max_count: usize,
    /// Particle sub-steps per step (liquidfun's `particleIterations`, default 1).
    pub iterations: u32,
    /// Contact-stage ordering.
    pub mode: SolverMode,
    /// Fast mode only: keep a second rayon worker spinning through the step's serial gaps, so
    /// that it takes the next parallel region at once instead of being woken (default false).
    /// It takes effect only while one step runs in the process on a pool of two or more
    /// threads, and changes who runs the work, never a result. It holds a core spinning for
    /// the whole step, which slows the step down when the cores are shared with other work:
    /// turn it on only with the cores to yourself, and measure (`fluid_tank
    /// --keep-worker-awake true` against `false`, paired with `tools/side-by-side.sh`).
    pub keep_worker_awake: bool,
    /// Implementation of the contact search (results are the same on every path); a path
    /// this CPU lacks is refused.
    pub search_path: SearchPath,
    /// How pressure, damping and the velocity limit depend on the step: liquidfun's per-step
    /// rules (default), or the fluid of a reference step at any finer step (see
    /// [`crate::time_scaling`]).
    pub time_scaling: TimeScaling,
}

impl Default for ParticleSystemDef {
    fn default() -> Self {
        ParticleSystemDef {
            radius: 1.0,
            density: 1.0,
            pressure_strength: 0.05,
            damping_strength: 1.0,
            gravity: Vec2::ZERO,
            max_count: 0,
            iterations: 1,
            mode: SolverMode::default(),
            keep_worker_awake: false,
            search_path: SearchPath::Auto,
            time_scaling: TimeScaling::PerStep,
        }
    }
}

impl ParticleSystemDef {
    /// Checks every field; the error names the first offending one.
    pub fn validate(&self) -> ParticleResult<()> {
        check_positive("ParticleSystemDef.radius", self.radius)?;
        check_positive("ParticleSystemDef.density", self.density)?;
        check_non_negative(
            "ParticleSystemDef.pressure_strength",
            self.pressure_strength,
        )?;
        check_non_negative("ParticleSystemDef.damping_strength", self.damping_strength)?;
        check_finite_vec("ParticleSystemDef.gravity", self.gravity)?;
        if self.iterations == 0 || self.iterations > 8 {
            return Err(invalid(
                "ParticleSystemDef.iterations",
                self.iterations,
                "must be 1 to 8 (liquidfun's clamp)",
            ));
        }
        self.time_scaling.validate()?;
        self.search_path.validate()
    }

    /// Particle diameter, m.
    pub fn diameter(&self) -> f32 {
        2.0 * self.radius
    }

    /// Mass of one particle, kg: `density · stride²` (liquidfun's `GetParticleMass`).
    pub fn particle_mass(&self) -> f32 {
        let stride = PARTICLE_STRIDE * self.diameter();
        self.density * stride * stride
    }

    /// Inverse particle mass, 1/kg, computed separately in float as liquidfun does
    /// (`GetParticleInvMass`), so `mass · inv_mass` is 1.0000001 for the paper's numbers.
    pub fn particle_inv_mass(&self) -> f32 {
        let inverse_stride = (1.0 / self.diameter()) * (1.0 / PARTICLE_STRIDE);
        (1.0 / self.density) * inverse_stride * inverse_stride
    }
}

/// Constants of one particle sub-step (docs/liquidfun-algorithm.md §0), in liquidfun's float operation order.
#[derive(Clone, Copy, Debug)]
pub(crate) struct StepConsts {
    pub dt: f32,
    pub inv_dt: f32,
    pub diameter: f32,
    pub inv_diameter: f32,
    pub squared_diameter: f32,
    pub critical_velocity_sq: f32,
    pub pressure_per_weight: f32,
    pub max_pressure: f32,
    pub velocity_per_pressure: f32,
    pub linear_damping: f32,
    pub quadratic_damping: f32,
    pub particle_mass: f32,
    pub particle_inv_mass: f32,
    /// Velocity change per step from gravity, m/s (zero: stage skipped).
    pub gravity_dv: Vec2,
}

impl StepConsts {
    /// `dt` is the world step, s; `inv_dt` follows `b2World::Step` (`1/dt`), then the sub-step
    /// scaling of `b2ParticleSystem::Solve`.
    pub fn new(def: &ParticleSystemDef, dt: f32) -> ParticleResult<StepConsts> {
        check_finite("ParticleSystem::step.dt", dt)?;
        if dt <= 0.0 {
            return Err(invalid("ParticleSystem::step.dt", dt, "must be > 0"));
        }
        let iterations = def.iterations as f32;
        let dt_sub = dt / iterations;
        let inv_dt = (1.0 / dt) * iterations;
        let diameter = def.diameter();
        let critical_velocity = diameter * inv_dt;
        // The per-step rules' own step (liquidfun: this one; see `time_scaling`).
        let rules = def.time_scaling.rules(dt_sub, inv_dt)?;
        let pressure_velocity = diameter * rules.pressure_inv_dt;
        let critical_pressure = def.density * (pressure_velocity * pressure_velocity);
        let limit_velocity = diameter * rules.limit_inv_dt;
        let critical_velocity_sq = limit_velocity * limit_velocity;
        Ok(StepConsts {
            dt: dt_sub,
            inv_dt,
            diameter,
            inv_diameter: 1.0 / diameter,
            squared_diameter: diameter * diameter,
            critical_velocity_sq,
            pressure_per_weight: def.pressure_strength * critical_pressure,
            max_pressure: MAX_PARTICLE_PRESSURE * critical_pressure,
            velocity_per_pressure: dt_sub / (def.density * diameter),
            linear_damping: def.damping_strength * rules.damping_scale,
            quadratic_damping: 1.0 / critical_velocity,
            particle_mass: def.particle_mass(),
            particle_inv_mass: def.particle_inv_mass(),
            gravity_dv: (dt_sub * 1.0) * def.gravity,
        })
    }
}
