//! shoal's side of tools/liquidfun-bench/swimmer.cpp: the synchronous 14.32 Hz gait of the
//! paper's triangle started at centroid (X0, 0) heading +x in a SIDE m tank (docs/walls.md),
//! with the same subcommands, arguments and printed text as liquidfun's `lfswimmer`, so that
//! the two can be diffed:
//!
//! ```text
//! cargo run --release --example lf_swimmer -- trace 8 0 500 > shoal.csv
//! target/liquidfun-bench/lfswimmer trace 8 0 500 > liquidfun.csv
//! ```
//!
//! `trace SIDE X0 STEPS [EVERY]`: step, centroid, mass centre and its velocity, live particles;
//! `bodies SIDE X0 STEPS`: every body's state every step; `wall SIDE X0 SECONDS`: peak centroid
//! speed over 0.14 s windows, farthest x and rebound (tests/wall_hard_case.rs `tank_run`),
//! the peak mass-centre speed (every step) and the first wall contact;
//! `dry`: the dry kick (`dry_wall_kick`). `--mode parallel` steps the fluid in the default
//! parallel order instead of liquidfun's (`LiquidfunOrder`, the default here).

#[path = "shared/wall_kick.rs"]
mod wall_kick;

use clap::{Parser, Subcommand, ValueEnum};
use glam::Vec2;
use shoal::env::{Environment, Simulation, StepSettings, SwimmerSpec, Tank, TankDef};
use shoal::particles::SolverMode;
use shoal::swimmers::StrokeShape;
use wall_kick::{actuator_force, WallsOnly};

#[derive(Clone, Copy, Debug, ValueEnum)]
enum Mode {
    /// `SolverMode::LiquidfunOrder`.
    LiquidfunOrder,
    /// `SolverMode::Parallel`.
    Parallel,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// CSV every EVERY steps: step, centroid, mass centre and its velocity, live particles.
    Trace {
        side: f32,
        #[arg(allow_hyphen_values = true)]
        x0: f32,
        steps: u64,
        #[arg(default_value_t = 1)]
        every: u64,
    },
    /// Every body's position, angle and velocities every step (nodes, then scales).
    Bodies {
        side: f32,
        #[arg(allow_hyphen_values = true)]
        x0: f32,
        steps: u64,
    },
    /// Peak centroid speed, farthest x and rebound over SECONDS.
    Wall {
        side: f32,
        #[arg(allow_hyphen_values = true)]
        x0: f32,
        seconds: f64,
    },
    /// The dry kick: the 8 m tank's walls, no water, the centroid 1.4 m from the wall.
    Dry,
}

#[derive(Parser, Debug)]
struct Args {
    #[command(subcommand)]
    command: Command,
    /// Contact order of the particle solver.
    #[arg(long, value_enum, default_value_t = Mode::LiquidfunOrder, global = true)]
    mode: Mode,
}

fn sync_gait() -> SwimmerSpec {
    shoal::experiments::open_loop_gait(0.0, 0.0, 90.0, StrokeShape::Sine)
}

fn simulation(
    side: f32,
    start: Vec2,
    water: bool,
    mode: SolverMode,
) -> Result<Simulation, Box<dyn std::error::Error>> {
    let env: Box<dyn Environment> = if water {
        Box::new(Tank::new(TankDef {
            side,
            ..TankDef::default()
        })?)
    } else {
        Box::new(WallsOnly)
    };
    let settings = StepSettings {
        particle_mode: mode,
        ..StepSettings::default()
    };
    let source = Vec2::new(100.0, 0.0);
    Ok(Simulation::new(
        &sync_gait(),
        start,
        0.0,
        env,
        source,
        settings,
    )?)
}

/// C's `%.9g` of an f32 (how liquidfun's harness prints), so the two outputs diff cleanly.
fn g9(v: f32) -> String {
    if v == 0.0 {
        return if v.is_sign_negative() { "-0" } else { "0" }.into();
    }
    let strip = |s: &str| -> String {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s.to_string()
        }
    };
    let sci = format!("{v:.8e}");
    let (mantissa, exp) = sci.split_once('e').expect("exponent");
    let exp: i32 = exp.parse().expect("exponent digits");
    if !(-4..9).contains(&exp) {
        let sign = if exp < 0 { '-' } else { '+' };
        format!("{}e{sign}{:02}", strip(mantissa), exp.abs())
    } else {
        strip(&format!("{v:.*}", (8 - exp) as usize))
    }
}

