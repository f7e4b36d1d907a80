//! Physical properties of the particle fluid that hold in either solver mode.

use glam::Vec2;
use shoal_particles::{
    scenes, FluidBodies, FluidBodyDesc, ParticleError, ParticleGroupDef, ParticleSystem,
    ParticleSystemDef, SolverMode,
};
use shoal_rigid::{PolygonShape, Shape, Transform};

const MODES: [SolverMode; 2] = [SolverMode::LiquidfunOrder, SolverMode::Parallel];
const DT: f32 = 0.001;

/// Two identical groups of water (exact twins), no walls: the block boils and sprays apart.
fn free_twins(side: f32, mode: SolverMode) -> ParticleSystem {
    let mut system = ParticleSystem::new(scenes::paper_def(Vec2::ZERO, mode)).unwrap();
    let block = PolygonShape::new_box(0.5 * side, 0.5 * side).unwrap();
    for _ in 0..2 {
        system
            .create_group(&ParticleGroupDef::new(block, Vec2::ZERO))
            .unwrap();
    }
    system
}

fn momentum(system: &ParticleSystem) -> (glam::DVec2, f64) {
    let m = system.particle_mass() as f64;
    let mut p = glam::DVec2::ZERO;
    let mut scale = 0.0;
    for v in system.velocities() {
        p += m * v.as_dvec2();
        scale += m * v.length() as f64;
    }
    (p, scale)
}

#[test]
fn closed_particle_system_conserves_momentum() {
    for mode in MODES {
        let mut system = free_twins(3.0, mode);
        let mut no_bodies = FluidBodies::new();
        // Give the block a drift so the test is not only about cancelling zeros.
        for v in system.velocities_mut() {
            *v = Vec2::new(1.5, -0.5);
        }
        let (p0, _) = momentum(&system);
        let mut worst: f64 = 0.0;
        for _ in 0..300 {
            system.step(DT, &mut no_bodies).unwrap();
            let (p, scale) = momentum(&system);
            worst = worst.max((p - p0).length() / scale);
        }
        // Every pair force is applied as +f / -f with bit-identical magnitudes; what remains is
        // float32 rounding of the velocity sums (~1e-7 per update, a few hundred updates per
        // particle): 1e-5 of the total |momentum| is round-off, while a one-sided force
        // would show up at order one.
        assert!(worst < 1e-5, "{mode:?}: relative momentum drift {worst:e}");
    }
}

#[test]
fn pressure_only_pushes_apart() {
    // Three particles in a row, 0.1 d apart: every weight exceeds 1, so all three are
    // pressurised; nothing approaches, so damping does not act. Pressure alone must move the
    // outer particles outward and keep the middle one still.
    for mode in MODES {
        let def = ParticleSystemDef {
            damping_strength: 0.0,
            ..scenes::paper_def(Vec2::ZERO, mode)
        };
        let mut system = ParticleSystem::new(def).unwrap();
        let h: Vec<_> = [-0.025f32, 0.0, 0.025]
            .iter()
            .map(|&x| {
                system
                    .create_particle(Vec2::new(x, 0.0), Vec2::ZERO, 0)
                    .unwrap()
            })
            .collect();
        system.step(DT, &mut FluidBodies::new()).unwrap();
        assert!(system.pressures().iter().all(|&p| p > 0.0));
        let v: Vec<Vec2> = h.iter().map(|&h| system.velocity(h).unwrap()).collect();
        assert!(v[0].x < -1.0 && v[2].x > 1.0, "{mode:?}: {v:?}");
        // Symmetric forces: the middle particle's pushes cancel to round-off.
        assert!(v[1].length() < 1e-5 * v[0].length(), "{mode:?}: {v:?}");
        assert!(v.iter().all(|v| v.y == 0.0));
    }
    // In a boiling block every pressure is non-negative (pressure never attracts).
    let mut system = free_twins(2.0, SolverMode::Parallel);
    for _ in 0..20 {
        system.step(DT, &mut FluidBodies::new()).unwrap();
        assert!(system.pressures().iter().all(|&p| p >= 0.0));
    }
}

