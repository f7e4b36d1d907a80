//! One stroke of the triangular swimmer in a tank, looked at closely: the particles' paths
//! (Fig. 14) and the body's four quarters during a turn (Fig. 15).

use crate::{run_until, save, FigResult};
use glam::Vec2;
use shoal::env::{Simulation, StepSettings, Swimmer, Tank, TankDef};
use shoal::experiments::open_loop_gait;
use shoal::frames::frame_of;
use shoal::render::figures::{
    colour_bar_room, stance_frame, tile, PanelFigure, ParticleTrace, StanceStyle, TraceColouring,
    TraceFigure,
};
use shoal::render::font::{draw_text, Align};
use shoal::render::{Aabb, ColourMap, Frame, Pixmap, Rgba};
use shoal::swimmers::triangle::{BACK_LEFT, BACK_RIGHT, FRONT};
use shoal::swimmers::StrokeShape;
use std::f64::consts::TAU;
use std::path::{Path, PathBuf};

/// Warm-up gate plus one second of strokes before the stroke that is drawn, s: long enough
/// for the wake to form, short enough to keep the swimmer in the middle of a 10 m tank.
const STROKE_START: f64 = 1.7;

fn gait_in_tank(
    phase_left: f32,
    phase_right: f32,
    angular_frequency: f32,
    start: Vec2,
) -> FigResult<Simulation> {
    let tank = Tank::new(TankDef {
        side: 10.0,
        ..TankDef::default()
    })?;
    Ok(Simulation::new(
        &open_loop_gait(
            phase_left,
            phase_right,
            angular_frequency,
            StrokeShape::Sine,
        ),
        start,
        0.0,
        Box::new(tank),
        Vec2::new(0.0, 50.0),
        StepSettings::default(),
    )?)
}

/// The traces of every particle within `reach` m of the swimmer's centre at the stroke's
/// start, over one stroke of the forward gait at `angular_frequency` rad/s, sampled every
/// `every` steps; and the swimmer's bodies at the stroke's start.
fn one_stroke_traces(
    angular_frequency: f32,
    every: u64,
    reach: f32,
) -> FigResult<(Vec<ParticleTrace>, Frame, [Vec2; 3])> {
    let mut sim = gait_in_tank(0.0, 0.0, angular_frequency, Vec2::new(-1.0, 0.0))?;
    run_until(&mut sim, STROKE_START, |_| {})?;
    let centre = sim.pose().center;
    let body = apices(&sim);
    let fluid = sim.environment().fluid().ok_or("the tank has water")?;
    let handles: Vec<_> = (0..fluid.len())
        .filter(|&s| (fluid.positions()[s] - centre).length() < reach)
        .map(|s| fluid.handle(s))
        .collect();
    let mut traces = vec![ParticleTrace::default(); handles.len()];
    let mut bodies = frame_of(&sim, &[], &[]);
    bodies.particles = Default::default();
    for p in &mut bodies.polygons {
        p.fill = Rgba::rgb(255, 255, 255);
    }
    let sample = |sim: &Simulation, traces: &mut [ParticleTrace]| {
        let fluid = sim.environment().fluid().expect("tank water");
        for (t, &h) in traces.iter_mut().zip(&handles) {
            if let Some(s) = fluid.index_of(h) {
                t.positions.push(fluid.positions()[s]);
                t.speeds.push(fluid.velocities()[s].length());
            }
        }
    };
    sample(&sim, &mut traces);
    let period = TAU / angular_frequency as f64;
    run_until(&mut sim, STROKE_START + period, |s| {
        if s.steps() % every == 0 {
            sample(s, &mut traces);
        }
    })?;
    Ok((traces, bodies, body))
}

/// A speed that most of the outside wake stays under: the 99th percentile of the samples of
/// particles that start outside the triangle, m/s. The cavity's water is excluded because it
/// is squeezed by the body and, with the few tunnelling particles the paper notes too, far
/// faster than the wake: on its scale the wake would be one colour.
fn p99(traces: &[ParticleTrace], body: [Vec2; 3]) -> f32 {
    let mut v: Vec<f32> = traces
        .iter()
        .filter(|t| t.positions.first().is_some_and(|&p| !inside(p, body)))
        .flat_map(|t| t.speeds.iter().copied())
        .collect();
    v.sort_by(f32::total_cmp);
    v.get(v.len() * 99 / 100).copied().unwrap_or(1.0).max(1e-3)
}

/// Whether `p` is inside the triangle `t` (either winding).
fn inside(p: Vec2, t: [Vec2; 3]) -> bool {
    let s = |a: Vec2, b: Vec2| (b - a).perp_dot(p - a);
    let (d0, d1, d2) = (s(t[0], t[1]), s(t[1], t[2]), s(t[2], t[0]));
    (d0 >= 0.0 && d1 >= 0.0 && d2 >= 0.0) || (d0 <= 0.0 && d1 <= 0.0 && d2 <= 0.0)
}

fn titled(mut img: Pixmap, title: &str) -> Pixmap {
    let x = img.width() as f32 * 0.5;
    draw_text(&mut img, title, x, 6.0, Align::Center, 2, Rgba::WHITE);
    img
}

