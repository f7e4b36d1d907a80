//! Definitions are checked when a joint is made; errors name the field and the value.

use glam::Vec2;

use super::{DistanceJointDef, Joint, JointDef, PrismaticJointDef, RevoluteJointDef, WeldJointDef};
use crate::handle::BodyHandle;
use crate::math::Transform;

const A: BodyHandle = BodyHandle(0);
const B: BodyHandle = BodyHandle(1);

fn message(def: impl Into<JointDef>) -> String {
    let def = def.into();
    assert!(def.validate().is_err(), "{def:?} should be rejected");
    Joint::new(&def).unwrap_err().to_string()
}

#[test]
fn defaults_are_valid_and_keep_bodies_and_flags() {
    let defs: [JointDef; 4] = [
        DistanceJointDef::new(A, B).into(),
        RevoluteJointDef::new(A, B).into(),
        PrismaticJointDef::new(A, B).into(),
        WeldJointDef {
            collide_connected: true,
            ..WeldJointDef::new(A, B)
        }
        .into(),
    ];
    for def in &defs {
        let joint = Joint::new(def).unwrap();
        assert_eq!((joint.body_a(), joint.body_b()), (A, B));
        assert_eq!(joint.collide_connected(), def.collide_connected());
    }
    assert!(Joint::new(&defs[3]).unwrap().collide_connected());
    assert!(Joint::new(&defs[0]).unwrap().as_distance().is_some());
    assert!(Joint::new(&defs[0]).unwrap().as_revolute().is_none());
}

#[test]
fn a_body_cannot_be_joined_to_itself() {
    assert_eq!(
        message(DistanceJointDef::new(A, A)),
        "invalid DistanceJointDef.body_b = BodyHandle(0): must differ from body_a"
    );
    assert!(message(WeldJointDef::new(B, B)).starts_with("invalid WeldJointDef.body_b"));
}

#[test]
fn negative_or_non_finite_distance_parameters_are_named() {
    let base = DistanceJointDef::new(A, B);
    assert_eq!(
        message(DistanceJointDef {
            frequency_hz: -1.0,
            ..base.clone()
        }),
        "invalid DistanceJointDef.frequency_hz = -1.0: must be finite and >= 0"
    );
    assert_eq!(
        message(DistanceJointDef {
            length: -0.5,
            ..base.clone()
        }),
        "invalid DistanceJointDef.length = -0.5: must be finite and >= 0"
    );
    assert_eq!(
        message(DistanceJointDef {
            damping_ratio: f32::NAN,
            ..base.clone()
        }),
        "invalid DistanceJointDef.damping_ratio = NaN: must be finite and >= 0"
    );
    for bad in [0.0, -1.0, f32::NAN] {
        assert!(message(DistanceJointDef {
            max_force: bad,
            ..base.clone()
        })
        .starts_with("invalid DistanceJointDef.max_force = "));
    }
    assert!(message(DistanceJointDef {
        local_anchor_b: Vec2::new(f32::INFINITY, 0.0),
        ..base
    })
    .starts_with("invalid DistanceJointDef.local_anchor_b = "));
}

#[test]
fn revolute_limits_motor_and_angles_are_checked() {
    let base = RevoluteJointDef::new(A, B);
    assert_eq!(
        message(RevoluteJointDef {
            lower_angle: 1.0,
            upper_angle: 0.5,
            ..base.clone()
        }),
        "invalid RevoluteJointDef.lower_angle = 1.0: must be <= upper_angle"
    );
    assert_eq!(
        message(RevoluteJointDef {
            max_motor_torque: -3.0,
            ..base.clone()
        }),
        "invalid RevoluteJointDef.max_motor_torque = -3.0: must be finite and >= 0"
    );
    assert!(message(RevoluteJointDef {
        motor_speed: f32::NAN,
        ..base.clone()
    })
    .starts_with("invalid RevoluteJointDef.motor_speed = NaN"));
    assert!(message(RevoluteJointDef {
        reference_angle: f32::NEG_INFINITY,
        ..base
    })
    .starts_with("invalid RevoluteJointDef.reference_angle"));
}

#[test]
fn prismatic_axis_limits_and_force_are_checked() {
    let base = PrismaticJointDef::new(A, B);
    assert_eq!(
        message(PrismaticJointDef {
            local_axis_a: Vec2::ZERO,
            ..base.clone()
        }),
        "invalid PrismaticJointDef.local_axis_a = Vec2(0.0, 0.0): must have non-zero length"
    );
    assert_eq!(
        message(PrismaticJointDef {
            lower_translation: 0.2,
            upper_translation: -0.2,
            ..base.clone()
        }),
        "invalid PrismaticJointDef.lower_translation = 0.2: must be <= upper_translation"
    );
    assert_eq!(
        message(PrismaticJointDef {
            max_motor_force: -1.0,
            ..base
        }),
        "invalid PrismaticJointDef.max_motor_force = -1.0: must be finite and >= 0"
    );
}

