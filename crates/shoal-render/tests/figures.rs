//! The figure makers put data where their projections say.

use glam::Vec2;
use shoal_render::figures::{
    stance_frame, PanelFigure, ParticleTrace, Run, StanceStyle, TraceColouring, TraceFigure,
    TrajectoryFigure,
};
use shoal_render::{pixel, Circle, ColourMap, Frame, LineStyle, Pixmap, Projection, Rgba};

const RUN: Rgba = Rgba::rgb(0, 90, 255);

fn px(img: &Pixmap, proj: &Projection, p: Vec2) -> Rgba {
    let (x, y) = proj
        .pixel_index(p, img.width(), img.height())
        .unwrap_or_else(|| panic!("{p} is outside the image"));
    pixel(img, x, y).unwrap()
}

#[test]
fn trajectory_follows_a_known_straight_path_and_marks_the_source() {
    let source = Vec2::new(1.0, 2.0);
    let path: Vec<Vec2> = (0..=80)
        .map(|k| Vec2::new(-4.0 + 0.1 * k as f32, -3.0))
        .collect();
    let fig = TrajectoryFigure {
        source: Some(source),
        line_width_px: 3.0, // wide enough that pixel centres on the path are fully covered
        start_marker_px: 5.0,
        ..TrajectoryFigure::default()
    }
    .draw(&[Run {
        points: path,
        colour: Some(RUN),
    }])
    .unwrap();
    let proj = &fig.panels[0];
    // The path y = -3 maps to a row; sample along it away from the start marker.
    for x in [-3.0, -1.5, 0.0, 1.7, 3.5] {
        assert_eq!(
            px(&fig.image, proj, Vec2::new(x, -3.0)),
            RUN,
            "on path at x = {x}"
        );
    }
    // 0.5 m off the path is tens of pixels on a 900 px plot of ~9 m: no run colour there.
    for x in [-3.0, 0.0, 3.5] {
        assert_ne!(
            px(&fig.image, proj, Vec2::new(x, -2.5)),
            RUN,
            "off path at x = {x}"
        );
    }
    assert_eq!(
        px(&fig.image, proj, Vec2::new(-4.0, -3.0)),
        RUN,
        "start marker"
    );
    // The source marker's centre dot is drawn in the source colour (black by default).
    assert_eq!(px(&fig.image, proj, source), Rgba::BLACK, "source marker");
    // Equal axes: 1 m is the same number of pixels both ways.
    let d = proj.to_pixel(Vec2::new(1.0, 1.0)) - proj.to_pixel(Vec2::ZERO);
    assert!((d.x + d.y).abs() < 1e-3, "{d}"); // y flipped: dy = -dx
}

#[test]
fn trajectory_runs_get_distinct_colours_by_default() {
    let runs: Vec<Run> = (0..3)
        .map(|k| Run::from(vec![Vec2::new(-2.0, k as f32), Vec2::new(2.0, k as f32)]))
        .collect();
    let fig = TrajectoryFigure {
        line_width_px: 3.0,
        ..TrajectoryFigure::default()
    }
    .draw(&runs)
    .unwrap();
    let c: Vec<Rgba> = (0..3)
        .map(|k| px(&fig.image, &fig.panels[0], Vec2::new(0.5, k as f32)))
        .collect();
    // Categorical hues are 0.618 turns apart; 100 levels of channel difference is far more
    // than antialiasing could blur and far less than the palette separates.
    assert!(
        c[0].distance(c[1]) > 100 && c[1].distance(c[2]) > 100,
        "{c:?}"
    );
}

#[test]
fn traces_are_coloured_by_speed() {
    let slow = ParticleTrace {
        positions: (0..20)
            .map(|k| Vec2::new(-2.0 + 0.2 * k as f32, 1.0))
            .collect(),
        speeds: vec![0.0; 20],
    };
    let fast = ParticleTrace {
        positions: (0..20)
            .map(|k| Vec2::new(-2.0 + 0.2 * k as f32, -1.0))
            .collect(),
        speeds: vec![2.0; 20],
    };
    let map = ColourMap::Viridis;
    let fig = TraceFigure {
        colouring: TraceColouring::BySpeed {
            max_speed: Some(2.0),
            map,
        },
        line_width_px: 3.0,
        ..TraceFigure::default()
    }
    .draw(&[slow, fast])
    .unwrap();
    let proj = &fig.panels[0];
    let s = px(&fig.image, proj, Vec2::new(0.1, 1.0));
    let f = px(&fig.image, proj, Vec2::new(0.1, -1.0));
    // 64 speed bins, each drawn in its centre colour.
    assert_eq!(s, map.sample(0.5 / 64.0));
    assert_eq!(f, map.sample(63.5 / 64.0));
    assert!(s.distance(f) > 150, "{s:?} vs {f:?}");
}

