//! Swimmer morphologies, sensors and controllers for shoal.
//!
//! Controllers are plain functions of time and sensor readings; morphologies build bodies and
//! joints in a `shoal_rigid::World` and know nothing of water.

pub mod chemotaxis;
pub mod controller;
pub mod ctrnn;
pub mod error;
pub mod jet;
pub mod modulated;
pub mod oscillators;
pub mod pacemaker;
pub mod pi;
pub mod soft_body;
pub mod soft_swimmer;
pub mod triangle;

pub use chemotaxis::{Chemotaxis, SensorReading};
pub use controller::{ControllerState, SoftController};
pub use ctrnn::{Ctrnn, CtrnnOutput};
pub use error::{SwimmerError, SwimmerResult};
pub use modulated::{Affine, Modulated, ModulatedEdge, SensorInput};
pub use oscillators::{EdgeDrive, Oscillators, Rhythm};
pub use pacemaker::{Pacemaker, SideDrive, StrokeShape};
pub use pi::PiController;
pub use soft_swimmer::{SoftEdge, SoftSwimmer, SoftSwimmerDef};
