//! Pictures of a real simulation: a scale is drawn where the world has it, and a frame sequence
//! has the expected number of frames.

use glam::Vec2;
use shoal::frames::{frame_of, FrameRecorder};
use shoal_env::{Simulation, StepSettings, Swimmer, SwimmerSpec, Tank, TankDef};
use shoal_render::{pixel, render, Camera, RenderStyle, Rgba};
use shoal_swimmers::Chemotaxis;

fn small_sim() -> Simulation {
    let tank = Tank::new(TankDef {
        side: 6.0,
        ..TankDef::default()
    })
    .unwrap();
    Simulation::new(
        &SwimmerSpec::chemotaxis(Chemotaxis::SwimmerA),
        Vec2::ZERO,
        0.3,
        Box::new(tank),
        Vec2::new(2.0, 2.0),
        StepSettings::default(),
    )
    .unwrap()
}

#[test]
fn scale_and_particles_are_drawn_where_they_are() {
    let mut sim = small_sim();
    sim.run(5).unwrap();
    let frame = frame_of(&sim, &[], &[]);
    assert_eq!(
        frame.particles.positions.len(),
        sim.environment().fluid().unwrap().live_count()
    );
    let camera = Camera::new(Vec2::ZERO, 8.0, (400, 400)).unwrap();
    let style = RenderStyle::paper_bands();
    let image = render(&frame, &camera, &style).unwrap();
    let Swimmer::Triangle { swimmer, .. } = sim.swimmer() else {
        unreachable!()
    };
    // The middle of the left face's first scale (0.7 m along the face from its node; 50 px/m,
    // so the 5 cm scale is 2.5 px thick and covers its centre pixel).
    let scale = sim.world().body(swimmer.body.faces[0].scale_a);
    let mid = scale.transform().apply(Vec2::new(0.7, 0.0));
    let q = camera.world_to_pixel(mid);
    let c = pixel(&image, q.x as u32, q.y as u32).unwrap();
    assert!(c.distance(Rgba::rgb(20, 20, 30)) < 60, "scale pixel {c:?}");
    // Outside the tank walls (interior ±3 m, walls 1 m thick): no particle, no body, only
    // the background (the walls are grey, not the dark body colour).
    let outside = camera.world_to_pixel(Vec2::new(3.9, 3.9));
    let b = pixel(&image, outside.x as u32, outside.y as u32).unwrap();
    assert!(
        b.distance(Rgba::rgb(20, 20, 30)) > 60,
        "background pixel {b:?}"
    );
}

#[test]
fn frame_sequence_has_the_expected_count() {
    let dir = std::env::temp_dir().join(format!("shoal_frames_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut sim = small_sim();
    let mut frames =
        FrameRecorder::new(&dir, 10, 8.0, (160, 160), RenderStyle::default(), true).unwrap();
    for _ in 0..35 {
        sim.step().unwrap();
        frames.observe(&sim).unwrap();
    }
    // Steps 10, 20, 30.
    assert_eq!(frames.frames_written(), 3);
    frames.finish().unwrap();
    let pngs = std::fs::read_dir(&dir)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "png")
        })
        .count();
    assert_eq!(pngs, 3);
    let gif = std::fs::File::open(dir.join("animation.gif")).unwrap();
    let mut decoder = gif::DecodeOptions::new().read_info(gif).unwrap();
    let mut n = 0;
    while decoder.read_next_frame().unwrap().is_some() {
        n += 1;
    }
    assert_eq!(n, 3);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `shoal render` draws the frames of a scenario's window: 0.1 s to 0.3 s every 50 steps gives
/// the frames at steps 100, 150, 200, 250 and 300.
#[test]
fn shoal_render_writes_the_window_of_frames() {
    let dir = std::env::temp_dir().join(format!("shoal_render_cli_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let scenario = dir.join("tiny.ron");
    std::fs::write(
        &scenario,
        r#"(
    description: "tiny",
    environment: NoFluid,
    swimmer: Triangle(control: OpenLoop(amplitude_left: 0.5, amplitude_right: 0.5, phase_left: 0.0, phase_right: 0.0)),
    source: (3.0, 0.0),
    starts: List([(center: (0.0, 0.0), heading: 0.0)]),
    duration: 1.0,
)"#,
    )
    .unwrap();
    let frames = dir.join("frames");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_shoal"))
        .args([
            "render",
            scenario.to_str().unwrap(),
            "--out",
            frames.to_str().unwrap(),
        ])
        .args([
            "--every", "50", "--from", "0.1", "--to", "0.3", "--size", "120",
        ])
        .status()
        .unwrap();
    assert!(status.success());
    let pngs = std::fs::read_dir(&frames)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "png")
        })
        .count();
    assert_eq!(pngs, 5);
    assert!(frames.join("animation.gif").is_file());
    std::fs::remove_dir_all(&dir).unwrap();
}
