//! Environments (tank, particle cloud, mobile tank, open water, drag, no fluid), the coupled world step and run records for shoal.
//!
//! The step order lives in one place, [`Simulation::step`].

pub mod cloud;
pub mod drag;
pub mod environment;
pub mod error;
pub mod guard;
pub mod limits;
pub mod mobile_tank;
pub mod no_fluid;
pub mod open_water;
pub mod record;
pub mod run;
pub mod scenario;
pub mod settings;
pub mod simulation;
pub mod swimmer;
pub mod tank;
pub mod water;

pub use cloud::{swimmer_length, ParticleCloud, ParticleCloudDef};
pub use drag::{drag_faces, DragDef, DragEnvironment};
pub use environment::Environment;
pub use error::{EnvError, EnvResult};
pub use guard::Guard;
pub use limits::Limits;
pub use mobile_tank::{MobileTank, MobileTankDef};
pub use no_fluid::NoFluid;
pub use open_water::{OpenWater, OpenWaterDef};
pub use record::{read_trajectory, Recorder, Sample};
pub use run::{run_recorded, RunSummary};
pub use scenario::{EnvironmentDef, Scenario, ScenarioError, Start, Starts};
pub use simulation::{Simulation, StepSettings, WallContact};
pub use swimmer::{Pose, Swimmer, SwimmerSpec, TriangleControl};
pub use tank::{Tank, TankDef};
pub use water::WaterDef;
