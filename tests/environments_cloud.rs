//! The environments that move their water with the swimmer: the particle cloud and the mobile
//! tank. Short runs (about 2 simulated s, the paper's 0.7 s start included) of the paper's
//! swimmers; speeds are measured in `examples/cloud_probe.rs`, not asserted here.

use glam::Vec2;
use shoal_env::{
    EnvError, Environment, MobileTank, MobileTankDef, ParticleCloud, ParticleCloudDef, Simulation,
    StepSettings, Swimmer, SwimmerSpec, TriangleControl,
};
use shoal_particles::{step_coupled, FluidBodies, ParticleGroupDef, ParticleSystem, RigidCoupling};
use shoal_rigid::{BodyType, PolygonShape, World};
use shoal_swimmers::triangle::TriangleSwimmerDef;
use shoal_swimmers::{Chemotaxis, Pacemaker, SideDrive};

/// The open-loop synchronous gait at the paper's 14.32 Hz and 0.5 m amplitude (`amplitude`
/// 0 gives a swimmer that never strokes).
fn triangle(amplitude: f32) -> SwimmerSpec {
    SwimmerSpec::Triangle {
        body: TriangleSwimmerDef::default(),
        pacemaker: Pacemaker::default(),
        control: TriangleControl::OpenLoop(SideDrive {
            amplitude_left: amplitude,
            amplitude_right: amplitude,
            phase_left: 0.0,
            phase_right: 0.0,
        }),
    }
}

fn sim(spec: &SwimmerSpec, env: Box<dyn shoal_env::Environment>) -> Simulation {
    Simulation::new(
        spec,
        Vec2::ZERO,
        0.0,
        env,
        Vec2::new(10.0, 4.0),
        StepSettings::default(),
    )
    .unwrap()
}

fn centroid(fluid: &ParticleSystem) -> Vec2 {
    fluid.positions().iter().copied().sum::<Vec2>() / fluid.len() as f32
}

/// Swimmer A swimming for 2 s: the exchange and the stray deletion keep the count near its
/// start, and the water's centroid stays with the swimmer.
#[test]
fn cloud_count_stays_in_band_and_centroid_follows_swimmer_a() {
    let cloud = ParticleCloud::new(ParticleCloudDef::default()).unwrap();
    let mut s = sim(
        &SwimmerSpec::chemotaxis(Chemotaxis::SwimmerA),
        Box::new(cloud),
    );
    let start = s.sample().particles;
    // The triangle is about 2.1 m across: 3.2 m side, created over 4.5 m, two groups of
    // (4.5 / 0.1875)^2 less the swimmer's volume: about 1040 particles.
    assert!((950..1150).contains(&start), "start count {start}");
    for step in 1..=2000 {
        s.step().unwrap();
        if step % 100 == 0 {
            let n = s.sample().particles;
            // Band: at most 5 % lost to strays at any time (measured: none at the defaults;
            // with a restoring force too weak to hold pressure, 20 % are lost in 0.3 s).
            assert!(
                n as f64 >= 0.95 * start as f64 && n <= start,
                "step {step}: {n} of {start}"
            );
            let fluid = s.environment().fluid().unwrap();
            let offset = centroid(fluid) - s.pose().center;
            // 0.5 m is a seventh of the side; measured offsets stay under 0.1 m. A cloud left
            // behind by the swimmer would fail it within a second at 0.5 m/s.
            assert!(
                offset.length() < 0.5,
                "step {step}: centroid offset {offset}"
            );
        }
    }
    assert!(s.pose().center.is_finite());
}

