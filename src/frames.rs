//! Pictures of a running [`Simulation`]: its state as a [`shoal_render::Frame`], and a
//! recorder that writes every n-th step as a PNG (and optionally a GIF).

use glam::Vec2;
use shoal_env::Simulation;
use shoal_render::{
    render, save_png, Camera, Circle, Frame, GifWriter, LineStyle, ParticleLayer, Polygon,
    RenderError, RenderStyle, Rgba, Trail,
};
use shoal_rigid::{BodyType, Shape};
use std::path::{Path, PathBuf};

/// Colour of swimmer parts.
const BODY: Rgba = Rgba::rgb(20, 20, 30);
/// Colour of walls.
const WALL: Rgba = Rgba::rgb(90, 90, 100);

/// The simulation's state now: particles (velocities, groups and colour tags for any
/// colouring), every fixture of every body (static ones in grey), the source, and the given
/// trails of the swimmer's centre (white) and front (grey), as in the paper's figures.
pub fn frame_of(sim: &Simulation, center_trail: &[Vec2], front_trail: &[Vec2]) -> Frame {
    let mut frame = Frame {
        source: Some(sim.source()),
        time: sim.time() as f32,
        ..Frame::default()
    };
    if let Some(fluid) = sim.environment().fluid() {
        frame.particles = ParticleLayer {
            positions: fluid.positions().to_vec(),
            velocities: fluid.velocities().to_vec(),
            groups: fluid.groups().to_vec(),
            tags: fluid.colors().to_vec(),
            radius: fluid.def().radius,
        };
    }
    for b in sim.world().bodies() {
        let body = sim.world().body(b);
        let xf = body.transform();
        let colour = if body.body_type() == BodyType::Static {
            WALL
        } else {
            BODY
        };
        for &f in body.fixtures() {
            match sim.world().fixture(f).shape() {
                Shape::Polygon(p) => frame.polygons.push(Polygon {
                    vertices: p.vertices().iter().map(|&v| xf.apply(v)).collect(),
                    fill: colour,
                    stroke: None,
                }),
                Shape::Circle(c) => frame.circles.push(Circle {
                    center: xf.apply(c.center),
                    radius: c.radius,
                    fill: colour,
                    stroke: None,
                }),
                Shape::Edge(e) => frame.segments.push(shoal_render::Segment {
                    a: xf.apply(e.v1),
                    b: xf.apply(e.v2),
                    colour,
                    width_px: 2.0,
                    style: LineStyle::Solid,
                }),
            }
        }
    }
    for (points, colour) in [
        (front_trail, Rgba::rgb(150, 150, 150)),
        (center_trail, Rgba::WHITE),
    ] {
        if points.len() > 1 {
            frame.trails.push(Trail {
                points: points.to_vec(),
                colour,
                width_px: 2.0,
                style: LineStyle::Solid,
            });
        }
    }
    frame
}

/// Writes a frame every `every` steps: `DIR/frame_NNNNN.png`, and `DIR/animation.gif` if asked.
/// The camera follows the swimmer with a fixed field of view.
pub struct FrameRecorder {
    dir: PathBuf,
    every: u64,
    view_m: f32,
    pixels: (u32, u32),
    style: RenderStyle,
    gif: Option<GifWriter>,
    centers: Vec<Vec2>,
    fronts: Vec<Vec2>,
    written: usize,
    window: (f64, f64),
}

impl FrameRecorder {
    /// Frames every `every` steps (>= 1) into `dir`, `view_m` metres wide, `pixels` in size,
    /// drawn in `style`.
    pub fn new(
        dir: &Path,
        every: u64,
        view_m: f32,
        pixels: (u32, u32),
        style: RenderStyle,
        gif: bool,
    ) -> Result<FrameRecorder, RenderError> {
        std::fs::create_dir_all(dir).map_err(|source| RenderError::Io {
            path: dir.to_path_buf(),
            source,
        })?;
        let gif = if gif {
            Some(GifWriter::create(
                dir.join("animation.gif"),
                pixels.0,
                pixels.1,
                4,
            )?)
        } else {
            None
        };
        Ok(FrameRecorder {
            dir: dir.to_path_buf(),
            every: every.max(1),
            view_m,
            pixels,
            style,
            gif,
            centers: Vec::new(),
            fronts: Vec::new(),
            written: 0,
            window: (f64::NEG_INFINITY, f64::INFINITY),
        })
    }

