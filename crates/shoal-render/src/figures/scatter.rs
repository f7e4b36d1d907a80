//! A labelled scatter plot with independent axes (the x axis optionally logarithmic), with some
//! points joined and marked: cost against error with its Pareto front, and the like.

use glam::Vec2;
use tiny_skia::Pixmap;

use super::axes::{self, PlotBox};
use crate::colour::Rgba;
use crate::error::{check_positive, RenderError};
use crate::font::{self, Align};
use crate::frame::LineStyle;
use crate::raster;

/// One point: its coordinates, a short label drawn beside it, and whether it is marked
/// (filled in the mark colour and joined to the other marked points in order of x).
#[derive(Clone, Debug, PartialEq)]
pub struct ScatterPoint {
    pub x: f64,
    pub y: f64,
    pub label: String,
    pub marked: bool,
}

/// How to draw a scatter plot: white background, black axes, the y axis from 0, points as
/// open circles, marked points filled and joined by a line.
#[derive(Clone, Debug)]
pub struct ScatterFigure {
    /// Image size, px. Default: 600 x 520.
    pub pixels: (u32, u32),
    /// Title above the plot. Default: none.
    pub title: Option<String>,
    /// Title of the x axis. Default: "".
    pub x_label: String,
    /// Decades on the x axis (x must then be > 0; smaller values sit at 1e-6). Default: true.
    pub log_x: bool,
    /// Point radius, px. Default: 5.
    pub point_px: f32,
    /// Colour of unmarked points. Default: (40, 70, 160).
    pub point_colour: Rgba,
    /// Colour of marked points and the line joining them. Default: (200, 30, 30).
    pub mark_colour: Rgba,
    /// Default: white.
    pub background: Rgba,
    /// Axes, ticks and text. Default: black.
    pub axis_colour: Rgba,
    /// Grid lines at the x ticks. Default: `Some((200, 200, 200))`.
    pub grid: Option<Rgba>,
    /// Built-in font magnification of titles (labels and ticks use 1). Default: 2.
    pub text_scale: u32,
}

impl Default for ScatterFigure {
    fn default() -> Self {
        ScatterFigure {
            pixels: (600, 520),
            title: None,
            x_label: String::new(),
            log_x: true,
            point_px: 5.0,
            point_colour: Rgba::rgb(40, 70, 160),
            mark_colour: Rgba::rgb(200, 30, 30),
            background: Rgba::WHITE,
            axis_colour: Rgba::BLACK,
            grid: Some(Rgba::rgb(200, 200, 200)),
            text_scale: 2,
        }
    }
}

