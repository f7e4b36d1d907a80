#![doc = include_str!("../README.md")]

pub mod runner;

pub use shoal_env as env;
pub use shoal_evolve as evolve;
pub use shoal_particles as particles;
pub use shoal_render as render;
pub use shoal_rigid as rigid;
pub use shoal_swimmers as swimmers;

/// `shoal evaluate` and `shoal evolve` (progress bars: `cli` feature).
#[cfg(feature = "cli")]
pub mod evolution;
pub mod experiments;
pub mod frames;
mod progress;
pub mod sets;
pub mod sweep;
