//! World-level behaviour of shoal-rigid: integration, contacts, friction, restitution,
//! stacking, filtering, sensors, sleeping and input validation.

use shoal_rigid::{
    BodyDef, BodyType, CircleShape, EdgeShape, Filter, FixtureDef, PolygonShape, RigidError, Vec2,
    World,
};

const DT: f32 = 1.0 / 60.0;

fn ground_box(world: &mut World, half_width: f32) -> shoal_rigid::FixtureHandle {
    let g = world
        .create_body(&BodyDef::fixed(Vec2::new(0.0, -0.5)))
        .unwrap();
    world
        .create_fixture(
            g,
            &FixtureDef::new(PolygonShape::new_box(half_width, 0.5).unwrap()),
        )
        .unwrap()
}

fn dynamic_box(world: &mut World, p: Vec2, hx: f32, hy: f32) -> shoal_rigid::BodyHandle {
    let b = world.create_body(&BodyDef::dynamic(p)).unwrap();
    world
        .create_fixture(
            b,
            &FixtureDef::new(PolygonShape::new_box(hx, hy).unwrap()).with_density(1.0),
        )
        .unwrap();
    b
}

#[test]
fn free_fall_is_semi_implicit_euler() {
    let mut world = World::new(Vec2::new(0.0, -10.0));
    let b = world
        .create_body(&BodyDef::dynamic(Vec2::new(0.0, 100.0)))
        .unwrap();
    world
        .create_fixture(
            b,
            &FixtureDef::new(CircleShape::new(Vec2::ZERO, 0.5).unwrap()).with_density(1.0),
        )
        .unwrap();
    // The same f32 recurrence Box2D runs: v += h g, then y += h v.
    let (mut v, mut y) = (0.0f32, 100.0f32);
    for n in 1..=120 {
        world.step(DT, 8, 3).unwrap();
        v += DT * -10.0;
        y += DT * v;
        let body = world.body(b);
        // Exact: no contact, no damping, so nothing else touches these numbers.
        assert_eq!(body.linear_velocity().y, v, "step {n}");
        assert_eq!(body.position().y, y, "step {n}");
        // And the recurrence is v = g t up to f32 accumulation (120 adds of ~0.17: < 1e-4).
        assert!((v - (-10.0 * DT * n as f32)).abs() < 1e-4);
    }
    assert_eq!(world.body(b).linear_velocity().x, 0.0);
}

#[test]
fn restitution_scales_rebound_speed() {
    let mut world = World::new(Vec2::new(0.0, -10.0));
    ground_box(&mut world, 5.0);
    let b = world
        .create_body(&BodyDef::dynamic(Vec2::new(0.0, 2.0)))
        .unwrap();
    world
        .create_fixture(
            b,
            &FixtureDef::new(CircleShape::new(Vec2::ZERO, 0.25).unwrap())
                .with_density(1.0)
                .with_restitution(0.5),
        )
        .unwrap();
    let mut impact_speed = 0.0f32;
    let mut rebound_speed = 0.0f32;
    for _ in 0..120 {
        let before = world.body(b).linear_velocity().y;
        world.step(DT, 8, 3).unwrap();
        let after = world.body(b).linear_velocity().y;
        if before < -1.0 && after > 0.0 {
            // The restitution bias uses the approach speed after this step's gravity.
            impact_speed = -(before - 10.0 * DT);
            rebound_speed = after;
            break;
        }
    }
    assert!(impact_speed > 5.0, "ball never hit: {impact_speed}");
    // Box2D's rule: outgoing normal speed = e * incoming, exactly within the velocity solve;
    // the friction row and float rounding leave well under 1 % here.
    let ratio = rebound_speed / impact_speed;
    assert!((ratio - 0.5).abs() < 0.005, "rebound ratio {ratio}");
}