#[test]
fn speed_never_exceeds_the_velocity_limit() {
    for mode in MODES {
        let mut system = free_twins(2.0, mode);
        // Some particles thrown far beyond the limit of one diameter per step (250 m/s).
        for (i, v) in system.velocities_mut().iter_mut().enumerate() {
            if i % 7 == 0 {
                *v = Vec2::new(400.0, -300.0);
            }
        }
        let limit = 0.25 / DT;
        for _ in 0..50 {
            system.step(DT, &mut FluidBodies::new()).unwrap();
            let fastest = system
                .velocities()
                .iter()
                .map(|v| v.length())
                .fold(0.0, f32::max);
            // LimitVelocity scales v by sqrt(v_c²/|v|²) in float32: a few ulp above v_c at most.
            assert!(fastest <= limit * (1.0 + 1e-6), "{mode:?}: {fastest}");
        }
    }
}

#[test]
fn kinetic_energy_of_a_closed_tank_never_climbs_back_after_the_boil() {
    for mode in MODES {
        let (mut system, mut walls) = scenes::tank(5.0, 2, mode).unwrap();
        let mut ke = Vec::new();
        for _ in 0..3000 {
            system.step(DT, &mut walls).unwrap();
            ke.push(system.kinetic_energy());
        }
        let max = |a: usize, b: usize| ke[a..b].iter().cloned().fold(0.0, f64::max);
        let after_boil = max(100, 200);
        let later = max(300, 3000);
        // The tank has no energy source: once the twins' boil has been damped, KE settles at a
        // jitter floor (~0.05 J, as in liquidfun) and never rises back to the post-boil level
        // (measured: 0.07 J later vs 0.18-0.32 J in steps 100-200).
        assert!(
            later < after_boil,
            "{mode:?}: later max {later} vs post-boil {after_boil}"
        );
        assert!(ke[2999] < 0.01 * max(0, 20), "{mode:?}: no decay");
    }
}

/// Throws particles at 50 m/s at a static plate 0.05 m thick (one step of travel) at several
/// plate angles, offsets along the plate and approach angles; returns the smallest distance
/// from the plate's mid-plane seen on the starting side (negative = tunnelled).
fn closest_approach(def: &ParticleSystemDef, start_height: f32) -> f32 {
    let mut closest = f32::MAX;
    for (angle_deg, offset) in [
        (0.0f32, 0.0f32),
        (30.0, 0.1),
        (60.0, -0.2),
        (90.0, 0.3),
        (135.0, 0.05),
    ] {
        let plate_angle = angle_deg.to_radians();
        let plate = PolygonShape::new_oriented_box(2.0, 0.025, Vec2::ZERO, plate_angle).unwrap();
        let normal = Vec2::new(-plate_angle.sin(), plate_angle.cos());
        let along = Vec2::new(plate_angle.cos(), plate_angle.sin());
        let mut walls = FluidBodies::new();
        walls.push_body(FluidBodyDesc::fixed(0, Transform::IDENTITY));
        walls.push_fixture(0, Shape::from(plate));
        let mut system = ParticleSystem::new(def.clone()).unwrap();
        let start = start_height * normal + offset * along;
        let dirs = [
            -normal,
            (-normal + 0.5 * along).normalize(),
            (-normal - along).normalize(),
        ];
        let handles: Vec<_> = dirs
            .iter()
            .map(|&d| system.create_particle(start, 50.0 * d, 0).unwrap())
            .collect();
        // 40 steps: long enough to hit (2-10 steps) and slide, too short to go round the 4 m
        // plate's end, so the distance from the mid-plane while over the plate measures
        // crossing it.
        for _ in 0..40 {
            system.step(DT, &mut walls).unwrap();
            for &h in &handles {
                let p = system.position(h).unwrap();
                if p.dot(along).abs() < 2.0 {
                    closest = closest.min(p.dot(normal));
                }
            }
        }
    }
    closest
}