#[test]
fn trace_figure_has_a_colour_bar_reaching_the_top_colour() {
    // All traces slow: the top of the map can only appear in the colour bar.
    let slow = ParticleTrace {
        positions: vec![Vec2::new(-1.0, 0.0), Vec2::new(1.0, 0.0)],
        speeds: vec![0.0, 0.0],
    };
    let map = ColourMap::Viridis;
    let fig = TraceFigure {
        colouring: TraceColouring::BySpeed {
            max_speed: Some(1.0),
            map,
        },
        ..TraceFigure::default()
    }
    .draw(&[slow])
    .unwrap();
    let top = map.sample(1.0);
    let img = &fig.image;
    let found = (0..img.height())
        .flat_map(|y| (0..img.width()).map(move |x| (x, y)))
        .filter(|&(x, y)| pixel(img, x, y).unwrap().distance(top) < 12)
        .count();
    // The bar's top rows (a few px of a ~300 px bar are within 12 levels of the end colour).
    assert!(found >= 16, "{found} pixels near the map's top colour");
}

#[test]
fn trace_figure_rejects_missing_speeds() {
    let t = ParticleTrace {
        positions: vec![Vec2::ZERO, Vec2::X],
        speeds: vec![1.0],
    };
    let err = TraceFigure::default().draw(&[t]).unwrap_err();
    assert!(err.to_string().contains("speeds"), "{err}");
}

#[test]
fn panels_share_one_scale_and_land_side_by_side() {
    let fill = [
        Rgba::rgb(255, 0, 0),
        Rgba::rgb(0, 160, 0),
        Rgba::rgb(0, 0, 255),
        Rgba::rgb(200, 0, 200),
    ];
    let frames: Vec<Frame> = (0..4)
        .map(|k| Frame {
            circles: vec![Circle {
                center: Vec2::new(k as f32 * 0.3, 0.0),
                radius: 0.3,
                fill: fill[k],
                stroke: None,
            }],
            ..Frame::default()
        })
        .collect();
    let figure = PanelFigure {
        panel_px: (100, 80),
        gap_px: 5,
        ..PanelFigure::default()
    };
    let fig = figure.draw(&frames).unwrap();
    assert_eq!(
        (fig.image.width(), fig.image.height()),
        (4 * 100 + 5 * 5, 80 + 2 * 5)
    );
    assert_eq!(fig.panels.len(), 4);
    for (k, proj) in fig.panels.iter().enumerate() {
        assert_eq!(proj.pixels_per_metre, fig.panels[0].pixels_per_metre);
        let c = Vec2::new(k as f32 * 0.3, 0.0);
        assert_eq!(px(&fig.image, proj, c), fill[k], "panel {k}");
        // Panel k's circle centre is inside panel k's column.
        let x = proj.to_pixel(c).x;
        assert!(
            x > (5 + k * 105) as f32 && x < (5 + k * 105 + 100) as f32,
            "{x}"
        );
    }
}

#[test]
fn stance_frame_has_dashed_start_solid_end_dotted_tracks() {
    let a = [
        Vec2::new(1.0, 0.0),
        Vec2::new(-0.5, 0.9),
        Vec2::new(-0.5, -0.9),
    ];
    let b = a.map(|p| p + Vec2::new(0.1, 0.0));
    let tracks: Vec<Vec<Vec2>> = (0..3).map(|k| vec![a[k], b[k]]).collect();
    let f = stance_frame(a, b, &tracks, &StanceStyle::default());
    let count = |s: LineStyle| f.segments.iter().filter(|g| g.style == s).count();
    assert_eq!(count(LineStyle::Dashed), 3);
    assert_eq!(count(LineStyle::Solid), 4); // end triangle + centroid-to-front line
    assert_eq!(f.trails.len(), 3);
    assert!(f.trails.iter().all(|t| t.style == LineStyle::Dotted));
    let heading = f.segments.last().unwrap();
    assert!((heading.a - (b[0] + b[1] + b[2]) / 3.0).length() < 1e-6);
    assert_eq!(heading.b, b[0]);
}

#[test]
fn paths_beyond_the_shown_bounds_are_clipped_to_the_plot_box() {
    let fig = TrajectoryFigure {
        bounds: Some(shoal_render::Aabb::new(Vec2::splat(-1.0), Vec2::splat(1.0))),
        line_width_px: 3.0,
        source: None,
        ..TrajectoryFigure::default()
    }
    .draw(&[Run {
        points: vec![Vec2::new(-5.0, 0.3), Vec2::new(5.0, 0.3)],
        colour: Some(RUN),
    }])
    .unwrap();
    let proj = &fig.panels[0];
    assert_eq!(
        px(&fig.image, proj, Vec2::new(0.5, 0.3)),
        RUN,
        "inside the box"
    );
    // Just outside the [-1, 1] box (~400 px/m: 40 px and 12 px out), still inside the image
    // margins (left ~100 px, right 20 px).
    for x in [-1.1, 1.03] {
        assert_ne!(
            px(&fig.image, proj, Vec2::new(x, 0.3)),
            RUN,
            "margin at x = {x}"
        );
    }
}

#[test]
fn uniform_traces_use_the_given_colour() {
    let c = Rgba::rgb(250, 120, 0);
    let t = ParticleTrace {
        positions: vec![Vec2::new(-1.0, 0.0), Vec2::new(1.0, 0.0)],
        speeds: Vec::new(), // not needed without speed colouring
    };
    let fig = TraceFigure {
        colouring: TraceColouring::Uniform(c),
        line_width_px: 3.0,
        ..TraceFigure::default()
    }
    .draw(&[t])
    .unwrap();
    assert_eq!(px(&fig.image, &fig.panels[0], Vec2::new(0.2, 0.0)), c);
}
