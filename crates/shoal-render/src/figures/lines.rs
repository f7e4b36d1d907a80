//! A line plot of a few named series over a shared x axis (fitness over generations and the
//! like), with a key; the y range is the data's, negative values included.

use glam::Vec2;
use tiny_skia::Pixmap;

use super::axes::{self, PlotBox};
use super::legend::legend;
use crate::colour::Rgba;
use crate::error::RenderError;
use crate::font::{self, Align};
use crate::frame::LineStyle;
use crate::raster;

/// One series: its name in the key, its colour, and its points in order of drawing.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    pub label: String,
    pub colour: Rgba,
    pub points: Vec<(f64, f64)>,
}

/// How to draw a line plot: white background, black axes, linear axes fitted to the data.
#[derive(Clone, Debug)]
pub struct LineFigure {
    /// Image size, px. Default: 640 x 420.
    pub pixels: (u32, u32),
    /// Title above the plot. Default: none.
    pub title: Option<String>,
    /// Title of the x axis. Default: "".
    pub x_label: String,
    /// Default: white.
    pub background: Rgba,
    /// Axes, ticks and text. Default: black.
    pub axis_colour: Rgba,
    /// Grid lines at the x ticks. Default: `Some((220, 220, 220))`.
    pub grid: Option<Rgba>,
    /// Built-in font magnification of titles (ticks use 1). Default: 2.
    pub text_scale: u32,
}

impl Default for LineFigure {
    fn default() -> Self {
        LineFigure {
            pixels: (640, 420),
            title: None,
            x_label: String::new(),
            background: Rgba::WHITE,
            axis_colour: Rgba::BLACK,
            grid: Some(Rgba::rgb(220, 220, 220)),
            text_scale: 2,
        }
    }
}

