//! Whole scenes: a swimmer in its water, drawn as the paper's screen captures are (Figs. 1-4,
//! 8, 9 and 16).

use crate::{run_until, save, FigResult};
use glam::Vec2;
use shoal::env::{
    MobileTank, MobileTankDef, ParticleCloud, ParticleCloudDef, Simulation, StepSettings,
    SwimmerSpec, Tank, TankDef,
};
use shoal::frames::frame_of;
use shoal::render::{render, Camera, Frame, ParticleColouring, RenderStyle, Rgba, Segment};
use shoal::rigid::BodyType;
use shoal::swimmers::jet::{JetController, JetStroke, JetSwimmerDef};
use shoal::swimmers::Chemotaxis;
use std::path::{Path, PathBuf};

/// Image size of the scene figures, px: wide enough to read, small enough to stay a few
/// hundred KB as PNG.
const PX: (u32, u32) = (900, 900);
/// Drawn particle radius as a fraction of the real one: a little air between the discs lets
/// the gradient tone show through, as the paper's debug draw does.
const DOT: f32 = 0.6;

/// Swimmer bodies drawn light on dark water.
const BODY_LIGHT: Rgba = Rgba::rgb(235, 235, 240);

/// Centre and front trails sampled every 10 steps, as `FrameRecorder` keeps them.
#[derive(Default)]
struct Trails {
    center: Vec<Vec2>,
    front: Vec<Vec2>,
}

impl Trails {
    fn observe(&mut self, sim: &Simulation) {
        if sim.steps().is_multiple_of(10) {
            let p = sim.pose();
            self.center.push(p.center);
            self.front.push(p.front);
        }
    }

    /// The scene with the trails moved on top of the water (as segments, which are drawn
    /// after particles and bodies): in a full tank they would otherwise be hidden.
    fn frame(&self, sim: &Simulation) -> Frame {
        let mut f = frame_of(sim, &self.center, &self.front);
        f.particles.radius *= DOT;
        for t in std::mem::take(&mut f.trails) {
            f.segments.extend(t.points.windows(2).map(|w| Segment {
                a: w[0],
                b: w[1],
                colour: t.colour,
                width_px: t.width_px,
                style: t.style,
            }));
        }
        f
    }
}

/// Repaints every non-wall polygon and circle (the swimmer's parts) in `colour`.
fn paint_bodies(frame: &mut Frame, sim: &Simulation, colour: Rgba) {
    let wall = walls_colour(sim);
    for p in &mut frame.polygons {
        if Some(p.fill) != wall {
            p.fill = colour;
        }
    }
    for c in &mut frame.circles {
        c.fill = colour;
    }
}

/// The colour `frame_of` gives static bodies, if the world has any.
fn walls_colour(sim: &Simulation) -> Option<Rgba> {
    sim.world()
        .bodies()
        .any(|b| sim.world().body(b).body_type() == BodyType::Static)
        .then_some(Rgba::rgb(90, 90, 100))
}

/// Particles by speed on the default dark, source-lit background.
fn speed_style(max_speed: f32) -> RenderStyle {
    RenderStyle {
        colouring: ParticleColouring::BySpeed { max_speed },
        ..RenderStyle::default()
    }
}

/// The injection bands of the cloud and the mobile tank: tag 0 is the water the run started
/// with, tags 1 and 2 alternate with each band (the cloud's `band_colors`). Tags go through
/// the group palette, which (unlike `ByTag`) can tell the first water from both bands.
fn band_style() -> RenderStyle {
    RenderStyle {
        colouring: ParticleColouring::ByGroup,
        group_palette: vec![
            Rgba::rgb(70, 120, 200),
            Rgba::rgb(15, 15, 15),
            Rgba::rgb(250, 250, 250),
        ],
        background: Rgba::rgb(100, 100, 108),
        source_tone: Rgba::rgb(150, 150, 120),
        ..RenderStyle::default()
    }
}

/// Copies the band tags into the groups the palette reads.
fn tags_as_groups(frame: &mut Frame) {
    frame.particles.groups = frame.particles.tags.clone();
}

fn tank(side: f32) -> FigResult<Box<Tank>> {
    Ok(Box::new(Tank::new(TankDef {
        side,
        ..TankDef::default()
    })?))
}

fn cloud() -> FigResult<Box<ParticleCloud>> {
    Ok(Box::new(ParticleCloud::new(ParticleCloudDef::default())?))
}

