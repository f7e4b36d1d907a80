//! Close-ups of the two bodies with their joints (the paper's Figs. 5 and 7), drawn from the
//! built world: every fixture, and a mark for every joint at its world anchors.

use crate::{run_until, save, FigResult};
use glam::Vec2;
use shoal::env::{NoFluid, Simulation, StepSettings, Swimmer, SwimmerSpec};
use shoal::experiments::open_loop_gait;
use shoal::render::font::{draw_text, Align};
use shoal::render::{
    render, Aabb, Camera, Circle, Frame, LineStyle, Overlay, Pixmap, Polygon, RenderStyle, Rgba,
    Segment,
};
use shoal::rigid::joints::JointKind;
use shoal::rigid::Shape;
use shoal::swimmers::jet::{JetSwimmer, LEFT, MIDDLE, RIGHT};
use shoal::swimmers::triangle::BACK_SIDE;
use shoal::swimmers::StrokeShape;
use std::f32::consts::{FRAC_PI_2, PI};
use std::path::{Path, PathBuf};

const PX: (u32, u32) = (900, 900);
const INK: Rgba = Rgba::rgb(25, 25, 35);
const ACTUATED: Rgba = Rgba::rgb(200, 40, 40);
const PASSIVE: Rgba = Rgba::rgb(40, 90, 200);
const REVOLUTE: Rgba = Rgba::rgb(20, 140, 60);
const PRISMATIC: Rgba = Rgba::rgb(150, 60, 170);
/// Drawn radius of a joint mark and of a node, m: the real nodes (5 mm) would be a pixel.
const MARK_M: f32 = 0.035;

fn white() -> RenderStyle {
    RenderStyle {
        polygon_stroke_px: 1.5,
        overlay: Overlay {
            time_label: false,
            ..RenderStyle::white().overlay
        },
        ..RenderStyle::white()
    }
}

/// Fixture outlines of `bodies`, filled with `fill(i)` for the i-th body (alpha shows overlaps).
fn body_shapes(sim: &Simulation, bodies: &[shoal::rigid::BodyHandle], frame: &mut Frame) {
    for (i, &b) in bodies.iter().enumerate() {
        let body = sim.world().body(b);
        let xf = body.transform();
        for &f in body.fixtures() {
            match sim.world().fixture(f).shape() {
                Shape::Polygon(p) => frame.polygons.push(Polygon {
                    vertices: p.vertices().iter().map(|&v| xf.apply(v)).collect(),
                    fill: fill(i),
                    stroke: Some(INK),
                }),
                Shape::Circle(c) => frame.circles.push(Circle {
                    center: xf.apply(c.center),
                    radius: c.radius.max(MARK_M),
                    fill: Rgba::rgb(60, 60, 70),
                    stroke: Some(INK),
                }),
                Shape::Edge(_) => {}
            }
        }
    }
}

/// Alternating translucent fills, so two overlapping scales of a face read as two.
fn fill(i: usize) -> Rgba {
    [
        Rgba::new(110, 160, 230, 150),
        Rgba::new(240, 170, 90, 150),
        Rgba::new(150, 200, 150, 150),
    ][i % 3]
}

/// Marks for every joint: distance joints as lines between anchors (actuated red, passive
/// blue), revolute joints as green rings, prismatic joints as purple rings joined by a dotted
/// line. `passive` lists the distance joints drawn as passive.
fn joint_marks(sim: &Simulation, passive: &[shoal::rigid::JointHandle], frame: &mut Frame) {
    for j in sim.world().joints() {
        let joint = sim.world().joint(j);
        let a = joint.anchor_a(&sim.world().body(joint.body_a()).transform());
        let b = joint.anchor_b(&sim.world().body(joint.body_b()).transform());
        let ring = |c: Rgba| Circle {
            center: a,
            radius: MARK_M * 1.4,
            fill: Rgba::new(255, 255, 255, 0),
            stroke: Some(c),
        };
        match joint.kind {
            JointKind::Distance(_) => frame.segments.push(Segment {
                a,
                b,
                colour: if passive.contains(&j) {
                    PASSIVE
                } else {
                    ACTUATED
                },
                width_px: 3.0,
                style: LineStyle::Dashed,
            }),
            JointKind::Revolute(_) => frame.circles.push(ring(REVOLUTE)),
            JointKind::Prismatic(_) => {
                frame.circles.push(ring(PRISMATIC));
                frame.circles.push(Circle {
                    center: b,
                    ..ring(PRISMATIC)
                });
                frame.segments.push(Segment {
                    a,
                    b,
                    colour: PRISMATIC,
                    width_px: 2.0,
                    style: LineStyle::Dotted,
                });
            }
            JointKind::Weld(_) => frame.circles.push(ring(INK)),
        }
    }
}

/// A legend of (colour, text) rows at the image's top-left.
fn legend(img: &mut Pixmap, rows: &[(Rgba, &str)]) {
    shoal::render::figures::legend(img, 12.0, 12.0, rows, INK, 2);
}

fn fitted(frame: &Frame, margin_m: f32) -> FigResult<Camera> {
    let b = frame
        .body_bounds()
        .unwrap_or(Aabb::new(Vec2::splat(-1.0), Vec2::splat(1.0)));
    Ok(Camera::fit(b, margin_m, PX)?)
}