/// Mass centre and its velocity over the swimmer's bodies (nodes, then scales).
fn mass_centre(sim: &Simulation) -> (Vec2, Vec2) {
    let (mut m, mut c, mut p) = (0.0f32, Vec2::ZERO, Vec2::ZERO);
    for b in sim.swimmer().bodies() {
        let body = sim.world().body(b);
        m += body.mass();
        c += body.mass() * body.world_center();
        p += body.mass() * body.linear_velocity();
    }
    (c / m, p / m)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    let mode = match args.mode {
        Mode::LiquidfunOrder => SolverMode::LiquidfunOrder,
        Mode::Parallel => SolverMode::Parallel,
    };
    match args.command {
        Command::Trace {
            side,
            x0,
            steps,
            every,
        } => {
            if every == 0 {
                return Err("trace: EVERY must be >= 1".into());
            }
            let mut sim = simulation(side, Vec2::new(x0, 0.0), true, mode)?;
            println!("step,cx,cy,mx,my,mvx,mvy,particles");
            loop {
                if sim.steps() % every == 0 {
                    let c = sim.pose().center;
                    let (mc, mv) = mass_centre(&sim);
                    let particles = sim.environment().fluid().map_or(0, |f| f.live_count());
                    let row = [c.x, c.y, mc.x, mc.y, mv.x, mv.y].map(g9).join(",");
                    println!("{},{row},{particles}", sim.steps());
                }
                if sim.steps() == steps {
                    break;
                }
                sim.run(1)?;
            }
        }
        Command::Bodies { side, x0, steps } => {
            let mut sim = simulation(side, Vec2::new(x0, 0.0), true, mode)?;
            println!("step,body,x,y,angle,vx,vy,omega");
            loop {
                for (i, b) in sim.swimmer().bodies().into_iter().enumerate() {
                    let body = sim.world().body(b);
                    let (p, v) = (body.position(), body.linear_velocity());
                    let row = [p.x, p.y, body.angle(), v.x, v.y, body.angular_velocity()]
                        .map(g9)
                        .join(",");
                    println!("{},{i},{row}", sim.steps());
                }
                if sim.steps() == steps {
                    break;
                }
                sim.run(1)?;
            }
        }
        Command::Wall { side, x0, seconds } => {
            let mut sim = simulation(side, Vec2::new(x0, 0.0), true, mode)?;
            // As tank_run: the centroid every 10 ms, speed over 14-sample windows once the
            // strokes have run a window (from 0.84 s).
            const WINDOW: usize = 14;
            let (mut peak, mut far, mut rebound, mut force) = (0.0f32, f32::MIN, 0.0f32, 0.0f32);
            let mut mass_peak = 0.0f32;
            let mut trail = [sim.pose().center; WINDOW];
            let samples = (seconds / 0.01).round() as usize;
            for i in 0..samples {
                for _ in 0..10 {
                    sim.run(1)?;
                    if i >= 70 {
                        force = force.max(actuator_force(&sim));
                    }
                    mass_peak = mass_peak.max(mass_centre(&sim).1.length());
                }
                let c = sim.pose().center;
                if i >= 70 + WINDOW {
                    let window = WINDOW as f32 * 0.01;
                    peak = peak.max((c - trail[i % WINDOW]).length() / window);
                }
                trail[i % WINDOW] = c;
                far = far.max(c.x);
                rebound = rebound.max(far - c.x);
            }
            let contact = sim
                .wall_contact()
                .first
                .map_or("none".to_string(), |t| format!("{t:.3} s"));
            println!(
                "{mode:?}: peak {peak:.2} m/s, farthest {far:.2} m, rebound {rebound:.2} m, \
                 actuator force {force:.0} N, mass-centre peak {mass_peak:.2} m/s, \
                 first wall contact {contact}"
            );
        }
        Command::Dry => {
            let mut sim = simulation(8.0, Vec2::new(4.0 - 1.4, 0.0), false, mode)?;
            let (mut peak, mut force) = (0.0f32, 0.0f32);
            for i in 0..3000 {
                sim.run(1)?;
                if i >= 700 {
                    force = force.max(actuator_force(&sim));
                }
                peak = peak.max(mass_centre(&sim).1.length());
            }
            println!("no water: peak mass-centre speed {peak:.2} m/s, actuator force {force:.0} N");
        }
    }
    Ok(())
}
