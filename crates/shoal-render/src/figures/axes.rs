//! Tick marks, grid lines and tick labels of a plot box, shared by the figures with
//! independent axes (scatter, lines).

use tiny_skia::Pixmap;

use crate::colour::Rgba;
use crate::font::{self, Align};
use crate::raster;
use crate::ticks;

/// The plot box, px: left, right, top and bottom edges.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PlotBox {
    pub left: f32,
    pub right: f32,
    pub top: f32,
    pub bottom: f32,
}

/// Labels `ticks` (data value, label) along the bottom edge, at `px(value)`, with a grid line
/// up the box for each when `grid` is set.
pub(crate) fn x_ticks(
    img: &mut Pixmap,
    b: PlotBox,
    ticks: &[(f64, String)],
    px: impl Fn(f64) -> f32,
    grid: Option<Rgba>,
    ink: Rgba,
) {
    for (x, label) in ticks {
        let x = px(*x);
        if let Some(g) = grid {
            raster::rect(img, x.round() - 0.5, b.top, 1.0, b.bottom - b.top, g);
        }
        font::draw_text(img, label, x, b.bottom + 6.0, Align::Center, 1, ink);
    }
}

/// Round ticks from `lo` to `hi` along the left edge, at `py(value)`, about `count` of them.
pub(crate) fn y_ticks(
    img: &mut Pixmap,
    b: PlotBox,
    (lo, hi): (f64, f64),
    count: u32,
    py: impl Fn(f64) -> f32,
    ink: Rgba,
) {
    let step = ticks::nice_step((hi - lo) as f32, count);
    let th1 = font::text_height(1) as f32;
    for t in ticks::ticks(lo as f32, hi as f32, step) {
        let y = py(t as f64);
        raster::rect(img, b.left - 5.0, y - 0.5, 5.0, 1.0, ink);
        let label = ticks::label(t, step);
        font::draw_text(
            img,
            &label,
            b.left - 8.0,
            y - th1 / 2.0,
            Align::Right,
            1,
            ink,
        );
    }
}

/// Round ticks over a linear x range, labelled.
pub(crate) fn linear_ticks(lo: f64, hi: f64, count: u32) -> Vec<(f64, String)> {
    let step = ticks::nice_step((hi - lo) as f32, count);
    ticks::ticks(lo as f32, hi as f32, step)
        .into_iter()
        .map(|t| (t as f64, ticks::label(t, step)))
        .collect()
}