/// The paper's 7 m two-group block (docs/model.md §1): free, it is tens of metres across after 200
/// steps; as a cloud held by the restoring force (created over 7 m, confined to half that
/// area) around a swimmer that never strokes, it stays together for 1.5 s.
#[test]
fn cloud_without_swimming_holds_together_unlike_the_free_block() {
    let def = ParticleCloudDef {
        side: Some(7.0 / 2f32.sqrt()),
        ..ParticleCloudDef::default()
    };
    let mut free =
        ParticleSystem::new(def.water.particle_def(&shoal_env::StepSettings::default())).unwrap();
    let block = PolygonShape::new_box(3.5, 3.5).unwrap();
    for _ in 0..2 {
        free.create_group(&ParticleGroupDef::new(block, Vec2::ZERO))
            .unwrap();
    }
    let mut bodies = FluidBodies::new();
    for _ in 0..200 {
        free.step(1e-3, &mut bodies).unwrap();
    }
    let width = |f: &ParticleSystem| {
        let (lo, hi) = f.positions().iter().fold(
            (Vec2::splat(f32::MAX), Vec2::splat(f32::MIN)),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        );
        (hi - lo).max_element()
    };
    // liquidfun measured 45 x 54 m (docs/model.md §1); 20 m leaves room for ordering differences and
    // is still three times the block.
    let free_width = width(&free);
    assert!(free_width > 20.0, "free block only {free_width} m wide");

    let side = def.side.unwrap();
    let mut s = sim(&triangle(0.0), Box::new(ParticleCloud::new(def).unwrap()));
    let start = s.sample().particles;
    s.run(1500).unwrap();
    let fluid = s.environment().fluid().unwrap();
    let held = width(fluid);
    // The stray margin (3 m beyond each edge) bounds the box by construction: 4.95 + 6 m. The
    // test is that it is not needed: nearly every particle is still there, and 90 % lie
    // within 2 m of the boundary (measured: the halo of a pressurised cloud reaches 2.6 m
    // beyond the edge at the default stiffness, the bulk much less).
    assert!(held < side + 6.5, "held cloud {held} m wide");
    let n = s.sample().particles;
    assert!(n as f64 >= 0.98 * start as f64, "{n} of {start} left");
    let c = s.pose().center;
    let near = fluid
        .positions()
        .iter()
        .filter(|&&p| (p - c).abs().max_element() < 0.5 * side + 2.0)
        .count();
    assert!(
        near as f64 >= 0.9 * fluid.len() as f64,
        "{near} of {} within 2 m of the boundary",
        fluid.len()
    );
}

/// The synchronous gait moves the triangle forward (along its heading, +x) in the cloud.
#[test]
fn triangle_travels_forward_in_the_cloud() {
    let cloud = ParticleCloud::new(ParticleCloudDef::default()).unwrap();
    let mut s = sim(&triangle(0.5), Box::new(cloud));
    s.run(700).unwrap();
    let start = s.pose().center;
    s.run(1500).unwrap();
    let d = s.pose().center - start;
    // Measured 0.55 m in these 1.5 s (the swimmer speeds up as it goes); 0.2 m is well clear
    // of the stroke's wobble (centre excursions of a few cm) and of the idle drift (< 0.05 m).
    assert!(d.x > 0.2, "forward displacement {d}");
    assert!(d.y.abs() < 0.5 * d.x, "sideways {d}");
}

/// The synchronous gait moves the triangle forward in the mobile tank; the walls follow it and
/// the particle count holds.
#[test]
fn triangle_travels_forward_in_the_mobile_tank_which_follows() {
    let tank = MobileTank::new(MobileTankDef::default()).unwrap();
    let step = tank.def.step;
    let mut s = sim(&triangle(0.5), Box::new(tank));
    let walls = s
        .world()
        .bodies()
        .find(|&b| s.world().body(b).body_type() == BodyType::Static)
        .unwrap();
    let wall_start = s.world().body(walls).position();
    let start_count = s.sample().particles;
    s.run(700).unwrap();
    let start = s.pose().center;
    s.run(1500).unwrap();
    let d = s.pose().center - start;
    // Measured 1.2 m in these 1.5 s (the continuous follow: 0.19 m); a quarter of it is far
    // clear of the stroke's wobble and of the old tank's speed.
    assert!(d.x > 0.3, "forward displacement {d}");
    let wall_now = s.world().body(walls).position();
    // The walls lag the swimmer by the follow's lag (about speed x follow time constant,
    // 0.8 m/s x 0.25 s) plus up to one step of dead band; 0.6 m allows that plus the wobble;
    // and they have moved most of the way, in whole steps.
    let lag = (s.pose().center - wall_now).length();
    assert!(lag < 0.6, "walls {wall_now} vs swimmer {}", s.pose().center);
    let moved = wall_now - wall_start;
    assert!(
        moved.x > 0.5 * (s.pose().center.x - wall_start.x),
        "walls moved {} m",
        moved.x
    );
    let steps = moved.x / step;
    assert!(
        (steps - steps.round()).abs() < 1e-3,
        "walls moved {} m, not whole steps of {step} m",
        moved.x
    );
    let n = s.sample().particles;
    // Recycling moves particles, never adds or drops them; only strays through the walls
    // are deleted (measured: none). 1 % allows a few.
    assert!(
        n <= start_count && n as f64 >= 0.99 * start_count as f64,
        "{n} of {start_count}"
    );
    let t = s.world().body(walls).transform();
    assert!(t.p.is_finite());
}

