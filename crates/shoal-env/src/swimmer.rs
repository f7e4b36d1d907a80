//! A swimmer in the coupled world: its morphology, its controller, and what a run records of it.

use glam::Vec2;
use serde::{Deserialize, Serialize};
use shoal_rigid::{BodyHandle, World};
use shoal_swimmers::jet::{JetController, JetSwimmer, JetSwimmerDef};
use shoal_swimmers::triangle::{TriangleSwimmer, TriangleSwimmerDef, BACK_LEFT, BACK_RIGHT, FRONT};
use shoal_swimmers::{
    Chemotaxis, EdgeDrive, Oscillators, Pacemaker, Rhythm, SensorReading, SideDrive,
    SoftController, SoftSwimmer, SoftSwimmerDef, SwimmerResult,
};

/// How the triangular swimmer's pacemaker is modulated.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum TriangleControl {
    /// One of the paper's sensor-driven controllers.
    Chemotaxis(Chemotaxis),
    /// Fixed amplitudes and phases (the motion-analysis gaits).
    OpenLoop(SideDrive),
}

/// What to build and how to drive it.
// One per run, never copied in a loop: boxing the jet's large definition would buy nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum SwimmerSpec {
    /// The pseudo-soft triangular swimmer.
    Triangle {
        /// Morphology (the paper's when omitted from a scenario).
        #[serde(default)]
        body: TriangleSwimmerDef,
        /// Pacemaker (frequency, waveform, start time; the paper's when omitted).
        #[serde(default)]
        pacemaker: Pacemaker,
        /// Modulation of the pacemaker.
        control: TriangleControl,
    },
    /// The jet-propelled swimmer.
    Jet {
        /// Morphology (the paper's when omitted from a scenario).
        #[serde(default)]
        body: JetSwimmerDef,
        /// Stroke and PI joint control (the paper's when omitted).
        #[serde(default)]
        controller: JetController,
    },
    /// Any triangulated pseudo-soft body with oscillators, sensor-modulated oscillators or a
    /// CTRNN.
    SoftBody {
        /// Morphology, in the body's own frame.
        body: SoftSwimmerDef,
        /// What drives the actuated edges.
        controller: SoftController,
    },
}

impl SwimmerSpec {
    /// The paper's Swimmer A, B or C with default morphology and pacemaker.
    pub fn chemotaxis(kind: Chemotaxis) -> SwimmerSpec {
        SwimmerSpec::Triangle {
            body: TriangleSwimmerDef::default(),
            pacemaker: Pacemaker::default(),
            control: TriangleControl::Chemotaxis(kind),
        }
    }

    /// The same body driven open loop from outside, every amplitude and phase zero until
    /// [`crate::Simulation::set_drive`] sets them: a triangle's control becomes `OpenLoop` (its
    /// pacemaker kept); a soft body's controller becomes `Oscillators`, one drive per actuated
    /// edge, on the rhythm it had (the default rhythm for a CTRNN, which has none). `None` for
    /// the jet, whose stroke is not a set of edge drives.
    pub fn open_loop(&self) -> Option<SwimmerSpec> {
        match self {
            SwimmerSpec::Triangle {
                body, pacemaker, ..
            } => Some(SwimmerSpec::Triangle {
                body: *body,
                pacemaker: *pacemaker,
                control: TriangleControl::OpenLoop(SideDrive::default()),
            }),
            SwimmerSpec::SoftBody { body, controller } => {
                let rhythm = match controller {
                    SoftController::Oscillators(o) => o.rhythm,
                    SoftController::Modulated(m) => m.rhythm,
                    SoftController::Ctrnn(_) => Rhythm::default(),
                };
                Some(SwimmerSpec::SoftBody {
                    body: body.clone(),
                    controller: SoftController::Oscillators(Oscillators {
                        rhythm,
                        edges: vec![EdgeDrive::default(); body.actuated_count()],
                    }),
                })
            }
            SwimmerSpec::Jet { .. } => None,
        }
    }
}

