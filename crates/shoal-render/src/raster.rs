//! Low-level drawing on a `tiny_skia::Pixmap`: precomputed disc stamps for particles, and thin
//! wrappers over tiny-skia paths for shapes and lines given in pixel coordinates.

use glam::Vec2;
use tiny_skia::{
    FillRule, LineCap, LineJoin, Paint, PathBuilder, Pixmap, Stroke, StrokeDash, Transform,
};

use crate::colour::Rgba;
use crate::error::RenderError;
use crate::frame::LineStyle;

/// Sub-pixel positions per axis a stamp is precomputed for; 4 keeps the worst placement
/// error at 1/8 px, invisible at particle sizes, for 16 small masks.
const SUB: usize = 4;

/// Antialiased disc coverage masks at `SUB` x `SUB` sub-pixel offsets, so drawing a particle
/// is a small blit instead of a path fill: 25k particles cost a few ms.
pub(crate) struct DiscStamps {
    /// Side of each square mask, px.
    side: usize,
    /// Offset from the pixel holding the centre to the mask's top-left, px.
    origin: i32,
    /// `SUB * SUB` masks of `side * side` coverages, 0..=255.
    masks: Vec<u8>,
}

impl DiscStamps {
    pub(crate) fn new(radius_px: f32) -> Self {
        let r = radius_px.max(0.0);
        let reach = r.ceil() as i32 + 1;
        let side = (2 * reach + 1) as usize;
        let mut masks = vec![0u8; SUB * SUB * side * side];
        for sy in 0..SUB {
            for sx in 0..SUB {
                // Disc centre inside its pixel, in that pixel's local coordinates.
                let c = Vec2::new(
                    (sx as f32 + 0.5) / SUB as f32,
                    (sy as f32 + 0.5) / SUB as f32,
                );
                let base = (sy * SUB + sx) * side * side;
                for j in 0..side {
                    for i in 0..side {
                        let p =
                            Vec2::new(i as f32 - reach as f32 + 0.5, j as f32 - reach as f32 + 0.5);
                        // Distance-to-edge coverage: exact for straight edges, within a few
                        // percent for discs above a pixel across.
                        let cov = (r - p.distance(c) + 0.5).clamp(0.0, 1.0);
                        masks[base + j * side + i] = (cov * 255.0 + 0.5) as u8;
                    }
                }
            }
        }
        DiscStamps {
            side,
            origin: -reach,
            masks,
        }
    }

    /// Blend one disc of opaque-or-translucent `colour` centred at continuous pixel `p`.
    #[inline]
    pub(crate) fn draw(&self, pixmap: &mut Pixmap, p: Vec2, colour: Rgba) {
        let (w, h) = (pixmap.width() as i32, pixmap.height() as i32);
        let fx = p.x.floor();
        let fy = p.y.floor();
        // Reject far-off and non-finite centres before any integer conversion.
        let lim = (w.max(h) + self.side as i32) as f32;
        if !(fx > -lim && fy > -lim && fx < lim && fy < lim) {
            return;
        }
        let (ix, iy) = (fx as i32, fy as i32);
        let sx = (((p.x - fx) * SUB as f32) as usize).min(SUB - 1);
        let sy = (((p.y - fy) * SUB as f32) as usize).min(SUB - 1);
        let side = self.side as i32;
        let x0 = ix + self.origin;
        let y0 = iy + self.origin;
        let i_start = (-x0).max(0);
        let i_end = (w - x0).min(side);
        let j_start = (-y0).max(0);
        let j_end = (h - y0).min(side);
        if i_start >= i_end || j_start >= j_end {
            return;
        }
        let mask = &self.masks[(sy * SUB + sx) * self.side * self.side..][..self.side * self.side];
        let a = colour.a as u32;
        // Premultiplied source.
        let src = [
            colour.r as u32 * a / 255,
            colour.g as u32 * a / 255,
            colour.b as u32 * a / 255,
            a,
        ];
        let data = pixmap.data_mut();
        for j in j_start..j_end {
            let row = ((y0 + j) * w) as usize;
            let mrow = (j * side) as usize;
            for i in i_start..i_end {
                let m = mask[mrow + i as usize] as u32;
                if m == 0 {
                    continue;
                }
                let cov = m * a / 255;
                let k = (row + (x0 + i) as usize) * 4;
                let px = &mut data[k..k + 4];
                for ch in 0..4 {
                    let s = src[ch] * m / 255;
                    px[ch] = (s + px[ch] as u32 * (255 - cov) / 255).min(255) as u8;
                }
            }
        }
    }
}

fn paint(colour: Rgba, anti_alias: bool) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color(colour.to_skia());
    p.anti_alias = anti_alias;
    p
}

