//! shoal: soft-bodied swimmers in particle-based fluids.
//!
//! This facade re-exports the workspace crates.

pub mod runner;

pub use shoal_env as env;
pub use shoal_particles as particles;
pub use shoal_rigid as rigid;
pub use shoal_swimmers as swimmers;
