//! Drawing one [`Frame`] into an image.

use glam::Vec2;
use tiny_skia::Pixmap;

use crate::camera::{Camera, Projection};
use crate::colour::Rgba;
use crate::error::RenderError;
use crate::font::{self, Align};
use crate::frame::{Frame, ParticleLayer};
use crate::raster::{self, DiscStamps};
use crate::style::{ParticleColouring, RenderStyle};
use crate::ticks;

/// Draw `frame` as seen by `camera`, in `style`.
///
/// Order, back to front: background (with the source's gradient tone), trails, particles,
/// polygons, circles, segments, source marker, overlays (scale bar, time label).
///
/// ```
/// use glam::Vec2;
/// use shoal_render::{render, Camera, Frame, RenderStyle};
/// let frame = Frame { source: Some(Vec2::ZERO), ..Frame::default() };
/// let camera = Camera::new(Vec2::ZERO, 4.0, (64, 64)).unwrap();
/// let image = render(&frame, &camera, &RenderStyle::default()).unwrap();
/// assert_eq!((image.width(), image.height()), (64, 64));
/// ```
pub fn render(frame: &Frame, camera: &Camera, style: &RenderStyle) -> Result<Pixmap, RenderError> {
    camera.validate()?;
    style.validate()?;
    check_layer(&frame.particles, &style.colouring)?;
    let (w, h) = camera.pixels;
    let mut pixmap = raster::canvas(w, h, style.background)?;
    draw_frame(&mut pixmap, frame, &camera.projection(), style);
    if style.overlay.scale_bar {
        draw_scale_bar(&mut pixmap, camera, style);
    }
    if style.overlay.time_label {
        let s = style.overlay.text_scale;
        let text = format!("t = {:.2} s", frame.time);
        let pad = 4.0 * s as f32;
        font::draw_text(
            &mut pixmap,
            &text,
            pad,
            pad,
            Align::Left,
            s,
            style.overlay.colour,
        );
    }
    Ok(pixmap)
}

/// Everything of `render` but validation and overlays, through any projection: the figure
/// makers reuse it for panels inside a larger image.
pub(crate) fn draw_frame(
    pixmap: &mut Pixmap,
    frame: &Frame,
    proj: &Projection,
    style: &RenderStyle,
) {
    let aa = style.anti_alias;
    if let Some(src) = frame.source {
        draw_gradient(pixmap, proj, src, style);
    }
    for t in &frame.trails {
        let pts: Vec<Vec2> = t.points.iter().map(|&p| proj.to_pixel(p)).collect();
        raster::polyline(pixmap, &pts, t.colour, t.width_px, t.style, aa);
    }
    draw_particles(pixmap, &frame.particles, proj, style);
    let mut pts = Vec::new();
    for poly in &frame.polygons {
        pts.clear();
        pts.extend(poly.vertices.iter().map(|&v| proj.to_pixel(v)));
        let outline = poly.stroke.map(|c| (c, style.polygon_stroke_px));
        raster::polygon(pixmap, &pts, poly.fill, outline, aa);
    }
    for c in &frame.circles {
        let outline = c.stroke.map(|s| (s, style.polygon_stroke_px));
        let r = c.radius * proj.pixels_per_metre;
        raster::circle(
            pixmap,
            proj.to_pixel(c.center),
            r,
            Some(c.fill),
            outline,
            aa,
        );
    }
    for s in &frame.segments {
        let pts = [proj.to_pixel(s.a), proj.to_pixel(s.b)];
        raster::polyline(pixmap, &pts, s.colour, s.width_px, s.style, aa);
    }
    if let Some(src) = frame.source {
        let r = style.source_marker_px;
        let outline = Some((contrast(style.source_marker), (r * 0.25).max(1.0)));
        raster::circle(
            pixmap,
            proj.to_pixel(src),
            r,
            Some(style.source_marker),
            outline,
            aa,
        );
    }
}

/// Black or white, whichever stands out against `c`.
pub(crate) fn contrast(c: Rgba) -> Rgba {
    let luma = 0.299 * c.r as f32 + 0.587 * c.g as f32 + 0.114 * c.b as f32;
    if luma > 128.0 {
        Rgba::BLACK
    } else {
        Rgba::WHITE
    }
}

