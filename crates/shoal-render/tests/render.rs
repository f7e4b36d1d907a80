//! Pixel-level checks of `render`: things are drawn where the camera says, and only there.

use glam::Vec2;
use shoal_render::{
    pixel, render, Aabb, Camera, Frame, LineStyle, Overlay, ParticleColouring, ParticleLayer,
    Polygon, RenderError, RenderStyle, Rgba, Segment,
};

const BG: Rgba = Rgba::rgb(10, 20, 30);
const PARTICLE: Rgba = Rgba::rgb(250, 250, 250);
const SCALE: Rgba = Rgba::rgb(200, 40, 40);
const JOINT: Rgba = Rgba::rgb(40, 200, 40);
const MARKER: Rgba = Rgba::rgb(255, 200, 0);

/// 10 m wide, 200 x 200 px: 20 px/m, world origin at pixel (100, 100).
fn camera() -> Camera {
    Camera::new(Vec2::ZERO, 10.0, (200, 200)).unwrap()
}

fn plain_style() -> RenderStyle {
    RenderStyle {
        colouring: ParticleColouring::Uniform(PARTICLE),
        background: BG,
        source_tone: BG, // no gradient: the background must stay exactly BG
        source_marker: MARKER,
        source_marker_px: 4.0,
        overlay: Overlay::none(),
        ..RenderStyle::default()
    }
}

fn scene() -> Frame {
    Frame {
        particles: ParticleLayer {
            positions: vec![Vec2::new(-3.0, 3.0)],
            radius: 0.2, // 4 px
            ..ParticleLayer::default()
        },
        // A 2 m x 0.3 m scale centred at (2, 2): pixels x 120..160, y 57..63.
        polygons: vec![Polygon {
            vertices: vec![
                Vec2::new(1.0, 1.85),
                Vec2::new(3.0, 1.85),
                Vec2::new(3.0, 2.15),
                Vec2::new(1.0, 2.15),
            ],
            fill: SCALE,
            stroke: None,
        }],
        segments: vec![Segment {
            a: Vec2::new(-4.0, -3.0),
            b: Vec2::new(0.0, -3.0),
            colour: JOINT,
            width_px: 3.0,
            style: LineStyle::Solid,
        }],
        source: Some(Vec2::new(3.0, -3.0)),
        ..Frame::default()
    }
}

/// Pixel containing world point `p` under `camera()`.
fn at(p: Vec2) -> (u32, u32) {
    camera().projection().pixel_index(p, 200, 200).unwrap()
}

fn px(img: &shoal_render::Pixmap, p: Vec2) -> Rgba {
    let (x, y) = at(p);
    pixel(img, x, y).unwrap()
}

#[test]
fn camera_maps_world_to_pixels_with_y_up() {
    let cam = camera();
    // Exact in f32: 20 px/m and centre (100, 100) are representable.
    assert_eq!(cam.world_to_pixel(Vec2::ZERO), Vec2::new(100.0, 100.0));
    assert_eq!(
        cam.world_to_pixel(Vec2::new(1.0, 0.0)),
        Vec2::new(120.0, 100.0)
    );
    // World +y is image up, i.e. smaller row index.
    assert_eq!(
        cam.world_to_pixel(Vec2::new(0.0, 1.0)),
        Vec2::new(100.0, 80.0)
    );
    let back = cam.projection().to_world(Vec2::new(37.0, 151.0));
    assert!((back - Vec2::new(-3.15, -2.55)).length() < 1e-5, "{back}");
}

#[test]
fn camera_fit_contains_box_with_margin() {
    let b = Aabb::new(Vec2::new(-1.0, 0.0), Vec2::new(3.0, 1.0));
    let cam = Camera::fit(b, 0.5, (400, 200)).unwrap();
    let v = cam.visible();
    // Width limits: 4 m + 2 * 0.5 m = 5 m across 400 px; height 2.5 m >= 1 m + 1 m.
    assert!((cam.width_m - 5.0).abs() < 1e-5);
    assert!(v.min.x <= -1.5 + 1e-5 && v.max.x >= 3.5 - 1e-5);
    assert!(v.min.y <= -0.5 + 1e-5 && v.max.y >= 1.5 - 1e-5);
}

