//! Rendering speed: 25k particles into a 1024x1024 frame (target well under 100 ms).

use criterion::{criterion_group, criterion_main, Criterion};
use glam::Vec2;
use shoal_render::{render, Camera, Frame, GifWriter, Overlay, ParticleLayer, RenderStyle};

/// A 20 m tank's worth of particles on a jittered lattice, with a swirl of velocities.
fn scene(n_side: usize) -> Frame {
    let spacing = 20.0 / n_side as f32;
    let mut positions = Vec::with_capacity(n_side * n_side);
    let mut velocities = Vec::with_capacity(n_side * n_side);
    for j in 0..n_side {
        for i in 0..n_side {
            let jitter = ((i * 7 + j * 13) % 10) as f32 * 0.03 * spacing;
            let p = Vec2::new(
                i as f32 * spacing - 10.0 + jitter,
                j as f32 * spacing - 10.0,
            );
            positions.push(p);
            velocities.push(Vec2::new(-p.y, p.x) * 0.05);
        }
    }
    Frame {
        particles: ParticleLayer {
            positions,
            velocities,
            radius: 0.025,
            ..ParticleLayer::default()
        },
        source: Some(Vec2::ZERO),
        ..Frame::default()
    }
}

fn bench_render(c: &mut Criterion) {
    let frame = scene(158); // 24,964 particles
    let camera = Camera::new(Vec2::ZERO, 20.0, (1024, 1024)).unwrap();
    let style = RenderStyle {
        overlay: Overlay::default(),
        ..RenderStyle::default()
    };
    c.bench_function("render_25k_particles_1024", |b| {
        b.iter(|| render(&frame, &camera, &style).unwrap())
    });
    let no_source = Frame {
        source: None,
        ..frame.clone()
    };
    c.bench_function("render_25k_particles_1024_no_gradient", |b| {
        b.iter(|| render(&no_source, &camera, &style).unwrap())
    });
}

/// Quantising and LZW-encoding one 1024x1024 frame into a streaming GIF.
fn bench_gif(c: &mut Criterion) {
    let frame = scene(158);
    let camera = Camera::new(Vec2::ZERO, 20.0, (1024, 1024)).unwrap();
    let img = render(&frame, &camera, &RenderStyle::default()).unwrap();
    let path = std::env::temp_dir().join("shoal_render_bench.gif");
    let mut gif = GifWriter::create(&path, 1024, 1024, 4).unwrap();
    c.bench_function("gif_add_frame_1024", |b| {
        b.iter(|| gif.add_frame(&img).unwrap())
    });
    drop(gif);
    let _ = std::fs::remove_file(path);
}

criterion_group!(benches, bench_render, bench_gif);
criterion_main!(benches);
