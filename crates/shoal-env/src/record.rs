//! What a run keeps: the swimmer's pose, sensors and drive at a chosen interval, streamed to a
//! CSV file as they come so an interrupted run loses nothing already computed.

use crate::error::{EnvError, EnvResult};
use crate::swimmer::Pose;
use serde::{Deserialize, Serialize};
use shoal_swimmers::{SensorReading, SideDrive};
use std::io::Write;
use std::path::{Path, PathBuf};

/// One recorded sample.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Simulated time, s.
    pub time: f64,
    /// Pose at that time.
    pub pose: Pose,
    /// Sensor readings of the last step, m.
    pub sensors: SensorReading,
    /// Drive (amplitudes, m; phases, rad) of the last step.
    pub drive: SideDrive,
    /// Live particles in the environment.
    pub particles: usize,
}

/// Column header of the trajectory CSV.
pub const CSV_HEADER: &str = "time,center_x,center_y,heading,front_x,front_y,sensor_left,sensor_right,amplitude_left,amplitude_right,phase_left,phase_right,particles";

impl Sample {
    /// The sample as one CSV line (no newline), columns as [`CSV_HEADER`].
    pub fn csv_line(&self) -> String {
        let p = &self.pose;
        format!(
            "{:.4},{},{},{},{},{},{},{},{},{},{},{},{}",
            self.time,
            p.center.x,
            p.center.y,
            p.heading,
            p.front.x,
            p.front.y,
            self.sensors.left,
            self.sensors.right,
            self.drive.amplitude_left,
            self.drive.amplitude_right,
            self.drive.phase_left,
            self.drive.phase_right,
            self.particles
        )
    }
}

/// Keeps samples in memory and, optionally, streams them to a CSV file (flushed every sample).
pub struct Recorder {
    /// Steps between samples.
    pub interval_steps: u64,
    samples: Vec<Sample>,
    file: Option<(PathBuf, std::io::BufWriter<std::fs::File>)>,
}

impl Recorder {
    /// A recorder keeping a sample every `interval_steps` steps (>= 1).
    pub fn new(interval_steps: u64) -> EnvResult<Recorder> {
        if interval_steps == 0 {
            return Err(crate::error::invalid(
                "Recorder.interval_steps",
                interval_steps,
                "must be >= 1",
            ));
        }
        Ok(Recorder {
            interval_steps,
            samples: Vec::new(),
            file: None,
        })
    }

    /// Also streams every sample to `path` (created, with a header; parent folders made).
    pub fn with_csv(mut self, path: impl AsRef<Path>) -> EnvResult<Recorder> {
        let path = path.as_ref().to_path_buf();
        let io = |source| EnvError::Io {
            path: path.display().to_string(),
            source,
        };
        if let Some(dir) = path.parent() {
            if !dir.as_os_str().is_empty() {
                std::fs::create_dir_all(dir).map_err(io)?;
            }
        }
        let mut w = std::io::BufWriter::new(std::fs::File::create(&path).map_err(io)?);
        writeln!(w, "{CSV_HEADER}").map_err(io)?;
        self.file = Some((path, w));
        Ok(self)
    }

    /// True when a sample is due after `steps` steps.
    pub fn due(&self, steps: u64) -> bool {
        steps.is_multiple_of(self.interval_steps)
    }

    /// Stores a sample (and writes it through).
    pub fn push(&mut self, sample: Sample) -> EnvResult<()> {
        if let Some((path, w)) = &mut self.file {
            let io = |source| EnvError::Io {
                path: path.display().to_string(),
                source,
            };
            writeln!(w, "{}", sample.csv_line()).map_err(io)?;
            w.flush().map_err(io)?;
        }
        self.samples.push(sample);
        Ok(())
    }

    /// The samples so far.
    pub fn samples(&self) -> &[Sample] {
        &self.samples
    }
}
