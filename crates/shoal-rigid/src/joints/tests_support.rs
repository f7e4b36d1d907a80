//! Scene helpers for the joint tests, which all run on the real [`World`]: bodies of a given
//! mass and inertia, joints from their definitions, the quantities the checks read, and the
//! liquidfun reference traces.
//!
//! The World lets bodies sleep by default, as Box2D does: a body slower than the sleep
//! tolerances for half a second stops being stepped, its velocity zeroed. Scenes whose checks
//! follow a motion until it has settled, or look at the settled state, turn sleeping off
//! (`World::set_allow_sleeping(false)`): asleep, the body would be frozen short of the state
//! the check is about, and a per-step check on it would check nothing.

use glam::Vec2;

use super::{BodyMotion, JointDef};
use crate::body::{Body, BodyDef};
use crate::handle::{BodyHandle, JointHandle};
use crate::shape::MassData;
use crate::world::World;

/// Reads a liquidfun reference trace (`tests/data/liquidfun/<name>` of the repository, or under
/// `$SHOAL_SHARED/reference/liquidfun` if that is set): column names and numeric rows.
pub(crate) fn read_trace(name: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let dir = match std::env::var("SHOAL_SHARED") {
        Ok(d) => std::path::PathBuf::from(d).join("reference/liquidfun"),
        Err(_) => {
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/liquidfun")
        }
    };
    let text = std::fs::read_to_string(dir.join(name)).expect("reference trace readable");
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header = lines
        .next()
        .expect("header")
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.trim().parse().expect("number"))
                .collect()
        })
        .collect();
    (header, rows)
}

/// A dynamic body from `def` without fixtures, given `mass` (kg) and `inertia` about its
/// origin, which is its centre of mass (kg m²; 0 means it cannot turn).
pub(crate) fn body_with_mass(
    world: &mut World,
    def: BodyDef,
    mass: f32,
    inertia: f32,
) -> BodyHandle {
    let h = world.create_body(&def).expect("valid body definition");
    world
        .set_mass_data(
            h,
            MassData {
                mass,
                center: Vec2::ZERO,
                inertia,
            },
        )
        .expect("valid mass data");
    h
}

/// A dynamic body at rest centred at `c`, of `mass` (kg) and `inertia` (kg m²).
pub(crate) fn dynamic(world: &mut World, c: Vec2, mass: f32, inertia: f32) -> BodyHandle {
    body_with_mass(world, BodyDef::dynamic(c), mass, inertia)
}

/// A static body with its origin at `p`.
pub(crate) fn fixed(world: &mut World, p: Vec2) -> BodyHandle {
    world
        .create_body(&BodyDef::fixed(p))
        .expect("valid body definition")
}

/// Adds a joint to the world.
pub(crate) fn joint(world: &mut World, def: impl Into<JointDef>) -> JointHandle {
    world
        .create_joint(&def.into())
        .expect("valid joint definition")
}

/// One `World::step`, which must succeed.
pub(crate) fn step(world: &mut World, dt: f32, velocity_iterations: u32, position_iterations: u32) {
    world
        .step(dt, velocity_iterations, position_iterations)
        .expect("valid step");
}

/// A body's state as joint getters take it.
pub(crate) fn motion(b: &Body) -> BodyMotion {
    BodyMotion {
        transform: b.transform(),
        center: b.world_center(),
        local_center: b.local_center(),
        linear_velocity: b.linear_velocity(),
        angular_velocity: b.angular_velocity(),
    }
}

/// Total linear momentum, kg m/s.
pub(crate) fn linear_momentum(world: &World) -> Vec2 {
    world
        .bodies()
        .map(|h| world.body(h))
        .map(|b| b.mass() * b.linear_velocity())
        .sum()
}

/// Total angular momentum about the world origin, kg m²/s.
pub(crate) fn angular_momentum(world: &World) -> f32 {
    world
        .bodies()
        .map(|h| world.body(h))
        .map(|b| {
            b.inertia_about_center() * b.angular_velocity()
                + b.mass() * crate::math::cross(b.world_center(), b.linear_velocity())
        })
        .sum()
}

/// Σ(I|ω| + m|c||v|): the scale against which angular momentum drift is judged.
pub(crate) fn angular_momentum_scale(world: &World) -> f32 {
    world
        .bodies()
        .map(|h| world.body(h))
        .map(|b| {
            b.inertia_about_center() * b.angular_velocity().abs()
                + b.mass() * b.world_center().length() * b.linear_velocity().length()
        })
        .sum()
}
