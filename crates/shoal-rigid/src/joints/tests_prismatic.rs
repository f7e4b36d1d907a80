//! Prismatic joint: frictionless sliding on an incline, the body held on its axis, limits and
//! the motor.

use glam::Vec2;

use super::harness::{Rig, RigBody};
use super::{BodyMotion, PrismaticJointDef};
use crate::handle::BodyHandle;
use crate::settings::LINEAR_SLOP;

const DT: f32 = 0.001;
const G: f32 = 10.0;

/// A 2 kg block (I = 0.1 kg m²) at (0.5, 0.3) sliding on a 30° incline fixed to the static
/// ground, anchored at its centre; gravity (0, −10).
fn incline() -> (Rig, BodyHandle, Vec2) {
    let mut rig = Rig::new(Vec2::new(0.0, -G));
    let ground = rig.add_body(RigBody::fixed(Vec2::ZERO));
    let start = Vec2::new(0.5, 0.3);
    let block = rig.add_body(RigBody::dynamic(start, 2.0, 0.1));
    let axis = Vec2::new(30f32.to_radians().cos(), 30f32.to_radians().sin());
    let (g, b) = (rig.body(ground), rig.body(block));
    let def = PrismaticJointDef::initialize(
        ground,
        &g.transform(),
        g.a,
        block,
        &b.transform(),
        b.a,
        start,
        axis,
    );
    rig.add_joint(def);
    (rig, block, axis)
}

fn motion(b: &RigBody) -> BodyMotion {
    BodyMotion {
        transform: b.transform(),
        center: b.c,
        local_center: b.local_center,
        linear_velocity: b.v,
        angular_velocity: b.w,
    }
}

#[test]
fn block_slides_freely_down_the_incline_and_stays_on_it() {
    let (mut rig, block, axis) = incline();
    let v0 = 1.5;
    rig.body_mut(block).v = v0 * axis;
    let start = rig.body(block).c;
    let perp = Vec2::new(-axis.y, axis.x);
    // Along the axis only gravity's component −g sin 30° acts (no friction). Box2D integrates
    // v then x (symplectic Euler): s_n = n h v0 − a h² n(n+1)/2 exactly, up to rounding.
    let a = G * 0.5;
    for n in 1..=1000 {
        rig.step(DT, 8, 3);
        let b = rig.body(block);
        let (nf, h) = (n as f32, DT);
        let expected = nf * h * v0 - a * h * h * nf * (nf + 1.0) / 2.0;
        let s = (b.c - start).dot(axis);
        // A 1000-step sum of O(1e-3) increments near 1 m: ~1e-6 m of f32 rounding.
        assert!((s - expected).abs() < 1e-5, "step {n}: s {s} vs {expected}");
        // Each step's velocity solve removes the perpendicular part exactly (one 2x2 block
        // solved in full), so the block never leaves the line or turns beyond rounding.
        assert!(
            (b.c - start).dot(perp).abs() < 1e-5,
            "step {n}: off the axis"
        );
        assert!(b.a.abs() < 1e-6 && b.w.abs() < 1e-5, "step {n}: turned");
        let speed = rig.joints[0]
            .as_prismatic()
            .unwrap()
            .joint_speed(&motion(rig.body(BodyHandle(0))), &motion(b));
        assert!(
            (speed - (v0 - a * h * nf)).abs() < 1e-4,
            "step {n}: speed {speed}"
        );
    }
    // The joint carries the weight's perpendicular component: m g cos 30° along the normal.
    let force = rig.joints[0].reaction_force(1.0 / DT);
    let expected = 2.0 * G * 30f32.to_radians().cos();
    assert!(
        (force.dot(perp) - expected).abs() < 1e-3 * expected,
        "normal force {force}"
    );
    assert!(force.dot(axis).abs() < 1e-3, "friction-like force {force}");
}

#[test]
fn translation_limits_stop_the_block_and_hold_it() {
    let (mut rig, block, axis) = incline();
    {
        let j = rig.joints[0].as_prismatic_mut().unwrap();
        j.enable_limit(true);
        j.set_limits(-0.3, 0.5).unwrap();
    }
    rig.body_mut(block).v = 3.0 * axis; // up the slope, past the upper limit
    let (mut lo, mut hi) = (f32::MAX, f32::MIN);
    for _ in 0..3000 {
        rig.step(DT, 8, 3);
        let j = rig.joints[0].as_prismatic().unwrap();
        let t = j.joint_translation(
            &rig.body(BodyHandle(0)).transform(),
            &rig.body(block).transform(),
        );
        lo = lo.min(t);
        hi = hi.max(t);
    }
    // The limit row stops the block in the step it arrives (a 3 m/s impact moves 3 mm per
    // step); the position pass accepts the 5 mm slop.
    assert!(hi <= 0.5 + LINEAR_SLOP, "passed the upper limit: {hi}");
    assert!(lo >= -0.3 - LINEAR_SLOP, "passed the lower limit: {lo}");
    assert!(
        hi > 0.5 - LINEAR_SLOP,
        "never reached the upper limit: {hi}"
    );
    // Finally at rest on the lower stop, which carries the weight's slope component.
    let b = rig.body(block);
    assert!(b.v.length() < 1e-3, "still moving at {}", b.v);
    let force = rig.joints[0].reaction_force(1.0 / DT);
    let expected = 2.0 * G * 0.5;
    assert!(
        (force.dot(axis) - expected).abs() < 1e-3 * expected,
        "limit force {force}"
    );
}

#[test]
fn motor_drives_the_slider_to_its_speed_within_its_force() {
    let mut rig = Rig::new(Vec2::ZERO);
    let ground = rig.add_body(RigBody::fixed(Vec2::ZERO));
    let block = rig.add_body(RigBody::dynamic(Vec2::new(0.0, 1.0), 2.0, 0.1));
    let mut def = PrismaticJointDef::new(ground, block);
    def.local_anchor_a = Vec2::new(0.0, 1.0);
    def.enable_motor = true;
    def.motor_speed = 2.0;
    def.max_motor_force = 10.0;
    rig.add_joint(def);
    let speed = |rig: &Rig| {
        rig.joints[0]
            .as_prismatic()
            .unwrap()
            .joint_speed(&motion(rig.body(ground)), &motion(rig.body(block)))
    };
    // 10 N on 2 kg: 5 m/s², so 1 m/s after 200 steps and 2 m/s from 0.4 s on.
    for _ in 0..200 {
        rig.step(DT, 8, 3);
        let f = rig.joints[0].as_prismatic().unwrap().motor_force(1.0 / DT);
        assert!(f.abs() <= 10.0 * (1.0 + 1e-6), "force {f}");
    }
    assert!((speed(&rig) - 1.0).abs() < 1e-4, "speed {}", speed(&rig));
    for _ in 0..600 {
        rig.step(DT, 8, 3);
    }
    assert!((speed(&rig) - 2.0).abs() < 1e-5, "speed {}", speed(&rig));
    // Nothing resists at speed: the motor force drops to zero.
    assert!(
        rig.joints[0]
            .as_prismatic()
            .unwrap()
            .motor_force(1.0 / DT)
            .abs()
            < 1e-3
    );
    assert!((rig.body(block).c.y - 1.0).abs() < 1e-6);
}