/// Fig. 5: the triangular swimmer, pointing up, a quarter stroke after the start with the
/// sides in anti-phase (left side long, right side short), so the scales of both actuated
/// faces are seen sliding over each other. No water.
pub fn fig05_triangle_body(out: &Path) -> FigResult<Vec<PathBuf>> {
    let spec = open_loop_gait(0.0, PI, 90.0, StrokeShape::Sine);
    let mut sim = Simulation::new(
        &spec,
        Vec2::ZERO,
        FRAC_PI_2,
        Box::new(NoFluid),
        Vec2::new(0.0, 50.0),
        StepSettings::default(),
    )?;
    // A quarter of the 69.8 ms period after the 0.7 s gate: the sides at their extremes.
    run_until(
        &mut sim,
        0.7 + 0.25 * (std::f64::consts::TAU / 90.0),
        |_| {},
    )?;
    let Swimmer::Triangle { swimmer, .. } = sim.swimmer() else {
        unreachable!("built as a triangle")
    };
    let body = &swimmer.body;
    let mut frame = Frame::default();
    let scales: Vec<_> = body
        .faces
        .iter()
        .flat_map(|f| [f.scale_a, f.scale_b])
        .collect();
    body_shapes(&sim, &scales, &mut frame);
    body_shapes(&sim, &body.nodes, &mut frame);
    joint_marks(&sim, &[body.springs[BACK_SIDE]], &mut frame);
    let camera = fitted(&frame, 0.35)?;
    let mut img = render(&frame, &camera, &white())?;
    legend(
        &mut img,
        &[
            (ACTUATED, "actuated spring (left, right sides)"),
            (PASSIVE, "passive spring (back side)"),
            (REVOLUTE, "revolute joint: scale on node"),
            (PRISMATIC, "prismatic joint: the two scales of a face"),
            (INK, "nodes (drawn 7x their 1 cm size)"),
        ],
    );
    save(&img, out, "fig05_triangle_body.png")
}

/// The open wedge between the middle triangle and triangle `side`: the shared apex and the
/// two base corners that face each other.
fn chamber(sim: &Simulation, jet: &JetSwimmer, side: usize) -> Vec<Vec2> {
    let corners = |t: usize| -> Vec<Vec2> {
        let body = sim.world().body(jet.triangles[t]);
        let xf = body.transform();
        match sim.world().fixture(body.fixtures()[0]).shape() {
            Shape::Polygon(p) => p.vertices().iter().map(|&v| xf.apply(v)).collect(),
            _ => Vec::new(),
        }
    };
    let apex = sim.world().body(jet.triangles[MIDDLE]).position();
    let (m, o) = (corners(MIDDLE), corners(side));
    let far = |v: &Vec2| (*v - apex).length_squared();
    // Base corners are the two far vertices; of each pair, the one nearer the other triangle.
    let nearest = |pts: &[Vec2], to: &[Vec2]| -> Vec2 {
        let mut base: Vec<Vec2> = pts.to_vec();
        base.sort_by(|a, b| far(b).total_cmp(&far(a)));
        base.truncate(2);
        let centre = to.iter().copied().sum::<Vec2>() / to.len().max(1) as f32;
        *base
            .iter()
            .min_by(|a, b| (**a - centre).length().total_cmp(&(**b - centre).length()))
            .unwrap_or(&apex)
    };
    vec![apex, nearest(&m, &o), nearest(&o, &m)]
}

/// Fig. 7: the jet swimmer, nose up, at full opening a quarter stroke after the start, with
/// its two chambers shaded. No water.
pub fn fig07_jet_body(out: &Path) -> FigResult<Vec<PathBuf>> {
    let spec = SwimmerSpec::Jet {
        body: Default::default(),
        controller: Default::default(),
    };
    let mut sim = Simulation::new(
        &spec,
        Vec2::ZERO,
        FRAC_PI_2,
        Box::new(NoFluid),
        Vec2::new(0.0, 50.0),
        StepSettings::default(),
    )?;
    // 45 rad/s: a quarter period is 34.9 ms.
    run_until(
        &mut sim,
        0.7 + 0.25 * (std::f64::consts::TAU / 45.0),
        |_| {},
    )?;
    let Swimmer::Jet { swimmer: jet, .. } = sim.swimmer() else {
        unreachable!("built as a jet")
    };
    let mut frame = Frame::default();
    let chamber_fill = Rgba::new(120, 190, 240, 110);
    for side in [LEFT, RIGHT] {
        frame.polygons.push(Polygon {
            vertices: chamber(&sim, jet, side),
            fill: chamber_fill,
            stroke: None,
        });
    }
    body_shapes(&sim, &jet.triangles, &mut frame);
    body_shapes(&sim, &jet.vertex_circles, &mut frame);
    joint_marks(&sim, &[], &mut frame);
    let camera = fitted(&frame, 0.3)?;
    let mut img = render(&frame, &camera, &white())?;
    for (side, name) in [(LEFT, "left chamber"), (RIGHT, "right chamber")] {
        let c = chamber(&sim, jet, side);
        let mid = camera.world_to_pixel((c[0] + c[1] * 2.0 + c[2] * 2.0) / 5.0);
        let align = if side == LEFT {
            Align::Right
        } else {
            Align::Left
        };
        let dx = if side == LEFT { -40.0 } else { 40.0 };
        draw_text(&mut img, name, mid.x + dx, mid.y, align, 2, INK);
    }
    legend(
        &mut img,
        &[
            (
                REVOLUTE,
                "revolute joints: apex hinges (motors), vertex circles",
            ),
            (
                Rgba::rgb(80, 150, 210),
                "chambers, open to the water at the back",
            ),
        ],
    );
    save(&img, out, "fig07_jet_body.png")
}