/// Fig. 1: Swimmer B in the paper's 20 m tank, from the main job's seed-1 start, 3 s in
/// (0.7 s of settling, then 2.3 s of swimming): the whole tank, the gradient around the source
/// at its centre.
pub fn fig01_tank(out: &Path) -> FigResult<Vec<PathBuf>> {
    let mut sim = Simulation::new(
        &SwimmerSpec::chemotaxis(Chemotaxis::SwimmerB),
        Vec2::new(-5.75, 0.67),
        -1.35,
        tank(20.0)?,
        Vec2::ZERO,
        StepSettings::default(),
    )?;
    let mut trails = Trails::default();
    run_until(&mut sim, 3.0, |s| trails.observe(s))?;
    let mut frame = trails.frame(&sim);
    paint_bodies(&mut frame, &sim, BODY_LIGHT);
    let camera = Camera::new(Vec2::ZERO, 22.4, PX)?;
    let style = RenderStyle {
        gradient_falloff_m: 6.0,
        ..speed_style(3.0)
    };
    save(&render(&frame, &camera, &style)?, out, "fig01_tank.png")
}

/// Swimmer A crossing towards the source in the particle cloud: what Figs. 2 and 3 show.
fn cloud_swim() -> FigResult<(Simulation, Trails)> {
    let mut sim = Simulation::new(
        &SwimmerSpec::chemotaxis(Chemotaxis::SwimmerA),
        Vec2::new(-5.0, -2.0),
        0.4,
        cloud()?,
        Vec2::ZERO,
        StepSettings::default(),
    )?;
    let mut trails = Trails::default();
    run_until(&mut sim, 8.0, |s| trails.observe(s))?;
    Ok((sim, trails))
}

/// The camera following the swimmer, `width` m wide.
fn follow(sim: &Simulation, width: f32) -> FigResult<Camera> {
    Ok(Camera::new(sim.pose().center, width, PX)?)
}

/// Fig. 2: the particle cloud around a swimming triangle, particles by speed.
pub fn fig02_cloud(out: &Path) -> FigResult<Vec<PathBuf>> {
    let (sim, trails) = cloud_swim()?;
    let mut frame = trails.frame(&sim);
    paint_bodies(&mut frame, &sim, BODY_LIGHT);
    // The cloud's water moves with the swimmer (docs/reproduction.md): 4 m/s keeps it from
    // saturating.
    let style = speed_style(4.0);
    save(
        &render(&frame, &follow(&sim, 12.0)?, &style)?,
        out,
        "fig02_cloud.png",
    )
}

/// Fig. 3: the same moment, particles by injection band (the first water blue, then black and
/// white bands), with the centre (white) and front (grey) trails.
pub fn fig03_cloud_bands(out: &Path) -> FigResult<Vec<PathBuf>> {
    let (sim, trails) = cloud_swim()?;
    let mut frame = trails.frame(&sim);
    tags_as_groups(&mut frame);
    paint_bodies(&mut frame, &sim, Rgba::rgb(200, 40, 40));
    save(
        &render(&frame, &follow(&sim, 12.0)?, &band_style())?,
        out,
        "fig03_cloud.png",
    )
}

/// Fig. 4: Swimmer B started 2.5 m from the source halts there and rotates on the spot; the
/// cloud's boundary grows ragged.
pub fn fig04_cloud_at_source(out: &Path) -> FigResult<Vec<PathBuf>> {
    let mut sim = Simulation::new(
        &SwimmerSpec::chemotaxis(Chemotaxis::SwimmerB),
        Vec2::new(2.0, -1.5),
        2.2,
        cloud()?,
        Vec2::ZERO,
        StepSettings::default(),
    )?;
    let mut trails = Trails::default();
    run_until(&mut sim, 8.0, |s| trails.observe(s))?;
    let mut frame = trails.frame(&sim);
    tags_as_groups(&mut frame);
    paint_bodies(&mut frame, &sim, Rgba::rgb(200, 40, 40));
    let camera = Camera::new(0.5 * (sim.pose().center + sim.source()), 9.0, PX)?;
    save(
        &render(&frame, &camera, &band_style())?,
        out,
        "fig04_cloud_source.png",
    )
}

