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

/// Reads a trajectory CSV written by [`Recorder::with_csv`] (columns found by their names in
/// [`CSV_HEADER`]). A last line without its newline is a sample still being written and is
/// left out; any other unreadable line is an error naming it.
pub fn read_trajectory(path: impl AsRef<Path>) -> EnvResult<Vec<Sample>> {
    let path = path.as_ref();
    let bad = |why: String| EnvError::Io {
        path: path.display().to_string(),
        source: std::io::Error::new(std::io::ErrorKind::InvalidData, why),
    };
    let text = std::fs::read_to_string(path).map_err(|source| EnvError::Io {
        path: path.display().to_string(),
        source,
    })?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines
        .next()
        .unwrap_or("")
        .split(',')
        .map(str::trim)
        .collect();
    let mut cols = [0usize; 13];
    for (col, name) in cols.iter_mut().zip(CSV_HEADER.split(',')) {
        *col = header
            .iter()
            .position(|h| *h == name)
            .ok_or_else(|| bad(format!("line 1: no `{name}` column")))?;
    }
    let complete = text.ends_with('\n');
    let count = text.lines().count();
    let mut samples = Vec::with_capacity(count.saturating_sub(1));
    for (i, line) in lines.enumerate() {
        let number = i + 2;
        match parse_sample(line, &cols) {
            Some(s) => samples.push(s),
            None if number == count && !complete => break,
            None => return Err(bad(format!("line {number}: unreadable sample {line:?}"))),
        }
    }
    Ok(samples)
}

/// One CSV line as a sample; `cols` gives the column of each [`CSV_HEADER`] name.
fn parse_sample(line: &str, cols: &[usize; 13]) -> Option<Sample> {
    let cells: Vec<&str> = line.split(',').map(str::trim).collect();
    let f = |k: usize| cells.get(cols[k])?.parse::<f32>().ok();
    let point = |k: usize| Some(glam::Vec2::new(f(k)?, f(k + 1)?));
    Some(Sample {
        time: cells.get(cols[0])?.parse().ok()?,
        pose: Pose {
            center: point(1)?,
            heading: f(3)?,
            front: point(4)?,
        },
        sensors: SensorReading {
            left: f(6)?,
            right: f(7)?,
        },
        drive: SideDrive {
            amplitude_left: f(8)?,
            amplitude_right: f(9)?,
            phase_left: f(10)?,
            phase_right: f(11)?,
        },
        particles: cells.get(cols[12])?.parse().ok()?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trajectory_reads_back_what_the_recorder_wrote() {
        let dir = std::env::temp_dir().join(format!("shoal_record_{}", std::process::id()));
        let path = dir.join("t.csv");
        let mut r = Recorder::new(1).unwrap().with_csv(&path).unwrap();
        let mut s = Sample::default();
        for k in 0..3 {
            s.time = 0.05 * k as f64;
            s.pose.center = glam::Vec2::new(0.1 * k as f32, -1.0 / 3.0);
            s.pose.heading = 1.0 + k as f32;
            s.sensors.left = 0.25 / (1 + k) as f32;
            s.drive.phase_right = 1.5707964;
            s.particles = 1000 + k;
            r.push(s).unwrap();
        }
        let written = r.samples().to_vec();
        drop(r);
        let back = read_trajectory(&path).unwrap();
        assert_eq!(back.len(), written.len());
        for (a, b) in back.iter().zip(&written) {
            // f32 columns are written in Rust's shortest round-trip form: exact. Time has 4
            // decimals.
            assert_eq!(
                (a.pose, a.sensors, a.drive, a.particles),
                (b.pose, b.sensors, b.drive, b.particles)
            );
            assert!((a.time - b.time).abs() < 5e-5);
        }
        // A sample cut off mid-line (a run still writing) is left out; a bad line inside is not.
        let text = std::fs::read_to_string(&path).unwrap();
        std::fs::write(&path, format!("{text}0.15,1.0")).unwrap();
        assert_eq!(read_trajectory(&path).unwrap().len(), 3);
        std::fs::write(&path, format!("{text}0.15,1.0\n")).unwrap();
        let e = read_trajectory(&path).unwrap_err().to_string();
        assert!(e.contains("line 5"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
