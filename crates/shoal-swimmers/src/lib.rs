//! Swimmer morphologies, sensors and controllers for shoal.
//!
//! Controllers are plain functions of time and sensor readings; morphologies build bodies and
//! joints in a `shoal_rigid::World` and know nothing of water.

pub mod chemotaxis;
pub mod error;
pub mod jet;
pub mod pacemaker;
pub mod pi;
pub mod soft_body;
pub mod triangle;

pub use chemotaxis::{Chemotaxis, SensorReading};
pub use error::{SwimmerError, SwimmerResult};
pub use pacemaker::{Pacemaker, SideDrive, StrokeShape};
pub use pi::PiController;
