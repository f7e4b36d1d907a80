//! A liquidfun 1.1.0-faithful water particle system for shoal.
//!
//! Plain water only (no viscous, elastic, tensile or powder particles): every sub-step runs
//! liquidfun's stages in its order — neighbour contacts, body contacts, weights, pending force,
//! gravity, pressure, damping, velocity limit, anti-tunnelling collision, integration
//! (docs/liquidfun-algorithm.md §2). Bodies are seen through a [`FluidBodies`] snapshot
//! whose velocities the step updates as liquidfun's `ApplyLinearImpulse` would; the caller
//! writes them back (particles never step bodies). [`rigid_coupling`] does this for a
//! `shoal_rigid::World`, inside its step where liquidfun runs the particles.
//!
//! Two pipelines ([`SolverMode`]):
//! * `LiquidfunOrder`, the reference pipeline (`system/reference.rs`): one call per liquidfun
//!   stage, reproducing liquidfun's float operations, contact order and even libstdc++'s
//!   unstable-sort tie order, so the reference traces (dam break, twins boil, box in water)
//!   are matched bit for bit; single-threaded;
//! * `Parallel` (default), the fast pipeline (`system/fast.rs`, whose doc maps its fused passes
//!   to liquidfun's stages): rows of the neighbour grid in two parity phases on rayon,
//!   bit-identical for any thread count, differing from liquidfun only in the Gauss–Seidel
//!   order of damping and in float summation order.
//!
//! Layout: [`storage`] (structure-of-arrays particles, stable handles), `grid` (64-bit sorted
//! cell keys; the contact search over them is in `search`), `contact` (the contact record),
//! [`coupling`] (particle–body contacts and ray-cast clamping), `stages` (liquidfun's stages,
//! one function each), `fused` (the fast pipeline's passes), `strips` and `lanes` (the
//! parity-phase parallelism and its SIMD damping), `pool` and `awake` (rayon's pool: entered
//! once, [`on_worker`]; the optional awake worker, [`ParticleSystemDef::keep_worker_awake`]),
//! [`group`] (lattice fill), [`scenes`] (the reference scenes), [`system`] (the step).
//!
//! Units are SI: metres, kilograms (densities per m², this is 2D), seconds.

mod awake;
pub mod bodies;
mod body_split;
mod clearance;
pub mod config;
mod contact;
pub mod coupling;
pub mod error;
mod fused;
mod grid;
pub mod group;
#[cfg(feature = "bench-internals")]
pub mod internals;
mod introsort;
mod lanes;
mod math;
mod pool;
pub mod rigid_coupling;
pub mod scenes;
mod search;
mod stages;
pub mod storage;
mod strips;
pub mod system;
pub mod time_scaling;

pub use bodies::{FluidBodies, FluidBody, FluidBodyDesc, FluidFixture};
pub use config::{ParticleSystemDef, SearchPath, SolverMode};
pub use contact::Contact;
pub use coupling::BodyContact;
pub use error::{ParticleError, ParticleResult};
pub use group::{GroupId, ParticleGroupDef};
pub use pool::{on_worker, SERIAL_BELOW};
pub use rigid_coupling::{step_coupled, CoupledStepError, RigidCoupling};
pub use storage::ParticleHandle;
pub use system::{ParticleSystem, StageTimes, NO_GROUP};
pub use time_scaling::TimeScaling;