#[test]
fn weld_spring_parameters_are_checked() {
    let base = WeldJointDef::new(A, B);
    assert_eq!(
        message(WeldJointDef {
            damping_ratio: -0.1,
            ..base.clone()
        }),
        "invalid WeldJointDef.damping_ratio = -0.1: must be finite and >= 0"
    );
    assert_eq!(
        message(WeldJointDef {
            frequency_hz: f32::INFINITY,
            ..base
        }),
        "invalid WeldJointDef.frequency_hz = inf: must be finite and >= 0"
    );
}

#[test]
fn setters_reject_bad_values_and_keep_the_old_ones() {
    let mut j = Joint::new(&RevoluteJointDef::new(A, B).into()).unwrap();
    let r = j.as_revolute_mut().unwrap();
    assert!(r.set_max_motor_torque(-1.0).is_err());
    assert!(r.set_motor_speed(f32::NAN).is_err());
    assert_eq!(
        r.set_limits(0.3, 0.1).unwrap_err().to_string(),
        "invalid RevoluteJoint.lower_angle = 0.3: must be <= upper_angle"
    );
    assert_eq!(
        (r.max_motor_torque(), r.motor_speed(), r.limits()),
        (0.0, 0.0, (0.0, 0.0))
    );

    let mut j = Joint::new(&PrismaticJointDef::new(A, B).into()).unwrap();
    let p = j.as_prismatic_mut().unwrap();
    assert!(p.set_max_motor_force(f32::NEG_INFINITY).is_err());
    assert!(p.set_limits(1.0, -1.0).is_err());
    assert_eq!((p.max_motor_force(), p.limits()), (0.0, (0.0, 0.0)));

    let mut j = Joint::new(&DistanceJointDef::new(A, B).into()).unwrap();
    let d = j.as_distance_mut().unwrap();
    assert!(d.set_frequency(-2.0).is_err());
    assert!(d.set_damping_ratio(f32::NAN).is_err());
    assert!(d.set_length(f32::INFINITY).is_err());
    assert_eq!(
        (d.frequency(), d.damping_ratio(), d.length()),
        (0.0, 0.0, 1.0)
    );
}

#[test]
fn initialize_expresses_world_anchors_in_body_frames() {
    let xf_a = Transform::new(Vec2::new(1.0, 2.0), 0.5);
    let xf_b = Transform::new(Vec2::new(-1.0, 0.0), -1.2);
    let anchor = Vec2::new(0.3, 0.7);
    let r = RevoluteJointDef::initialize(A, &xf_a, 0.5, B, &xf_b, -1.2, anchor);
    // Back to the world within f32 rounding of a few operations on O(1) numbers.
    assert!((xf_a.apply(r.local_anchor_a) - anchor).length() < 1e-6);
    assert!((xf_b.apply(r.local_anchor_b) - anchor).length() < 1e-6);
    assert_eq!(r.reference_angle, -1.2 - 0.5);

    let axis = Vec2::new(0.6, 0.8);
    let p = PrismaticJointDef::initialize(A, &xf_a, 0.5, B, &xf_b, -1.2, anchor, axis);
    assert!((xf_a.q.apply(p.local_axis_a) - axis).length() < 1e-6);

    let d = DistanceJointDef::initialize(A, &xf_a, B, &xf_b, anchor, Vec2::new(3.3, 4.7));
    assert_eq!(d.length, 5.0);
    assert!((xf_b.apply(d.local_anchor_b) - Vec2::new(3.3, 4.7)).length() < 1e-6);

    let w = WeldJointDef::initialize(A, &xf_a, 0.5, B, &xf_b, -1.2, anchor);
    assert!((xf_b.apply(w.local_anchor_b) - anchor).length() < 1e-6);
}

#[test]
fn a_prismatic_axis_is_normalised_at_creation() {
    let def = PrismaticJointDef {
        local_axis_a: Vec2::new(0.0, 3.0),
        ..PrismaticJointDef::new(A, B)
    };
    let joint = Joint::new(&def.into()).unwrap();
    assert_eq!(joint.as_prismatic().unwrap().local_axis_a(), Vec2::Y);
}