#[test]
fn shapes_are_where_they_must_be_and_nowhere_else() {
    let img = render(&scene(), &camera(), &plain_style()).unwrap();
    assert_eq!(px(&img, Vec2::new(-3.0, 3.0)), PARTICLE, "particle centre");
    assert_eq!(px(&img, Vec2::new(2.0, 2.0)), SCALE, "scale polygon centre");
    assert_eq!(
        px(&img, Vec2::new(1.2, 2.0)),
        SCALE,
        "inside the scale near its end"
    );
    assert_eq!(px(&img, Vec2::new(-2.0, -3.0)), JOINT, "segment middle");
    assert_eq!(
        px(&img, Vec2::new(3.0, -3.0)),
        MARKER,
        "source marker centre"
    );
    // Background: beside each item by more than its size plus one pixel of antialiasing.
    for p in [
        Vec2::new(-3.0, 2.5),  // 10 px below the 4 px particle
        Vec2::new(2.0, 2.5),   // 7 px above the scale's top edge
        Vec2::new(3.3, 2.0),   // 6 px right of its end
        Vec2::new(-2.0, -2.7), // 6 px above a 3 px line
        Vec2::new(0.5, -3.0),  // 10 px past the segment's end
        Vec2::new(3.5, -3.0),  // 10 px right of the marker centre (radius 4 + outline)
        Vec2::new(0.0, 0.0),
        Vec2::new(-4.9, -4.9),
    ] {
        assert_eq!(px(&img, p), BG, "background expected at {p}");
    }
    let drawn = (0..200)
        .flat_map(|y| (0..200).map(move |x| (x, y)))
        .filter(|&(x, y)| pixel(&img, x, y).unwrap() != BG)
        .count();
    // Expected ink: particle ~pi*4^2 = 50, scale 40x6 = 240, line 80x3 = 240, marker
    // ~pi*5^2 = 80 (with outline): ~610 px. Allow antialiased fringes (~+60%) but catch
    // anything drawn at large (which would be thousands).
    assert!(
        (450..1000).contains(&drawn),
        "{drawn} non-background pixels"
    );
}

#[test]
fn speed_colouring_separates_fast_and_slow() {
    let frame = Frame {
        particles: ParticleLayer {
            positions: vec![Vec2::new(-2.0, 0.0), Vec2::new(2.0, 0.0)],
            velocities: vec![Vec2::new(0.0, 0.01), Vec2::new(1.0, 0.0)],
            radius: 0.2,
            ..ParticleLayer::default()
        },
        ..Frame::default()
    };
    let style = RenderStyle {
        colouring: ParticleColouring::BySpeed { max_speed: 1.0 },
        ..plain_style()
    };
    let img = render(&frame, &camera(), &style).unwrap();
    let slow = px(&img, Vec2::new(-2.0, 0.0));
    let fast = px(&img, Vec2::new(2.0, 0.0));
    // Particles are coloured through the 256-entry table, so compare with it exactly.
    let lut = style.colour_map.lut();
    assert_eq!(slow, lut.get(0.01));
    assert_eq!(fast, lut.get(1.0));
    // Viridis ends differ by hundreds of levels; 150 is far beyond antialiasing or rounding.
    assert!(slow.distance(fast) > 150, "{slow:?} vs {fast:?}");
}

#[test]
fn tag_colouring_alternates_black_and_white() {
    let frame = Frame {
        particles: ParticleLayer {
            positions: vec![Vec2::new(-2.0, 0.0), Vec2::new(2.0, 0.0)],
            tags: vec![4, 7],
            radius: 0.2,
            ..ParticleLayer::default()
        },
        ..Frame::default()
    };
    let style = RenderStyle {
        colouring: ParticleColouring::ByTag,
        ..plain_style()
    };
    let img = render(&frame, &camera(), &style).unwrap();
    assert_eq!(px(&img, Vec2::new(-2.0, 0.0)), Rgba::BLACK);
    assert_eq!(px(&img, Vec2::new(2.0, 0.0)), Rgba::WHITE);
}

