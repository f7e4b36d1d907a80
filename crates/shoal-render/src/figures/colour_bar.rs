//! A vertical colour bar with labelled ticks.

use tiny_skia::Pixmap;

use crate::colour::{ColourMap, Rgba};
use crate::font::{self, Align};
use crate::raster;
use crate::ticks;

/// Where and how to draw a colour bar.
#[derive(Clone, Debug)]
pub struct ColourBar {
    /// Top-left corner of the bar, px.
    pub x: f32,
    pub y: f32,
    /// Bar size, px.
    pub width: f32,
    pub height: f32,
    pub map: ColourMap,
    /// Value at the bar's top (bottom is 0), in the labelled unit.
    pub max: f32,
    /// Title above the bar, e.g. "m/s".
    pub title: String,
    pub text_colour: Rgba,
    pub text_scale: u32,
}

/// Horizontal room a colour bar of `width` px with its labels needs, px.
pub fn colour_bar_room(width: f32, text_scale: u32) -> f32 {
    width + font::text_width("0.000", text_scale) as f32 + 14.0 * text_scale as f32
}

impl ColourBar {
    /// Draw the bar (low values at the bottom) with ticks and labels to its right.
    pub fn draw(&self, pixmap: &mut Pixmap) {
        let rows = self.height.max(1.0).round() as u32;
        for r in 0..rows {
            // Row r from the top shows the value at its centre.
            let t = 1.0 - (r as f32 + 0.5) / rows as f32;
            raster::rect(
                pixmap,
                self.x,
                self.y + r as f32,
                self.width,
                1.0,
                self.map.sample(t),
            );
        }
        let s = self.text_scale as f32;
        let c = self.text_colour;
        let lw = s.max(1.0);
        let (x0, y0, w, h) = (self.x, self.y, self.width, self.height);
        raster::rect(pixmap, x0 - lw, y0 - lw, w + 2.0 * lw, lw, c);
        raster::rect(pixmap, x0 - lw, y0 + h, w + 2.0 * lw, lw, c);
        raster::rect(pixmap, x0 - lw, y0, lw, h, c);
        raster::rect(pixmap, x0 + w, y0, lw, h, c);
        if !(self.max > 0.0 && self.max.is_finite()) {
            return;
        }
        let step = ticks::nice_step(self.max, 4);
        let th = font::text_height(self.text_scale) as f32;
        for v in ticks::ticks(0.0, self.max, step) {
            let py = y0 + h * (1.0 - v / self.max);
            raster::rect(pixmap, x0 + w, py - lw * 0.5, 4.0 * s, lw, c);
            let label = ticks::label(v, step);
            font::draw_text(
                pixmap,
                &label,
                x0 + w + 6.0 * s,
                py - th * 0.5,
                Align::Left,
                self.text_scale,
                c,
            );
        }
        font::draw_text(
            pixmap,
            &self.title,
            x0 + w * 0.5,
            y0 - th - 6.0 * s,
            Align::Center,
            self.text_scale,
            c,
        );
    }
}
