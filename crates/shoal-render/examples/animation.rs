//! A short synthetic animation written three ways: out/anim.gif (streamed), a PNG sequence in
//! out/anim_frames/, and out/anim.mp4 when ffmpeg is on PATH (otherwise the error says so
//! and the PNG frames remain).
//!
//! Run: `cargo run --release -p shoal-render --example animation`

use glam::Vec2;
use shoal_render::{
    render, Camera, Frame, GifWriter, ParticleLayer, PngSequence, RenderError, RenderStyle, Rgba,
    Trail,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n = 60;
    let camera = Camera::new(Vec2::ZERO, 8.0, (320, 320))?;
    let style = RenderStyle {
        colouring: shoal_render::ParticleColouring::BySpeed { max_speed: 1.0 },
        ..RenderStyle::default()
    };
    let fps = 20.0;
    let mut gif = GifWriter::create("out/anim.gif", 320, 320, GifWriter::delay_for_fps(fps))?;
    let mut seq = PngSequence::create("out/anim_frames")?;
    let mut trail = Trail {
        points: Vec::new(),
        colour: Rgba::WHITE,
        width_px: 1.5,
        style: shoal_render::LineStyle::Solid,
    };
    for k in 0..n {
        let t = k as f32 / fps;
        // A ring of particles spinning faster towards its centre.
        let mut layer = ParticleLayer {
            radius: 0.06,
            ..ParticleLayer::default()
        };
        for i in 0..800 {
            let r = 0.5 + 3.0 * (i as f32 / 800.0);
            let w = 0.6 / (r * r); // speed 0.6 / r: 1.2 m/s inside, 0.17 m/s at the rim
            let a = i as f32 * 2.399 + w * t;
            let p = r * Vec2::new(a.cos(), a.sin());
            layer.positions.push(p);
            layer.velocities.push(p.perp() * w);
        }
        trail
            .points
            .push(Vec2::new(2.0 * (0.8 * t).cos(), 2.0 * (0.8 * t).sin()));
        let frame = Frame {
            particles: layer,
            trails: vec![trail.clone()],
            source: Some(Vec2::new(2.5, 2.5)),
            time: t,
            ..Frame::default()
        };
        let img = render(&frame, &camera, &style)?;
        gif.add_frame(&img)?;
        seq.push(&img)?;
    }
    println!("wrote {}", gif.finish()?.display());
    match seq.encode_mp4(fps, "out/anim.mp4") {
        Ok(p) => println!("wrote {}", p.display()),
        Err(e @ RenderError::FfmpegNotFound { .. }) => println!("{e}"),
        Err(e) => return Err(e.into()),
    }
    Ok(())
}