/// Largest |mean water velocity| (m/s) of an idle triangle's mobile tank sampled every 25
/// steps over 0.1-1.5 s.
fn idle_slosh(env: Box<dyn Environment>) -> f32 {
    let mut s = sim(&triangle(0.0), env);
    s.run(100).unwrap();
    let mut worst = 0.0f32;
    for _ in 0..56 {
        s.run(25).unwrap();
        let f = s.environment().fluid().unwrap();
        let mean = f.velocities().iter().copied().sum::<Vec2>() / f.len() as f32;
        worst = worst.max(mean.length());
    }
    worst
}

/// With an idle swimmer the mobile tank's water stays as still as a static tank's. Sampled
/// this way, a static 8.4 m tank (the mobile tank's size for the triangle) reaches 0.11 m/s of
/// mean water velocity, the mobile tank 0.10, and the continuous follow (`step: 0`, the
/// paper's option, whose recycling moves the row each wall holds on its face to the other,
/// docs/accuracy.md §6) 0.81. Bounds: within 1.5 times the static tank's (its own start-up
/// noise; the two differ only by the swimmer's wobble), and the continuous follow over 3 times
/// it, so the check tells the two designs apart.
#[test]
fn idle_mobile_tank_water_stays_still() {
    let mobile = MobileTank::new(MobileTankDef::default()).unwrap();
    let stepped = idle_slosh(Box::new(mobile));
    let fixed = idle_slosh(Box::new(
        shoal_env::Tank::new(shoal_env::TankDef {
            side: 8.4,
            ..shoal_env::TankDef::default()
        })
        .unwrap(),
    ));
    assert!(
        stepped < 1.5 * fixed,
        "mean water velocity reached {stepped} m/s (static tank: {fixed})"
    );
    let continuous = idle_slosh(Box::new(
        MobileTank::new(MobileTankDef {
            step: 0.0,
            ..MobileTankDef::default()
        })
        .unwrap(),
    ));
    assert!(
        continuous > 3.0 * fixed,
        "the continuous follow's slosh: {continuous} m/s (static tank: {fixed})"
    );
}

fn field_of(e: EnvError) -> &'static str {
    match e {
        EnvError::InvalidParameter { field, .. } => field,
        other => panic!("expected an invalid parameter, got {other}"),
    }
}

