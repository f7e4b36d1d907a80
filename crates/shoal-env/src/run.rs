//! Running a simulation for a duration while recording, and the summary of a run.

use crate::error::EnvResult;
use crate::record::Recorder;
use crate::simulation::Simulation;
use glam::Vec2;
use serde::{Deserialize, Serialize};

/// What a finished run reports.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// Centre at the start, m.
    pub start_center: Vec2,
    /// Heading at the start, rad.
    pub start_heading: f32,
    /// Centre at the end, m.
    pub final_center: Vec2,
    /// Heading at the end, rad (unwrapped: total turning is `final - start`).
    pub final_heading: f32,
    /// Distance from the centre to the source at the start, m.
    pub initial_distance_to_source: f32,
    /// Distance from the centre to the source at the end, m.
    pub final_distance_to_source: f32,
    /// Smallest distance from the centre to the source over the run, m (checked every step).
    pub min_distance_to_source: f32,
    /// Length of the centre's path, m (summed over recorded samples).
    pub path_length: f32,
    /// Straight-line displacement of the centre, m.
    pub displacement: f32,
    /// Simulated time, s.
    pub simulated_s: f64,
    /// Wall-clock time, s.
    pub wall_s: f64,
    /// Steps taken.
    pub steps: u64,
    /// Mean live particle count over the recorded samples.
    pub mean_particles: f64,
}

/// Runs `sim` for `steps` steps, recording into `recorder` (a sample at the start and every
/// `recorder.interval_steps` steps), calling `observe(step, &sim)` after every step (progress
/// bars, frames).
pub fn run_recorded(
    sim: &mut Simulation,
    steps: u64,
    recorder: &mut Recorder,
    observe: impl FnMut(u64, &Simulation) + Send,
) -> EnvResult<RunSummary> {
    // The whole run on one of rayon's workers: the fluid's parallel regions then never hand
    // work across threads just to start (see `shoal_particles::on_worker`). A serial run
    // needs no worker.
    if sim.runs_serially() {
        return run_in_pool(sim, steps, recorder, observe);
    }
    shoal_particles::on_worker(|| run_in_pool(sim, steps, recorder, observe))
}

fn run_in_pool(
    sim: &mut Simulation,
    steps: u64,
    recorder: &mut Recorder,
    mut observe: impl FnMut(u64, &Simulation),
) -> EnvResult<RunSummary> {
    let clock = std::time::Instant::now();
    let start = sim.pose();
    let dist = |c: Vec2| c.distance(sim.source());
    let mut min_distance = dist(start.center);
    recorder.push(sim.sample())?;
    let mut heading = start.heading;
    let mut last_heading = start.heading;
    let (mut path, mut last_center) = (0.0f32, start.center);
    let (mut particle_sum, mut samples) = (0.0f64, 0u64);
    for i in 1..=steps {
        sim.step()?;
        let pose = sim.pose();
        min_distance = min_distance.min(pose.center.distance(sim.source()));
        heading += wrap_angle(pose.heading - last_heading);
        last_heading = pose.heading;
        if recorder.due(sim.steps()) || i == steps {
            let mut sample = sim.sample();
            sample.pose.heading = heading;
            path += sample.pose.center.distance(last_center);
            last_center = sample.pose.center;
            particle_sum += sample.particles as f64;
            samples += 1;
            recorder.push(sample)?;
        }
        observe(i, sim);
    }
    let end = sim.pose();
    Ok(RunSummary {
        start_center: start.center,
        start_heading: start.heading,
        final_center: end.center,
        final_heading: heading,
        initial_distance_to_source: start.center.distance(sim.source()),
        final_distance_to_source: end.center.distance(sim.source()),
        min_distance_to_source: min_distance,
        path_length: path,
        displacement: end.center.distance(start.center),
        simulated_s: steps as f64 * sim.settings().dt as f64,
        wall_s: clock.elapsed().as_secs_f64(),
        steps,
        mean_particles: if samples > 0 {
            particle_sum / samples as f64
        } else {
            0.0
        },
    })
}

/// `a` wrapped into (-pi, pi].
pub fn wrap_angle(a: f32) -> f32 {
    let tau = std::f32::consts::TAU;
    let w = a.rem_euclid(tau);
    if w > std::f32::consts::PI {
        w - tau
    } else {
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wraps_into_half_open_interval() {
        assert!((wrap_angle(3.0 * std::f32::consts::PI) - std::f32::consts::PI).abs() < 1e-5);
        assert!((wrap_angle(-0.1) + 0.1).abs() < 1e-6);
        assert!((wrap_angle(7.0) - (7.0 - std::f32::consts::TAU)).abs() < 1e-5);
    }
}
