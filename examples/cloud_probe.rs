//! Quick diagnostic of the moving environments: a swimmer in the 20 m tank, the particle cloud
//! or the mobile tank; prints speed, turn rate, particle count, the water's spread and ms/step.
//!
//! `cargo run --release --example cloud_probe -- --env cloud --swimmer triangle --duration 5.7`
//!
//! Speeds are measured from the pacemaker's start (0.7 s) to the end: forward speed along the
//! heading at the start of actuation, and turn rate from the unwrapped heading.

use clap::{Parser, ValueEnum};
use glam::Vec2;
use shoal::env::run::wrap_angle;
use shoal::env::{
    DragDef, Environment, EnvironmentDef, MobileTankDef, OpenWaterDef, ParticleCloudDef,
    Simulation, StepSettings, SwimmerSpec, TankDef, TriangleControl,
};
use shoal::swimmers::jet::{JetController, JetStroke, JetSwimmerDef};
use shoal::swimmers::triangle::TriangleSwimmerDef;
use shoal::swimmers::{
    EdgeDrive, Oscillators, Pacemaker, Rhythm, SideDrive, SoftController, SoftSwimmerDef,
    StrokeShape,
};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Counts heap allocations so the run can report those of steady-state steps.
struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator unchanged, only counting calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[derive(Clone, Copy, Debug, ValueEnum)]
enum Env {
    Tank,
    Cloud,
    Mobile,
    Open,
    Drag,
    None,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum Kind {
    Triangle,
    JetBoth,
    JetRight,
    Idle,
    RightLead,
    LeftLead,
    AntiPhase,
    Slow,
}

#[derive(Parser, Debug)]
struct Args {
    #[arg(long, value_enum, default_value = "cloud")]
    env: Env,
    #[arg(long, value_enum, default_value = "triangle")]
    swimmer: Kind,
    /// Simulated time, s.
    #[arg(long, default_value_t = 5.7)]
    duration: f64,
    /// Time the speeds are measured from, s (the pacemaker starts at 0.7 s).
    #[arg(long, default_value_t = 0.7)]
    from: f64,
    /// Seconds between printed lines.
    #[arg(long, default_value_t = 1.0)]
    every: f64,
    /// Worker threads for the fluid.
    #[arg(long, default_value_t = 1)]
    threads: usize,
    /// Cloud restoring stiffness, 1/s² (default: the def's).
    #[arg(long)]
    stiffness: Option<f32>,
    /// Cloud restoring cap, m/s².
    #[arg(long)]
    cap: Option<f32>,
    /// Cloud restoring damping, 1/s (default: the def's).
    #[arg(long)]
    damping: Option<f32>,
    /// Mobile tank follow time constant, s (default: the def's).
    #[arg(long)]
    follow: Option<f32>,
    /// Mobile tank move length, m (0: the paper's continuous follow; default: the def's).
    #[arg(long)]
    step: Option<f32>,
    /// Cloud exchanges per step (default: the def's).
    #[arg(long)]
    exchanges: Option<u32>,
    /// Cloud / mobile tank side, m (default: sized from the swimmer); tank side (default 20).
    #[arg(long)]
    side: Option<f32>,
    /// Jet swimmer's motor torque limit, N m (default: the def's).
    #[arg(long)]
    torque: Option<f32>,
    /// Open water / cloud margin, body lengths (default: the def's).
    #[arg(long)]
    reach: Option<f32>,
    /// Open water sponge rate, 1/s.
    #[arg(long)]
    sponge: Option<f32>,
    /// Open water sponge width, m.
    #[arg(long)]
    sponge_width: Option<f32>,
    /// Open water ring width, diameters.
    #[arg(long)]
    ring: Option<f32>,
    /// Open water fill, particles per lattice cell.
    #[arg(long)]
    fill: Option<f32>,
    /// Open water ring hold time, s.
    #[arg(long)]
    hold: Option<f32>,
    /// Open water follow slack, m.
    #[arg(long)]
    slack: Option<f32>,
    /// Radius of the region around the swimmer's centre where water is sampled, m.
    #[arg(long, default_value_t = 1.6)]
    near: f32,
    /// Seed of the cloud's RNG.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// An oscillator gait for the paper's triangle as a soft body, replacing `--swimmer`:
    /// `FREQ,CONTRACTION,A0,A1,P0,P1` (rad/s, contraction fraction of an asymmetric stroke or
    /// 0.5 with `--sine`, amplitudes m, phases rad), as `GaitEncoding` decodes its genes.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    gait: Option<Vec<f32>>,
    /// With `--gait`: a sine stroke instead of the asymmetric one.
    #[arg(long)]
    sine: bool,
}

/// The `--gait` swimmer: the paper's triangle as a soft body with oscillators.
fn gait_swimmer(g: &[f32], sine: bool) -> SwimmerSpec {
    let shape = if sine {
        StrokeShape::Sine
    } else {
        StrokeShape::Asymmetric {
            contraction_fraction: g[1],
        }
    };
    SwimmerSpec::SoftBody {
        body: SoftSwimmerDef::triangle(&TriangleSwimmerDef::default(), 2.0),
        controller: SoftController::Oscillators(Oscillators {
            rhythm: Rhythm {
                angular_frequency: g[0],
                shape,
                ..Rhythm::default()
            },
            edges: vec![
                EdgeDrive {
                    amplitude: g[2],
                    phase: g[4],
                },
                EdgeDrive {
                    amplitude: g[3],
                    phase: g[5],
                },
            ],
        }),
    }
}

/// Quantiles (50 %, 90 %, 99 %) of the particles' Chebyshev distance from `center`, m.
fn radii(env: &dyn Environment, center: Vec2, buf: &mut Vec<f32>) -> [f32; 3] {
    buf.clear();
    if let Some(f) = env.fluid() {
        buf.extend(
            f.positions()
                .iter()
                .map(|&p| (p - center).abs().max_element()),
        );
    }
    if buf.is_empty() {
        return [0.0; 3];
    }
    buf.sort_by(f32::total_cmp);
    let q = |x: f64| buf[((buf.len() - 1) as f64 * x) as usize];
    [q(0.5), q(0.9), q(0.99)]
}

fn spread(env: &dyn Environment, center: Vec2) -> (Vec2, Vec2, Vec2) {
    let Some(f) = env.fluid() else {
        return (Vec2::ZERO, Vec2::ZERO, Vec2::ZERO);
    };
    let (mut lo, mut hi, mut sum) = (Vec2::splat(f32::MAX), Vec2::splat(f32::MIN), Vec2::ZERO);
    for &p in f.positions() {
        lo = lo.min(p);
        hi = hi.max(p);
        sum += p;
    }
    let n = f.len().max(1) as f32;
    (lo - center, hi - center, sum / n - center)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    if args.gait.as_ref().is_some_and(|g| g.len() != 6) {
        return Err("--gait takes six comma-separated numbers".into());
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads)
        .build_global()?;
    let spec = match args.swimmer {
        _ if args.gait.is_some() => gait_swimmer(args.gait.as_deref().unwrap(), args.sine),
        Kind::Triangle
        | Kind::Idle
        | Kind::RightLead
        | Kind::LeftLead
        | Kind::AntiPhase
        | Kind::Slow => {
            let a = if matches!(args.swimmer, Kind::Idle) {
                0.0
            } else {
                0.5
            };
            let (phase_left, phase_right) = match args.swimmer {
                Kind::RightLead => (0.0, std::f32::consts::FRAC_PI_2),
                Kind::LeftLead => (std::f32::consts::FRAC_PI_2, 0.0),
                Kind::AntiPhase => (0.0, std::f32::consts::PI),
                _ => (0.0, 0.0),
            };
            let mut pacemaker = Pacemaker::default();
            if matches!(args.swimmer, Kind::Slow) {
                pacemaker.angular_frequency = std::f32::consts::TAU;
            }
            SwimmerSpec::Triangle {
                body: TriangleSwimmerDef::default(),
                pacemaker,
                control: TriangleControl::OpenLoop(SideDrive {
                    amplitude_left: a,
                    amplitude_right: a,
                    phase_left,
                    phase_right,
                }),
            }
        }
        Kind::JetBoth | Kind::JetRight => SwimmerSpec::Jet {
            body: JetSwimmerDef {
                max_motor_torque: args
                    .torque
                    .unwrap_or(JetSwimmerDef::default().max_motor_torque),
                ..JetSwimmerDef::default()
            },
            controller: JetController {
                stroke: if matches!(args.swimmer, Kind::JetBoth) {
                    JetStroke::Both
                } else {
                    JetStroke::RightOnly
                },
                ..JetController::default()
            },
        },
    };
    let env = match args.env {
        Env::Tank => EnvironmentDef::Tank(TankDef {
            side: args.side.unwrap_or(20.0),
            ..TankDef::default()
        }),
        Env::Cloud => {
            let mut d = ParticleCloudDef {
                side: args.side,
                seed: args.seed,
                ..ParticleCloudDef::default()
            };
            if let Some(k) = args.stiffness {
                d.restoring_stiffness = k;
            }
            if let Some(c) = args.cap {
                d.max_restoring_acceleration = c;
            }
            if let Some(x) = args.exchanges {
                d.exchanges_per_step = x;
            }
            if let Some(c) = args.damping {
                d.restoring_damping = c;
            }
            EnvironmentDef::Cloud(d)
        }
        Env::Mobile => EnvironmentDef::MobileTank(MobileTankDef {
            side: args.side,
            follow_time_constant: args
                .follow
                .unwrap_or(MobileTankDef::default().follow_time_constant),
            step: args.step.unwrap_or(MobileTankDef::default().step),
            ..MobileTankDef::default()
        }),
        Env::Open => {
            let mut d = OpenWaterDef {
                side: args.side,
                ..OpenWaterDef::default()
            };
            if let Some(x) = args.reach {
                d.reach_body_lengths = x;
            }
            if let Some(x) = args.sponge {
                d.sponge_rate = x;
            }
            if let Some(x) = args.sponge_width {
                d.sponge_width = x;
            }
            if let Some(x) = args.ring {
                d.ring_diameters = x;
            }
            if let Some(x) = args.fill {
                d.fill = x;
            }
            if let Some(x) = args.hold {
                d.ring_hold_time = x;
            }
            if let Some(x) = args.slack {
                d.follow_slack = x;
            }
            EnvironmentDef::OpenWater(d)
        }
        Env::Drag => EnvironmentDef::Drag(DragDef::default()),
        Env::None => EnvironmentDef::NoFluid,
    };
    let settings = StepSettings::default();
    let source = Vec2::new(100.0, 0.0);
    let mut sim = Simulation::new(&spec, Vec2::ZERO, 0.0, env.build()?, source, settings)?;
    let steps = (args.duration / settings.dt as f64).round() as u64;
    let every = ((args.every / settings.dt as f64).round() as u64).max(1);
    let start_step = (args.from / settings.dt as f64).round() as u64;
    let mut heading = sim.pose().heading;
    let mut last = heading;
    let (mut p0, mut h0, mut dir0) = (sim.pose().center, heading, Vec2::X);
    let mut buf = Vec::new();
    let clock = std::time::Instant::now();
    let mut clock_start = clock;
    println!("particles at start: {}", sim.sample().particles);
    let (mut allocs, mut counted) = (0usize, 0u64);
    let mut opening_range = [(f32::MAX, f32::MIN); 2];
    // Path length from the centre sampled every 0.1 s: a speed that a circling swimmer keeps,
    // where net displacement over a circle is near zero.
    let path_every = ((0.1 / settings.dt as f64).round() as u64).max(1);
    let (mut path, mut path_last) = (0.0f64, sim.pose().center);
    for i in 1..=steps {
        let before = ALLOCATIONS.load(Ordering::Relaxed);
        sim.step()?;
        if i > steps / 2 {
            allocs += ALLOCATIONS.load(Ordering::Relaxed) - before;
            counted += 1;
        }
        if i > start_step {
            if let shoal::env::Swimmer::Jet { swimmer, .. } = sim.swimmer() {
                let o = swimmer.chamber_openings(sim.world());
                for k in 0..2 {
                    opening_range[k].0 = opening_range[k].0.min(o[k]);
                    opening_range[k].1 = opening_range[k].1.max(o[k]);
                }
            }
        }
        let pose = sim.pose();
        heading += wrap_angle(pose.heading - last);
        last = pose.heading;
        if i > start_step && (i - start_step).is_multiple_of(path_every) {
            path += pose.center.distance(path_last) as f64;
            path_last = pose.center;
        }
        if i == start_step {
            path_last = pose.center;
            p0 = pose.center;
            h0 = heading;
            dir0 = Vec2::from_angle(heading);
            clock_start = std::time::Instant::now();
        }
        if i % every == 0 || i == steps {
            let (lo, hi, mean) = spread(sim.environment(), pose.center);
            let r = radii(sim.environment(), pose.center, &mut buf);
            let vbar = sim.environment().fluid().map_or(Vec2::ZERO, |f| {
                f.velocities().iter().copied().sum::<Vec2>() / f.len().max(1) as f32
            });
            let vmax = sim.environment().fluid().map_or(0.0, |f| {
                f.velocities()
                    .iter()
                    .map(|v| v.length())
                    .fold(0.0, f32::max)
            });
            let (nw, nv, nn, nv2) =
                sim.environment()
                    .fluid()
                    .map_or((0.0, Vec2::ZERO, 0, 0.0), |f| {
                        let (mut w, mut v, mut n, mut v2) = (0.0f32, Vec2::ZERO, 0usize, 0.0f32);
                        for s in 0..f.len() {
                            if f.colors()[s] != 3
                                && f.positions()[s].distance(pose.center) < args.near
                            {
                                w += f.weights()[s];
                                v += f.velocities()[s];
                                v2 += f.velocities()[s].length_squared();
                                n += 1;
                            }
                        }
                        let k = n.max(1) as f32;
                        (w / k, v / k, n, v2 / k)
                    });
            // The spread of the near water's velocities about their mean: the fluid's agitation.
            let agitation = (nv2 - nv.length_squared()).max(0.0).sqrt();
            println!(
                "t {:5.2} s  fastest particle {vmax:.1} m/s  near: n {nn} mean weight {nw:.3} water v ({:5.2}, {:5.2}) agitation {agitation:.3} m/s",
                sim.time(),
                nv.x,
                nv.y
            );
            println!(
                "t {:5.2} s  water v ({:5.2}, {:5.2})  centre ({:7.3}, {:7.3})  heading {:7.3}  n {:5}  box x [{:6.1}, {:6.1}] y [{:6.1}, {:6.1}]  mean offset ({:5.2}, {:5.2})  r50/90/99 {:.2} {:.2} {:.2}",
                sim.time(), vbar.x, vbar.y, pose.center.x, pose.center.y, heading, sim.sample().particles,
                lo.x, hi.x, lo.y, hi.y, mean.x, mean.y, r[0], r[1], r[2]
            );
        }
    }
    println!("allocations in the last {counted} steps: {allocs}");
    if opening_range[0].0 <= opening_range[0].1 {
        println!(
            "chamber openings above rest after the start, rad: left [{:.3}, {:.3}], right [{:.3}, {:.3}]",
            opening_range[0].0, opening_range[0].1, opening_range[1].0, opening_range[1].1
        );
    }
    let active = (steps.saturating_sub(start_step)) as f64 * settings.dt as f64;
    let pose = sim.pose();
    let d = pose.center - p0;
    println!(
        "{:?} {:?}: forward speed {:.4} m/s, speed {:.4} m/s, path speed {:.4} m/s, turn rate {:.4} rad/s over {:.2} s; {:.3} ms/step overall, {:.3} ms/step after start",
        args.env,
        args.swimmer,
        d.dot(dir0) as f64 / active,
        d.length() as f64 / active,
        path / active,
        (heading - h0) as f64 / active,
        active,
        1e3 * clock.elapsed().as_secs_f64() / steps as f64,
        1e3 * clock_start.elapsed().as_secs_f64() / (steps - start_step.min(steps)).max(1) as f64,
    );
    Ok(())
}