fn stroke(width_px: f32, style: LineStyle) -> Stroke {
    let w = width_px.max(0.0);
    let dash = match style {
        LineStyle::Solid => None,
        LineStyle::Dashed => StrokeDash::new(vec![4.0 * w.max(1.0), 3.0 * w.max(1.0)], 0.0),
        LineStyle::Dotted => StrokeDash::new(vec![0.01, 2.5 * w.max(1.0)], 0.0),
    };
    Stroke {
        width: w,
        line_cap: if style == LineStyle::Dotted || w >= 2.0 {
            LineCap::Round
        } else {
            LineCap::Butt
        },
        line_join: LineJoin::Round,
        dash,
        ..Stroke::default()
    }
}

/// Fill (and optionally outline) a closed polygon given in pixel coordinates.
pub(crate) fn polygon(
    pixmap: &mut Pixmap,
    pts: &[Vec2],
    fill: Rgba,
    outline: Option<(Rgba, f32)>,
    anti_alias: bool,
) {
    if pts.len() < 2 || pts.iter().any(|p| !p.is_finite()) {
        return;
    }
    let mut pb = PathBuilder::new();
    pb.move_to(pts[0].x, pts[0].y);
    for p in &pts[1..] {
        pb.line_to(p.x, p.y);
    }
    pb.close();
    let Some(path) = pb.finish() else { return };
    if fill.a > 0 {
        pixmap.fill_path(
            &path,
            &paint(fill, anti_alias),
            FillRule::Winding,
            Transform::identity(),
            None,
        );
    }
    if let Some((c, w)) = outline {
        pixmap.stroke_path(
            &path,
            &paint(c, anti_alias),
            &stroke(w, LineStyle::Solid),
            Transform::identity(),
            None,
        );
    }
}

/// Fill (and optionally outline) a circle given in pixel coordinates.
pub(crate) fn circle(
    pixmap: &mut Pixmap,
    c: Vec2,
    r: f32,
    fill: Option<Rgba>,
    outline: Option<(Rgba, f32)>,
    anti_alias: bool,
) {
    if !(c.is_finite() && r > 0.0 && r.is_finite()) {
        return;
    }
    let Some(path) = PathBuilder::from_circle(c.x, c.y, r) else {
        return;
    };
    if let Some(f) = fill {
        pixmap.fill_path(
            &path,
            &paint(f, anti_alias),
            FillRule::Winding,
            Transform::identity(),
            None,
        );
    }
    if let Some((col, w)) = outline {
        pixmap.stroke_path(
            &path,
            &paint(col, anti_alias),
            &stroke(w, LineStyle::Solid),
            Transform::identity(),
            None,
        );
    }
}

/// Stroke an open polyline given in pixel coordinates; non-finite points break the line.
pub(crate) fn polyline(
    pixmap: &mut Pixmap,
    pts: &[Vec2],
    colour: Rgba,
    width_px: f32,
    style: LineStyle,
    anti_alias: bool,
) {
    let mut pb = PathBuilder::new();
    let mut pen_down = false;
    for p in pts {
        if !p.is_finite() {
            pen_down = false;
        } else if pen_down {
            pb.line_to(p.x, p.y);
        } else {
            pb.move_to(p.x, p.y);
            pen_down = true;
        }
    }
    stroke_builder(pixmap, pb, colour, width_px, style, anti_alias);
}

/// Stroke everything in `pb` at once: one paint call for many segments.
pub(crate) fn stroke_builder(
    pixmap: &mut Pixmap,
    pb: PathBuilder,
    colour: Rgba,
    width_px: f32,
    style: LineStyle,
    anti_alias: bool,
) {
    let Some(path) = pb.finish() else { return };
    pixmap.stroke_path(
        &path,
        &paint(colour, anti_alias),
        &stroke(width_px, style),
        Transform::identity(),
        None,
    );
}

/// Fill an axis-aligned pixel rectangle (clipped).
pub(crate) fn rect(pixmap: &mut Pixmap, x: f32, y: f32, w: f32, h: f32, colour: Rgba) {
    if let Some(r) = tiny_skia::Rect::from_xywh(x, y, w, h) {
        pixmap.fill_rect(r, &paint(colour, false), Transform::identity(), None);
    }
}

/// Straight RGBA of one pixel (`None` outside the image).
pub fn pixel(pixmap: &Pixmap, x: u32, y: u32) -> Option<Rgba> {
    let c = pixmap.pixel(x, y)?.demultiply();
    Some(Rgba::new(c.red(), c.green(), c.blue(), c.alpha()))
}

/// A new pixmap filled with `colour`.
pub(crate) fn canvas(w: u32, h: u32, colour: Rgba) -> Result<Pixmap, RenderError> {
    let mut p = Pixmap::new(w, h).ok_or_else(|| RenderError::InvalidParameter {
        field: "pixels",
        value: format!("{w}x{h}"),
        reason: "image must be at least 1x1 and small enough to allocate",
    })?;
    p.fill(colour.to_skia());
    Ok(p)
}
