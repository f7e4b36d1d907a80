//! Particle traces over one stroke, coloured by speed (the paper's Figure 14).

use glam::Vec2;
use tiny_skia::PathBuilder;

use super::colour_bar::{colour_bar_room, ColourBar};
use super::plot::{axis_margins, pad, PlotArea};
use super::Figure;
use crate::camera::Aabb;
use crate::colour::{ColourMap, Rgba};
use crate::error::{check_positive, RenderError};
use crate::frame::{Frame, LineStyle};
use crate::raster;
use crate::render::draw_frame;
use crate::style::{Overlay, RenderStyle};

/// One particle's positions over the stroke (m) and its speed at each (m/s).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ParticleTrace {
    pub positions: Vec<Vec2>,
    /// One per position, m/s; may be empty for [`TraceColouring::Uniform`].
    pub speeds: Vec<f32>,
}

/// How trace lines are coloured.
#[derive(Clone, Debug, PartialEq)]
pub enum TraceColouring {
    /// Speed through `map`, 0 to `max_speed` m/s (`None`: the largest speed in the data).
    BySpeed {
        max_speed: Option<f32>,
        map: ColourMap,
    },
    /// The paper's top row: positions only.
    Uniform(Rgba),
}

/// How to draw particle traces: each trace is a polyline whose pieces take the colour of
/// their mean speed; faster pieces are drawn last so the energetic wake shows on top.
#[derive(Clone, Debug)]
pub struct TraceFigure {
    /// Image size, px. Default: 900 x 900.
    pub pixels: (u32, u32),
    /// Default: `BySpeed { max_speed: None, map: Inferno }`.
    pub colouring: TraceColouring,
    /// World box shown. Default `None`: all traces (and the overlay), padded by 3%.
    pub bounds: Option<Aabb>,
    /// Trace width, px. Default: 1.
    pub line_width_px: f32,
    /// Default: black (speed colours read best on it).
    pub background: Rgba,
    /// Axes and text colour. Default: light grey (220, 220, 220).
    pub axis_colour: Rgba,
    /// A colour bar in m/s beside the plot (only with `BySpeed`). Default: true.
    pub colour_bar: bool,
    /// Bodies drawn over the traces (e.g. the swimmer's stance at the stroke's start);
    /// its particles and source are ignored. Default: none.
    pub overlay: Option<Frame>,
    /// Built-in font magnification. Default: 2.
    pub text_scale: u32,
}

impl Default for TraceFigure {
    fn default() -> Self {
        TraceFigure {
            pixels: (900, 900),
            colouring: TraceColouring::BySpeed {
                max_speed: None,
                map: ColourMap::Inferno,
            },
            bounds: None,
            line_width_px: 1.0,
            background: Rgba::BLACK,
            axis_colour: Rgba::rgb(220, 220, 220),
            colour_bar: true,
            overlay: None,
            text_scale: 2,
        }
    }
}

/// Colour bins for speed: 64 steps are finer than the eye separates along a thin line, and
/// make drawing one stroke call per bin instead of one per segment.
const BINS: usize = 64;