impl LineFigure {
    /// Draws `series` (non-finite points are left out; with none left the plot says
    /// "no data").
    pub fn draw(&self, series: &[Series]) -> Result<Pixmap, RenderError> {
        if self.text_scale == 0 {
            return Err(RenderError::invalid("text_scale", 0.0, "must be >= 1"));
        }
        let (w, h) = (self.pixels.0 as f32, self.pixels.1 as f32);
        let s = self.text_scale as f32;
        let th = font::text_height(self.text_scale) as f32;
        let b = PlotBox {
            left: 40.0 * s,
            right: w - 10.0 * s,
            top: 2.0 * th + 10.0,
            bottom: h - 2.5 * th - 10.0,
        };
        if b.right - b.left < 10.0 || b.bottom - b.top < 10.0 {
            return Err(RenderError::InvalidParameter {
                field: "pixels",
                value: format!("{}x{}", self.pixels.0, self.pixels.1),
                reason: "too small for the plot's margins (need 10 px of plot each way)",
            });
        }
        let mut img = raster::canvas(self.pixels.0, self.pixels.1, self.background)?;
        let ink = self.axis_colour;
        if let Some(t) = &self.title {
            let mid = (b.left + b.right) / 2.0;
            font::draw_text(&mut img, t, mid, 5.0, Align::Center, self.text_scale, ink);
        }
        let mid = (b.left + b.right) / 2.0;
        let (label_y, scale) = (h - th - 5.0, self.text_scale);
        font::draw_text(
            &mut img,
            &self.x_label,
            mid,
            label_y,
            Align::Center,
            scale,
            ink,
        );
        let frame = [
            Vec2::new(b.left, b.top),
            Vec2::new(b.left, b.bottom),
            Vec2::new(b.right, b.bottom),
        ];
        raster::polyline(&mut img, &frame, ink, 2.0, LineStyle::Solid, false);
        let finite = |&&(x, y): &&(f64, f64)| x.is_finite() && y.is_finite();
        let all: Vec<(f64, f64)> = series
            .iter()
            .flat_map(|s| s.points.iter().filter(finite).copied())
            .collect();
        if all.is_empty() {
            let at = Vec2::new(b.left + b.right, b.top + b.bottom) / 2.0;
            font::draw_text(&mut img, "no data", at.x, at.y, Align::Center, scale, ink);
            return Ok(img);
        }
        let range = |f: fn(&(f64, f64)) -> f64| {
            let (lo, hi) = all
                .iter()
                .map(f)
                .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
            let pad = 0.05 * (hi - lo).max(1e-9 * (1.0 + hi.abs()));
            (lo - pad, hi + pad)
        };
        let (x0, x1) = range(|p| p.0);
        let (y0, y1) = range(|p| p.1);
        let px = |x: f64| b.left + ((x - x0) / (x1 - x0)) as f32 * (b.right - b.left);
        let py = |y: f64| b.bottom - ((y - y0) / (y1 - y0)) as f32 * (b.bottom - b.top);
        let xticks = axes::linear_ticks(x0, x1, 6);
        axes::x_ticks(&mut img, b, &xticks, px, self.grid, ink);
        axes::y_ticks(&mut img, b, (y0, y1), 5, py, ink);
        for s in series {
            let line: Vec<Vec2> = s
                .points
                .iter()
                .filter(finite)
                .map(|&(x, y)| Vec2::new(px(x), py(y)))
                .collect();
            raster::polyline(&mut img, &line, s.colour, 2.0, LineStyle::Solid, true);
        }
        let key: Vec<(Rgba, &str)> = series
            .iter()
            .map(|s| (s.colour, s.label.as_str()))
            .collect();
        legend(&mut img, b.left + 10.0, b.top + 5.0, &key, ink, 1);
        Ok(img)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::raster::pixel;

    #[test]
    fn a_line_runs_where_its_values_put_it() {
        let red = Rgba::rgb(200, 30, 30);
        let fig = LineFigure {
            grid: None,
            ..LineFigure::default()
        };
        // A flat series at y = -1 from x = 0 to 10, and a second one setting the y range
        // to [-1, 1] (padded 5 % each way).
        let img = fig
            .draw(&[
                Series {
                    label: "flat".into(),
                    colour: red,
                    points: vec![(0.0, -1.0), (10.0, -1.0)],
                },
                Series {
                    label: "top".into(),
                    colour: Rgba::rgb(40, 70, 160),
                    points: vec![(0.0, 1.0), (f64::NAN, 0.0)],
                },
            ])
            .unwrap();
        let (w, h) = (640.0f32, 420.0f32);
        let th = font::text_height(2) as f32;
        let (left, right, top, bottom) = (80.0, w - 20.0, 2.0 * th + 10.0, h - 2.5 * th - 10.0);
        // y = -1 sits 0.1 / 2.2 of the way up from the bottom; x = 5 half-way across.
        let x = left + 0.5 * (right - left);
        let y = bottom - (0.1 / 2.2) * (bottom - top);
        // The line is 2 px wide and anti-aliased: fully red within a pixel of its centre.
        let rows = [y - 1.0, y, y + 1.0];
        assert!(
            rows.iter()
                .any(|&r| pixel(&img, x as u32, r.round() as u32) == Some(red)),
            "no red at ({x}, {y})"
        );
        // Nothing red a quarter of the way up.
        let y_off = bottom - 0.25 * (bottom - top);
        assert_ne!(pixel(&img, x as u32, y_off as u32), Some(red));
    }

    #[test]
    fn no_finite_points_still_draws_and_bad_sizes_are_refused() {
        let fig = LineFigure::default();
        let empty = Series {
            label: "x".into(),
            colour: Rgba::BLACK,
            points: vec![(f64::NAN, 1.0)],
        };
        assert!(fig.draw(&[empty]).is_ok());
        let tiny = LineFigure {
            pixels: (40, 40),
            ..LineFigure::default()
        };
        assert!(tiny.draw(&[]).is_err());
    }
}