#[test]
fn friction_stops_box_sliding_down_slope() {
    // A slope of 10 degrees with friction 0.6 (> tan 10° = 0.176): a box sent down it at
    // 3 m/s decelerates at g (mu cos - sin) and stops after v0² / (2 a).
    let theta = 10.0f32.to_radians();
    let mu = 0.6f32;
    let g = 10.0f32;
    let mut world = World::new(Vec2::new(0.0, -g));
    let ground = world
        .create_body(&BodyDef {
            angle: -theta,
            ..BodyDef::default()
        })
        .unwrap();
    world
        .create_fixture(
            ground,
            &FixtureDef::new(PolygonShape::new_box(20.0, 0.5).unwrap()).with_friction(mu),
        )
        .unwrap();
    // Slope direction (down-hill) and surface normal.
    let down = Vec2::new(theta.cos(), -theta.sin());
    let normal = Vec2::new(theta.sin(), theta.cos());
    let start = -8.0 * down + (0.5 + 0.25) * normal;
    let b = world
        .create_body(&BodyDef {
            body_type: BodyType::Dynamic,
            position: start,
            angle: -theta,
            linear_velocity: 3.0 * down,
            ..BodyDef::default()
        })
        .unwrap();
    world
        .create_fixture(
            b,
            &FixtureDef::new(PolygonShape::new_box(0.5, 0.25).unwrap())
                .with_density(1.0)
                .with_friction(mu),
        )
        .unwrap();
    for _ in 0..180 {
        world.step(DT, 8, 3).unwrap();
    }
    let body = world.body(b);
    let travelled = (body.position() - start).dot(down);
    let a = g * (mu * theta.cos() - theta.sin());
    let expected = 9.0 / (2.0 * a);
    // Discrete time: the box covers ~v0*dt/2 = 2.5 cm more or less than the continuous
    // solution in the first step, and the skin overlap settles by < 1 cm: allow 5 %.
    assert!(
        (travelled - expected).abs() < 0.05 * expected,
        "travelled {travelled}, expected {expected}"
    );
    assert!(body.linear_velocity().length() < 0.01, "still moving");
}

/// A column of `n` unit boxes dropped from 2 cm gaps; returns (max speed, max |x|) after
/// 10 s, and checks every box's height against the contact slop bounds.
fn stack(n: usize, allow_sleep: bool) -> (f32, f32, bool) {
    let mut world = World::new(Vec2::new(0.0, -10.0));
    world.set_allow_sleeping(allow_sleep);
    ground_box(&mut world, 10.0);
    let boxes: Vec<_> = (0..n)
        .map(|i| dynamic_box(&mut world, Vec2::new(0.0, 0.5 + 1.02 * i as f32), 0.5, 0.5))
        .collect();
    for _ in 0..600 {
        world.step(DT, 8, 3).unwrap();
    }
    let mut max_speed = 0.0f32;
    let mut max_drift = 0.0f32;
    let mut all_asleep = true;
    for (i, &b) in boxes.iter().enumerate() {
        let body = world.body(b);
        max_speed = max_speed.max(body.linear_velocity().length());
        max_drift = max_drift.max(body.position().x.abs());
        all_asleep &= !body.is_awake();
        // Below box i are i + 1 contacts. Each keeps a core gap between 2 skins (0.02 m) less
        // the penetration the position solver accepts (3 slop = 0.015 m) and 2 skins less
        // nothing: between 0.005 and 0.02 m per contact.
        let y = body.position().y - (0.5 + i as f32);
        let contacts = (i + 1) as f32;
        assert!(
            y > 0.005 * contacts - 1e-3 && y < 0.02 * contacts + 1e-3,
            "box {i}: height above core contact {y}"
        );
    }
    (max_speed, max_drift, all_asleep)
}

#[test]
fn twenty_box_stack_settles_and_sleeps() {
    let (speed, drift, asleep) = stack(20, true);
    // Box2D's own testbed stacks rely on sleep: once every box has been below 1 cm/s for
    // 0.5 s the island sleeps and the stack cannot creep any more.
    assert!(asleep, "stack did not fall asleep within 10 s");
    assert_eq!(speed, 0.0);
    // A symmetric column drifts sideways only by rounding: 1 cm is 1 % of a box.
    assert!(drift < 0.01, "drift {drift}");
}

#[test]
fn ten_box_stack_stays_without_sleep() {
    // Kept awake, the 8/3-iteration solver must hold a 10-high column still: under 5 mm/s
    // (0.1 mm per step) and 5 mm of sideways creep after 10 s. (A 20-high column kept awake
    // slowly buckles with this soft iterative solver, which is why the 20-box case sleeps.)
    let (speed, drift, asleep) = stack(10, false);
    assert!(!asleep);
    assert!(speed < 0.005, "speed {speed}");
    assert!(drift < 0.005, "drift {drift}");
}

