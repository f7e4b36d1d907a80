//! Prismatic joint: frictionless sliding on an incline, the body held on its axis, limits and
//! the motor.

use glam::Vec2;

use super::tests_support::{dynamic, fixed, joint, motion, step};
use super::{PrismaticJoint, PrismaticJointDef};
use crate::handle::{BodyHandle, JointHandle};
use crate::settings::LINEAR_SLOP;
use crate::world::World;

const DT: f32 = 0.001;
const G: f32 = 10.0;

/// A 2 kg block (I = 0.1 kg m²) at (0.5, 0.3) sliding on a 30° incline fixed to the static
/// ground, anchored at its centre; gravity (0, −10).
fn slider(world: &World, j: JointHandle) -> &PrismaticJoint {
    world.joint(j).as_prismatic().unwrap()
}

struct Incline {
    world: World,
    ground: BodyHandle,
    block: BodyHandle,
    joint: JointHandle,
    axis: Vec2,
}

fn incline() -> Incline {
    let mut world = World::new(Vec2::new(0.0, -G));
    let ground = fixed(&mut world, Vec2::ZERO);
    let start = Vec2::new(0.5, 0.3);
    let block = dynamic(&mut world, start, 2.0, 0.1);
    let axis = Vec2::new(30f32.to_radians().cos(), 30f32.to_radians().sin());
    let (g, b) = (world.body(ground), world.body(block));
    let def = PrismaticJointDef::initialize(
        ground,
        &g.transform(),
        g.angle(),
        block,
        &b.transform(),
        b.angle(),
        start,
        axis,
    );
    let joint = joint(&mut world, def);
    Incline {
        world,
        ground,
        block,
        joint,
        axis,
    }
}

#[test]
fn block_slides_freely_down_the_incline_and_stays_on_it() {
    let Incline {
        mut world,
        ground,
        block,
        joint,
        axis,
    } = incline();
    let v0 = 1.5;
    world.set_linear_velocity(block, v0 * axis).unwrap();
    let start = world.body(block).world_center();
    let perp = Vec2::new(-axis.y, axis.x);
    // Along the axis only gravity's component −g sin 30° acts (no friction). Box2D integrates
    // v then x (symplectic Euler): s_n = n h v0 − a h² n(n+1)/2 exactly, up to rounding.
    let a = G * 0.5;
    for n in 1..=1000 {
        step(&mut world, DT, 8, 3);
        let b = world.body(block);
        let (nf, h) = (n as f32, DT);
        let expected = nf * h * v0 - a * h * h * nf * (nf + 1.0) / 2.0;
        let s = (b.world_center() - start).dot(axis);
        // A 1000-step sum of O(1e-3) increments near 1 m: ~1e-6 m of f32 rounding.
        assert!((s - expected).abs() < 1e-5, "step {n}: s {s} vs {expected}");
        // Each step's velocity solve removes the perpendicular part exactly (one 2x2 block
        // solved in full), so the block never leaves the line or turns beyond rounding.
        assert!(
            (b.world_center() - start).dot(perp).abs() < 1e-5,
            "step {n}: off the axis"
        );
        assert!(
            b.angle().abs() < 1e-6 && b.angular_velocity().abs() < 1e-5,
            "step {n}: turned"
        );
        let speed = world
            .joint(joint)
            .as_prismatic()
            .unwrap()
            .joint_speed(&motion(world.body(ground)), &motion(b));
        assert!(
            (speed - (v0 - a * h * nf)).abs() < 1e-4,
            "step {n}: speed {speed}"
        );
    }
    // The joint carries the weight's perpendicular component: m g cos 30° along the normal.
    let force = world.joint(joint).reaction_force(1.0 / DT);
    let expected = 2.0 * G * 30f32.to_radians().cos();
    assert!(
        (force.dot(perp) - expected).abs() < 1e-3 * expected,
        "normal force {force}"
    );
    assert!(force.dot(axis).abs() < 1e-3, "friction-like force {force}");
}

#[test]
fn translation_limits_stop_the_block_and_hold_it() {
    let Incline {
        mut world,
        ground,
        block,
        joint,
        axis,
    } = incline();
    // No sleeping: see the module docs of `tests_support`.
    world.set_allow_sleeping(false);
    {
        let j = world.joint_mut(joint).as_prismatic_mut().unwrap();
        j.enable_limit(true);
        j.set_limits(-0.3, 0.5).unwrap();
    }
    // Up the slope, past the upper limit.
    world.set_linear_velocity(block, 3.0 * axis).unwrap();
    let (mut lo, mut hi) = (f32::MAX, f32::MIN);
    for _ in 0..3000 {
        step(&mut world, DT, 8, 3);
        let j = world.joint(joint).as_prismatic().unwrap();
        let t = j.joint_translation(
            &world.body(ground).transform(),
            &world.body(block).transform(),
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
    let v = world.body(block).linear_velocity();
    assert!(v.length() < 1e-3, "still moving at {v}");
    let force = world.joint(joint).reaction_force(1.0 / DT);
    let expected = 2.0 * G * 0.5;
    assert!(
        (force.dot(axis) - expected).abs() < 1e-3 * expected,
        "limit force {force}"
    );
}

#[test]
fn motor_drives_the_slider_to_its_speed_within_its_force() {
    let mut world = World::new(Vec2::ZERO);
    let ground = fixed(&mut world, Vec2::ZERO);
    let block = dynamic(&mut world, Vec2::new(0.0, 1.0), 2.0, 0.1);
    let mut def = PrismaticJointDef::new(ground, block);
    def.local_anchor_a = Vec2::new(0.0, 1.0);
    def.enable_motor = true;
    def.motor_speed = 2.0;
    def.max_motor_force = 10.0;
    let j = joint(&mut world, def);
    let speed = |world: &World| {
        slider(world, j).joint_speed(&motion(world.body(ground)), &motion(world.body(block)))
    };
    // 10 N on 2 kg: 5 m/s², so 1 m/s after 200 steps and 2 m/s from 0.4 s on.
    for _ in 0..200 {
        step(&mut world, DT, 8, 3);
        let f = slider(&world, j).motor_force(1.0 / DT);
        assert!(f.abs() <= 10.0 * (1.0 + 1e-6), "force {f}");
    }
    assert!(
        (speed(&world) - 1.0).abs() < 1e-4,
        "speed {}",
        speed(&world)
    );
    for _ in 0..600 {
        step(&mut world, DT, 8, 3);
    }
    assert!(
        (speed(&world) - 2.0).abs() < 1e-5,
        "speed {}",
        speed(&world)
    );
    // Nothing resists at speed: the motor force drops to zero.
    assert!(slider(&world, j).motor_force(1.0 / DT).abs() < 1e-3);
    assert!((world.body(block).world_center().y - 1.0).abs() < 1e-6);
}
