//! shoal-particles against liquidfun 1.1.0 reference traces (tests/data/liquidfun/README.md).
//!
//! `SolverMode::LiquidfunOrder` reproduces liquidfun's float operations and contact order
//! (including libstdc++'s tie order), so the dam break is compared bit for bit. The parallel
//! mode changes the Gauss–Seidel order, and liquidfun amplifies rounding differences
//! (docs/liquidfun-algorithm.md §12.14), so it is compared statistically.

mod common;

use shoal_particles::{scenes, ParticleHandle, ParticleSystem, SolverMode};

/// Reference rows of `trace_dambreak.csv` at one step: (x, y, vx, vy) by liquidfun index.
fn dam_reference(table: &common::Table, step: usize) -> Vec<[f32; 4]> {
    let (s, i) = (table.col("step"), table.col("index"));
    let cols = ["x", "y", "vx", "vy"].map(|c| table.col(c));
    let mut rows: Vec<(usize, [f32; 4])> = table
        .rows
        .iter()
        .filter(|r| r[s] as usize == step)
        .map(|r| (r[i] as usize, cols.map(|c| r[c] as f32)))
        .collect();
    rows.sort_by_key(|r| r.0);
    rows.into_iter().map(|r| r.1).collect()
}

/// Our particles in liquidfun's index order (creation order; nothing is destroyed).
fn states(system: &ParticleSystem, handles: &[ParticleHandle]) -> Vec<[f32; 4]> {
    handles
        .iter()
        .map(|&h| {
            let p = system.position(h).unwrap();
            let v = system.velocity(h).unwrap();
            [p.x, p.y, v.x, v.y]
        })
        .collect()
}

#[test]
fn dam_break_liquidfun_order_is_bit_identical_to_the_trace() {
    let table = common::read_trace("trace_dambreak.csv");
    let (mut system, mut bodies, handles) = scenes::dam_break(SolverMode::LiquidfunOrder).unwrap();
    assert_eq!(handles.len(), 121);
    let mut step = 0;
    for target in [0, 1, 2, 5, 10, 20, 50, 100, 500] {
        while step < target {
            system.step(0.001, &mut bodies).unwrap();
            step += 1;
        }
        let ours = states(&system, &handles);
        let reference = dam_reference(&table, step);
        assert_eq!(reference.len(), 121);
        // %.9g round-trips float32 exactly, and every operation is liquidfun's in its order,
        // so the tolerance is zero: any difference is a semantic deviation.
        for (i, (a, b)) in ours.iter().zip(&reference).enumerate() {
            assert_eq!(a, b, "step {step}, particle {i}");
        }
    }
}

#[test]
fn dam_break_energy_curves() {
    let table = common::read_trace("energy_dambreak.csv");
    let (ke_col, count_col, body_col) = (
        table.col("kinetic_energy"),
        table.col("contacts"),
        table.col("body_contacts"),
    );
    for mode in [SolverMode::LiquidfunOrder, SolverMode::Parallel] {
        let (mut system, mut bodies, _) = scenes::dam_break(mode).unwrap();
        let mut worst: f64 = 0.0;
        for step in 1..=500 {
            system.step(0.001, &mut bodies).unwrap();
            let row = &table.rows[step];
            let ke = system.kinetic_energy();
            let reference = row[ke_col];
            let err = (ke - reference).abs();
            worst = worst.max(err / (reference + 0.05));
            match mode {
                SolverMode::LiquidfunOrder => {
                    // Same float32 state; only the energy sum differs (ours in f64 over f32
                    // terms, the harness's own) — 1e-6 relative covers that, nothing more.
                    assert!(
                        err <= 1e-6 * reference + 1e-9,
                        "step {step}: {ke} vs {reference}"
                    );
                    assert_eq!(system.contact_count() as f64, row[count_col]);
                    assert_eq!(system.body_contacts().len() as f64, row[body_col]);
                }
                SolverMode::Parallel => {
                    // Only the damping order differs; trajectories separate chaotically after
                    // ~100 steps, so compare the curve: measured worst 10 % of (KE + 0.05 J).
                    // 20 % leaves room for float-order changes without hiding a wrong stage
                    // (dropping damping or the wall term moves KE by factors, not percent).
                    assert!(
                        err <= 0.2 * (reference + 0.05),
                        "step {step}: {ke} vs {reference}"
                    );
                }
            }
        }
        eprintln!("{mode:?}: worst KE error {worst:.4} of (KE_ref + 0.05 J)");
    }
}

