//! Draws a synthetic scene (a triangle of scales in a box of particles, a gradient source)
//! to out/demo.png, plus a white-background band-coloured variant to out/demo_bands.png.
//!
//! Run: `cargo run --release -p shoal-render --example demo_frame`

use glam::Vec2;
use shoal_render::{
    render, save_png, Camera, Circle, Frame, LineStyle, ParticleColouring, Polygon, RenderStyle,
    Rgba, Segment, Trail,
};

/// Side of the paper's triangular swimmer, m.
const SIDE: f32 = 2.0;
/// Scale thickness and length, m (SPEC defaults).
const SCALE_T: f32 = 0.05;
const SCALE_L: f32 = 1.5;
/// Particle radius, m (SPEC).
const RADIUS: f32 = 0.125;

/// A thin box from `node` along `dir`: 0.05 m behind the node to 1.45 m ahead.
fn scale(node: Vec2, dir: Vec2) -> Polygon {
    let n = dir.perp() * (SCALE_T * 0.5);
    let a = node - dir * 0.05;
    let b = node + dir * (SCALE_L - 0.05);
    Polygon {
        vertices: vec![a - n, b - n, b + n, a + n],
        fill: Rgba::rgb(30, 30, 30),
        stroke: Some(Rgba::rgb(230, 230, 230)),
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let centroid = Vec2::new(0.0, 0.0);
    let heading = 0.4f32;
    let r = SIDE / 3f32.sqrt();
    let dir = |a: f32| Vec2::new(a.cos(), a.sin());
    let nodes = [
        centroid + r * dir(heading),
        centroid + r * dir(heading + 2.0944),
        centroid + r * dir(heading - 2.0944),
    ];
    let mut frame = Frame {
        source: Some(Vec2::new(3.0, 2.5)),
        time: 12.34,
        ..Frame::default()
    };
    for (i, j) in [(0, 1), (0, 2), (1, 2)] {
        let d = (nodes[j] - nodes[i]).normalize();
        frame.polygons.push(scale(nodes[i], d));
        frame.polygons.push(scale(nodes[j], -d));
    }
    // The back spring (passive distance joint) as a thin dashed line inside the body.
    frame.segments.push(Segment {
        a: nodes[1] + (nodes[0] - nodes[1]) * 0.1,
        b: nodes[2] + (nodes[0] - nodes[2]) * 0.1,
        colour: Rgba::rgb(240, 90, 60),
        width_px: 1.0,
        style: LineStyle::Dashed,
    });
    for &n in &nodes {
        frame.circles.push(Circle {
            center: n,
            radius: 0.06,
            fill: Rgba::rgb(250, 250, 250),
            stroke: Some(Rgba::BLACK),
        });
    }
    // Curving tracks behind the swimmer, as the paper's Fig. 3: centre of mass (white) and
    // front node (grey).
    for (start, colour) in [
        (centroid, Rgba::WHITE),
        (nodes[0], Rgba::rgb(170, 170, 170)),
    ] {
        frame.trails.push(Trail {
            points: (0..60)
                .map(|k| {
                    let s = k as f32 * 0.05;
                    start - dir(heading) * s * 1.5 + dir(heading).perp() * (s * s * 0.2)
                })
                .collect(),
            colour,
            width_px: 2.0,
            style: LineStyle::Solid,
        });
    }

    // Particles on a lattice in a 7 m box, skipping those inside a scale; a vortex pair
    // gives a spread of speeds for the colour map.
    let spacing = 2.0 * RADIUS;
    let n = (7.0 / spacing) as i32;
    let layer = &mut frame.particles;
    layer.radius = RADIUS;
    for j in 0..n {
        for i in 0..n {
            let p = Vec2::new(i as f32, j as f32) * spacing - Vec2::splat(3.5);
            let inside_scale = frame.polygons.iter().any(|poly| {
                let v = &poly.vertices;
                let (a, b, c) = (v[0], v[1], v[3]);
                let (u, w) = (b - a, c - a);
                let t = (p - a).dot(u) / u.length_squared();
                let s = (p - a).dot(w) / w.length_squared();
                (-0.3..=1.3).contains(&t) && (-3.0..=4.0).contains(&s)
            });
            if inside_scale {
                continue;
            }
            let swirl = |c: Vec2, k: f32| {
                let d = p - c;
                d.perp() * k / (d.length_squared() + 0.3)
            };
            layer.positions.push(p);
            layer
                .velocities
                .push(swirl(Vec2::new(-1.5, -1.0), 0.25) + swirl(Vec2::new(1.5, -1.0), -0.25));
            layer.tags.push(((p.x + 3.5) / 1.0) as u32);
        }
    }
    println!("{} particles", frame.particles.positions.len());

    let bounds = frame.bounds().expect("scene is not empty");
    let camera = Camera::fit(bounds, 0.3, (800, 800))?;
    let image = render(&frame, &camera, &RenderStyle::default())?;
    save_png(&image, "out/demo.png")?;

    let bands = RenderStyle {
        colouring: ParticleColouring::ByTag,
        ..RenderStyle::paper_bands()
    };
    for p in &mut frame.polygons {
        p.stroke = None;
    }
    save_png(&render(&frame, &camera, &bands)?, "out/demo_bands.png")?;
    println!("wrote out/demo.png and out/demo_bands.png");
    Ok(())
}
