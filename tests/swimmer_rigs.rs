//! Hard cases for the rigid engine with the paper's swimmer rigs, without fluid: the triangular
//! swimmer driven at 14.32 Hz for 90 simulated seconds, and the jet swimmer's near-massless
//! vertex circles on their triangles.

use glam::Vec2;
use shoal_rigid::World;
use shoal_swimmers::jet::{JetController, JetStroke, JetSwimmerDef};
use shoal_swimmers::triangle::TriangleSwimmerDef;
use shoal_swimmers::{Pacemaker, SideDrive};

const DT: f32 = 1e-3;

/// 90 s of the triangular swimmer at the paper's settings (dt 1 ms, 1 velocity and 1 position
/// iteration, 0.5 m amplitude, 90 rad/s) with a 90-degree phase lead so the body also turns.
#[test]
fn triangle_rig_survives_90_seconds_at_paper_settings() {
    let mut world = World::new(Vec2::ZERO);
    let swimmer = TriangleSwimmerDef::default()
        .build(&mut world, Vec2::new(3.0, -2.0), 0.3)
        .unwrap();
    let pacemaker = Pacemaker::default();
    let drive = SideDrive {
        amplitude_left: 0.5,
        amplitude_right: 0.5,
        phase_left: 0.0,
        phase_right: std::f32::consts::FRAC_PI_2,
    };
    let bodies: Vec<_> = swimmer.body.bodies().collect();
    let (mut min_side, mut max_side) = ([f32::MAX; 3], [f32::MIN; 3]);
    let mut worst_hinge = 0.0f32;
    for step in 0..90_000 {
        let t = step as f32 * DT;
        let (l, r) = pacemaker.rest_lengths(t, &drive);
        swimmer.set_actuation(&mut world, l, r).unwrap();
        world.step(DT, 1, 1).unwrap();
        if step % 10 == 0 {
            for &b in &bodies {
                let body = world.body(b);
                assert!(
                    body.position().is_finite() && body.linear_velocity().is_finite(),
                    "non-finite state at step {step}"
                );
            }
            let sides = swimmer.side_lengths(&world);
            for k in 0..3 {
                min_side[k] = min_side[k].min(sides[k]);
                max_side[k] = max_side[k].max(sides[k]);
            }
            // Each scale hangs on its node: the revolute anchor (the scale's origin) must stay
            // on the node centre.
            for f in &swimmer.body.faces {
                for (node, scale) in [(f.a, f.scale_a), (f.b, f.scale_b)] {
                    let gap = world
                        .body(swimmer.body.nodes[node])
                        .position()
                        .distance(world.body(scale).position());
                    worst_hinge = worst_hinge.max(gap);
                }
            }
        }
    }
    // Actuated rest lengths span 1.5..2.5 m; the 100 Hz springs track them with a small lag,
    // so the sides must stay inside that span widened by 0.1 m. The passive 10 Hz back side is
    // squeezed by the others but must keep the scales overlapping (< 2.9 m, where a face would
    // open) and not fold past a scale length (> 1.45 m).
    for k in 0..2 {
        assert!(
            min_side[k] > 1.4 && max_side[k] < 2.6,
            "side {k}: {} .. {}",
            min_side[k],
            max_side[k]
        );
    }
    assert!(
        min_side[2] > 1.45 && max_side[2] < 2.9,
        "back: {} .. {}",
        min_side[2],
        max_side[2]
    );
    // Revolute position error: Box2D's NGS corrects it every step; 1 cm is 1/200 of a side.
    assert!(worst_hinge < 0.01, "worst hinge gap {worst_hinge}");
}

/// The jet swimmer's 2e-5 kg vertex circles are pinned to 0.47 kg triangles (mass ratio ~2e4)
/// and its chamber motors stroke at 45 rad/s for 10 s; every circle must stay on its vertex.
#[test]
fn jet_rig_keeps_its_vertex_circles_attached() {
    let mut world = World::new(Vec2::ZERO);
    // Without water the motors must accelerate the triangles' inertia alone: the stroke's peak
    // angular acceleration, 45² · 0.9 alpha_r = 478 rad/s², on a side triangle of about
    // 2 kg m² about the apex needs about 1000 N m, twice the default limit (chosen for water,
    // which carries part of the load; see `JetSwimmerDef::max_motor_torque`). With 500 N m
    // the saturated motors lag and the error reaches 0.5 rad, so this rig test of attachment
    // and tracking gives the motors room.
    let def = JetSwimmerDef {
        max_motor_torque: 1.0e4,
        ..JetSwimmerDef::default()
    };
    let swimmer = def.build(&mut world, Vec2::ZERO, 0.0).unwrap();
    let mass_ratio =
        world.body(swimmer.triangles[0]).mass() / world.body(swimmer.vertex_circles[0]).mass();
    assert!(mass_ratio > 1e4, "mass ratio {mass_ratio}");
    let mut controller = JetController {
        stroke: JetStroke::Both,
        start_time: 0.0,
        ..JetController::default()
    };
    let local = {
        let axis = def.axis_length();
        [Vec2::ZERO, Vec2::new(-axis, -0.15), Vec2::new(-axis, 0.15)]
    };
    let mut worst = 0.0f32;
    let mut worst_tracking = 0.0f32;
    for step in 0..10_000 {
        let t = step as f32 * DT;
        controller.apply(&mut world, &swimmer, t, DT).unwrap();
        world.step(DT, 1, 1).unwrap();
        for (ti, &tri) in swimmer.triangles.iter().enumerate() {
            let xf = world.body(tri).transform();
            for (v, &lv) in local.iter().enumerate() {
                let c = world.body(swimmer.vertex_circles[3 * ti + v]).position();
                assert!(c.is_finite(), "non-finite circle at step {step}");
                worst = worst.max(c.distance(xf.apply(lv)));
            }
        }
        if t > 1.0 {
            let reference = controller.reference_openings(&def, t + DT);
            let opening = swimmer.chamber_openings(&world);
            for k in 0..2 {
                worst_tracking = worst_tracking.max((reference[k] - opening[k]).abs());
            }
        }
    }
    // Box2D's revolute position solve accepts errors up to the linear slop (5 mm): staying
    // inside it means attached, not drifting (measured: about 1 mm at 1400 m/s² vertex
    // acceleration).
    assert!(
        worst < shoal_rigid::settings::LINEAR_SLOP,
        "worst circle offset {worst} m"
    );
    // Without water the motors only move inertia; feed-forward plus PI must track the 0.236 rad
    // stroke within 10 % of its amplitude once the start-up transient has passed (measured:
    // 0.012 rad, 5 %; a pure position loop would lag by rate/kp = 10.6/60 = 0.18 rad).
    assert!(
        worst_tracking < 0.1 * 0.9 * def.rest_spacing,
        "tracking error {worst_tracking} rad"
    );
}