#[test]
fn gradient_background_falls_with_distance_from_source() {
    let frame = Frame {
        source: Some(Vec2::ZERO),
        ..Frame::default()
    };
    let style = RenderStyle {
        background: Rgba::BLACK,
        source_tone: Rgba::rgb(200, 200, 200),
        gradient_falloff_m: 2.0,
        ..plain_style()
    };
    let img = render(&frame, &camera(), &style).unwrap();
    let near = px(&img, Vec2::new(1.0, 0.0)).r;
    let mid = px(&img, Vec2::new(2.0, 0.0)).r;
    let far = px(&img, Vec2::new(4.5, 0.0)).r;
    assert!(near > mid && mid > far, "{near} {mid} {far}");
    // At 2 m = one falloff length: 200 / e = 73.6, +-2 levels for pixel-centre offset.
    assert!((mid as f32 - 73.6).abs() < 2.0, "{mid}");
}

#[test]
fn invalid_inputs_are_rejected_with_the_field_named() {
    let mut frame = scene();
    frame.particles.velocities = vec![Vec2::ZERO; 3];
    let err = render(&frame, &camera(), &RenderStyle::default()).unwrap_err();
    assert!(
        matches!(
            err,
            RenderError::InvalidParameter {
                field: "particles.velocities",
                ..
            }
        ),
        "{err}"
    );
    let err = Camera::new(Vec2::ZERO, 0.0, (10, 10)).unwrap_err();
    assert!(err.to_string().contains("camera.width_m"), "{err}");
    let style = RenderStyle {
        colouring: ParticleColouring::BySpeed {
            max_speed: f32::NAN,
        },
        ..RenderStyle::default()
    };
    let err = render(&Frame::default(), &camera(), &style).unwrap_err();
    assert!(err.to_string().contains("max_speed"), "{err}");
}

#[test]
fn non_finite_and_off_screen_particles_are_skipped() {
    let frame = Frame {
        particles: ParticleLayer {
            positions: vec![
                Vec2::new(f32::NAN, 0.0),
                Vec2::new(1e30, -1e30),
                Vec2::new(5.05, 0.0), // just outside the right edge (5 m): only a fringe
                Vec2::new(0.0, 0.0),
            ],
            radius: 0.2,
            ..ParticleLayer::default()
        },
        ..Frame::default()
    };
    let img = render(&frame, &camera(), &plain_style()).unwrap();
    assert_eq!(px(&img, Vec2::ZERO), PARTICLE);
    assert_eq!(
        px(&img, Vec2::new(4.99, 0.0)),
        PARTICLE,
        "edge particle's visible part"
    );
}

#[test]
fn group_colouring_cycles_the_palette() {
    let frame = Frame {
        particles: ParticleLayer {
            positions: vec![
                Vec2::new(-2.0, 0.0),
                Vec2::new(0.0, 0.0),
                Vec2::new(2.0, 0.0),
            ],
            groups: vec![0, 1, 2],
            radius: 0.2,
            ..ParticleLayer::default()
        },
        ..Frame::default()
    };
    let style = RenderStyle {
        colouring: ParticleColouring::ByGroup,
        group_palette: vec![Rgba::rgb(255, 0, 0), Rgba::rgb(0, 0, 255)],
        ..plain_style()
    };
    let img = render(&frame, &camera(), &style).unwrap();
    assert_eq!(px(&img, Vec2::new(-2.0, 0.0)), Rgba::rgb(255, 0, 0));
    assert_eq!(px(&img, Vec2::new(0.0, 0.0)), Rgba::rgb(0, 0, 255));
    assert_eq!(
        px(&img, Vec2::new(2.0, 0.0)),
        Rgba::rgb(255, 0, 0),
        "group 2 wraps to 0"
    );
}
