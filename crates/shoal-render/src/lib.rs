//! Headless rendering for shoal: draws a neutral description of a world state ([`Frame`]) into
//! an image with no GPU or window, writes PNG files, streaming animated GIFs and (through an
//! external ffmpeg) MP4 videos, and makes the paper's figures from plain data.
//!
//! This crate knows nothing of the physics crates and they know nothing of it: a simulation
//! fills a [`Frame`] (positions in metres, colours), and this crate draws it.
//!
//! World coordinates are metres with +y up; image coordinates are pixels with +y down.
//!
//! ```
//! use glam::Vec2;
//! use shoal_render::{render, Camera, Frame, ParticleLayer, RenderStyle};
//! let frame = Frame {
//!     particles: ParticleLayer {
//!         positions: vec![Vec2::new(0.0, 0.0), Vec2::new(0.5, 0.0)],
//!         velocities: vec![Vec2::ZERO, Vec2::new(0.4, 0.0)],
//!         radius: 0.05,
//!         ..ParticleLayer::default()
//!     },
//!     ..Frame::default()
//! };
//! let camera = Camera::new(Vec2::ZERO, 2.0, (200, 200)).unwrap();
//! let image = render(&frame, &camera, &RenderStyle::default()).unwrap();
//! assert_eq!(image.width(), 200);
//! ```

mod camera;
mod colour;
mod error;
pub mod figures;
pub mod font;
mod frame;
mod indexed;
mod output;
mod raster;
mod render;
pub mod ticks;

pub use camera::{Aabb, Camera, Projection};
pub use colour::{categorical, ColourLut, ColourMap, Rgba};
pub use error::RenderError;
pub use frame::{Circle, Frame, LineStyle, ParticleLayer, Polygon, Segment, Trail};
pub use indexed::save_png_indexed;
pub use output::{
    encode_mp4_with_ffmpeg, encode_mp4_with_ffmpeg_on_path, frame_path, save_png, GifWriter,
    PngSequence,
};
pub use raster::pixel;
pub use render::render;
pub use style::{Overlay, ParticleColouring, RenderStyle};
/// The image type returned by every drawing function.
pub use tiny_skia::Pixmap;

mod style;
