//! Any soft body in a run: the paper's triangle written as a `SoftBody` with oscillators or
//! sensor-modulated oscillators moves exactly as the built-in `Triangle` (every body's position,
//! angle and velocity equal bit for bit at every step); bad bodies are refused by element.

use glam::Vec2;
use shoal_env::{
    DragDef, DragEnvironment, Environment, NoFluid, ParticleCloud, ParticleCloudDef, Scenario,
    Simulation, StepSettings, SwimmerSpec, TriangleControl,
};
use shoal_swimmers::triangle::TriangleSwimmerDef;
use shoal_swimmers::{
    Chemotaxis, EdgeDrive, Modulated, Oscillators, Pacemaker, Rhythm, SideDrive, SoftController,
    SoftSwimmerDef, StrokeShape,
};

fn soft_triangle(controller: SoftController) -> SwimmerSpec {
    SwimmerSpec::SoftBody {
        body: SoftSwimmerDef::triangle(&TriangleSwimmerDef::default(), 2.0),
        controller,
    }
}

fn state_bits(sim: &Simulation) -> Vec<[u32; 5]> {
    sim.swimmer()
        .bodies()
        .iter()
        .map(|&b| {
            let body = sim.world().body(b);
            let (p, v) = (body.position(), body.linear_velocity());
            [p.x, p.y, body.angle(), v.x, v.y].map(f32::to_bits)
        })
        .collect()
}

/// Steps both swimmers side by side and asserts identical states at every step.
fn assert_same_trajectory(
    a: &SwimmerSpec,
    b: &SwimmerSpec,
    env: impl Fn() -> Box<dyn Environment>,
    heading: f32,
    steps: u64,
) {
    let source = Vec2::new(6.0, -3.5);
    let center = Vec2::new(-1.0, 0.5);
    let s = StepSettings::default();
    let mut x = Simulation::new(a, center, heading, env(), source, s).unwrap();
    let mut y = Simulation::new(b, center, heading, env(), source, s).unwrap();
    assert_eq!(state_bits(&x), state_bits(&y), "built differently");
    for i in 0..steps {
        x.step().unwrap();
        y.step().unwrap();
        assert_eq!(state_bits(&x), state_bits(&y), "diverged at step {i}");
    }
    // The record agrees too (sensors and drives of the last step).
    assert_eq!(x.sample(), y.sample());
}

fn drag() -> Box<dyn Environment> {
    Box::new(DragEnvironment::new(DragDef::default()))
}

#[test]
fn open_loop_gait_as_soft_body_is_the_triangle_bit_for_bit() {
    for shape in [
        StrokeShape::Sine,
        StrokeShape::Asymmetric {
            contraction_fraction: 0.3,
        },
    ] {
        let drive = SideDrive {
            amplitude_left: 0.5,
            amplitude_right: 0.35,
            phase_left: 0.0,
            phase_right: 1.2,
        };
        let triangle = SwimmerSpec::Triangle {
            body: TriangleSwimmerDef::default(),
            pacemaker: Pacemaker {
                shape,
                ..Pacemaker::default()
            },
            control: TriangleControl::OpenLoop(drive),
        };
        let soft = soft_triangle(SoftController::Oscillators(Oscillators {
            rhythm: Rhythm {
                shape,
                ..Rhythm::default()
            },
            edges: vec![
                EdgeDrive {
                    amplitude: 0.5,
                    phase: 0.0,
                },
                EdgeDrive {
                    amplitude: 0.35,
                    phase: 1.2,
                },
            ],
        }));
        // 2 s: 0.7 s settling then 1.3 s (18 strokes) of swimming in drag.
        assert_same_trajectory(&triangle, &soft, drag, 0.0, 2000);
    }
}

#[test]
fn swimmers_a_b_c_as_modulated_oscillators_are_bit_for_bit_identical() {
    for kind in [
        Chemotaxis::SwimmerA,
        Chemotaxis::SwimmerB,
        Chemotaxis::SwimmerC,
    ] {
        let soft = soft_triangle(SoftController::Modulated(Modulated::swimmer(kind)));
        assert_same_trajectory(&SwimmerSpec::chemotaxis(kind), &soft, drag, 0.0, 2000);
    }
}

#[test]
fn swimmer_b_in_the_particle_cloud_is_bit_for_bit_identical() {
    let kind = Chemotaxis::SwimmerB;
    let soft = soft_triangle(SoftController::Modulated(Modulated::swimmer(kind)));
    let cloud = || -> Box<dyn Environment> {
        Box::new(ParticleCloud::new(ParticleCloudDef::default()).unwrap())
    };
    // 1 s: 0.3 s of strokes among ~1,400 particles (a few seconds of test time).
    assert_same_trajectory(&SwimmerSpec::chemotaxis(kind), &soft, cloud, 0.0, 1000);
}