#[test]
fn invalid_definitions_name_the_field() {
    let cloud = |d: ParticleCloudDef| field_of(ParticleCloud::new(d).err().unwrap());
    let base = ParticleCloudDef::default;
    assert_eq!(
        cloud(ParticleCloudDef {
            side: Some(-1.0),
            ..base()
        }),
        "ParticleCloudDef.side"
    );
    assert_eq!(
        cloud(ParticleCloudDef {
            creation_area_ratio: 0.5,
            ..base()
        }),
        "ParticleCloudDef.creation_area_ratio"
    );
    assert_eq!(
        cloud(ParticleCloudDef {
            restoring_stiffness: f32::NAN,
            ..base()
        }),
        "ParticleCloudDef.restoring_stiffness"
    );
    assert_eq!(
        cloud(ParticleCloudDef {
            restoring_damping: -1.0,
            ..base()
        }),
        "ParticleCloudDef.restoring_damping"
    );
    assert_eq!(
        cloud(ParticleCloudDef {
            stray_margin: 0.1,
            ..base()
        }),
        "ParticleCloudDef.stray_margin"
    );
    assert_eq!(
        cloud(ParticleCloudDef {
            band_injections: 0,
            ..base()
        }),
        "ParticleCloudDef.band_injections"
    );
    assert_eq!(
        cloud(ParticleCloudDef {
            groups: 0,
            ..base()
        }),
        "ParticleCloudDef.groups"
    );
    let tank = |d: MobileTankDef| field_of(MobileTank::new(d).err().unwrap());
    let base = MobileTankDef::default;
    assert_eq!(
        tank(MobileTankDef {
            side: Some(0.0),
            ..base()
        }),
        "MobileTankDef.side"
    );
    assert_eq!(
        tank(MobileTankDef {
            follow_time_constant: 0.0,
            ..base()
        }),
        "MobileTankDef.follow_time_constant"
    );
    assert_eq!(
        tank(MobileTankDef {
            max_step_displacement: 2.0,
            ..base()
        }),
        "MobileTankDef.max_step_displacement"
    );
    assert_eq!(
        tank(MobileTankDef {
            wall_thickness: f32::INFINITY,
            ..base()
        }),
        "MobileTankDef.wall_thickness"
    );
    assert_eq!(
        tank(MobileTankDef {
            step: -0.1,
            ..base()
        }),
        "MobileTankDef.step"
    );
    assert_eq!(
        tank(MobileTankDef {
            step: 1.0,
            ..base()
        }),
        "MobileTankDef.step"
    );
}

/// Same seed, same run, to the bit; another seed changes which particles are exchanged; the
/// injected particles' colour tags alternate in bands.
#[test]
fn cloud_is_deterministic_for_a_seed() {
    let run = |seed: u64| {
        let def = ParticleCloudDef {
            seed,
            // A small cloud keeps the three runs short; the exchange logic is the same.
            side: Some(5.0),
            ..ParticleCloudDef::default()
        };
        let mut s = sim(&triangle(0.5), Box::new(ParticleCloud::new(def).unwrap()));
        s.run(300).unwrap();
        let fluid = s.environment().fluid().unwrap();
        (
            s.pose(),
            fluid.positions().to_vec(),
            fluid.colors().to_vec(),
        )
    };
    let a = run(7);
    // 300 steps inject at least 300 particles in bands of 250: both band tags are present,
    // next to the setup's water (tag 0).
    for tag in [0, 1, 2] {
        assert!(a.2.contains(&tag), "no particle tagged {tag}");
    }
    let b = run(7);
    assert_eq!(a.0, b.0);
    assert_eq!(a.1, b.1);
    let c = run(8);
    assert_ne!(a.1, c.1, "the seed has no effect");
}

/// Work of `steps` steps of Swimmer C in the cloud with the whole scene (swimmer and source)
/// translated by `offset`: mean contacts per step, mean body contacts per step, and the
/// smallest and largest live particle count.
fn cloud_work(offset: Vec2, seed: u64, steps: usize) -> (f64, f64, usize, usize) {
    let cloud = ParticleCloud::new(ParticleCloudDef {
        seed,
        ..ParticleCloudDef::default()
    })
    .unwrap();
    let mut s = Simulation::new(
        &SwimmerSpec::chemotaxis(Chemotaxis::SwimmerC),
        offset + Vec2::new(-2.0, 1.0),
        0.3,
        Box::new(cloud),
        offset,
        StepSettings::default(),
    )
    .unwrap();
    let (mut contacts, mut body_contacts) = (0usize, 0usize);
    let (mut lo, mut hi) = (usize::MAX, 0usize);
    for _ in 0..steps {
        s.step().unwrap();
        let fluid = s.environment().fluid().unwrap();
        contacts += fluid.contact_count();
        body_contacts += fluid.body_contacts().len();
        lo = lo.min(fluid.live_count());
        hi = hi.max(fluid.live_count());
    }
    (
        contacts as f64 / steps as f64,
        body_contacts as f64 / steps as f64,
        lo,
        hi,
    )
}