    /// Draws frames only for simulated times in `[from, to]` s (trails are still kept outside).
    pub fn set_window(&mut self, from: f64, to: f64) {
        self.window = (from, to);
    }

    /// Call after every step: extends the trails and draws a frame when one is due.
    pub fn observe(&mut self, sim: &Simulation) -> Result<(), RenderError> {
        let pose = sim.pose();
        if sim.steps().is_multiple_of(10) {
            self.centers.push(pose.center);
            self.fronts.push(pose.front);
        }
        // Half a step of slack: times are counted in f32 steps and must not fall off the ends.
        let (t, slack) = (sim.time(), 0.5 * sim.settings().dt as f64);
        if !sim.steps().is_multiple_of(self.every)
            || t < self.window.0 - slack
            || t > self.window.1 + slack
        {
            return Ok(());
        }
        let frame = frame_of(sim, &self.centers, &self.fronts);
        let camera = Camera::new(pose.center, self.view_m, self.pixels)?;
        let image = render(&frame, &camera, &self.style)?;
        save_png(&image, shoal_render::frame_path(&self.dir, self.written))?;
        if let Some(gif) = &mut self.gif {
            gif.add_frame(&image)?;
        }
        self.written += 1;
        Ok(())
    }

    /// Frames written so far.
    pub fn frames_written(&self) -> usize {
        self.written
    }

    /// Finishes the GIF, if any.
    pub fn finish(self) -> Result<(), RenderError> {
        if let Some(gif) = self.gif {
            gif.finish()?;
        }
        Ok(())
    }
}

/// What `shoal render` draws.
#[derive(Clone, Debug)]
pub struct RenderOptions {
    /// Index of the run of the scenario's set.
    pub run: usize,
    /// Steps between frames.
    pub every: u64,
    /// First and last simulated time drawn, s.
    pub from: f64,
    /// Last simulated time drawn (and where the run stops), s.
    pub to: f64,
    /// Width of the view, m (the camera follows the swimmer).
    pub view_m: f32,
    /// Image size, px.
    pub pixels: (u32, u32),
    /// Also write `animation.gif`.
    pub gif: bool,
    /// Also encode `animation.mp4` with ffmpeg (a clear error if it is not installed).
    pub mp4: bool,
}

/// Runs run `opt.run` of `scenario` up to `opt.to` seconds, writing frames into `out`; returns
/// the number of frames. Particles are coloured by speed (0–2 m/s).
pub fn render_scenario(
    scenario: &shoal_env::Scenario,
    out: &Path,
    opt: &RenderOptions,
) -> Result<usize, Box<dyn std::error::Error>> {
    let mut sim = scenario.simulation(opt.run)?;
    let style = RenderStyle {
        colouring: shoal_render::ParticleColouring::BySpeed { max_speed: 2.0 },
        ..RenderStyle::default()
    };
    let mut frames = FrameRecorder::new(out, opt.every, opt.view_m, opt.pixels, style, opt.gif)?;
    frames.set_window(opt.from, opt.to);
    let steps = (opt.to.min(scenario.duration) / sim.settings().dt as f64).round() as u64;
    for _ in 0..steps {
        sim.step()?;
        frames.observe(&sim)?;
    }
    let n = frames.frames_written();
    frames.finish()?;
    if opt.mp4 && n > 0 {
        let fps = 1.0 / (opt.every as f32 * sim.settings().dt);
        shoal_render::encode_mp4_with_ffmpeg(out, fps, out.join("animation.mp4"))?;
    }
    Ok(n)
}