#[test]
fn at_other_headings_only_the_placement_rounding_differs() {
    // Triangle places node k at r (cos(h + k 2pi/3), sin(h + k 2pi/3)); the soft body rotates
    // r (cos(k 2pi/3), sin(k 2pi/3)) by h. Both are within a few f32 ulps of the same point, so
    // bit-equality holds only at heading 0; elsewhere the runs agree to the rounding of that
    // placement, which the 1 s run (no fluid, so no chaos) keeps small: 1e-4 m.
    let kind = Chemotaxis::SwimmerA;
    let soft = soft_triangle(SoftController::Modulated(Modulated::swimmer(kind)));
    let s = StepSettings::default();
    let run = |spec: &SwimmerSpec| {
        let mut sim = Simulation::new(
            spec,
            Vec2::ZERO,
            1.0,
            Box::new(NoFluid),
            Vec2::new(5.0, 5.0),
            s,
        )
        .unwrap();
        sim.run(1000).unwrap();
        sim.pose()
    };
    let (a, b) = (run(&SwimmerSpec::chemotaxis(kind)), run(&soft));
    assert!(a.center.distance(b.center) < 1e-4, "{a:?} vs {b:?}");
    assert!((a.heading - b.heading).abs() < 1e-4);
}

fn scenario_with_body(body: &str) -> String {
    format!(
        "(environment: NoFluid, swimmer: SoftBody(body: {body}, controller: Oscillators(edges: [(amplitude: 0.3, phase: 0.0)])), starts: List([(center: (0.0, 0.0))]), duration: 1.0)"
    )
}

#[test]
fn a_soft_body_runs_from_a_scenario_file() {
    // A square of two triangles, one diagonal actuated, sides 2 m.
    let body = "(vertices: [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)], triangles: [(0, 1, 2), (0, 2, 3)], \
        edges: [(a: 0, b: 1, frequency_hz: 10.0, damping_ratio: 1.0), (a: 1, b: 2, frequency_hz: 10.0, damping_ratio: 1.0), \
        (a: 2, b: 3, frequency_hz: 10.0, damping_ratio: 1.0), (a: 3, b: 0, frequency_hz: 10.0, damping_ratio: 1.0), \
        (a: 0, b: 2, frequency_hz: 100.0, damping_ratio: 1.0, actuated: true)], front: 1)";
    let text = scenario_with_body(body);
    let scenario = Scenario::parse(&text, "square.ron").unwrap();
    let mut sim = scenario.simulation(0).unwrap();
    sim.run(1000).unwrap();
    assert!(sim.pose().center.is_finite());
    // Written back and read again: the same scenario.
    assert_eq!(
        Scenario::parse(&scenario.to_ron(), "again").unwrap(),
        scenario
    );
}

/// A 2 m x 0.5 m rectangle, its diagonal actuated; `long` and `short` are extra fields of the long
/// and short sides (their scale lengths).
fn rectangle(long: &str, short: &str) -> String {
    format!(
        "(vertices: [(-1.0, -0.25), (1.0, -0.25), (1.0, 0.25), (-1.0, 0.25)], triangles: [(0, 1, 2), (0, 2, 3)], \
        edges: [(a: 0, b: 1, frequency_hz: 10.0, damping_ratio: 1.0{long}), (a: 1, b: 2, frequency_hz: 10.0, damping_ratio: 1.0{short}), \
        (a: 2, b: 3, frequency_hz: 10.0, damping_ratio: 1.0{long}), (a: 3, b: 0, frequency_hz: 10.0, damping_ratio: 1.0{short}), \
        (a: 0, b: 2, frequency_hz: 100.0, damping_ratio: 1.0, actuated: true)], front: 1)"
    )
}

