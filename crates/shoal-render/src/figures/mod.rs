//! The paper's figures, made from plain data (no physics types): trajectories of many runs
//! (Figs. 10-13), particle traces coloured by speed (Fig. 14), and frames of one stroke side
//! by side (Fig. 15), labelled scatter plots (cost against error), line plots (fitness over generations), and finished images tiled into one (the 2 x 2 Fig. 14).

mod axes;
mod colour_bar;
mod legend;
mod lines;
mod plot;
mod quarters;
mod scatter;
mod tile;
mod traces;
mod trajectories;

pub use colour_bar::{colour_bar_room, ColourBar};
pub use legend::legend;
pub use lines::{LineFigure, Series};
pub use quarters::{stance_frame, PanelFigure, StanceStyle};
pub use scatter::{ScatterFigure, ScatterPoint};
pub use tile::tile;
pub use traces::{ParticleTrace, TraceColouring, TraceFigure};
pub use trajectories::{Run, TrajectoryFigure};

use crate::camera::Projection;
use tiny_skia::Pixmap;

/// A finished figure: the image, and for each panel the map from metres to its pixels (so
/// callers can annotate, and tests can check where things landed).
#[derive(Clone, Debug)]
pub struct Figure {
    pub image: Pixmap,
    pub panels: Vec<Projection>,
}