/// Fig. 14: particle traces over one stroke of the forward gait at 14.32 Hz (left) and 1 Hz
/// (right); top row positions only, bottom row coloured by speed. Both speed panels share the
/// 14.32 Hz wake's colour scale, so the 1 Hz stroke's lower energy shows as darker traces.
pub fn fig14_traces(out: &Path) -> FigResult<Vec<PathBuf>> {
    // Within 1.5 body lengths of the faces the swimmer moves the water (the paper's
    // observation): 0.6 m centroid-to-face plus 3 m.
    let reach = 3.6;
    let (fast, fast_body, fast_apices) = one_stroke_traces(90.0, 1, reach)?;
    let (slow, slow_body, slow_apices) = one_stroke_traces(std::f32::consts::TAU, 10, reach)?;
    let max_speed = p99(&fast, fast_apices);
    let mut bounds = Aabb::EMPTY;
    for t in fast.iter().chain(&slow) {
        t.positions.iter().for_each(|&p| bounds.add_point(p));
    }
    let side = 480;
    let base = TraceFigure {
        pixels: (side, side),
        bounds: Some(bounds),
        line_width_px: 1.0,
        ..TraceFigure::default()
    };
    let positions = TraceColouring::Uniform(Rgba::rgb(200, 200, 210));
    let speeds = TraceColouring::BySpeed {
        max_speed: Some(max_speed),
        map: ColourMap::Viridis,
    };
    // The speed panels are widened by their colour bar's room, so all four plots share one
    // scale in metres.
    let bar_room = colour_bar_room(16.0 * base.text_scale as f32, base.text_scale) + 10.0;
    let panel = |traces: &[ParticleTrace], body: &Frame, c: &TraceColouring| {
        let wide = matches!(c, TraceColouring::BySpeed { .. });
        TraceFigure {
            pixels: (side + if wide { bar_room as u32 } else { 0 }, side),
            colouring: c.clone(),
            overlay: Some(body.clone()),
            ..base.clone()
        }
        .draw(traces)
        .map(|f| f.image)
    };
    let images = [
        titled(panel(&fast, &fast_body, &positions)?, "14.32 Hz: positions"),
        titled(panel(&slow, &slow_body, &positions)?, "1 Hz: positions"),
        titled(panel(&fast, &fast_body, &speeds)?, "14.32 Hz: speed"),
        titled(panel(&slow, &slow_body, &speeds)?, "1 Hz: speed"),
    ];
    let img = tile(&images, 2, 6, Rgba::rgb(40, 40, 40))?;
    eprintln!(
        "fig14: {} and {} traces; colour scale top {max_speed:.3} m/s (p99 of 14.32 Hz); \
         p99 of 1 Hz {:.3} m/s",
        fast.len(),
        slow.len(),
        p99(&slow, slow_apices)
    );
    save(&img, out, "fig14_traces.png")
}

/// The three node positions, front first.
fn apices(sim: &Simulation) -> [Vec2; 3] {
    let Swimmer::Triangle { swimmer, .. } = sim.swimmer() else {
        unreachable!("built as a triangle")
    };
    [FRONT, BACK_LEFT, BACK_RIGHT].map(|i| swimmer.node(sim.world(), i))
}

/// Fig. 15: one stroke of the 90-degree right-lead gait (it turns left) in a 10 m tank, in
/// four quarters: stance at the quarter's start dashed, at its end solid, apex tracks dotted,
/// centroid-to-front line bold.
pub fn fig15_quarters(out: &Path) -> FigResult<Vec<PathBuf>> {
    let mut sim = gait_in_tank(0.0, std::f32::consts::FRAC_PI_2, 90.0, Vec2::ZERO)?;
    run_until(&mut sim, STROKE_START, |_| {})?;
    let period = TAU / 90.0;
    let style = StanceStyle::default();
    // Drawn turned about the stroke's first centroid so the swimmer faces up, as in the
    // paper (after 1 s of turning its heading is anywhere).
    let pose = sim.pose();
    let turn = Vec2::from_angle(std::f32::consts::FRAC_PI_2 - pose.heading);
    let up = move |p: Vec2| pose.center + turn.rotate(p - pose.center);
    let apices_up = move |s: &Simulation| apices(s).map(up);
    let mut frames = Vec::with_capacity(4);
    for q in 1..=4 {
        let start = apices_up(&sim);
        let mut tracks = vec![Vec::new(); 3];
        let mut push = |s: &Simulation| {
            for (t, p) in tracks.iter_mut().zip(apices_up(s)) {
                t.push(p);
            }
        };
        push(&sim);
        run_until(&mut sim, STROKE_START + period * q as f64 / 4.0, &mut push)?;
        frames.push(stance_frame(start, apices_up(&sim), &tracks, &style));
    }
    let fig = PanelFigure {
        panel_px: (300, 300),
        margin_m: 0.25,
        labels: Some((1..=4).map(|q| format!("quarter {q}")).collect()),
        ..PanelFigure::default()
    }
    .draw(&frames)?;
    save(&fig.image, out, "fig15_quarters.png")
}