/// A swimmer's pose, as recorded.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Centre (triangle: centroid of the nodes; jet: mean of the triangle centroids), m.
    pub center: Vec2,
    /// Heading, rad (left turns positive).
    pub heading: f32,
    /// Front point (front node, or nose), m.
    pub front: Vec2,
}

/// A built swimmer with its controller state.
// One per simulation, never moved in a loop.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug)]
pub enum Swimmer {
    /// Triangular swimmer.
    Triangle {
        /// Bodies and joints.
        swimmer: TriangleSwimmer,
        /// Pacemaker.
        pacemaker: Pacemaker,
        /// Modulation.
        control: TriangleControl,
        /// The drive of the last step.
        last_drive: SideDrive,
        /// Sensor readings of the last step.
        last_sensors: SensorReading,
    },
    /// Jet swimmer.
    Jet {
        /// Bodies and joints.
        swimmer: JetSwimmer,
        /// Stroke and PI state.
        controller: JetController,
    },
    /// Any soft body.
    SoftBody(SoftSwimmer),
}

impl Swimmer {
    /// Builds `spec` in `world` with centre `center` (m) and heading `heading` (rad).
    pub fn build(
        spec: &SwimmerSpec,
        world: &mut World,
        center: Vec2,
        heading: f32,
    ) -> SwimmerResult<Swimmer> {
        Ok(match spec {
            SwimmerSpec::Triangle {
                body,
                pacemaker,
                control,
            } => Swimmer::Triangle {
                swimmer: body.build(world, center, heading)?,
                pacemaker: *pacemaker,
                control: *control,
                last_drive: SideDrive::default(),
                last_sensors: SensorReading::default(),
            },
            SwimmerSpec::Jet { body, controller } => Swimmer::Jet {
                swimmer: body.build(world, center, heading)?,
                controller: *controller,
            },
            SwimmerSpec::SoftBody { body, controller } => {
                Swimmer::SoftBody(body.build(controller, world, center, heading)?)
            }
        })
    }

    /// Reads the sensors at controller time `t` (s, start of the step) and sets the joint
    /// targets for the step of length `dt` (s).
    pub fn control(
        &mut self,
        world: &mut World,
        source: Vec2,
        t: f32,
        dt: f32,
    ) -> SwimmerResult<()> {
        match self {
            Swimmer::Triangle {
                swimmer,
                pacemaker,
                control,
                last_drive,
                last_sensors,
            } => {
                let sensors = swimmer.sensors(world, source);
                let drive = match control {
                    TriangleControl::Chemotaxis(c) => c.drive(sensors),
                    TriangleControl::OpenLoop(d) => *d,
                };
                let (left, right) = pacemaker.rest_lengths(t, &drive);
                swimmer.set_actuation(world, left, right)?;
                *last_drive = drive;
                *last_sensors = sensors;
                Ok(())
            }
            Swimmer::Jet {
                swimmer,
                controller,
            } => controller.apply(world, swimmer, t, dt),
            Swimmer::SoftBody(s) => s.control(world, source, t, dt),
        }
    }

    /// Current pose.
    pub fn pose(&self, world: &World) -> Pose {
        match self {
            Swimmer::Triangle { swimmer, .. } => Pose {
                center: swimmer.center(world),
                heading: swimmer.heading(world),
                front: swimmer.node(world, FRONT),
            },
            Swimmer::Jet { swimmer, .. } => Pose {
                center: swimmer.center(world),
                heading: swimmer.heading(world),
                front: swimmer.nose(world),
            },
            Swimmer::SoftBody(s) => Pose {
                center: s.center(world),
                heading: s.heading(world),
                front: s.node(world, s.front),
            },
        }
    }

    /// Every body of the swimmer.
    pub fn bodies(&self) -> Vec<BodyHandle> {
        match self {
            Swimmer::Triangle { swimmer, .. } => swimmer.body.bodies().collect(),
            Swimmer::Jet { swimmer, .. } => swimmer
                .triangles
                .iter()
                .chain(&swimmer.vertex_circles)
                .copied()
                .collect(),
            Swimmer::SoftBody(s) => s.body.bodies().collect(),
        }
    }

