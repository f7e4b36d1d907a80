//! Degenerate and less common configurations: no NaN from singular systems, joints that must
//! stay idle, equal limits, an axis that turns with its body.

use glam::Vec2;

use super::tests_support::{body_with_mass, dynamic, fixed, joint, step};
use super::{DistanceJointDef, JointDef, PrismaticJointDef, RevoluteJointDef, WeldJointDef};
use crate::body::{BodyDef, BodyType};
use crate::settings::{ANGULAR_SLOP, LINEAR_SLOP};
use crate::world::World;

const DT: f32 = 0.001;

#[test]
fn joints_between_static_and_kinematic_bodies_stay_finite_and_idle() {
    // Neither body has mass or inertia, so every effective mass is singular: Box2D's solves
    // return zero instead of dividing by 0. (Two static bodies would never be solved: no
    // island starts at a static body. A kinematic body at rest starts one, and the joints
    // join it.)
    let mut world = World::new(Vec2::new(0.0, -10.0));
    let a = fixed(&mut world, Vec2::ZERO);
    let b = world
        .create_body(&BodyDef {
            body_type: BodyType::Kinematic,
            ..BodyDef::fixed(Vec2::new(1.0, 0.5))
        })
        .unwrap();
    let defs: [JointDef; 5] = [
        DistanceJointDef::new(a, b).into(),
        DistanceJointDef {
            frequency_hz: 3.0,
            damping_ratio: 0.5,
            ..DistanceJointDef::new(a, b)
        }
        .into(),
        RevoluteJointDef {
            enable_limit: true,
            enable_motor: true,
            motor_speed: 1.0,
            max_motor_torque: 10.0,
            ..RevoluteJointDef::new(a, b)
        }
        .into(),
        PrismaticJointDef {
            enable_limit: true,
            upper_translation: 0.1,
            enable_motor: true,
            max_motor_force: 10.0,
            ..PrismaticJointDef::new(a, b)
        }
        .into(),
        WeldJointDef {
            frequency_hz: 2.0,
            ..WeldJointDef::new(a, b)
        }
        .into(),
    ];
    let joints: Vec<_> = defs.into_iter().map(|d| joint(&mut world, d)).collect();
    let created: Vec<String> = joints
        .iter()
        .map(|&h| format!("{:?}", world.joint(h)))
        .collect();
    for _ in 0..5 {
        step(&mut world, DT, 8, 3);
    }
    for (&h, created) in joints.iter().zip(&created) {
        let j = world.joint(h);
        // The step reached the joint: its solver state (the bodies' island indices, lever
        // arms, axes) was filled in, so the singular solves did run.
        assert_ne!(&format!("{j:?}"), created, "joint never solved");
        let (f, t) = (j.reaction_force(1.0 / DT), j.reaction_torque(1.0 / DT));
        assert!(f.is_finite() && t.is_finite(), "{j:?}");
    }
    for h in [a, b] {
        let body = world.body(h);
        assert!(body.linear_velocity() == Vec2::ZERO && body.angular_velocity() == 0.0);
    }
    assert_eq!(world.body(b).world_center(), Vec2::new(1.0, 0.5));
}

#[test]
fn coincident_distance_anchors_switch_the_row_off() {
    // Anchors closer than the linear slop have no direction; Box2D zeroes u instead of
    // normalising a near-zero vector, so nothing is pushed and nothing turns NaN.
    let mut world = World::new(Vec2::ZERO);
    let a = dynamic(&mut world, Vec2::ZERO, 1.0, 0.1);
    let b = body_with_mass(
        &mut world,
        BodyDef {
            linear_velocity: Vec2::new(0.0, 0.5),
            ..BodyDef::dynamic(Vec2::new(0.001, 0.0))
        },
        1.0,
        0.1,
    );
    let j = joint(
        &mut world,
        DistanceJointDef {
            length: 0.0,
            frequency_hz: 5.0,
            damping_ratio: 1.0,
            ..DistanceJointDef::new(a, b)
        },
    );
    step(&mut world, DT, 8, 3);
    assert_eq!(world.joint(j).reaction_force(1.0 / DT), Vec2::ZERO);
    assert_eq!(world.body(b).linear_velocity(), Vec2::new(0.0, 0.5));
    assert_eq!(world.body(a).linear_velocity(), Vec2::ZERO);
}

