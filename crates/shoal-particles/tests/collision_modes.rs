//! The fast mode runs `SolveCollision` particle by particle inside its damping pass, before
//! the swept box of all particles (which decides whether liquidfun looks at a fixture at all)
//! is known. Isolated particles (no particle contacts) follow the same arithmetic in both modes,
//! so the fast mode must match the liquidfun order bit for bit here, including the case where
//! that decision matters.

use glam::Vec2;
use shoal_particles::{FluidBodies, FluidBodyDesc, ParticleSystem, ParticleSystemDef, SolverMode};
use shoal_rigid::{PolygonShape, Transform};

/// A 2 m × 0.4 m rod that turned from vertical to horizontal over the last rigid step, a small
/// box 3 m away, and particles more than a diameter apart: one 0.15 m above the rod's swept box
/// (inside its search window, outside its fat box) whose carried ray start (rotated with the
/// rod) makes its ray cross the rod; one falling onto the small box; optionally one inside the
/// rod's fat box (which makes liquidfun look at the rod for every particle) and one falling
/// onto the rod.
type State = (Vec<Vec2>, Vec<Vec2>, Vec<Vec2>, Vec<u32>);

fn run(mode: SolverMode, with_inside: bool) -> State {
    let def = ParticleSystemDef {
        radius: 0.125,
        density: 0.005,
        mode,
        ..Default::default()
    };
    let mut system = ParticleSystem::new(def).unwrap();
    let mut bodies = FluidBodies::new();
    bodies.push_body(FluidBodyDesc {
        previous_transform: Transform::new(Vec2::ZERO, std::f32::consts::FRAC_PI_2),
        ..FluidBodyDesc::fixed(0, Transform::IDENTITY)
    });
    bodies.push_fixture(0, PolygonShape::new_box(1.0, 0.2).unwrap().into());
    let small = PolygonShape::new_oriented_box(0.1, 0.1, Vec2::new(3.0, 3.0), 0.0).unwrap();
    bodies.push_fixture(1, small.into());
    let mut particles = vec![
        (Vec2::new(0.0, 1.15), Vec2::ZERO),
        (Vec2::new(3.0, 3.26), Vec2::new(10.0, -180.0)),
    ];
    if with_inside {
        particles.push((Vec2::new(0.0, -1.05), Vec2::ZERO));
        particles.push((Vec2::new(-0.5, 0.36), Vec2::new(0.0, -200.0)));
    }
    for (i, (p, v)) in particles.into_iter().enumerate() {
        system.create_particle(p, v, i as u32).unwrap();
    }
    system.step(0.001, &mut bodies).unwrap();
    (
        system.positions().to_vec(),
        system.velocities().to_vec(),
        system.forces().to_vec(),
        system.colors().to_vec(),
    )
}

#[test]
fn fast_mode_collision_matches_the_liquidfun_order_bit_for_bit() {
    for with_inside in [false, true] {
        let lf = run(SolverMode::LiquidfunOrder, with_inside);
        let fast = run(SolverMode::Parallel, with_inside);
        // Exact: the same float operations on each particle.
        assert_eq!(lf, fast, "with_inside {with_inside}");
    }
    // The case is live: the particle above the rod (colour 0) is stopped at the rod only when
    // liquidfun looks at the rod, i.e. only with the particle inside the fat box.
    let above = |r: &State| {
        let i =
            r.3.iter()
                .position(|&c| c == 0)
                .expect("particle above the rod");
        r.1[i]
    };
    let (alone, with) = (
        run(SolverMode::Parallel, false),
        run(SolverMode::Parallel, true),
    );
    assert_eq!(above(&alone), Vec2::ZERO, "no fixture looked at: no clamp");
    assert!(above(&with).length() > 1.0, "clamped: {}", above(&with));
}
