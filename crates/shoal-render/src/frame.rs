//! A neutral description of one world state: what to draw, in world units (metres).
//!
//! The physics crates fill a [`Frame`] from their own types (or a caller does); this crate
//! never sees a body, joint or particle system.

use glam::Vec2;
use serde::{Deserialize, Serialize};

use crate::camera::Aabb;
use crate::colour::Rgba;

/// How a line is drawn along its length.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub enum LineStyle {
    #[default]
    Solid,
    /// Dashes of about four line widths with equal gaps (the paper's Fig. 15 start stance).
    Dashed,
    /// Dots about one line width apart (the paper's Fig. 15 apex tracks).
    Dotted,
}

/// The fluid particles, as flat parallel arrays.
///
/// `velocities`, `groups` and `tags` may be empty when the chosen colouring does not need
/// them; when present they must have one entry per position.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ParticleLayer {
    /// Particle centres, m.
    pub positions: Vec<Vec2>,
    /// Particle velocities, m/s (for [`crate::ParticleColouring::BySpeed`]).
    pub velocities: Vec<Vec2>,
    /// Particle group index (for [`crate::ParticleColouring::ByGroup`]).
    pub groups: Vec<u32>,
    /// Free tag, e.g. the injection band counter (for [`crate::ParticleColouring::ByTag`]).
    pub tags: Vec<u32>,
    /// Drawn disc radius, m (liquidfun's particle radius).
    pub radius: f32,
}

/// A filled polygon (a scale, a body, a wall block).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Polygon {
    /// Vertices in order (either winding), m.
    pub vertices: Vec<Vec2>,
    pub fill: Rgba,
    /// Outline colour; drawn `RenderStyle::polygon_stroke_px` wide.
    pub stroke: Option<Rgba>,
}

/// A filled circle (a node, a wheel).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Circle {
    /// Centre, m.
    pub center: Vec2,
    /// Radius, m.
    pub radius: f32,
    pub fill: Rgba,
    pub stroke: Option<Rgba>,
}

/// A straight line (a joint, a wall edge).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    /// End points, m.
    pub a: Vec2,
    pub b: Vec2,
    pub colour: Rgba,
    /// Line width in pixels (independent of zoom, so joints stay visible).
    pub width_px: f32,
    pub style: LineStyle,
}

/// A polyline through past positions (centre of mass, front node).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Trail {
    /// Points in time order, m.
    pub points: Vec<Vec2>,
    pub colour: Rgba,
    /// Line width in pixels.
    pub width_px: f32,
    pub style: LineStyle,
}

/// One world state to draw. World units are metres, +y up.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    pub particles: ParticleLayer,
    /// Drawn in order, after particles.
    pub polygons: Vec<Polygon>,
    /// Drawn after polygons.
    pub circles: Vec<Circle>,
    /// Drawn after circles.
    pub segments: Vec<Segment>,
    /// Drawn first, under everything but the background.
    pub trails: Vec<Trail>,
    /// Chemical-gradient source, m: the background brightens towards it and a marker is drawn.
    pub source: Option<Vec2>,
    /// Simulated time, s (shown by the time label).
    pub time: f32,
}

impl Frame {
    /// Bounds of everything drawable (particles with their radius, shapes, trails, source);
    /// `None` for an empty frame. Non-finite coordinates are ignored.
    pub fn bounds(&self) -> Option<Aabb> {
        let mut b = Aabb::EMPTY;
        let r = self.particles.radius.max(0.0);
        for &p in &self.particles.positions {
            b.add_disc(p, r);
        }
        for poly in &self.polygons {
            for &v in &poly.vertices {
                b.add_point(v);
            }
        }
        for c in &self.circles {
            b.add_disc(c.center, c.radius.max(0.0));
        }
        for s in &self.segments {
            b.add_point(s.a);
            b.add_point(s.b);
        }
        for t in &self.trails {
            for &p in &t.points {
                b.add_point(p);
            }
        }
        if let Some(s) = self.source {
            b.add_point(s);
        }
        b.non_empty()
    }

    /// Bounds of the bodies only (polygons, circles, segments), ignoring fluid and trails:
    /// what a camera following a swimmer should frame.
    pub fn body_bounds(&self) -> Option<Aabb> {
        let mut b = Aabb::EMPTY;
        for poly in &self.polygons {
            for &v in &poly.vertices {
                b.add_point(v);
            }
        }
        for c in &self.circles {
            b.add_disc(c.center, c.radius.max(0.0));
        }
        for s in &self.segments {
            b.add_point(s.a);
            b.add_point(s.b);
        }
        b.non_empty()
    }
}
