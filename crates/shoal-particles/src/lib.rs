//! A liquidfun 1.1.0-faithful water particle system for shoal.
//!
//! Plain water only (no viscous, elastic, tensile or powder particles): every sub-step runs
//! liquidfun's stages in its order — neighbour contacts, body contacts, weights, pending force,
//! gravity, pressure, damping, velocity limit, anti-tunnelling collision, integration
//! (`reference/liquidfun/ALGORITHM.md` §2). Bodies are seen through a [`FluidBodies`] snapshot
//! whose velocities the step updates as liquidfun's `ApplyLinearImpulse` would; the caller
//! writes them back (particles never step bodies).
//!
//! Units are SI: metres, kilograms (densities per m², this is 2D), seconds.

pub mod bodies;
pub mod config;
pub mod coupling;
pub mod error;
pub mod grid;
pub mod group;
mod introsort;
pub mod math;
pub mod rigid_coupling;
pub mod scenes;
mod stages;
pub mod storage;
mod strips;
pub mod system;

pub use bodies::{FluidBodies, FluidBody, FluidBodyDesc, FluidFixture};
pub use config::{ParticleSystemDef, SolverMode};
pub use coupling::BodyContact;
pub use error::{ParticleError, ParticleResult};
pub use grid::Contact;
pub use group::{GroupId, ParticleGroupDef};
pub use rigid_coupling::{step_coupled, CoupledStepError, RigidCoupling};
pub use storage::ParticleHandle;
pub use system::{ParticleSystem, StageTimes, NO_GROUP};
