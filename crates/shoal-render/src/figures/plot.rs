//! A plot area with equal-scale axes in metres: layout, frame, ticks and labels.

use glam::Vec2;
use tiny_skia::Pixmap;

use crate::camera::{Aabb, Projection};
use crate::colour::Rgba;
use crate::error::RenderError;
use crate::font::{self, Align};
use crate::raster;
use crate::ticks;

/// Space around the plot box, px, at text scale 1 (multiplied by the text scale).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Margins {
    pub left: f32,
    pub right: f32,
    pub top: f32,
    pub bottom: f32,
}

/// Where data lands in an image: the projection, and the plot box it fills, px.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PlotArea {
    pub proj: Projection,
    pub data: Aabb,
    /// Top-left and bottom-right pixel corners of the plot box.
    pub px_min: Vec2,
    pub px_max: Vec2,
}

impl PlotArea {
    /// Fit `data` (already padded) into a `pixels` image minus `margins`, equal scale on both
    /// axes, centred in the free space; the box shrinks to the data's aspect ratio.
    pub fn fit(data: Aabb, pixels: (u32, u32), margins: Margins) -> Result<Self, RenderError> {
        let free_w = pixels.0 as f32 - margins.left - margins.right;
        let free_h = pixels.1 as f32 - margins.top - margins.bottom;
        if free_w < 10.0 || free_h < 10.0 {
            return Err(RenderError::InvalidParameter {
                field: "pixels",
                value: format!("{}x{}", pixels.0, pixels.1),
                reason: "too small for the plot's margins (need 10 px of plot each way)",
            });
        }
        let size = data.size().max(Vec2::splat(1e-6));
        let ppm = (free_w / size.x).min(free_h / size.y);
        let centre_px = Vec2::new(margins.left + free_w * 0.5, margins.top + free_h * 0.5);
        let proj = Projection {
            world_center: data.center(),
            pixel_center: centre_px,
            pixels_per_metre: ppm,
        };
        let half = size * ppm * 0.5;
        Ok(PlotArea {
            proj,
            data,
            px_min: centre_px - half,
            px_max: centre_px + half,
        })
    }

    /// Tick step and tick positions on x and y (one step for both: the scale is equal).
    fn ticks(&self) -> (f32, Vec<f32>, Vec<f32>) {
        let step = ticks::nice_step(self.data.size().max_element(), 6);
        let xs = ticks::ticks(self.data.min.x, self.data.max.x, step);
        let ys = ticks::ticks(self.data.min.y, self.data.max.y, step);
        (step, xs, ys)
    }

    /// One-pixel grid lines at the ticks, inside the plot box.
    pub fn draw_grid(&self, pixmap: &mut Pixmap, colour: Rgba) {
        let (_, xs, ys) = self.ticks();
        let (a, b) = (self.px_min, self.px_max);
        for &x in &xs {
            let px = self.proj.to_pixel(Vec2::new(x, 0.0)).x;
            raster::rect(pixmap, px.round() - 0.5, a.y, 1.0, b.y - a.y, colour);
        }
        for &y in &ys {
            let py = self.proj.to_pixel(Vec2::new(0.0, y)).y;
            raster::rect(pixmap, a.x, py.round() - 0.5, b.x - a.x, 1.0, colour);
        }
    }

    /// Repaint everything outside the plot box: a cheap clip for data drawn beyond the
    /// shown bounds, done before the axes and labels go on.
    pub fn clear_margins(&self, pixmap: &mut Pixmap, background: Rgba) {
        let (w, h) = (pixmap.width() as f32, pixmap.height() as f32);
        let (a, b) = (self.px_min, self.px_max);
        raster::rect(pixmap, 0.0, 0.0, w, a.y, background);
        raster::rect(pixmap, 0.0, b.y, w, h - b.y, background);
        raster::rect(pixmap, 0.0, a.y, a.x, b.y - a.y, background);
        raster::rect(pixmap, b.x, a.y, w - b.x, b.y - a.y, background);
    }

    /// Box outline, ticks every round step on both axes, tick labels, and axis titles
    /// "x (m)" / "y (m)".
    pub fn draw_axes(&self, pixmap: &mut Pixmap, colour: Rgba, scale: u32) {
        let s = scale as f32;
        let tick_len = 4.0 * s;
        let (step, xs, ys) = self.ticks();
        let (a, b) = (self.px_min, self.px_max);
        let lw = s.max(1.0);
        raster::rect(pixmap, a.x - lw, a.y - lw, b.x - a.x + 2.0 * lw, lw, colour);
        raster::rect(pixmap, a.x - lw, b.y, b.x - a.x + 2.0 * lw, lw, colour);
        raster::rect(pixmap, a.x - lw, a.y, lw, b.y - a.y, colour);
        raster::rect(pixmap, b.x, a.y, lw, b.y - a.y, colour);
        let th = font::text_height(scale) as f32;
        for &x in &xs {
            let px = self.proj.to_pixel(Vec2::new(x, 0.0)).x;
            raster::rect(pixmap, px - lw * 0.5, b.y + lw, lw, tick_len, colour);
            let label = ticks::label(x, step);
            font::draw_text(
                pixmap,
                &label,
                px,
                b.y + lw + tick_len + 2.0 * s,
                Align::Center,
                scale,
                colour,
            );
        }
        for &y in &ys {
            let py = self.proj.to_pixel(Vec2::new(0.0, y)).y;
            raster::rect(
                pixmap,
                a.x - lw - tick_len,
                py - lw * 0.5,
                tick_len,
                lw,
                colour,
            );
            let label = ticks::label(y, step);
            font::draw_text(
                pixmap,
                &label,
                a.x - lw - tick_len - 2.0 * s,
                py - th * 0.5,
                Align::Right,
                scale,
                colour,
            );
        }
        let xt_y = b.y + lw + tick_len + th + 6.0 * s;
        font::draw_text(
            pixmap,
            "x (m)",
            (a.x + b.x) * 0.5,
            xt_y,
            Align::Center,
            scale,
            colour,
        );
        font::draw_text(
            pixmap,
            "y (m)",
            a.x,
            a.y - th - 4.0 * s,
            Align::Center,
            scale,
            colour,
        );
    }
}

/// Margins that hold tick labels of up to six characters and the axis titles.
pub(crate) fn axis_margins(scale: u32, right_extra: f32, title: bool) -> Margins {
    let s = scale as f32;
    let th = font::text_height(scale) as f32;
    Margins {
        left: font::text_width("-00.00", scale) as f32 + 12.0 * s,
        right: 10.0 * s + right_extra,
        top: th * if title { 3.0 } else { 1.5 } + 8.0 * s,
        bottom: 2.0 * th + 16.0 * s,
    }
}

/// Pad `b` by `frac` of its larger side on every side (so paths do not touch the frame).
pub(crate) fn pad(b: Aabb, frac: f32) -> Aabb {
    let m = b.size().max_element().max(1e-3) * frac;
    Aabb::new(b.min - Vec2::splat(m), b.max + Vec2::splat(m))
}
