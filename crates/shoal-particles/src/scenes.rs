//! Standard scenes of the reference traces and benchmarks (tests/data/liquidfun/README.md), built without a rigid
//! world: walls are a static [`FluidBodies`] entry.

use crate::bodies::{FluidBodies, FluidBodyDesc};
use crate::group::ParticleGroupDef;
use crate::{ParticleHandle, ParticleResult, ParticleSystem, ParticleSystemDef, SolverMode};
use glam::Vec2;
use shoal_rigid::{PolygonShape, Transform};

/// Thickness of the tank walls, m (tests/data/liquidfun/README.md: 1 m thick polygon boxes).
pub const WALL_THICKNESS: f32 = 1.0;

/// Pushes one static body at the origin with four `WALL_THICKNESS`-thick boxes just outside
/// the interior `[lower, upper]` (bottom, right, top, left; the boxes overlap at the corners).
pub fn push_box_walls(bodies: &mut FluidBodies, key: u32, lower: Vec2, upper: Vec2) {
    let t = WALL_THICKNESS;
    let half = 0.5 * t;
    let c = 0.5 * (lower + upper);
    let e = 0.5 * (upper - lower);
    bodies.push_body(FluidBodyDesc::fixed(key, Transform::IDENTITY));
    let walls = [
        (e.x + t, half, Vec2::new(c.x, lower.y - half)),
        (half, e.y + t, Vec2::new(upper.x + half, c.y)),
        (e.x + t, half, Vec2::new(c.x, upper.y + half)),
        (half, e.y + t, Vec2::new(lower.x - half, c.y)),
    ];
    for (i, (hx, hy, center)) in walls.into_iter().enumerate() {
        let shape = PolygonShape::new_oriented_box(hx, hy, center, 0.0)
            .expect("wall dimensions are positive");
        bodies.push_fixture(i as u32, shape.into());
    }
}

/// The paper's fluid parameters: r = 0.125 m, density 0.005 kg/m², given gravity and mode.
pub fn paper_def(gravity: Vec2, mode: SolverMode) -> ParticleSystemDef {
    ParticleSystemDef {
        radius: 0.125,
        density: 0.005,
        gravity,
        mode,
        ..ParticleSystemDef::default()
    }
}

/// liquidfun's reference (tests/data/liquidfun/README.md) tank: a `side` × `side` square of water centred at the origin, filled by
/// `groups` identical groups, inside static box walls; no gravity.
pub fn tank(
    side: f32,
    groups: usize,
    mode: SolverMode,
) -> ParticleResult<(ParticleSystem, FluidBodies)> {
    let mut system = ParticleSystem::new(paper_def(Vec2::ZERO, mode))?;
    let half = 0.5 * side;
    let shape = PolygonShape::new_box(half, half)
        .map_err(|_| crate::error::invalid("tank.side", side, "must be finite and > 0"))?;
    for _ in 0..groups {
        system.create_group(&ParticleGroupDef::new(shape, Vec2::ZERO))?;
    }
    let mut bodies = FluidBodies::new();
    push_box_walls(&mut bodies, 0, Vec2::splat(-half), Vec2::splat(half));
    Ok((system, bodies))
}

/// liquidfun's reference (tests/data/liquidfun/README.md) dam break: `SetAsBox(1, 1)` at (1, 1) in a 4 × 4 m walled box, gravity (0, −10).
/// Also returns the handles in liquidfun's index order.
pub fn dam_break(
    mode: SolverMode,
) -> ParticleResult<(ParticleSystem, FluidBodies, Vec<ParticleHandle>)> {
    let mut system = ParticleSystem::new(paper_def(Vec2::new(0.0, -10.0), mode))?;
    let shape = PolygonShape::new_box(1.0, 1.0).expect("unit box");
    let (_, handles) = system.create_group(&ParticleGroupDef::new(shape, Vec2::new(1.0, 1.0)))?;
    let mut bodies = FluidBodies::new();
    push_box_walls(&mut bodies, 0, Vec2::ZERO, Vec2::splat(4.0));
    Ok((system, bodies, handles))
}