impl TraceFigure {
    pub fn draw(&self, traces: &[ParticleTrace]) -> Result<Figure, RenderError> {
        check_positive("line_width_px", self.line_width_px)?;
        if self.text_scale == 0 {
            return Err(RenderError::invalid("text_scale", 0.0, "must be >= 1"));
        }
        let by_speed = matches!(self.colouring, TraceColouring::BySpeed { .. });
        if by_speed {
            if let Some(i) = traces
                .iter()
                .position(|t| t.speeds.len() != t.positions.len())
            {
                return Err(RenderError::InvalidParameter {
                    field: "traces[].speeds",
                    value: format!("trace {i}: {} speeds", traces[i].speeds.len()),
                    reason: "speed colouring needs one speed per position",
                });
            }
        }
        let max_speed = match self.colouring {
            TraceColouring::BySpeed {
                max_speed: Some(m), ..
            } => {
                check_positive("colouring.max_speed", m)?;
                m
            }
            _ => {
                let m = traces
                    .iter()
                    .flat_map(|t| t.speeds.iter().copied())
                    .filter(|s| s.is_finite())
                    .fold(0.0f32, f32::max);
                if m > 0.0 {
                    m
                } else {
                    1.0
                }
            }
        };
        let data = match self.bounds {
            Some(b) => b,
            None => {
                let mut b = Aabb::EMPTY;
                for t in traces {
                    t.positions.iter().for_each(|&p| b.add_point(p));
                }
                if let Some(ob) = self.overlay.as_ref().and_then(Frame::body_bounds) {
                    b = b.union(ob);
                }
                if b.is_empty() {
                    b = Aabb::new(Vec2::splat(-1.0), Vec2::splat(1.0));
                }
                pad(b, 0.03)
            }
        };
        let bar_w = 16.0 * self.text_scale as f32;
        let show_bar = self.colour_bar && by_speed;
        let extra = if show_bar {
            colour_bar_room(bar_w, self.text_scale) + 10.0
        } else {
            0.0
        };
        let margins = axis_margins(self.text_scale, extra, false);
        let area = PlotArea::fit(data, self.pixels, margins)?;
        let mut img = raster::canvas(self.pixels.0, self.pixels.1, self.background)?;

        match &self.colouring {
            TraceColouring::Uniform(c) => {
                let mut pb = PathBuilder::new();
                for t in traces {
                    add_polyline(&mut pb, t.positions.iter().map(|&p| area.proj.to_pixel(p)));
                }
                raster::stroke_builder(
                    &mut img,
                    pb,
                    *c,
                    self.line_width_px,
                    LineStyle::Solid,
                    true,
                );
            }
            TraceColouring::BySpeed { map, .. } => {
                let mut bins: Vec<PathBuilder> = (0..BINS).map(|_| PathBuilder::new()).collect();
                for t in traces {
                    for k in 1..t.positions.len() {
                        let (a, b) = (t.positions[k - 1], t.positions[k]);
                        if !(a.is_finite() && b.is_finite()) {
                            continue;
                        }
                        let v = 0.5 * (t.speeds[k - 1] + t.speeds[k]) / max_speed;
                        let bin = ((v.clamp(0.0, 1.0) * BINS as f32) as usize).min(BINS - 1);
                        let (pa, pb) = (area.proj.to_pixel(a), area.proj.to_pixel(b));
                        bins[bin].move_to(pa.x, pa.y);
                        bins[bin].line_to(pb.x, pb.y);
                    }
                }
                for (i, pb) in bins.into_iter().enumerate() {
                    let c = map.sample((i as f32 + 0.5) / BINS as f32);
                    raster::stroke_builder(
                        &mut img,
                        pb,
                        c,
                        self.line_width_px,
                        LineStyle::Solid,
                        true,
                    );
                }
            }
        }
        if let Some(ov) = &self.overlay {
            let bodies = Frame {
                particles: Default::default(),
                source: None,
                ..ov.clone()
            };
            let style = RenderStyle {
                background: self.background,
                source_tone: self.background,
                overlay: Overlay::none(),
                ..RenderStyle::default()
            };
            draw_frame(&mut img, &bodies, &area.proj, &style);
        }
        area.clear_margins(&mut img, self.background);
        area.draw_axes(&mut img, self.axis_colour, self.text_scale);
        if show_bar {
            if let TraceColouring::BySpeed { map, .. } = self.colouring {
                // Sized from the image, not the plot box, so a flat data box still gets a
                // readable bar.
                let h = self.pixels.1 as f32 * 0.5;
                let mid = (area.px_min.y + area.px_max.y) * 0.5;
                ColourBar {
                    x: area.px_max.x + 20.0 * self.text_scale as f32,
                    y: mid - h * 0.5,
                    width: bar_w,
                    height: h,
                    map,
                    max: max_speed,
                    title: "m/s".into(),
                    text_colour: self.axis_colour,
                    text_scale: self.text_scale,
                }
                .draw(&mut img);
            }
        }
        Ok(Figure {
            image: img,
            panels: vec![area.proj],
        })
    }
}

fn add_polyline(pb: &mut PathBuilder, pts: impl Iterator<Item = Vec2>) {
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
}