#[test]
fn moderate_speed_circle_stops_at_edge_wall() {
    // 12 m/s at 60 Hz is 0.2 m per step, less than the 0.25 m radius, so the discrete solver
    // must catch it (no time-of-impact solver is needed below that speed).
    let mut world = World::new(Vec2::ZERO);
    let wall = world
        .create_body(&BodyDef::fixed(Vec2::new(5.0, 0.0)))
        .unwrap();
    world
        .create_fixture(
            wall,
            &FixtureDef::new(EdgeShape::new(Vec2::new(0.0, -2.0), Vec2::new(0.0, 2.0)).unwrap()),
        )
        .unwrap();
    let b = world
        .create_body(&BodyDef {
            body_type: BodyType::Dynamic,
            linear_velocity: Vec2::new(12.0, 0.0),
            ..BodyDef::default()
        })
        .unwrap();
    world
        .create_fixture(
            b,
            &FixtureDef::new(CircleShape::new(Vec2::ZERO, 0.25).unwrap()).with_density(1.0),
        )
        .unwrap();
    for _ in 0..120 {
        world.step(DT, 8, 3).unwrap();
        assert!(world.body(b).position().x < 5.0, "tunnelled");
    }
    let x = world.body(b).position().x;
    // Rests against the wall: centre at wall - radius - skin (0.01 m), within the 5 mm slop.
    assert!((x - (5.0 - 0.25 - 0.01)).abs() < 0.006, "x {x}");
    assert!(world.body(b).linear_velocity().x.abs() < 1e-3);
}

/// A 0.25 m circle shot at `speed` (m/s) towards an edge wall 5 m away; returns its largest x.
fn shoot_at_wall(speed: f32, continuous: bool) -> f32 {
    let mut world = World::new(Vec2::ZERO);
    world.set_continuous(continuous);
    let wall = world
        .create_body(&BodyDef::fixed(Vec2::new(5.0, 0.0)))
        .unwrap();
    world
        .create_fixture(
            wall,
            &FixtureDef::new(EdgeShape::new(Vec2::new(0.0, -2.0), Vec2::new(0.0, 2.0)).unwrap()),
        )
        .unwrap();
    let b = world
        .create_body(&BodyDef {
            body_type: BodyType::Dynamic,
            linear_velocity: Vec2::new(speed, 0.0),
            ..BodyDef::default()
        })
        .unwrap();
    world
        .create_fixture(
            b,
            &FixtureDef::new(CircleShape::new(Vec2::ZERO, 0.25).unwrap()).with_density(1.0),
        )
        .unwrap();
    let mut max_x = f32::MIN;
    for _ in 0..60 {
        world.step(DT, 8, 3).unwrap();
        max_x = max_x.max(world.body(b).position().x);
    }
    max_x
}

#[test]
fn fast_circle_does_not_tunnel_through_edge_wall() {
    // 90 m/s at 60 Hz is 1.5 m per step, six radii, and the discrete poses (x = 4.5, 6.0)
    // straddle the wall at x = 5: the time-of-impact pass must stop the circle in front of it.
    let max_x = shoot_at_wall(90.0, true);
    // It reaches the wall (within the TOI target separation, a few slops) but never the far
    // side: centre at most 5 - radius + slop.
    assert!(max_x < 5.0 - 0.25 + 0.005, "passed the wall: {max_x}");
    assert!(max_x > 5.0 - 0.25 - 0.05, "stopped short: {max_x}");
    // Without continuous collision it tunnels (this checks the scene is a real test).
    assert!(shoot_at_wall(90.0, false) > 6.0);
}

/// Drops a box onto the ground with the given filters; returns the box's final height.
fn drop_with_filters(ground: Filter, falling: Filter) -> f32 {
    let mut world = World::new(Vec2::new(0.0, -10.0));
    let g = ground_box(&mut world, 5.0);
    world.set_filter(g, ground).unwrap();
    let b = world
        .create_body(&BodyDef::dynamic(Vec2::new(0.0, 1.0)))
        .unwrap();
    world
        .create_fixture(
            b,
            &FixtureDef::new(PolygonShape::new_box(0.5, 0.5).unwrap())
                .with_density(1.0)
                .with_filter(falling),
        )
        .unwrap();
    for _ in 0..90 {
        world.step(DT, 8, 3).unwrap();
    }
    world.body(b).position().y
}

