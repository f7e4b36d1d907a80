//! A key of coloured swatches with labels, for figures that colour parts by kind.

use tiny_skia::Pixmap;

use crate::colour::Rgba;
use crate::font::{self, Align};
use crate::raster;

/// Draw one row per `(colour, label)` from `(x, y)` (top-left, px) downwards: a filled swatch
/// in the colour, then the label in `text_colour`. Returns the y just below the last row.
pub fn legend(
    pixmap: &mut Pixmap,
    x: f32,
    y: f32,
    rows: &[(Rgba, &str)],
    text_colour: Rgba,
    text_scale: u32,
) -> f32 {
    let s = text_scale.max(1) as f32;
    let th = font::text_height(text_scale) as f32;
    let row_h = th + 4.0 * s;
    for (i, (c, label)) in rows.iter().enumerate() {
        let ry = y + i as f32 * row_h;
        raster::rect(pixmap, x, ry, 8.0 * s, th, *c);
        font::draw_text(
            pixmap,
            label,
            x + 12.0 * s,
            ry,
            Align::Left,
            text_scale,
            text_colour,
        );
    }
    y + rows.len() as f32 * row_h
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::raster::pixel;

    #[test]
    fn swatches_take_their_colours() {
        let mut img = raster::canvas(200, 60, Rgba::WHITE).unwrap();
        let red = Rgba::rgb(200, 0, 0);
        let blue = Rgba::rgb(0, 0, 200);
        let end = legend(
            &mut img,
            4.0,
            4.0,
            &[(red, "a"), (blue, "b")],
            Rgba::BLACK,
            1,
        );
        // Scale 1: 7 px text, rows 11 px apart; swatches 8 px wide.
        assert_eq!(pixel(&img, 7, 7), Some(red));
        assert_eq!(pixel(&img, 7, 18), Some(blue));
        assert!((end - 26.0).abs() < 1e-3, "end {end}");
    }
}