#[test]
fn fast_particle_never_tunnels_through_a_thin_scale() {
    for mode in MODES {
        // Paper parameters: wall pressure and damping already stop the particle.
        let def = scenes::paper_def(Vec2::ZERO, mode);
        let closest = closest_approach(&def, 0.5);
        assert!(
            closest > 0.025,
            "{mode:?}: reached {closest} (plate face at 0.025)"
        );
        // Without wall pressure and linear damping only the anti-tunnelling clamp stands in
        // the way (it stops the particle b2_linearSlop = 5 mm in front of the face, parking the
        // removed velocity in the force buffer); the quadratic damping alone does not stop a
        // 50 m/s particle within 0.1 m.
        let bare = ParticleSystemDef {
            pressure_strength: 0.0,
            damping_strength: 0.0,
            ..def
        };
        let closest = closest_approach(&bare, 0.1);
        assert!(
            closest > 0.025,
            "{mode:?}: clamp let a particle reach {closest}"
        );
    }
}

#[test]
fn churn_of_one_particle_per_step_keeps_storage_flat() {
    // 90,000 steps of destroy-one/create-one on a small walled block: the count, the buffer
    // capacity and the handle table must not grow, and survivors' handles stay valid.
    let (mut system, mut walls, handles) = scenes::dam_break(SolverMode::LiquidfunOrder).unwrap();
    let n = system.len();
    let keeper = handles[60];
    let mut capacity_after_warmup = 0;
    let mut table_after_warmup = 0;
    for step in 0..90_000usize {
        let slot = (step * 37) % system.len();
        let victim = system.handle(slot);
        if victim != keeper {
            let (p, v) = (system.positions()[slot], system.velocities()[slot]);
            system.destroy_particle(victim).unwrap();
            assert!(
                system.position(victim).is_err(),
                "destroyed handle must go stale"
            );
            system.create_particle(p, v, 0).unwrap();
        }
        system.step(DT, &mut walls).unwrap();
        assert_eq!(system.len(), n);
        if step == 100 {
            capacity_after_warmup = system.capacity();
            table_after_warmup = system.handle_table_len();
        }
        if step > 100 {
            assert_eq!(system.capacity(), capacity_after_warmup, "step {step}");
            assert_eq!(system.handle_table_len(), table_after_warmup, "step {step}");
        }
    }
    assert!(system.position(keeper).is_ok());
    assert!(table_after_warmup <= n + 1);
}

fn state_bits(system: &ParticleSystem) -> Vec<u32> {
    system
        .positions()
        .iter()
        .chain(system.velocities())
        .flat_map(|v| [v.x.to_bits(), v.y.to_bits()])
        .collect()
}

#[test]
fn parallel_mode_is_bit_identical_on_one_and_two_threads() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let (mut system, mut walls) = scenes::tank(5.0, 2, SolverMode::Parallel).unwrap();
            for _ in 0..1000 {
                system.step(DT, &mut walls).unwrap();
            }
            state_bits(&system)
        })
    };
    let one = run(1);
    let two = run(2);
    assert_eq!(one.len(), 2 * 2 * 1458);
    assert!(one == two, "1 and 2 threads diverged");
}