    /// Sensor readings and drive of the last step (triangle swimmers; zeros for the jet).
    pub fn last_drive(&self) -> (SensorReading, SideDrive) {
        match self {
            Swimmer::Triangle {
                last_sensors,
                last_drive,
                ..
            } => (*last_sensors, *last_drive),
            Swimmer::Jet { .. } => (SensorReading::default(), SideDrive::default()),
            // The first two sensors and actuated edges (a soft body may have any number).
            Swimmer::SoftBody(s) => {
                let at = |v: &[f32], i: usize| v.get(i).copied().unwrap_or(0.0);
                let d = |i: usize| s.drives.get(i).copied().unwrap_or((0.0, 0.0));
                (
                    SensorReading {
                        left: at(&s.sensors, 0),
                        right: at(&s.sensors, 1),
                    },
                    SideDrive {
                        amplitude_left: d(0).0,
                        amplitude_right: d(1).0,
                        phase_left: d(0).1,
                        phase_right: d(1).1,
                    },
                )
            }
        }
    }

    /// Back-node positions (triangle) for sensor placement checks.
    pub fn sensor_nodes(&self, world: &World) -> Option<(Vec2, Vec2)> {
        match self {
            Swimmer::Triangle { swimmer, .. } => Some((
                swimmer.node(world, BACK_LEFT),
                swimmer.node(world, BACK_RIGHT),
            )),
            Swimmer::Jet { .. } | Swimmer::SoftBody(_) => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use shoal_swimmers::{Ctrnn, Modulated, StrokeShape};

    fn soft(controller: SoftController) -> SwimmerSpec {
        SwimmerSpec::SoftBody {
            body: SoftSwimmerDef::triangle(&TriangleSwimmerDef::default(), 2.0),
            controller,
        }
    }

    #[test]
    fn open_loop_keeps_the_body_and_rhythm_and_zeroes_the_drives() {
        let rhythm = Rhythm {
            angular_frequency: 40.0,
            shape: StrokeShape::Asymmetric {
                contraction_fraction: 0.3,
            },
            start_time: 0.2,
        };
        let zero = |rhythm| {
            soft(SoftController::Oscillators(Oscillators {
                rhythm,
                edges: vec![EdgeDrive::default(); 2],
            }))
        };
        let modulated = Modulated {
            rhythm,
            ..Modulated::swimmer(Chemotaxis::SwimmerB)
        };
        assert_eq!(
            soft(SoftController::Modulated(modulated)).open_loop(),
            Some(zero(rhythm))
        );
        let ctrnn: Ctrnn = ron::from_str(
            "(tau: [0.1], bias: [0.0], gain: [1.0], weights: [[0.0]], outputs: [(neuron: 0, amplitude: 0.1), (neuron: 0, amplitude: 0.1)])",
        )
        .unwrap();
        assert_eq!(
            soft(SoftController::Ctrnn(ctrnn)).open_loop(),
            Some(zero(Rhythm::default()))
        );
        let pacemaker = Pacemaker {
            angular_frequency: 50.0,
            ..Pacemaker::default()
        };
        let b = SwimmerSpec::Triangle {
            body: TriangleSwimmerDef::default(),
            pacemaker,
            control: TriangleControl::Chemotaxis(Chemotaxis::SwimmerB),
        };
        assert_eq!(
            b.open_loop(),
            Some(SwimmerSpec::Triangle {
                body: TriangleSwimmerDef::default(),
                pacemaker,
                control: TriangleControl::OpenLoop(SideDrive::default()),
            })
        );
        let jet = SwimmerSpec::Jet {
            body: JetSwimmerDef::default(),
            controller: JetController::default(),
        };
        assert_eq!(jet.open_loop(), None);
    }
}
