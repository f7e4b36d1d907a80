//! Several frames of one stroke side by side at a common scale (the paper's Figure 15).

use glam::Vec2;
use tiny_skia::{PixmapPaint, Transform};

use super::Figure;
use crate::camera::{Aabb, Camera, Projection};
use crate::colour::Rgba;
use crate::error::{check_non_negative, RenderError};
use crate::font::{self, Align};
use crate::frame::{Circle, Frame, LineStyle, Segment, Trail};
use crate::raster;
use crate::render::render;
use crate::style::{Overlay, RenderStyle};

/// How to lay out a row (or grid) of panels. Every panel uses the same camera, fitted to the
/// bodies of all frames (or everything, for frames without bodies), so motion between panels
/// is at one scale.
#[derive(Clone, Debug)]
pub struct PanelFigure {
    /// Size of each panel, px. Default: 400 x 400.
    pub panel_px: (u32, u32),
    /// Panels per row. Default: 4 (the paper's four quarters in a row).
    pub columns: u32,
    /// Gap between panels and around the edge, px. Default: 8.
    pub gap_px: u32,
    /// Space around the fitted geometry, m. Default: 0.3.
    pub margin_m: f32,
    /// Style of every panel. Default: white background, particles light grey, a scale bar,
    /// no time label.
    pub style: RenderStyle,
    /// Labels drawn at each panel's top-left ("1", "2", ... when `None`). Default: `None`.
    pub labels: Option<Vec<String>>,
    /// Colour behind and between panels. Default: white.
    pub background: Rgba,
}

impl Default for PanelFigure {
    fn default() -> Self {
        let style = RenderStyle {
            colouring: crate::style::ParticleColouring::Uniform(Rgba::rgb(200, 200, 210)),
            overlay: Overlay {
                time_label: false,
                ..RenderStyle::white().overlay
            },
            ..RenderStyle::white()
        };
        PanelFigure {
            panel_px: (400, 400),
            columns: 4,
            gap_px: 8,
            margin_m: 0.3,
            style,
            labels: None,
            background: Rgba::WHITE,
        }
    }
}

impl PanelFigure {
    /// Draw `frames` (typically the four quarters of a stroke) into one image; the figure's
    /// panel projections map metres to pixels of the combined image, one per frame.
    pub fn draw(&self, frames: &[Frame]) -> Result<Figure, RenderError> {
        if frames.is_empty() {
            return Err(RenderError::invalid(
                "frames.len()",
                0.0,
                "need at least one frame",
            ));
        }
        if self.columns == 0 {
            return Err(RenderError::invalid("columns", 0.0, "must be >= 1"));
        }
        check_non_negative("margin_m", self.margin_m)?;
        let mut b = Aabb::EMPTY;
        for f in frames {
            if let Some(fb) = f.body_bounds().or_else(|| f.bounds()) {
                b = b.union(fb);
            }
        }
        if b.is_empty() {
            b = Aabb::new(Vec2::splat(-1.0), Vec2::splat(1.0));
        }
        let camera = Camera::fit(b, self.margin_m, self.panel_px)?;
        let n = frames.len() as u32;
        let cols = self.columns.min(n);
        let rows = n.div_ceil(cols);
        let (pw, ph) = self.panel_px;
        let g = self.gap_px;
        let w = cols * pw + (cols + 1) * g;
        let h = rows * ph + (rows + 1) * g;
        let mut img = raster::canvas(w, h, self.background)?;
        let mut panels = Vec::with_capacity(frames.len());
        let text_colour = self.style.overlay.colour;
        let s = self.style.overlay.text_scale;
        for (i, f) in frames.iter().enumerate() {
            let (c, r) = (i as u32 % cols, i as u32 / cols);
            let (x0, y0) = (g + c * (pw + g), g + r * (ph + g));
            let mut panel = render(f, &camera, &self.style)?;
            let label = match &self.labels {
                Some(l) => l.get(i).cloned().unwrap_or_default(),
                None => format!("{}", i + 1),
            };
            let pad = 4.0 * s as f32;
            font::draw_text(&mut panel, &label, pad, pad, Align::Left, s, text_colour);
            // A thin frame makes panels on a same-colour background distinct.
            let edge = Rgba::rgb(160, 160, 160);
            raster::rect(&mut panel, 0.0, 0.0, pw as f32, 1.0, edge);
            raster::rect(&mut panel, 0.0, ph as f32 - 1.0, pw as f32, 1.0, edge);
            raster::rect(&mut panel, 0.0, 0.0, 1.0, ph as f32, edge);
            raster::rect(&mut panel, pw as f32 - 1.0, 0.0, 1.0, ph as f32, edge);
            img.draw_pixmap(
                x0 as i32,
                y0 as i32,
                panel.as_ref(),
                &PixmapPaint::default(),
                Transform::identity(),
                None,
            );
            let p = camera.projection();
            panels.push(Projection {
                pixel_center: p.pixel_center + Vec2::new(x0 as f32, y0 as f32),
                ..p
            });
        }
        Ok(Figure { image: img, panels })
    }
}

/// Colours and widths of a [`stance_frame`].
#[derive(Clone, Debug)]
pub struct StanceStyle {
    /// Triangle edges at start (dashed) and end (solid). Default: black.
    pub edges: Rgba,
    /// Apex tracks (dotted). Default: grey (110, 110, 110).
    pub tracks: Rgba,
    /// Centroid-to-front-apex line (bold). Default: dark red (170, 20, 20).
    pub heading: Rgba,
    /// Edge width, px; the heading line is twice this. Default: 1.5.
    pub width_px: f32,
}

impl Default for StanceStyle {
    fn default() -> Self {
        StanceStyle {
            edges: Rgba::BLACK,
            tracks: Rgba::rgb(110, 110, 110),
            heading: Rgba::rgb(170, 20, 20),
            width_px: 1.5,
        }
    }
}

/// One Fig. 15 panel from plain geometry: the triangle at the quarter's start `start`
/// (dashed) and end `end` (solid), each apex's track during the quarter (dotted), and a bold
/// line from the end stance's centroid to its front apex (`end[0]`). Apices in m, front first.
pub fn stance_frame(
    start: [Vec2; 3],
    end: [Vec2; 3],
    apex_tracks: &[Vec<Vec2>],
    style: &StanceStyle,
) -> Frame {
    let mut f = Frame::default();
    for t in apex_tracks {
        f.trails.push(Trail {
            points: t.clone(),
            colour: style.tracks,
            width_px: style.width_px,
            style: LineStyle::Dotted,
        });
    }
    for (stance, line) in [(start, LineStyle::Dashed), (end, LineStyle::Solid)] {
        for (i, j) in [(0, 1), (1, 2), (2, 0)] {
            f.segments.push(Segment {
                a: stance[i],
                b: stance[j],
                colour: style.edges,
                width_px: style.width_px,
                style: line,
            });
        }
    }
    let centroid = (end[0] + end[1] + end[2]) / 3.0;
    f.segments.push(Segment {
        a: centroid,
        b: end[0],
        colour: style.heading,
        width_px: 2.0 * style.width_px,
        style: LineStyle::Solid,
    });
    f.circles.push(Circle {
        center: centroid,
        radius: 0.03,
        fill: style.heading,
        stroke: None,
    });
    f
}
