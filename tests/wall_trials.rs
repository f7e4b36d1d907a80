//! An evaluation cannot score the wall push-off (docs/walls.md): the synchronous gait swims at
//! a wall of a 6 m tank; with `Walls::Allow` what the wall gives it scores, with the default
//! `Walls::EndTrial` nothing after the first contact does, and `Walls::Fail` fails the genome.

use glam::Vec2;
use shoal_env::{EnvironmentDef, Start, Starts, TankDef};
use shoal_evolve::{
    evaluate_swimmer, Encoding, EvaluationSpec, Fitness, GaitEncoding, Status, Walls,
};
use shoal_swimmers::StrokeShape;

/// The gait started at `x` (m) facing the wall at x = 3 m.
fn spec(walls: Walls, x: f32, duration: f64) -> EvaluationSpec {
    EvaluationSpec {
        encoding: Encoding::Gait(GaitEncoding::default()),
        environment: Some(EnvironmentDef::Tank(TankDef {
            side: 6.0,
            ..TankDef::default()
        })),
        source: Vec2::new(100.0, 0.0),
        starts: Starts::List(vec![Start {
            center: Vec2::new(x, 0.0),
            heading: 0.0,
        }]),
        duration,
        step: Default::default(),
        // Displacement away from the wall: what a push-off earns.
        fitness: Fitness::Distance {
            direction: Some(Vec2::new(-1.0, 0.0)),
        },
        seed: 0,
        walls,
    }
}

fn sync_gait() -> shoal_env::SwimmerSpec {
    shoal::experiments::open_loop_gait(0.0, 0.0, 90.0, StrokeShape::Sine)
}

/// From x = −1.0 m the scales reach the wall at about 3.6 s and the swimmer leaves it
/// backwards: by 5.5 s it is about 3 m back from where it touched (measured: 2.97 m; it swims
/// at about 1.4 m/s in open water). Allowed, that return scores; ended at the wall, the measures
/// are those of the pose at the first contact, which a plain run stopped there confirms.
#[test]
fn the_push_off_scores_only_when_walls_are_allowed() {
    let (x, duration) = (-1.0, 5.5);
    let allowed = evaluate_swimmer(&sync_gait(), 0, &spec(Walls::Allow, x, duration));
    let ended = evaluate_swimmer(&sync_gait(), 0, &spec(Walls::EndTrial, x, duration));
    assert_eq!(allowed.status, Status::Ok);
    assert_eq!(ended.status, Status::Ok);
    let (a, e) = (&allowed.measures[0], &ended.measures[0]);
    eprintln!(
        "away from the wall: Allow {:.3} m, EndTrial {:.3} m, contact at {:?} s",
        allowed.fitness, ended.fitness, e.wall_contact_s
    );
    // Up to the contact both ran the same steps.
    assert_eq!(a.wall_contact_s, e.wall_contact_s);
    let t = e.wall_contact_s.expect("the swimmer reaches the wall");
    assert!((1.5..5.0).contains(&t), "contact at {t} s");
    // The policy matters here: after the contact the swimmer is carried more than 1.5 m back
    // (a bound well below the measured 2.97 m, so that a changed stroke phase at arrival does not
    // hide the case; below it, pick another start).
    assert!(
        allowed.fitness - ended.fitness > 1.5,
        "no return from the wall in this case: {} against {}",
        allowed.fitness,
        ended.fitness
    );
    // Ended: the pose at the contact, found by stepping the same scenario until it touches.
    let scenario = spec(Walls::EndTrial, x, duration).scenario(sync_gait(), 0);
    let mut sim = scenario.simulation(0).unwrap();
    while sim.wall_contact().first.is_none() {
        sim.step().unwrap();
    }
    assert_eq!(e.end, sim.pose().center);
    // It swam only towards the wall, and speed is still over the whole duration.
    assert!(
        ended.fitness < -1.0,
        "{} m away from the wall",
        ended.fitness
    );
    assert!((e.simulated_s - duration).abs() < 1e-6, "{}", e.simulated_s);
    assert!((e.speed * duration / e.displacement - 1.0).abs() < 1e-6);
}

#[test]
fn a_wall_contact_fails_the_genome_under_fail() {
    // Front node 0.85 m from the wall: contact soon after the strokes start.
    let e = evaluate_swimmer(&sync_gait(), 0, &spec(Walls::Fail, 1.0, 3.0));
    match &e.status {
        Status::Failed { reason } => assert!(reason.contains("wall"), "{reason}"),
        other => panic!("not failed: {other:?}"),
    }
    assert_eq!(e.fitness, shoal_evolve::FAILED_FITNESS);
}

#[test]
fn open_water_runs_never_touch_a_wall() {
    let mut s = spec(Walls::Fail, 0.0, 2.0);
    s.environment = Some(EnvironmentDef::reduced_default());
    let e = evaluate_swimmer(&sync_gait(), 0, &s);
    assert_eq!(e.status, Status::Ok);
    assert_eq!(e.measures[0].wall_contact_s, None);
}