/// Coincident pairs: particle contacts with normal exactly zero (docs/liquidfun-algorithm.md §3).
fn coincident_pairs(system: &ParticleSystem) -> usize {
    system
        .contacts()
        .filter(|c| c.normal == glam::Vec2::ZERO)
        .count()
}

fn max_speed(system: &ParticleSystem) -> f64 {
    system
        .velocities()
        .iter()
        .map(|v| v.length() as f64)
        .fold(0.0, f64::max)
}

#[test]
fn twins_boil_in_the_20m_tank() {
    let table = common::read_trace("twins_tank20.csv");
    let cols = [
        "step",
        "coincident_pairs",
        "kinetic_energy",
        "mean_weight",
        "max_speed",
    ]
    .map(|c| table.col(c));
    for mode in [SolverMode::LiquidfunOrder, SolverMode::Parallel] {
        let (mut system, mut bodies) = scenes::tank(20.0, 2, mode).unwrap();
        assert_eq!(system.len(), 22898);
        let mut step = 0;
        let mut peak: f64 = 0.0;
        let mut collapsed_at = None;
        for row in &table.rows {
            let target = row[cols[0]] as usize;
            while step < target {
                system.step(0.001, &mut bodies).unwrap();
                step += 1;
                peak = peak.max(system.kinetic_energy());
                if collapsed_at.is_none() && coincident_pairs(&system) == 0 {
                    collapsed_at = Some(step);
                }
            }
            let ke = system.kinetic_energy();
            let mean_w =
                system.weights().iter().map(|&w| w as f64).sum::<f64>() / system.len() as f64;
            if mode == SolverMode::LiquidfunOrder {
                // Same float operations in the same order (libstdc++ tie order included): the
                // file's 6 significant digits must agree, except the harness's mean weight,
                // which it sums in float32 (22898 terms of ~3: ~1e-3 of rounding).
                assert_eq!(
                    coincident_pairs(&system) as f64,
                    row[cols[1]],
                    "step {step}"
                );
                assert!(
                    (ke - row[cols[2]]).abs() <= 1e-5 * row[cols[2]] + 1e-6,
                    "step {step}: KE {ke}"
                );
                assert!(
                    (mean_w - row[cols[3]]).abs() <= 2e-3,
                    "step {step}: mean weight {mean_w}"
                );
                assert!(
                    (max_speed(&system) - row[cols[4]]).abs() <= 0.006,
                    "step {step}"
                );
            }
        }
        let ke200 = system.kinetic_energy();
        eprintln!("{mode:?}: pairs gone at step {collapsed_at:?}, KE peak {peak:.1} J, KE(200) {ke200:.2} J");
        // The reference's shape (any ordering): twins split within ~8 steps, the boil peaks at
        // O(300 J) for 22898 particles, and the walled tank calms ~100x by step 200.
        assert!(collapsed_at.is_some_and(|s| s <= 10), "{collapsed_at:?}");
        assert!((150.0..600.0).contains(&peak), "peak {peak}");
        assert!(ke200 < peak / 50.0, "KE(200) {ke200} vs peak {peak}");
    }
}

/// The box of `trace_box_in_water_walled.csv`, integrated as Box2D's island solve does for a
/// lone body with no gravity, joints or contacts: v unchanged, c += dt v, angle += dt ω.
struct LoneBox {
    center: glam::Vec2,
    angle: f32,
    velocity: glam::Vec2,
    omega: f32,
    xf: shoal_rigid::Transform,
    xf0: shoal_rigid::Transform,
    inv_mass: f32,
    inv_inertia: f32,
    shape: shoal_rigid::Shape,
}

impl LoneBox {
    fn new() -> LoneBox {
        let shape: shoal_rigid::Shape =
            shoal_rigid::PolygonShape::new_box(0.5, 0.5).unwrap().into();
        let md = shape.compute_mass(1.0);
        let xf = shoal_rigid::Transform::IDENTITY;
        LoneBox {
            center: glam::Vec2::ZERO,
            angle: 0.0,
            velocity: glam::Vec2::new(2.0, 0.0),
            omega: 0.0,
            xf,
            xf0: xf,
            inv_mass: 1.0 / md.mass,
            inv_inertia: 1.0 / (md.inertia - md.mass * md.center.length_squared()),
            shape,
        }
    }