/// The cloud's cost does not grow with the world: the same scene 100 m and 10 km from the
/// origin (where Swimmer C ends up escaping) does the same work per step as at the origin —
/// the same particle count and, within round-off-driven divergence, the same contacts. Time
/// per step is measured in `benches/cloud_distance.rs`; this checks what drives it.
#[test]
fn cloud_work_per_step_is_independent_of_where_the_swimmer_is() {
    // 1.5 s: through the 0.7 s start and 0.8 s of strokes.
    let steps = 1500;
    let (c0, b0, lo0, hi0) = cloud_work(Vec2::ZERO, 0, steps);
    // Far out, f32 round-off is coarser (an ulp of 4.9e-4 m at 7 km), so the runs are not
    // bit-identical and diverge like runs with another exchange seed do. The yardstick is
    // that spread, measured here at the origin; a grid or cloud that grew with distance would
    // multiply the counts instead.
    let (mut spread_c, mut spread_b) = (0.0f64, 0.0f64);
    for seed in [1, 2] {
        let (c, b, _, _) = cloud_work(Vec2::ZERO, seed, steps);
        spread_c = spread_c.max((c / c0 - 1.0).abs());
        spread_b = spread_b.max((b / b0 - 1.0).abs());
    }
    for offset in [Vec2::new(100.0, 0.0), Vec2::new(7000.0, -7000.0)] {
        let (c, b, lo, hi) = cloud_work(offset, 0, steps);
        // Twice the seed spread plus 1 % for the few samples.
        assert!(
            (c / c0 - 1.0).abs() < 2.0 * spread_c + 0.01,
            "offset {offset}: {c:.0} contacts/step vs {c0:.0} at the origin (seed spread {spread_c:.3})"
        );
        assert!(
            (b / b0 - 1.0).abs() < 2.0 * spread_b + 0.01,
            "offset {offset}: {b:.0} body contacts/step vs {b0:.0} at the origin (seed spread {spread_b:.3})"
        );
        // The exchange keeps the count; strays (none expected) could only lower it.
        assert_eq!((lo, hi), (lo0, hi0), "offset {offset}: particle count band");
    }
}

/// The jet swimmer with `stroke` in the mobile tank for 3.7 s (3 s of strokes, from 0.7 s):
/// forward speed along the initial heading (m/s) and turning rate (rad/s) over the strokes.
fn jet_in_mobile_tank(stroke: shoal_swimmers::jet::JetStroke) -> (f32, f32) {
    use shoal_swimmers::jet::{JetController, JetSwimmerDef};
    let spec = SwimmerSpec::Jet {
        body: JetSwimmerDef::default(),
        controller: JetController {
            stroke,
            ..JetController::default()
        },
    };
    let tank = MobileTank::new(MobileTankDef::default()).unwrap();
    let mut s = sim(&spec, Box::new(tank));
    s.run(700).unwrap();
    let (p0, h0) = (s.pose().center, s.pose().heading);
    let mut heading = h0;
    let mut last = h0;
    for _ in 0..3000 {
        s.step().unwrap();
        heading += shoal_env::run::wrap_angle(s.pose().heading - last);
        last = s.pose().heading;
    }
    let forward = (s.pose().center - p0).dot(Vec2::from_angle(h0)) / 3.0;
    (forward, (heading - h0) / 3.0)
}