impl ScatterFigure {
    /// Draws `points` (non-finite ones are left out; with none left the plot says "no data").
    pub fn draw(&self, points: &[ScatterPoint]) -> Result<Pixmap, RenderError> {
        check_positive("point_px", self.point_px)?;
        if self.text_scale == 0 {
            return Err(RenderError::invalid("text_scale", 0.0, "must be >= 1"));
        }
        let (w, h) = (self.pixels.0 as f32, self.pixels.1 as f32);
        let s = self.text_scale as f32;
        let th = font::text_height(self.text_scale) as f32;
        let (left, right, top, bottom) =
            (35.0 * s, w - 10.0 * s, 2.0 * th + 10.0, h - 2.5 * th - 10.0);
        if right - left < 10.0 || bottom - top < 10.0 {
            return Err(RenderError::InvalidParameter {
                field: "pixels",
                value: format!("{}x{}", self.pixels.0, self.pixels.1),
                reason: "too small for the plot's margins (need 10 px of plot each way)",
            });
        }
        let mut img = raster::canvas(self.pixels.0, self.pixels.1, self.background)?;
        let ink = self.axis_colour;
        if let Some(t) = &self.title {
            font::draw_text(
                &mut img,
                t,
                (left + right) / 2.0,
                5.0,
                Align::Center,
                self.text_scale,
                ink,
            );
        }
        font::draw_text(
            &mut img,
            &self.x_label,
            (left + right) / 2.0,
            h - th - 5.0,
            Align::Center,
            self.text_scale,
            ink,
        );
        let axes = [
            Vec2::new(left, top),
            Vec2::new(left, bottom),
            Vec2::new(right, bottom),
        ];
        raster::polyline(&mut img, &axes, ink, 2.0, LineStyle::Solid, false);
        let x_of = |x: f64| if self.log_x { x.max(1e-6).log10() } else { x };
        let pts: Vec<(usize, f64, f64)> = points
            .iter()
            .enumerate()
            .map(|(i, p)| (i, x_of(p.x), p.y))
            .filter(|&(_, x, y)| x.is_finite() && y.is_finite())
            .collect();
        if pts.is_empty() {
            let mid = Vec2::new(left + right, top + bottom) / 2.0;
            font::draw_text(
                &mut img,
                "no data",
                mid.x,
                mid.y,
                Align::Center,
                self.text_scale,
                ink,
            );
            return Ok(img);
        }
        let (xmin, xmax) = pts
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.1), b.max(p.1)));
        let (lo, hi) = if self.log_x {
            (xmin.floor(), xmax.ceil().max(xmin.floor() + 1.0))
        } else {
            let pad = 0.05 * (xmax - xmin).max(1e-9);
            (xmin - pad, xmax + pad)
        };
        let ymax = pts.iter().map(|p| p.2).fold(0.0, f64::max).max(1e-9) * 1.1;
        let px = |x: f64| left + ((x - lo) / (hi - lo)) as f32 * (right - left);
        let py = |y: f64| bottom - (y / ymax) as f32 * (bottom - top);
        // x ticks: decades, or round steps.
        let xticks: Vec<(f64, String)> = if self.log_x {
            (lo as i32..=hi as i32)
                .map(|d| (d as f64, format!("1e{d}")))
                .collect()
        } else {
            axes::linear_ticks(lo, hi, 6)
        };
        let b = PlotBox {
            left,
            right,
            top,
            bottom,
        };
        axes::x_ticks(&mut img, b, &xticks, px, self.grid, ink);
        axes::y_ticks(&mut img, b, (0.0, ymax), 4, py, ink);
        let mut marked: Vec<&(usize, f64, f64)> =
            pts.iter().filter(|p| points[p.0].marked).collect();
        marked.sort_by(|a, b| a.1.total_cmp(&b.1));
        let line: Vec<Vec2> = marked.iter().map(|p| Vec2::new(px(p.1), py(p.2))).collect();
        raster::polyline(
            &mut img,
            &line,
            self.mark_colour,
            2.0,
            LineStyle::Solid,
            true,
        );
        for &(i, x, y) in &pts {
            let c = Vec2::new(px(x), py(y));
            let p = &points[i];
            if p.marked {
                raster::circle(
                    &mut img,
                    c,
                    self.point_px,
                    Some(self.mark_colour),
                    None,
                    true,
                );
            } else {
                let outline = Some((self.point_colour, 2.0));
                raster::circle(&mut img, c, self.point_px - 1.0, None, outline, true);
            }
            let at = c + Vec2::new(self.point_px + 2.0, -self.point_px - 7.0);
            font::draw_text(&mut img, &p.label, at.x, at.y, Align::Left, 1, ink);
        }
        Ok(img)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::raster::pixel;

    fn point(x: f64, y: f64, marked: bool) -> ScatterPoint {
        ScatterPoint {
            x,
            y,
            label: String::new(),
            marked,
        }
    }

    #[test]
    fn marked_points_are_filled_where_their_values_put_them() {
        let fig = ScatterFigure {
            title: Some("t".into()),
            grid: None,
            ..ScatterFigure::default()
        };
        // Decades 0.1 .. 10 on x; y from 0 to 1.1 * 2.
        let img = fig
            .draw(&[
                point(0.1, 0.0, false),
                point(1.0, 2.0, true),
                point(10.0, 1.0, false),
            ])
            .unwrap();
        let (w, h) = (600.0f32, 520.0f32);
        let th = font::text_height(2) as f32;
        let (left, right, top, bottom) = (70.0, w - 20.0, 2.0 * th + 10.0, h - 2.5 * th - 10.0);
        // x = 1 is half-way along the decades; y = 2 is 2 / 2.2 of the way up.
        let cx = left + 0.5 * (right - left);
        let cy = bottom - (2.0 / 2.2) * (bottom - top);
        assert_eq!(
            pixel(&img, cx as u32, cy as u32),
            Some(Rgba::rgb(200, 30, 30))
        );
        // An unmarked point is an open circle: its centre stays background.
        let ux = left + (right - left);
        let uy = bottom - (1.0 / 2.2) * (bottom - top);
        assert_eq!(pixel(&img, (ux - 1.0) as u32, uy as u32), Some(Rgba::WHITE));
    }

    #[test]
    fn no_finite_points_still_draws_and_bad_sizes_are_refused() {
        let fig = ScatterFigure::default();
        assert!(fig.draw(&[point(f64::NAN, 1.0, true)]).is_ok());
        let tiny = ScatterFigure {
            pixels: (40, 40),
            ..ScatterFigure::default()
        };
        assert!(tiny.draw(&[]).is_err());
    }
}