    fn push(&self, bodies: &mut shoal_particles::FluidBodies) {
        bodies.push_body(shoal_particles::FluidBodyDesc {
            key: 1,
            transform: self.xf,
            previous_transform: self.xf0,
            world_center: self.center,
            linear_velocity: self.velocity,
            angular_velocity: self.omega,
            inv_mass: self.inv_mass,
            inv_inertia: self.inv_inertia,
        });
        bodies.push_fixture(0, self.shape);
    }

    fn integrate(&mut self, body: &shoal_particles::FluidBody, dt: f32) {
        self.velocity = body.linear_velocity;
        self.omega = body.angular_velocity;
        self.xf0 = self.xf;
        self.center += dt * self.velocity;
        self.angle += dt * self.omega;
        self.xf = shoal_rigid::Transform::new(self.center, self.angle);
    }
}

#[test]
fn box_braked_by_still_water_in_a_walled_tank() {
    let table = common::read_trace("trace_box_in_water_walled.csv");
    let cols = [
        "step",
        "x",
        "vx",
        "y",
        "vy",
        "angle",
        "omega",
        "particles",
        "body_contacts",
    ]
    .map(|c| table.col(c));
    for mode in [SolverMode::LiquidfunOrder, SolverMode::Parallel] {
        let mut system = ParticleSystem::new(scenes::paper_def(glam::Vec2::ZERO, mode)).unwrap();
        let block = shoal_rigid::PolygonShape::new_box(3.0, 3.0).unwrap();
        for _ in 0..2 {
            let def = shoal_particles::ParticleGroupDef::new(block, glam::Vec2::ZERO);
            system.create_group(&def).unwrap();
        }
        assert_eq!(system.len(), 2178);
        let mut body = LoneBox::new();
        assert_eq!(system.destroy_in_shape(&body.shape, &body.xf), 50);
        let mut bodies = shoal_particles::FluidBodies::new();
        let mut worst_vx: f64 = 0.0;
        for row in &table.rows[1..] {
            bodies.clear();
            scenes::push_box_walls(
                &mut bodies,
                0,
                glam::Vec2::splat(-3.0),
                glam::Vec2::splat(3.0),
            );
            body.push(&mut bodies);
            system.step(0.001, &mut bodies).unwrap();
            body.integrate(&bodies.bodies()[1], 0.001);
            let step = row[cols[0]] as usize;
            let ours = [
                body.center.x,
                body.velocity.x,
                body.center.y,
                body.velocity.y,
                body.angle,
                body.omega,
            ];
            let box_contacts = system
                .body_contacts()
                .iter()
                .filter(|c| c.body == 1)
                .count();
            assert_eq!(system.len() as f64, row[cols[7]]);
            match mode {
                SolverMode::LiquidfunOrder => {
                    // Bit-faithful particle stages and Box2D's integration of a lone body: the
                    // 9 printed digits must agree at every one of the 1000 steps.
                    for (k, &v) in ours.iter().enumerate() {
                        assert_eq!(v, row[cols[1 + k]] as f32, "step {step}, column {}", k + 1);
                    }
                    assert_eq!(box_contacts as f64, row[cols[8]], "step {step}");
                }
                SolverMode::Parallel => {
                    worst_vx = worst_vx.max((ours[1] as f64 - row[cols[2]]).abs());
                }
            }
        }
        if mode == SolverMode::Parallel {
            let last = table.rows.last().unwrap();
            let dx = (body.center.x as f64 - last[cols[1]]).abs();
            eprintln!("Parallel: worst |vx - ref| {worst_vx:.3} m/s, final |x - ref| {dx:.3} m");
            // Strip-order damping changes which of the ~80 touching particles are damped first;
            // the braking is the same process (vx 2 -> ~0 over 300-400 steps) but the exchange
            // with individual particles is chaotic. Measured: worst 0.19 m/s, final x off by
            // 0.01 m. Bands: 15 % of the initial 2 m/s, and 30 % of the 0.36 m stopping distance.
            assert!(worst_vx <= 0.3, "vx off by {worst_vx}");
            assert!(dx <= 0.11, "final x off by {dx}");
        }
    }
}
