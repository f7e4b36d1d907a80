//! Swimmer morphologies, sensors and controllers for shoal.
//!
//! Controllers are plain functions of time and sensor readings; morphologies build bodies and
//! joints in a `shoal_rigid::World` and know nothing of water.

pub mod chemotaxis;
pub mod pacemaker;
pub mod pi;

pub use chemotaxis::{Chemotaxis, SensorReading};
pub use pacemaker::{Pacemaker, SideDrive, StrokeShape};
pub use pi::PiController;