#[test]
fn ten_kilometres_from_the_origin_gives_the_same_contacts() {
    // Lattice points are multiples of 3/16 m; 10 km + k·3/16 is exact in float32 (ulp 2^-10 m),
    // so differences are exact and the contact list must be identical, weight for weight.
    let contacts_at = |origin: Vec2| {
        let mut system =
            ParticleSystem::new(scenes::paper_def(Vec2::ZERO, SolverMode::Parallel)).unwrap();
        let block = PolygonShape::new_box(1.5, 1.5).unwrap();
        for _ in 0..2 {
            system
                .create_group(&ParticleGroupDef::new(block, origin))
                .unwrap();
        }
        system.step(DT, &mut FluidBodies::new()).unwrap();
        let list: Vec<_> = system
            .contacts()
            .map(|c| {
                let (a, b) = (system.handle(c.a as usize), system.handle(c.b as usize));
                (
                    a,
                    b,
                    c.weight.to_bits(),
                    c.normal.x.to_bits(),
                    c.normal.y.to_bits(),
                )
            })
            .collect();
        let velocities: Vec<u64> = (0..system.len())
            .map(|i| {
                let h = system.handle(i);
                let v = system.velocity(h).unwrap();
                ((h.index as u64) << 40) ^ ((v.x.to_bits() as u64) << 20) ^ v.y.to_bits() as u64
            })
            .collect();
        (list, velocities)
    };
    let (near, v_near) = contacts_at(Vec2::ZERO);
    let (far, v_far) = contacts_at(Vec2::new(10_000.0, -10_000.0));
    assert!(near.len() > 1000);
    assert_eq!(near, far);
    let (mut a, mut b) = (v_near, v_far);
    a.sort_unstable();
    b.sort_unstable();
    assert_eq!(a, b);
}

#[test]
fn invalid_definitions_name_the_field() {
    let field_of = |def: ParticleSystemDef| match ParticleSystem::new(def) {
        Err(ParticleError::InvalidParameter { field, .. }) => field,
        other => panic!("expected InvalidParameter, got {:?}", other.map(|_| ())),
    };
    let base = scenes::paper_def(Vec2::ZERO, SolverMode::Parallel);
    assert_eq!(
        field_of(ParticleSystemDef {
            radius: 0.0,
            ..base.clone()
        }),
        "ParticleSystemDef.radius"
    );
    assert_eq!(
        field_of(ParticleSystemDef {
            radius: f32::NAN,
            ..base.clone()
        }),
        "ParticleSystemDef.radius"
    );
    assert_eq!(
        field_of(ParticleSystemDef {
            density: -1.0,
            ..base.clone()
        }),
        "ParticleSystemDef.density"
    );
    assert_eq!(
        field_of(ParticleSystemDef {
            gravity: Vec2::new(0.0, f32::INFINITY),
            ..base.clone()
        }),
        "ParticleSystemDef.gravity"
    );
    assert_eq!(
        field_of(ParticleSystemDef {
            pressure_strength: -0.1,
            ..base.clone()
        }),
        "ParticleSystemDef.pressure_strength"
    );
    assert_eq!(
        field_of(ParticleSystemDef {
            iterations: 0,
            ..base.clone()
        }),
        "ParticleSystemDef.iterations"
    );
    let msg = ParticleSystem::new(ParticleSystemDef {
        density: 0.0,
        ..base.clone()
    })
    .err()
    .unwrap()
    .to_string();
    assert!(
        msg.contains("ParticleSystemDef.density") && msg.contains('0'),
        "{msg}"
    );
    let mut system = ParticleSystem::new(base).unwrap();
    let err = system
        .create_particle(Vec2::new(f32::NAN, 0.0), Vec2::ZERO, 0)
        .unwrap_err();
    assert!(err.to_string().contains("ParticleDef.position"), "{err}");
    let err = system.step(-1.0, &mut FluidBodies::new()).unwrap_err();
    assert!(err.to_string().contains("dt"), "{err}");
}

