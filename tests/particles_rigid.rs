//! The particle system coupled to `shoal_rigid::World` through `step_coupled`, against the
//! walled box-in-water trace (the same scene as `particles_traces.rs`, with real bodies).

mod common;

use glam::Vec2;
use shoal_particles::{
    scenes, step_coupled, ParticleGroupDef, ParticleSystem, RigidCoupling, SolverMode,
};
use shoal_rigid::{BodyDef, FixtureDef, PolygonShape, Transform, World};

#[test]
fn world_coupled_box_in_water_matches_the_trace() {
    let table = common::read_trace("trace_box_in_water_walled.csv");
    let cols = ["x", "vx", "y", "vy", "angle", "omega"].map(|c| table.col(c));
    let mut world = World::new(Vec2::ZERO);
    let walls = world.create_body(&BodyDef::fixed(Vec2::ZERO)).unwrap();
    let t = scenes::WALL_THICKNESS;
    for (hx, hy, c) in [
        (3.0 + t, 0.5 * t, Vec2::new(0.0, -3.0 - 0.5 * t)),
        (0.5 * t, 3.0 + t, Vec2::new(3.0 + 0.5 * t, 0.0)),
        (3.0 + t, 0.5 * t, Vec2::new(0.0, 3.0 + 0.5 * t)),
        (0.5 * t, 3.0 + t, Vec2::new(-3.0 - 0.5 * t, 0.0)),
    ] {
        let shape = PolygonShape::new_oriented_box(hx, hy, c, 0.0).unwrap();
        world
            .create_fixture(walls, &FixtureDef::new(shape))
            .unwrap();
    }
    let mut def = BodyDef::dynamic(Vec2::ZERO);
    def.linear_velocity = Vec2::new(2.0, 0.0);
    let boat = world.create_body(&def).unwrap();
    let box_shape = PolygonShape::new_box(0.5, 0.5).unwrap();
    let mut fixture = FixtureDef::new(box_shape);
    fixture.density = 1.0;
    world.create_fixture(boat, &fixture).unwrap();

    let mut system =
        ParticleSystem::new(scenes::paper_def(Vec2::ZERO, SolverMode::LiquidfunOrder)).unwrap();
    let block = PolygonShape::new_box(3.0, 3.0).unwrap();
    for _ in 0..2 {
        system
            .create_group(&ParticleGroupDef::new(block, Vec2::ZERO))
            .unwrap();
    }
    assert_eq!(
        system.destroy_in_shape(&box_shape.into(), &Transform::IDENTITY),
        50
    );
    let mut coupling = RigidCoupling::new();
    for row in &table.rows[1..] {
        step_coupled(&mut world, &mut system, &mut coupling, 0.001, 1, 1).unwrap();
        let b = world.body(boat);
        let ours = [
            b.world_center().x,
            b.linear_velocity().x,
            b.world_center().y,
            b.linear_velocity().y,
            b.angle(),
            b.angular_velocity(),
        ];
        // The World runs Box2D's island solve for the lone box (no contact touches it) and
        // the fluid runs in liquidfun order inside the step, so every printed float32 of the
        // 1000 steps must agree exactly (%.9g round-trips float32).
        for k in 0..6 {
            assert_eq!(ours[k], row[cols[k]] as f32, "step {}, column {k}", row[0]);
        }
    }
}