#[test]
fn collision_filtering_rules() {
    let group = |g| Filter {
        group_index: g,
        ..Filter::default()
    };
    // Landed: centre at 0.5 (+ skin); fallen through: 1.5 s of free fall puts it below -5.
    let landed = |y: f32| (y - 0.5).abs() < 0.05;
    assert!(landed(drop_with_filters(
        Filter::default(),
        Filter::default()
    )));
    assert!(
        drop_with_filters(group(-3), group(-3)) < -5.0,
        "negative group collided"
    );
    // A positive shared group collides even when category/mask would not.
    let picky = |g| Filter {
        category_bits: 0x2,
        mask_bits: 0x0,
        group_index: g,
    };
    assert!(landed(drop_with_filters(picky(4), picky(4))));
    assert!(
        drop_with_filters(picky(0), picky(0)) < -5.0,
        "mask 0 collided"
    );
    // Category/mask: ground category 4, box mask without 4.
    let ground = Filter {
        category_bits: 0x4,
        ..Filter::default()
    };
    let blind = Filter {
        mask_bits: !0x4,
        ..Filter::default()
    };
    assert!(drop_with_filters(ground, blind) < -5.0);
    assert!(landed(drop_with_filters(ground, Filter::default())));
}

#[test]
fn sensors_report_overlap_without_response() {
    let mut world = World::new(Vec2::new(0.0, -10.0));
    let g = world
        .create_body(&BodyDef::fixed(Vec2::new(0.0, -0.5)))
        .unwrap();
    let sensor = world
        .create_fixture(
            g,
            &FixtureDef::new(PolygonShape::new_box(5.0, 0.5).unwrap()).with_sensor(true),
        )
        .unwrap();
    let b = dynamic_box(&mut world, Vec2::new(0.0, 1.0), 0.5, 0.5);
    let mut saw_touching = false;
    let mut v_prev = 0.0f32;
    for _ in 0..60 {
        world.step(DT, 8, 3).unwrap();
        let v = world.body(b).linear_velocity().y;
        // Free fall every step: the sensor applies no impulse (exact f32 recurrence).
        assert_eq!(v, v_prev + DT * -10.0);
        v_prev = v;
        saw_touching |= world
            .contacts()
            .any(|c| (c.fixture_a == sensor || c.fixture_b == sensor) && c.touching);
    }
    assert!(saw_touching, "sensor never reported the overlap");
}

#[test]
fn resting_body_falls_asleep_unless_forbidden() {
    for allow in [true, false] {
        let mut world = World::new(Vec2::new(0.0, -10.0));
        world.set_allow_sleeping(allow);
        ground_box(&mut world, 5.0);
        let b = dynamic_box(&mut world, Vec2::new(0.0, 0.5), 0.5, 0.5);
        let mut asleep_at = None;
        for n in 0..180 {
            world.step(DT, 8, 3).unwrap();
            if asleep_at.is_none() && !world.body(b).is_awake() {
                asleep_at = Some(n);
            }
        }
        if allow {
            // Still from the start apart from settling: asleep after TIME_TO_SLEEP = 0.5 s
            // (30 steps) plus a few settling steps; well within 1 s.
            let n = asleep_at.expect("never slept");
            assert!((29..60).contains(&n), "slept at step {n}");
            assert_eq!(world.body(b).linear_velocity(), Vec2::ZERO);
            assert_eq!(world.body(b).angular_velocity(), 0.0);
        } else {
            assert_eq!(asleep_at, None, "slept although forbidden");
        }
    }
}

fn field_of(e: RigidError) -> String {
    match e {
        RigidError::InvalidParameter { field, .. } => field.to_string(),
        other => format!("{other}"),
    }
}