#[test]
fn particle_body_exchange_conserves_momentum() {
    // A dynamic 1 kg box (0.4 m square, rotated, off-centre in a block of still water):
    // pressure and damping impulses go to the box as liquidfun's ApplyLinearImpulse, so the
    // total momentum of particles + box stays put (the box starts still, the water too).
    for mode in MODES {
        let mut system = ParticleSystem::new(scenes::paper_def(Vec2::ZERO, mode)).unwrap();
        let block = PolygonShape::new_box(1.5, 1.5).unwrap();
        system
            .create_group(&ParticleGroupDef::new(block, Vec2::ZERO))
            .unwrap();
        let shape: Shape = PolygonShape::new_box(0.2, 0.2).unwrap().into();
        let xf = Transform::new(Vec2::new(0.3, -0.2), 0.4);
        let md = shape.compute_mass(6.25);
        let mut bodies = FluidBodies::new();
        bodies.push_body(FluidBodyDesc {
            key: 7,
            transform: xf,
            previous_transform: xf,
            world_center: xf.p,
            linear_velocity: Vec2::ZERO,
            angular_velocity: 0.0,
            inv_mass: 1.0 / md.mass,
            inv_inertia: 1.0 / md.inertia,
        });
        bodies.push_fixture(0, shape);
        system.step(DT, &mut bodies).unwrap();
        let (p, scale) = momentum(&system);
        let body = &bodies.bodies()[0];
        assert!(
            body.linear_velocity.length() > 1e-3,
            "{mode:?}: the box must be pushed"
        );
        let total = p + (md.mass as f64) * body.linear_velocity.as_dvec2();
        // liquidfun's particle mass times its separately computed inverse is 1.0000001, so the
        // exchange conserves momentum to ~1e-7 of what is exchanged, plus float32 rounding.
        assert!(
            total.length() < 1e-5 * scale,
            "{mode:?}: total momentum {total} vs exchanged {scale}"
        );
    }
}

#[test]
fn body_contacts_for_every_shape_kind() {
    // One particle 0.1 m from a circle, an edge and a polygon face, and one inside the polygon:
    // weight = 1 - distance/d (d = 0.25 m), normal from the particle towards the body, and a
    // weight above 1 inside the polygon (negative distance).
    use shoal_rigid::{CircleShape, EdgeShape};
    let mut walls = FluidBodies::new();
    walls.push_body(FluidBodyDesc::fixed(0, Transform::IDENTITY));
    walls.push_fixture(
        0,
        CircleShape::new(Vec2::new(-5.0, 0.0), 0.5).unwrap().into(),
    );
    walls.push_fixture(
        1,
        EdgeShape::new(Vec2::new(5.0, -1.0), Vec2::new(5.0, 1.0))
            .unwrap()
            .into(),
    );
    walls.push_fixture(
        2,
        PolygonShape::new_oriented_box(0.5, 0.5, Vec2::new(0.0, 5.0), 0.0)
            .unwrap()
            .into(),
    );
    let mut system =
        ParticleSystem::new(scenes::paper_def(Vec2::ZERO, SolverMode::LiquidfunOrder)).unwrap();
    let cases = [
        (Vec2::new(-5.0, 0.6), 0.1, Vec2::new(0.0, -1.0)),
        (Vec2::new(5.1, 0.0), 0.1, Vec2::new(-1.0, 0.0)),
        (Vec2::new(0.0, 4.4), 0.1, Vec2::new(0.0, 1.0)),
        (Vec2::new(0.0, 5.4), -0.1, Vec2::new(0.0, -1.0)),
    ];
    let handles: Vec<_> = cases
        .iter()
        .map(|c| system.create_particle(c.0, Vec2::ZERO, 0).unwrap())
        .collect();
    system.step(DT, &mut walls).unwrap();
    assert_eq!(system.body_contacts().len(), 4);
    for (h, (_, dist, normal)) in handles.iter().zip(cases) {
        let slot = system.index_of(*h).unwrap() as u32;
        let bc = system
            .body_contacts()
            .iter()
            .find(|c| c.particle == slot)
            .unwrap();
        // Float32 geometry around coordinates of 5 m: 1e-5 covers the rounding.
        assert!((bc.weight - (1.0 - dist / 0.25)).abs() < 1e-5, "{bc:?}");
        assert!((bc.normal - normal).length() < 1e-5, "{bc:?}");
        // A static body: the contact mass is the particle's own.
        assert!((bc.mass - system.particle_mass()).abs() < 1e-9);
    }
}