fn check_layer(layer: &ParticleLayer, colouring: &ParticleColouring) -> Result<(), RenderError> {
    let n = layer.positions.len();
    let arrays: [(&'static str, usize, bool); 3] = [
        (
            "particles.velocities",
            layer.velocities.len(),
            matches!(colouring, ParticleColouring::BySpeed { .. }),
        ),
        (
            "particles.groups",
            layer.groups.len(),
            matches!(colouring, ParticleColouring::ByGroup),
        ),
        (
            "particles.tags",
            layer.tags.len(),
            matches!(colouring, ParticleColouring::ByTag),
        ),
    ];
    for (field, len, needed) in arrays {
        if len != n && (len != 0 || (needed && n > 0)) {
            return Err(RenderError::InvalidParameter {
                field,
                value: format!("{len} entries"),
                reason: "must have one entry per particle position (or be empty when unused)",
            });
        }
    }
    if n > 0 && !(layer.radius >= 0.0 && layer.radius.is_finite()) {
        return Err(RenderError::invalid(
            "particles.radius",
            layer.radius,
            "must be finite and >= 0",
        ));
    }
    Ok(())
}

fn draw_particles(
    pixmap: &mut Pixmap,
    layer: &ParticleLayer,
    proj: &Projection,
    style: &RenderStyle,
) {
    if layer.positions.is_empty() {
        return;
    }
    let r_px = (layer.radius * proj.pixels_per_metre).max(style.min_particle_radius_px);
    let stamps = DiscStamps::new(r_px);
    match &style.colouring {
        ParticleColouring::BySpeed { max_speed } => {
            let lut = style.colour_map.lut();
            let inv = 1.0 / max_speed;
            for (&p, &v) in layer.positions.iter().zip(&layer.velocities) {
                stamps.draw(pixmap, proj.to_pixel(p), lut.get(v.length() * inv));
            }
        }
        ParticleColouring::ByGroup => {
            let pal = &style.group_palette;
            for (&p, &g) in layer.positions.iter().zip(&layer.groups) {
                stamps.draw(pixmap, proj.to_pixel(p), pal[g as usize % pal.len()]);
            }
        }
        ParticleColouring::ByTag => {
            for (&p, &t) in layer.positions.iter().zip(&layer.tags) {
                stamps.draw(
                    pixmap,
                    proj.to_pixel(p),
                    style.tag_colours[(t & 1) as usize],
                );
            }
        }
        ParticleColouring::Uniform(c) => {
            for &p in &layer.positions {
                stamps.draw(pixmap, proj.to_pixel(p), *c);
            }
        }
    }
}

/// Background tone rising towards the source: bg + (tone - bg) * exp(-d / falloff).
fn draw_gradient(pixmap: &mut Pixmap, proj: &Projection, src: Vec2, style: &RenderStyle) {
    if !src.is_finite() || style.source_tone == style.background {
        return;
    }
    let (w, h) = (pixmap.width() as usize, pixmap.height() as usize);
    let bg = [style.background.r, style.background.g, style.background.b].map(|c| c as f32);
    let tone = [
        style.source_tone.r,
        style.source_tone.g,
        style.source_tone.b,
    ]
    .map(|c| c as f32);
    let diff = [tone[0] - bg[0], tone[1] - bg[1], tone[2] - bg[2]];
    let sp = proj.to_pixel(src);
    // exp(-d/L) with d in pixels: d_px / (L * ppm).
    let inv_l = 1.0 / (style.gradient_falloff_m * proj.pixels_per_metre);
    let data = pixmap.data_mut();
    for y in 0..h {
        let dy = y as f32 + 0.5 - sp.y;
        let dy2 = dy * dy;
        for x in 0..w {
            let dx = x as f32 + 0.5 - sp.x;
            let f = (-(dx * dx + dy2).sqrt() * inv_l).exp();
            let k = (y * w + x) * 4;
            for ch in 0..3 {
                data[k + ch] = (bg[ch] + diff[ch] * f + 0.5) as u8;
            }
            data[k + 3] = 255;
        }
    }
}

fn draw_scale_bar(pixmap: &mut Pixmap, camera: &Camera, style: &RenderStyle) {
    let ppm = camera.pixels_per_metre();
    let len_m = ticks::nice_floor(camera.width_m / 6.0);
    let len_px = len_m * ppm;
    let s = style.overlay.text_scale;
    let pad = 4.0 * s as f32;
    let thick = s as f32 * 1.5;
    let y = camera.pixels.1 as f32 - pad - thick;
    let c = style.overlay.colour;
    raster::rect(pixmap, pad, y, len_px, thick, c);
    // End ticks make the bar's extent unambiguous against busy particles.
    let tick_h = thick * 3.0;
    raster::rect(pixmap, pad, y - tick_h + thick, thick.max(1.0), tick_h, c);
    raster::rect(
        pixmap,
        pad + len_px - thick.max(1.0),
        y - tick_h + thick,
        thick.max(1.0),
        tick_h,
        c,
    );
    let text = format!("{} m", ticks::label(len_m, len_m));
    let ty = y - tick_h - font::text_height(s) as f32 - s as f32;
    // Centred over the bar, but never pushed off the image's left edge by a short bar.
    let half_text = font::text_width(&text, s) as f32 * 0.5;
    let tx = (pad + len_px * 0.5).max(pad + half_text);
    font::draw_text(pixmap, &text, tx, ty, Align::Center, s, c);
}