#[test]
fn bad_input_is_rejected_with_field_names() {
    let mut world = World::new(Vec2::ZERO);
    let e = world
        .create_body(&BodyDef::dynamic(Vec2::new(f32::NAN, 0.0)))
        .unwrap_err();
    assert_eq!(field_of(e), "BodyDef.position");
    let b = world.create_body(&BodyDef::dynamic(Vec2::ZERO)).unwrap();
    let circle = CircleShape::new(Vec2::ZERO, 1.0).unwrap();
    let e = world
        .create_fixture(b, &FixtureDef::new(circle).with_density(-1.0))
        .unwrap_err();
    assert_eq!(field_of(e), "FixtureDef.density");
    let e = world
        .create_fixture(b, &FixtureDef::new(circle).with_friction(f32::NAN))
        .unwrap_err();
    assert_eq!(field_of(e), "FixtureDef.friction");
    assert_eq!(field_of(world.step(-0.01, 8, 3).unwrap_err()), "step.dt");
    assert_eq!(field_of(world.step(f32::NAN, 8, 3).unwrap_err()), "step.dt");
    let e = world
        .set_linear_velocity(b, Vec2::new(0.0, f32::INFINITY))
        .unwrap_err();
    assert_eq!(field_of(e), "set_linear_velocity.v");

    world.destroy_body(b).unwrap();
    assert!(matches!(
        world.try_body(b),
        Err(RigidError::InvalidHandle { what: "body", .. })
    ));
    assert!(world.create_fixture(b, &FixtureDef::new(circle)).is_err());
    assert!(world.set_awake(b, true).is_err());
    assert!(world.destroy_body(b).is_err());
}

#[test]
fn joints_validate_and_disable_collision_between_their_bodies() {
    use shoal_rigid::joints::{JointDef, RevoluteJointDef};
    let mut world = World::new(Vec2::ZERO);
    let a = dynamic_box(&mut world, Vec2::ZERO, 0.5, 0.5);
    let b = dynamic_box(&mut world, Vec2::new(0.5, 0.0), 0.5, 0.5);
    // A joint of a body to itself names the field.
    let e = world
        .create_joint(&JointDef::Revolute(RevoluteJointDef::new(a, a)))
        .unwrap_err();
    assert_eq!(field_of(e), "RevoluteJointDef.body_b");
    // A joint to a dead body is a handle error.
    let dead = world.create_body(&BodyDef::dynamic(Vec2::ZERO)).unwrap();
    world.destroy_body(dead).unwrap();
    assert!(matches!(
        world.create_joint(&JointDef::Revolute(RevoluteJointDef::new(a, dead))),
        Err(RigidError::InvalidHandle { what: "body", .. })
    ));

    // The overlapping boxes touch until a joint (collide_connected = false) joins them.
    world.step(DT, 8, 3).unwrap();
    world.step(DT, 8, 3).unwrap();
    assert_eq!(world.contacts().filter(|c| c.touching).count(), 1);
    let (xa, xb) = (world.body(a).transform(), world.body(b).transform());
    let def = RevoluteJointDef::initialize(a, &xa, 0.0, b, &xb, 0.0, Vec2::new(0.25, 0.0));
    let j = world.create_joint(&JointDef::Revolute(def)).unwrap();
    world.step(DT, 8, 3).unwrap();
    assert_eq!(world.contact_count(), 0, "joined bodies still in contact");
    assert_eq!(world.body(a).joints().collect::<Vec<_>>(), vec![j]);
    // After the joint goes, the pair forms again once the broad phase re-pairs a proxy:
    // Box2D 2.3 re-pairs only proxies that moved out of their fat AABB or were touched, and
    // `set_filter` touches the fixture's proxy.
    world.destroy_joint(j).unwrap();
    assert!(world.destroy_joint(j).is_err());
    let fa = world.body(a).fixtures()[0];
    world.set_filter(fa, Filter::default()).unwrap();
    world.step(DT, 8, 3).unwrap();
    world.step(DT, 8, 3).unwrap();
    assert_eq!(world.contacts().filter(|c| c.touching).count(), 1);
}

#[test]
fn same_inputs_same_numbers() {
    // Two identical worlds stepped identically agree bit for bit (no hidden global state,
    // no hash-ordered iteration).
    let run = || {
        let mut world = World::new(Vec2::new(0.0, -10.0));
        ground_box(&mut world, 10.0);
        let bodies: Vec<_> = (0..10)
            .map(|i| {
                let x = 0.3 * (i % 3) as f32;
                dynamic_box(&mut world, Vec2::new(x, 1.0 + 1.1 * i as f32), 0.4, 0.3)
            })
            .collect();
        for _ in 0..200 {
            world.step(DT, 8, 3).unwrap();
        }
        bodies
            .iter()
            .map(|&b| (world.body(b).position(), world.body(b).angle()))
            .collect::<Vec<_>>()
    };
    assert_eq!(run(), run());
}