/// The jet swimmer driven by `stroke` in a 12 m tank, from (-4.5, -1) heading along +x, to
/// `until` s (strokes start at 0.7 s).
fn jet_in_tank(stroke: JetStroke, until: f64, name: &str, out: &Path) -> FigResult<Vec<PathBuf>> {
    let spec = SwimmerSpec::Jet {
        body: JetSwimmerDef::default(),
        controller: JetController {
            stroke,
            ..JetController::default()
        },
    };
    let mut sim = Simulation::new(
        &spec,
        Vec2::new(-4.5, -1.0),
        0.0,
        tank(12.0)?,
        Vec2::ZERO,
        StepSettings::default(),
    )?;
    let mut trails = Trails::default();
    run_until(&mut sim, until, |s| trails.observe(s))?;
    let mut frame = trails.frame(&sim);
    paint_bodies(&mut frame, &sim, BODY_LIGHT);
    let camera = Camera::new(Vec2::ZERO, 14.4, PX)?;
    // The jet's strokes stir the whole tank to several m/s.
    save(&render(&frame, &camera, &speed_style(5.0))?, out, name)
}

/// Fig. 8: the jet swimmer, both chambers alike, swims straight: stopped at 1.2 s, before it
/// reaches the far wall (it crosses the tank in about half a second of strokes).
pub fn fig08_jet_straight(out: &Path) -> FigResult<Vec<PathBuf>> {
    jet_in_tank(JetStroke::Both, 1.2, "fig08_jet_straight.png", out)
}

/// Fig. 9: the right chamber only turns it left (2 s).
pub fn fig09_jet_turning(out: &Path) -> FigResult<Vec<PathBuf>> {
    jet_in_tank(JetStroke::RightOnly, 2.0, "fig09_jet_turning.png", out)
}

/// Band of each particle by handle: the handle table entry's generation when it was first
/// seen, and its tag. New handles (particles the mobile tank re-created at its leading wall)
/// take the band of the moment, so bands are intervals of time, as in the paper's Fig. 16.
struct Bands {
    seen: Vec<Option<(u32, u32)>>,
    period_s: f64,
}

impl Bands {
    fn observe(&mut self, sim: &Simulation) {
        let Some(fluid) = sim.environment().fluid() else {
            return;
        };
        let first = sim.steps() <= 1;
        let tag = 1 + (sim.time() / self.period_s) as u32 % 2;
        self.seen.resize(fluid.handle_table_len(), None);
        for slot in 0..fluid.len() {
            let h = fluid.handle(slot);
            let entry = &mut self.seen[h.index as usize];
            if !matches!(*entry, Some((g, _)) if g == h.generation) {
                *entry = Some((h.generation, if first { 0 } else { tag }));
            }
        }
    }

    fn tags(&self, sim: &Simulation) -> Vec<u32> {
        let fluid = sim
            .environment()
            .fluid()
            .expect("the mobile tank has water");
        (0..fluid.len())
            .map(|slot| {
                let h = fluid.handle(slot);
                self.seen[h.index as usize].map_or(0, |(_, t)| t)
            })
            .collect()
    }
}

/// Fig. 16: Swimmer B in the mobile tank, which follows it; water re-created at the leading
/// wall is coloured by the second it entered in (black, white, black, ...); the water the
/// run started with is blue.
pub fn fig16_mobile_tank(out: &Path) -> FigResult<Vec<PathBuf>> {
    let mut sim = Simulation::new(
        &SwimmerSpec::chemotaxis(Chemotaxis::SwimmerB),
        Vec2::new(-5.0, -1.0),
        0.3,
        Box::new(MobileTank::new(MobileTankDef::default())?),
        Vec2::ZERO,
        StepSettings::default(),
    )?;
    let mut trails = Trails::default();
    let mut bands = Bands {
        seen: Vec::new(),
        period_s: 1.0,
    };
    run_until(&mut sim, 6.0, |s| {
        trails.observe(s);
        bands.observe(s);
    })?;
    let mut frame = trails.frame(&sim);
    frame.particles.groups = bands.tags(&sim);
    paint_bodies(&mut frame, &sim, Rgba::rgb(200, 40, 40));
    // The default wall grey is close to the band style's background.
    for p in &mut frame.polygons {
        if Some(p.fill) == walls_colour(&sim) {
            p.fill = Rgba::rgb(45, 45, 52);
        }
    }
    let walls = sim
        .world()
        .bodies()
        .find(|&b| sim.world().body(b).body_type() == BodyType::Static)
        .map(|b| sim.world().body(b).position())
        .unwrap_or(sim.pose().center);
    let camera = Camera::new(walls, 11.0, PX)?;
    save(
        &render(&frame, &camera, &band_style())?,
        out,
        "fig16_mobile_tank.png",
    )
}
