//! Degenerate and less common configurations: no NaN from singular systems, joints that must
//! stay idle, equal limits, an axis that turns with its body.

use glam::Vec2;

use super::harness::{Rig, RigBody};
use super::{DistanceJointDef, JointDef, PrismaticJointDef, RevoluteJointDef, WeldJointDef};
use crate::settings::{ANGULAR_SLOP, LINEAR_SLOP};

const DT: f32 = 0.001;

#[test]
fn joints_between_two_static_bodies_stay_finite_and_idle() {
    // Every effective mass is singular: Box2D's solves return zero instead of dividing by 0.
    let mut rig = Rig::new(Vec2::new(0.0, -10.0));
    let a = rig.add_body(RigBody::fixed(Vec2::ZERO));
    let b = rig.add_body(RigBody::fixed(Vec2::new(1.0, 0.5)));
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
    for d in defs {
        rig.add_joint(d);
    }
    for _ in 0..5 {
        rig.step(DT, 8, 3);
    }
    for j in &rig.joints {
        let (f, t) = (j.reaction_force(1.0 / DT), j.reaction_torque(1.0 / DT));
        assert!(f.is_finite() && t.is_finite(), "{j:?}");
    }
    for body in &rig.bodies {
        assert!(body.v == Vec2::ZERO && body.w == 0.0);
    }
    assert_eq!(rig.body(b).c, Vec2::new(1.0, 0.5));
}

#[test]
fn coincident_distance_anchors_switch_the_row_off() {
    // Anchors closer than the linear slop have no direction; Box2D zeroes u instead of
    // normalising a near-zero vector, so nothing is pushed and nothing turns NaN.
    let mut rig = Rig::new(Vec2::ZERO);
    let a = rig.add_body(RigBody::dynamic(Vec2::ZERO, 1.0, 0.1));
    let b = rig.add_body(RigBody::dynamic(Vec2::new(0.001, 0.0), 1.0, 0.1));
    rig.body_mut(b).v = Vec2::new(0.0, 0.5);
    rig.add_joint(DistanceJointDef {
        length: 0.0,
        frequency_hz: 5.0,
        damping_ratio: 1.0,
        ..DistanceJointDef::new(a, b)
    });
    rig.step(DT, 8, 3);
    assert_eq!(rig.joints[0].reaction_force(1.0 / DT), Vec2::ZERO);
    assert_eq!(rig.body(b).v, Vec2::new(0.0, 0.5));
    assert_eq!(rig.body(a).v, Vec2::ZERO);
}

#[test]
fn welded_bodies_in_free_fall_feel_no_joint() {
    // Gravity accelerates both bodies alike, so the weld has nothing to hold: its impulse
    // stays at the rounding of the velocity difference (O(1e-7) of g h).
    let mut rig = Rig::new(Vec2::new(0.0, -10.0));
    let a = rig.add_body(RigBody::dynamic(Vec2::ZERO, 1.0, 0.2));
    let b = rig.add_body(RigBody::dynamic(Vec2::new(1.0, 0.0), 3.0, 0.4));
    let (ba, bb) = (rig.body(a), rig.body(b));
    rig.add_joint(WeldJointDef::initialize(
        a,
        &ba.transform(),
        ba.a,
        b,
        &bb.transform(),
        bb.a,
        Vec2::new(0.5, 0.0),
    ));
    for _ in 0..500 {
        rig.step(DT, 8, 3);
        assert!(rig.joints[0].reaction_force(1.0 / DT).length() < 1e-4);
    }
    let (ba, bb) = (rig.body(a), rig.body(b));
    assert!((bb.c - ba.c - Vec2::new(1.0, 0.0)).length() < 1e-5);
    assert!((ba.v.y + 5.0).abs() < 1e-3 && (bb.v.y + 5.0).abs() < 1e-3);
}

#[test]
fn equal_revolute_limits_lock_the_angle() {
    // Limits within 2 × 2° of each other are held as an equality, like a weld on the angle.
    let mut rig = Rig::new(Vec2::new(0.0, -10.0));
    let ground = rig.add_body(RigBody::fixed(Vec2::ZERO));
    let arm = rig.add_body(RigBody::dynamic(Vec2::new(0.5, 0.0), 1.0, 1.0 / 12.0));
    let mut def = RevoluteJointDef::new(ground, arm);
    def.local_anchor_b = Vec2::new(-0.5, 0.0);
    def.enable_limit = true;
    def.lower_angle = 0.01;
    def.upper_angle = 0.02;
    // The motor is disabled by an equality limit even if switched on.
    def.enable_motor = true;
    def.motor_speed = 5.0;
    def.max_motor_torque = 100.0;
    rig.add_joint(def);
    for _ in 0..2000 {
        rig.step(DT, 8, 3);
        let a = rig.body(arm).a;
        // Held at the lower value to within the slop the position pass tolerates.
        assert!((a - 0.01).abs() < ANGULAR_SLOP, "angle {a}");
    }
    assert_eq!(
        rig.joints[0].as_revolute().unwrap().motor_torque(1.0 / DT),
        0.0
    );
    // The equality row carries the weight's moment about the pin, m g L/2 = 5 N m (cos 0.01).
    let torque = rig.joints[0].reaction_torque(1.0 / DT);
    assert!(
        (torque - 5.0 * 0.01f32.cos()).abs() < 1e-2,
        "torque {torque}"
    );
}

#[test]
fn prismatic_axis_turns_with_a_spinning_body_a() {
    // A free hub spinning at 2 rad/s with a slider on a radial axis, limited to
    // [0.4, 0.6] m: the slider must stay on the rotating axis and co-rotate with the hub.
    let mut rig = Rig::new(Vec2::ZERO);
    let hub = rig.add_body(RigBody::dynamic(Vec2::ZERO, 10.0, 1.0));
    let slider = rig.add_body(RigBody::dynamic(Vec2::new(0.5, 0.0), 0.5, 0.01));
    rig.body_mut(hub).w = 2.0;
    rig.body_mut(slider).v = Vec2::new(0.0, 1.0);
    rig.body_mut(slider).w = 2.0;
    let mut def = PrismaticJointDef::new(hub, slider);
    def.enable_limit = true;
    def.lower_translation = 0.4;
    def.upper_translation = 0.6;
    rig.add_joint(def);
    for _ in 0..3000 {
        rig.step(DT, 8, 3);
        let (h, s) = (rig.body(hub), rig.body(slider));
        let axis = h.transform().q.apply(Vec2::X);
        let offset = s.c - h.c;
        let perp = offset.dot(Vec2::new(-axis.y, axis.x));
        let along = offset.dot(axis);
        assert!(perp.abs() < LINEAR_SLOP, "off the axis by {perp}");
        assert!(
            (0.4 - LINEAR_SLOP..=0.6 + LINEAR_SLOP).contains(&along),
            "translation {along}"
        );
        assert!(
            (s.a - h.a).abs() < ANGULAR_SLOP,
            "relative angle {}",
            s.a - h.a
        );
    }
    // The slider is flung out against the upper stop and co-rotates.
    let j = rig.joints[0].as_prismatic().unwrap();
    let t = j.joint_translation(&rig.body(hub).transform(), &rig.body(slider).transform());
    assert!(t > 0.6 - LINEAR_SLOP, "translation {t}");
}