#[test]
fn exterior_edges_of_very_different_lengths_each_get_their_own_scales() {
    // One scale size cannot fit sides of 2 m and 0.5 m (reach < 0.5 m and 2 reach > 2 m): the
    // body's default 1.5 m scales are refused on the first short side, named.
    let e = Scenario::parse(&scenario_with_body(&rectangle("", "")), "one_size.ron")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("swimmer.body.edges")
            && e.contains("(1, (1, 2), 0.5")
            && e.contains("does not fit its scales"),
        "{e}"
    );
    // Scales sized per edge (reach 0.75 of each side, overhang 0.05 m) fit, and the body runs.
    let text = scenario_with_body(&rectangle(", scale_length: 1.55", ", scale_length: 0.425"));
    let scenario = Scenario::parse(&text, "per_edge.ron").unwrap();
    let mut sim = scenario.simulation(0).unwrap();
    sim.run(200).unwrap();
    assert!(sim.pose().center.is_finite() && sim.pose().heading.is_finite());
    assert_eq!(
        Scenario::parse(&scenario.to_ron(), "again").unwrap(),
        scenario
    );
    // An actuated long side whose base rest length its scales do not fit (reach 1.5 m, so
    // 2 x 1.5 = 3 m is too long) is refused, named, before it runs.
    let stretched = text.replace(
        "(a: 0, b: 1, frequency_hz: 10.0, damping_ratio: 1.0, scale_length: 1.55)",
        "(a: 0, b: 1, frequency_hz: 10.0, damping_ratio: 1.0, scale_length: 1.55, actuated: true, rest_length: Some(3.0))",
    );
    assert_ne!(stretched, text);
    let stretched = stretched.replace(
        "edges: [(amplitude: 0.3, phase: 0.0)]",
        "edges: [(amplitude: 0.3, phase: 0.0), (amplitude: 0.3, phase: 0.0)]",
    );
    let e = Scenario::parse(&stretched, "stretched.ron")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("swimmer.body.edges.rest_length") && e.contains("(0, 3.0, 1.55)"),
        "{e}"
    );
    // Scales on an interior edge (the diagonal) are refused, named.
    let diagonal = text.replace("actuated: true)", "actuated: true, scale_length: 1.0)");
    let e = Scenario::parse(&diagonal, "diagonal.ron")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("swimmer.body.edges.scale_length") && e.contains("only for exterior edges"),
        "{e}"
    );
}

#[test]
fn bad_bodies_are_refused_naming_the_element() {
    let edges = "edges: [(a: 0, b: 1, frequency_hz: 10.0, damping_ratio: 1.0, actuated: true), \
        (a: 1, b: 2, frequency_hz: 10.0, damping_ratio: 1.0), (a: 2, b: 0, frequency_hz: 10.0, damping_ratio: 1.0)]";
    let cases = [
        // Clockwise: inverted.
        (
            format!("(vertices: [(0.0, 0.0), (0.0, 2.0), (2.0, 0.0)], triangles: [(0, 1, 2)], {edges})"),
            "inverted",
        ),
        // Collinear: degenerate.
        (
            format!("(vertices: [(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)], triangles: [(0, 1, 2)], {edges})"),
            "degenerate",
        ),
        // Sides of 0.5 m cannot hold 1.5 m scales.
        (
            format!("(vertices: [(0.0, 0.0), (0.5, 0.0), (0.0, 0.5)], triangles: [(0, 1, 2)], {edges})"),
            "does not fit its scales",
        ),
        // A side without an edge.
        (
            "(vertices: [(0.0, 0.0), (2.0, 0.0), (0.0, 2.0)], triangles: [(0, 1, 2)], edges: [(a: 0, b: 1, frequency_hz: 10.0, damping_ratio: 1.0, actuated: true)])".to_string(),
            "triangle side has no edge",
        ),
    ];
    for (body, want) in cases {
        let e = Scenario::parse(&scenario_with_body(&body), "bad.ron")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(want) && e.contains("swimmer.body"),
            "{want}: {e}"
        );
    }
    // Two triangles touching at one vertex: a pinched boundary.
    let bow = "(vertices: [(0.0, 0.0), (2.0, -1.0), (2.0, 1.0), (-2.0, 1.0), (-2.0, -1.0)], triangles: [(0, 1, 2), (0, 3, 4)], \
        edges: [(a: 0, b: 1, frequency_hz: 10.0, damping_ratio: 1.0, actuated: true), (a: 1, b: 2, frequency_hz: 10.0, damping_ratio: 1.0), \
        (a: 2, b: 0, frequency_hz: 10.0, damping_ratio: 1.0), (a: 0, b: 3, frequency_hz: 10.0, damping_ratio: 1.0), \
        (a: 3, b: 4, frequency_hz: 10.0, damping_ratio: 1.0), (a: 4, b: 0, frequency_hz: 10.0, damping_ratio: 1.0)])";
    let e = Scenario::parse(&scenario_with_body(bow), "bow.ron")
        .unwrap_err()
        .to_string();
    assert!(e.contains("pinched"), "{e}");
    // A controller with the wrong number of edges.
    let good = format!(
        "(vertices: [(0.0, 0.0), (2.0, 0.0), (0.0, 2.0)], triangles: [(0, 1, 2)], {edges})"
    );
    let text = scenario_with_body(&good).replace(
        "edges: [(amplitude: 0.3, phase: 0.0)]",
        "edges: [(amplitude: 0.3, phase: 0.0), (amplitude: 0.3, phase: 0.0)]",
    );
    let e = Scenario::parse(&text, "c.ron").unwrap_err().to_string();
    assert!(e.contains("swimmer.controller.edges"), "{e}");
}
