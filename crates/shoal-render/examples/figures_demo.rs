//! Synthetic versions of the paper's figures, to check their look:
//! out/fig_trajectories.png (Figs. 10-13), out/fig_traces.png (Fig. 14),
//! out/fig_quarters.png (Fig. 15).
//!
//! Run: `cargo run --release -p shoal-render --example figures_demo`

use glam::Vec2;
use shoal_render::figures::{
    stance_frame, PanelFigure, ParticleTrace, Run, StanceStyle, TraceFigure, TrajectoryFigure,
};
use shoal_render::{save_png, Circle, Frame, Rgba};

/// Deterministic pseudo-random numbers in [0, 1) (xorshift), so the demo needs no rand crate.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }
}

fn dir(a: f32) -> Vec2 {
    Vec2::new(a.cos(), a.sin())
}

fn triangle(c: Vec2, heading: f32) -> [Vec2; 3] {
    let r = 2.0 / 3f32.sqrt();
    [
        c + r * dir(heading),
        c + r * dir(heading + 2.0944),
        c + r * dir(heading - 2.0944),
    ]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);

    // 40 runs of a Braitenberg-like steerer from random starts towards the origin.
    let runs: Vec<Run> = (0..40)
        .map(|_| {
            let mut p = Vec2::new(rng.next() * 16.0 - 8.0, rng.next() * 16.0 - 8.0);
            let mut h = rng.next() * std::f32::consts::TAU;
            let mut pts = vec![p];
            for _ in 0..600 {
                let to = -p;
                let err = dir(h).perp_dot(to.normalize_or_zero());
                h += 0.04 * err.signum() * err.abs().sqrt() + 0.01 * (rng.next() - 0.5);
                p += dir(h) * 0.03;
                pts.push(p);
            }
            Run::from(pts)
        })
        .collect();
    let fig = TrajectoryFigure {
        title: Some("Swimmer A (synthetic)".into()),
        ..TrajectoryFigure::default()
    }
    .draw(&runs)?;
    save_png(&fig.image, "out/fig_trajectories.png")?;

    // Particle traces around a swimmer: swirls whose speed falls with distance.
    let body = triangle(Vec2::ZERO, 0.0);
    let mut traces = Vec::new();
    for _ in 0..1500 {
        let mut p = Vec2::new(rng.next() * 8.0 - 4.0, rng.next() * 8.0 - 4.0);
        if p.length() < 1.3 {
            continue;
        }
        let mut t = ParticleTrace::default();
        for _ in 0..40 {
            let behind = (p - Vec2::new(-1.2, 0.0)).length();
            let v = (p - Vec2::new(-1.2, 0.0)).perp() * 0.4 / (behind * behind + 0.5);
            p += v * 0.05;
            t.positions.push(p);
            t.speeds.push(v.length());
        }
        traces.push(t);
    }
    let mut overlay = Frame::default();
    for &n in &body {
        overlay.circles.push(Circle {
            center: n,
            radius: 0.06,
            fill: Rgba::WHITE,
            stroke: None,
        });
    }
    overlay.segments = stance_frame(body, body, &[], &StanceStyle::default()).segments;
    for s in &mut overlay.segments {
        s.colour = Rgba::WHITE;
    }
    let fig = TraceFigure {
        overlay: Some(overlay),
        ..TraceFigure::default()
    }
    .draw(&traces)?;
    save_png(&fig.image, "out/fig_traces.png")?;

    // Four quarters of a left turn: heading rises and the centroid barely moves.
    let style = StanceStyle::default();
    let quarters: Vec<Frame> = (0..4)
        .map(|q| {
            let (h0, h1) = (q as f32 * 0.06, (q + 1) as f32 * 0.06);
            let squeeze = |h: f32, s: f32| {
                let mut t = triangle(Vec2::new(0.02 * h, 0.0), h);
                t[1] += (t[0] - t[1]) * s;
                t
            };
            let s0 = 0.08 * (q as f32 * 1.57).sin();
            let s1 = 0.08 * ((q + 1) as f32 * 1.57).sin();
            let (a, b) = (squeeze(h0, s0), squeeze(h1, s1));
            let tracks: Vec<Vec<Vec2>> = (0..3)
                .map(|k| (0..=10).map(|i| a[k].lerp(b[k], i as f32 / 10.0)).collect())
                .collect();
            stance_frame(a, b, &tracks, &style)
        })
        .collect();
    let fig = PanelFigure::default().draw(&quarters)?;
    save_png(&fig.image, "out/fig_quarters.png")?;
    println!("wrote out/fig_trajectories.png, out/fig_traces.png, out/fig_quarters.png");
    Ok(())
}
