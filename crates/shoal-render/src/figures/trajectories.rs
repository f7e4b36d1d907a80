//! Trajectories of many runs on one plot (the paper's Figures 10-13).

use glam::Vec2;

use super::plot::{axis_margins, pad, PlotArea};
use super::Figure;
use crate::camera::Aabb;
use crate::colour::{categorical, Rgba};
use crate::error::{check_non_negative, check_positive, RenderError};
use crate::font::{self, Align};
use crate::frame::LineStyle;
use crate::raster;

/// One run's path, in time order, m.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Run {
    pub points: Vec<Vec2>,
    /// `None`: the figure picks a distinct colour by the run's index.
    pub colour: Option<Rgba>,
}

impl From<Vec<Vec2>> for Run {
    fn from(points: Vec<Vec2>) -> Self {
        Run {
            points,
            colour: None,
        }
    }
}

/// How to draw a trajectory plot: white background, equal-scale axes in metres, one coloured
/// path per run with a dot at its start, and the gradient source as an open circle with a
/// centre dot (the paper marks it with a small open circle).
#[derive(Clone, Debug)]
pub struct TrajectoryFigure {
    /// Image size, px. Default: 900 x 900.
    pub pixels: (u32, u32),
    /// Title above the plot. Default: none.
    pub title: Option<String>,
    /// Gradient source, m. Default: the origin, as in the paper's figures.
    pub source: Option<Vec2>,
    /// World box shown. Default `None`: all paths and the source, padded by 5%.
    pub bounds: Option<Aabb>,
    /// Path width, px. Default: 1.5.
    pub line_width_px: f32,
    /// Start dot radius, px. Default: 3.5.
    pub start_marker_px: f32,
    /// Source circle radius, px. Default: 7.
    pub source_marker_px: f32,
    /// Source marker colour. Default: black.
    pub source_colour: Rgba,
    /// Default: white.
    pub background: Rgba,
    /// Axes, ticks and text. Default: black.
    pub axis_colour: Rgba,
    /// Light grid lines at the ticks. Default: `Some((225, 225, 225))`.
    pub grid: Option<Rgba>,
    /// Built-in font magnification. Default: 2.
    pub text_scale: u32,
}

impl Default for TrajectoryFigure {
    fn default() -> Self {
        TrajectoryFigure {
            pixels: (900, 900),
            title: None,
            source: Some(Vec2::ZERO),
            bounds: None,
            line_width_px: 1.5,
            start_marker_px: 3.5,
            source_marker_px: 7.0,
            source_colour: Rgba::BLACK,
            background: Rgba::WHITE,
            axis_colour: Rgba::BLACK,
            grid: Some(Rgba::rgb(225, 225, 225)),
            text_scale: 2,
        }
    }
}

impl TrajectoryFigure {
    /// Draw `runs`; the returned figure's single panel projection maps metres to its pixels.
    pub fn draw(&self, runs: &[Run]) -> Result<Figure, RenderError> {
        check_positive("line_width_px", self.line_width_px)?;
        check_non_negative("start_marker_px", self.start_marker_px)?;
        check_non_negative("source_marker_px", self.source_marker_px)?;
        if self.text_scale == 0 {
            return Err(RenderError::invalid("text_scale", 0.0, "must be >= 1"));
        }
        let data = match self.bounds {
            Some(b) if !b.is_empty() => b,
            Some(b) => {
                return Err(RenderError::InvalidParameter {
                    field: "bounds",
                    value: format!("{b:?}"),
                    reason: "must be a non-empty box",
                })
            }
            None => {
                let mut b = Aabb::EMPTY;
                for r in runs {
                    r.points.iter().for_each(|&p| b.add_point(p));
                }
                if let Some(s) = self.source {
                    b.add_point(s);
                }
                if b.is_empty() {
                    b = Aabb::new(Vec2::splat(-1.0), Vec2::splat(1.0));
                }
                pad(b, 0.05)
            }
        };
        let margins = axis_margins(self.text_scale, 0.0, self.title.is_some());
        let area = PlotArea::fit(data, self.pixels, margins)?;
        let mut img = raster::canvas(self.pixels.0, self.pixels.1, self.background)?;
        if let Some(g) = self.grid {
            area.draw_grid(&mut img, g);
        }

        let palette = categorical(runs.len());
        let mut pts = Vec::new();
        for (run, &auto) in runs.iter().zip(&palette) {
            pts.clear();
            pts.extend(run.points.iter().map(|&p| area.proj.to_pixel(p)));
            let c = run.colour.unwrap_or(auto);
            raster::polyline(
                &mut img,
                &pts,
                c,
                self.line_width_px,
                LineStyle::Solid,
                true,
            );
        }
        // Start dots on top of every path, so no later path hides where a run began.
        for (run, &auto) in runs.iter().zip(&palette) {
            if let Some(&p0) = run.points.iter().find(|p| p.is_finite()) {
                let c = run.colour.unwrap_or(auto);
                let outline = Some((self.axis_colour, 1.0));
                raster::circle(
                    &mut img,
                    area.proj.to_pixel(p0),
                    self.start_marker_px,
                    Some(c),
                    outline,
                    true,
                );
            }
        }
        if let Some(s) = self.source {
            let q = area.proj.to_pixel(s);
            let r = self.source_marker_px;
            let c = self.source_colour;
            raster::circle(&mut img, q, r, None, Some((c, (r * 0.3).max(1.5))), true);
            raster::circle(&mut img, q, (r * 0.3).max(1.5), Some(c), None, true);
        }
        area.clear_margins(&mut img, self.background);
        area.draw_axes(&mut img, self.axis_colour, self.text_scale);
        if let Some(t) = &self.title {
            let y = 4.0 * self.text_scale as f32;
            let x = self.pixels.0 as f32 * 0.5;
            font::draw_text(
                &mut img,
                t,
                x,
                y,
                Align::Center,
                self.text_scale,
                self.axis_colour,
            );
        }
        Ok(Figure {
            image: img,
            panels: vec![area.proj],
        })
    }
}