/// The mobile tank, the jet's default reduced environment, swims it as a 40 m tank does (the
/// 20 m tank is not converged for the jet): straight, and turned by either chamber, within
/// 20 % of the 40 m tank over 0.7-3.7 s. The cloud does not support the jet (the paper's reason
/// for the mobile tank).
#[test]
fn jet_swims_straight_and_turns_both_ways_in_the_mobile_tank() {
    use shoal_swimmers::jet::JetStroke;
    // The 40 m tank over the same 0.7-3.7 s (`cloud_probe --env tank --side 40 --threads 2
    // --swimmer jet-both --duration 3.7`, and `jet_environments` for each chamber;
    // docs/accuracy.md §6): 4.905 m/s straight, +1.619 rad/s with the right chamber,
    // -1.627 rad/s with the left. Band: the 20 % a reduced environment must meet for the jet.
    let within = |got: f32, tank: f32| ((got - tank) / tank).abs() <= 0.2;
    let (v, w) = jet_in_mobile_tank(JetStroke::Both);
    assert!(within(v, 4.905), "straight speed {v} m/s (40 m tank 4.905)");
    // Straight: less than 0.3 rad/s, a fifth of a one-chamber turn.
    assert!(w.abs() < 0.3, "straight run turns at {w} rad/s");
    let (_, left) = jet_in_mobile_tank(JetStroke::RightOnly);
    let (_, right) = jet_in_mobile_tank(JetStroke::LeftOnly);
    assert!(
        within(left, 1.619),
        "right chamber turns at {left} rad/s (left is positive; 40 m tank 1.619)"
    );
    assert!(
        within(right, -1.627),
        "left chamber turns at {right} rad/s (40 m tank -1.627)"
    );
}

/// Total momentum of the water per unit particle mass, kg·m/s / kg.
fn water_momentum(fluid: &ParticleSystem) -> Vec2 {
    fluid.velocities().iter().copied().sum()
}

/// With `momentum_neutral_restoring`, the confining spring's push is taken back from all the
/// water: the upkeep alone (no exchange, no damping) leaves the water's momentum as it was,
/// while the plain spring changes it.
#[test]
fn momentum_neutral_restoring_adds_no_momentum() {
    let change = |neutral: bool| {
        let cloud = ParticleCloud::new(ParticleCloudDef {
            momentum_neutral_restoring: neutral,
            exchanges_per_step: 0,
            max_refill_per_step: 0,
            restoring_damping: 0.0,
            ..ParticleCloudDef::default()
        })
        .unwrap();
        // The parts of a simulation, so that the upkeep can be called alone: the swimmer
        // never strokes, so its controller is left out.
        let mut cloud = cloud;
        let mut world = World::new(Vec2::ZERO);
        let swimmer = Swimmer::build(&triangle(0.0), &mut world, Vec2::ZERO, 0.0).unwrap();
        cloud
            .setup(&mut world, &swimmer, &StepSettings::default())
            .unwrap();
        let mut coupling = RigidCoupling::new();
        // Let the over-dense start push water past the boundary, where the spring acts.
        for _ in 0..100 {
            cloud.prepare_step(&mut world, &swimmer, 1e-3).unwrap();
            let fluid = cloud.fluid_mut().unwrap();
            step_coupled(&mut world, fluid, &mut coupling, 1e-3, 1, 1).unwrap();
        }
        let before = water_momentum(cloud.fluid().unwrap());
        cloud.prepare_step(&mut world, &swimmer, 1e-3).unwrap();
        (water_momentum(cloud.fluid().unwrap()) - before).length()
    };
    let plain = change(false);
    let neutral = change(true);
    eprintln!("momentum change: plain spring {plain}, momentum-neutral spring {neutral}");
    // The plain spring's push on the halo sums to 9.4 m/s over the particles (measured in the
    // default 1,040-particle cloud; 8.9 in the former 1,400-particle one); taken back, f32
    // round-off of the 1,040-term sums remains (measured 0.0012; 0.0033 at 1,400): 1e-3 of
    // the plain push leaves a margin of about 3 at the larger cloud's round-off.
    assert!(
        plain > 1.0,
        "plain spring changed the momentum by only {plain}"
    );
    assert!(
        neutral < 1e-3 * plain,
        "neutral spring left {neutral} (plain {plain})"
    );
}