#[test]
fn welded_bodies_in_free_fall_feel_no_joint() {
    // Gravity accelerates both bodies alike, so the weld has nothing to hold: its impulse
    // stays at the rounding of the velocity difference (O(1e-7) of g h).
    let mut world = World::new(Vec2::new(0.0, -10.0));
    let a = dynamic(&mut world, Vec2::ZERO, 1.0, 0.2);
    let b = dynamic(&mut world, Vec2::new(1.0, 0.0), 3.0, 0.4);
    let (ba, bb) = (world.body(a), world.body(b));
    let def = WeldJointDef::initialize(
        a,
        &ba.transform(),
        ba.angle(),
        b,
        &bb.transform(),
        bb.angle(),
        Vec2::new(0.5, 0.0),
    );
    let j = joint(&mut world, def);
    for _ in 0..500 {
        step(&mut world, DT, 8, 3);
        assert!(world.joint(j).reaction_force(1.0 / DT).length() < 1e-4);
    }
    let (ba, bb) = (world.body(a), world.body(b));
    assert!((bb.world_center() - ba.world_center() - Vec2::new(1.0, 0.0)).length() < 1e-5);
    let (va, vb) = (ba.linear_velocity().y, bb.linear_velocity().y);
    assert!((va + 5.0).abs() < 1e-3 && (vb + 5.0).abs() < 1e-3);
}

#[test]
fn equal_revolute_limits_lock_the_angle() {
    // Limits within 2 × 2° of each other are held as an equality, like a weld on the angle.
    let mut world = World::new(Vec2::new(0.0, -10.0));
    // No sleeping: see the module docs of `tests_support`.
    world.set_allow_sleeping(false);
    let ground = fixed(&mut world, Vec2::ZERO);
    let arm = dynamic(&mut world, Vec2::new(0.5, 0.0), 1.0, 1.0 / 12.0);
    let mut def = RevoluteJointDef::new(ground, arm);
    def.local_anchor_b = Vec2::new(-0.5, 0.0);
    def.enable_limit = true;
    def.lower_angle = 0.01;
    def.upper_angle = 0.02;
    // The motor is disabled by an equality limit even if switched on.
    def.enable_motor = true;
    def.motor_speed = 5.0;
    def.max_motor_torque = 100.0;
    let j = joint(&mut world, def);
    for _ in 0..2000 {
        step(&mut world, DT, 8, 3);
        let a = world.body(arm).angle();
        // Held at the lower value to within the slop the position pass tolerates.
        assert!((a - 0.01).abs() < ANGULAR_SLOP, "angle {a}");
    }
    assert_eq!(
        world.joint(j).as_revolute().unwrap().motor_torque(1.0 / DT),
        0.0
    );
    // The equality row carries the weight's moment about the pin, m g L/2 = 5 N m (cos 0.01).
    let torque = world.joint(j).reaction_torque(1.0 / DT);
    assert!(
        (torque - 5.0 * 0.01f32.cos()).abs() < 1e-2,
        "torque {torque}"
    );
}

#[test]
fn prismatic_axis_turns_with_a_spinning_body_a() {
    // A free hub spinning at 2 rad/s with a slider on a radial axis, limited to
    // [0.4, 0.6] m: the slider must stay on the rotating axis and co-rotate with the hub.
    let mut world = World::new(Vec2::ZERO);
    let spinning = BodyDef {
        angular_velocity: 2.0,
        ..BodyDef::dynamic(Vec2::ZERO)
    };
    let hub = body_with_mass(&mut world, spinning, 10.0, 1.0);
    let slider = body_with_mass(
        &mut world,
        BodyDef {
            position: Vec2::new(0.5, 0.0),
            linear_velocity: Vec2::new(0.0, 1.0),
            ..spinning
        },
        0.5,
        0.01,
    );
    let mut def = PrismaticJointDef::new(hub, slider);
    def.enable_limit = true;
    def.lower_translation = 0.4;
    def.upper_translation = 0.6;
    let j = joint(&mut world, def);
    for _ in 0..3000 {
        step(&mut world, DT, 8, 3);
        let (h, s) = (world.body(hub), world.body(slider));
        let axis = h.transform().q.apply(Vec2::X);
        let offset = s.world_center() - h.world_center();
        let perp = offset.dot(Vec2::new(-axis.y, axis.x));
        let along = offset.dot(axis);
        assert!(perp.abs() < LINEAR_SLOP, "off the axis by {perp}");
        assert!(
            (0.4 - LINEAR_SLOP..=0.6 + LINEAR_SLOP).contains(&along),
            "translation {along}"
        );
        assert!(
            (s.angle() - h.angle()).abs() < ANGULAR_SLOP,
            "relative angle {}",
            s.angle() - h.angle()
        );
    }
    // The slider is flung out against the upper stop and co-rotates.
    let t = world.joint(j).as_prismatic().unwrap().joint_translation(
        &world.body(hub).transform(),
        &world.body(slider).transform(),
    );
    assert!(t > 0.6 - LINEAR_SLOP, "translation {t}");
}
