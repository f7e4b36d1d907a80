//! shoal-particles against liquidfun 1.1.0 reference traces (BASELINE.md §d).
//!
//! `SolverMode::LiquidfunOrder` reproduces liquidfun's float operations and contact order
//! (including libstdc++'s tie order), so the dam break is compared bit for bit. The parallel
//! mode changes the Gauss–Seidel order, and liquidfun amplifies rounding differences
//! (ALGORITHM.md §12.14), so it is compared statistically.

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
                    // ~100 steps, so compare the curve: measured worst 5 % of (KE + 0.05 J).
                    // 15 % leaves room for float-order changes without hiding a wrong stage
                    // (dropping damping or the wall term moves KE by factors, not percent).
                    assert!(
                        err <= 0.15 * (reference + 0.05),
                        "step {step}: {ke} vs {reference}"
                    );
                }
            }
        }
        eprintln!("{mode:?}: worst KE error {worst:.4} of (KE_ref + 0.05 J)");
    }
}
