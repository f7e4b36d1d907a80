//! `shoal.Simulation`: one run of a scenario, stepped from Python, its state read as numpy
//! arrays.

use crate::{array, f32_bytes, SimulationError};
use glam::Vec2;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use shoal_env::{Recorder, Swimmer};
use shoal_render::{Camera, ParticleColouring, RenderStyle};
use std::sync::{Mutex, MutexGuard};

pub(crate) fn sim_error(e: impl std::fmt::Display) -> PyErr {
    SimulationError::new_err(e.to_string())
}

/// The swimmer's pose: centre (m), heading (rad, left turns positive), front point (m).
#[pyclass(module = "shoal", frozen, get_all)]
#[derive(Clone, Copy)]
pub struct Pose {
    /// Centre `(x, y)`, m (triangle and soft bodies: centroid of the nodes).
    pub center: (f32, f32),
    /// Heading, rad.
    pub heading: f32,
    /// Front point `(x, y)`, m (front node, or the jet's nose).
    pub front: (f32, f32),
}

#[pymethods]
impl Pose {
    fn __repr__(&self) -> String {
        format!(
            "Pose(center=({}, {}), heading={}, front=({}, {}))",
            self.center.0, self.center.1, self.heading, self.front.0, self.front.1
        )
    }
}

/// One run of a scenario: a swimmer in its environment, stepped from Python.
///
/// Build it with `Simulation(scenario, run=0)` or `scenario.simulation(run)`. `step(n)`
/// releases the GIL while it runs.
#[pyclass(module = "shoal")]
pub struct Simulation {
    // A pyclass must be Sync; the environment is only Send. Methods taking `&mut self` reach
    // it without locking (`get_mut`), the others lock an uncontended mutex.
    sim: Mutex<shoal_env::Simulation>,
    record_interval_steps: u64,
    scenario_steps: u64,
}

impl Simulation {
    pub(crate) fn from_scenario(s: &shoal_env::Scenario, run: usize) -> PyResult<Simulation> {
        // Building the water may run in parallel: on this process's pool too.
        let pool = crate::pools::pool(None)?;
        let sim = pool
            .install(|| s.simulation(run))
            .map_err(crate::scenario::scenario_error)?;
        Ok(Simulation {
            sim: Mutex::new(sim),
            record_interval_steps: s.record_interval_steps(),
            scenario_steps: s.steps(),
        })
    }

    fn s(&self) -> MutexGuard<'_, shoal_env::Simulation> {
        self.sim.lock().unwrap_or_else(|p| p.into_inner())
    }

    fn s_mut(&mut self) -> &mut shoal_env::Simulation {
        self.sim.get_mut().unwrap_or_else(|p| p.into_inner())
    }
}

/// (vertex a, vertex b) of every spring, and the node bodies.
type Springs<'a> = (Vec<(usize, usize)>, &'a [shoal_rigid::BodyHandle]);

/// The springs of a triangle or soft body (none for the jet).
fn edges_and_nodes(sim: &shoal_env::Simulation) -> Option<Springs<'_>> {
    match sim.swimmer() {
        Swimmer::Triangle { swimmer, .. } => Some((
            swimmer.def.edges.iter().map(|e| (e.a, e.b)).collect(),
            &swimmer.body.nodes,
        )),
        Swimmer::SoftBody(s) => Some((
            s.def.edges.iter().map(|e| (e.a, e.b)).collect(),
            &s.body.nodes,
        )),
        Swimmer::Jet { .. } => None,
    }
}

fn node(sim: &shoal_env::Simulation, b: shoal_rigid::BodyHandle) -> Vec2 {
    sim.world().body(b).position()
}

#[pymethods]
impl Simulation {
    #[new]
    #[pyo3(signature = (scenario, run = 0))]
    fn new(scenario: &crate::scenario::Scenario, run: usize) -> PyResult<Simulation> {
        Simulation::from_scenario(&scenario.inner, run)
    }

    /// Takes `n` steps of `dt` each (the GIL is released meanwhile). An unstable run or one
    /// past a resource limit raises `SimulationError`; the simulation should then be dropped.
    #[pyo3(signature = (n = 1))]
    fn step(&mut self, py: Python<'_>, n: u64) -> PyResult<()> {
        let pool = crate::pools::pool(None)?;
        let sim = self.s_mut();
        py.detach(|| pool.install(|| sim.run(n))).map_err(sim_error)
    }

    /// Sets the stroke from now on: `[(amplitude m, phase rad), ...]` per actuated edge (an
    /// open-loop triangle: left, right; a soft body with `Oscillators`: edge order). Bad values
    /// raise `ValueError` naming them and leave the stroke as it was.
    fn set_drive(&mut self, drives: Vec<(f32, f32)>) -> PyResult<()> {
        self.s_mut()
            .set_drive(&drives)
            .map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// Simulated time, s.
    #[getter]
    fn time(&self) -> f64 {
        self.s().time()
    }

    /// Steps taken.
    #[getter]
    fn steps(&self) -> u64 {
        self.s().steps()
    }

    /// Time step, s.
    #[getter]
    fn dt(&self) -> f32 {
        self.s().settings().dt
    }

    /// Steps of the scenario's full duration.
    #[getter]
    fn scenario_steps(&self) -> u64 {
        self.scenario_steps
    }

    /// Gradient source `(x, y)`, m.
    #[getter]
    fn source(&self) -> (f32, f32) {
        let s = self.s().source();
        (s.x, s.y)
    }

    /// The swimmer's pose now.
    #[getter]
    fn pose(&self) -> Pose {
        let p = self.s().pose();
        Pose {
            center: (p.center.x, p.center.y),
            heading: p.heading,
            front: (p.front.x, p.front.y),
        }
    }

    /// Mass-weighted mean velocity of the swimmer's bodies `(vx, vy)`, m/s, world frame.
    #[getter]
    fn center_velocity(&self) -> (f32, f32) {
        let (mut m, mut mv) = (0.0f32, Vec2::ZERO);
        let sim = self.s();
        for b in sim.swimmer().bodies() {
            let body = sim.world().body(b);
            m += body.mass();
            mv += body.mass() * body.linear_velocity();
        }
        let v = if m > 0.0 { mv / m } else { Vec2::ZERO };
        (v.x, v.y)
    }

    /// Sensor readings now: the distance of each sensor node to the source, m (triangle: the
    /// back-left and back-right nodes; soft body: its `sensors` vertices; jet: none).
    #[getter]
    fn sensors(&self) -> Vec<f32> {
        let sim = self.s();
        let source = sim.source();
        let world = sim.world();
        match sim.swimmer() {
            Swimmer::Triangle { swimmer, .. } => {
                let r = swimmer.sensors(world, source);
                vec![r.left, r.right]
            }
            Swimmer::SoftBody(s) => s
                .sensor_nodes
                .iter()
                .map(|&v| s.node(world, v).distance(source))
                .collect(),
            Swimmer::Jet { .. } => vec![],
        }
    }

    /// The springs of a triangle or soft body as `(vertex a, vertex b)` (empty for the jet).
    #[getter]
    fn edges(&self) -> Vec<(usize, usize)> {
        edges_and_nodes(&self.s()).map_or(vec![], |(e, _)| e)
    }

    /// Indices into `edges` of the actuated springs (triangle: left and right sides).
    #[getter]
    fn actuated_edges(&self) -> Vec<usize> {
        match self.s().swimmer() {
            Swimmer::Triangle { .. } => vec![0, 1],
            Swimmer::SoftBody(s) => s.actuated.clone(),
            Swimmer::Jet { .. } => vec![],
        }
    }

    /// Current length of every spring (node to node), m: float32 array shaped like `edges`.
    fn edge_lengths<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let sim = self.s();
        let lengths: Vec<f32> = match edges_and_nodes(&sim) {
            Some((edges, nodes)) => edges
                .iter()
                .map(|&(a, b)| node(&sim, nodes[a]).distance(node(&sim, nodes[b])))
                .collect(),
            None => vec![],
        };
        array(
            py,
            &f32_bytes(lengths.iter().copied()),
            "float32",
            &[lengths.len()],
        )
    }

    /// Node positions of a triangle or soft body, `(V, 2)` float32, m (copy).
    fn node_positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let sim = self.s();
        let nodes: Vec<Vec2> = edges_and_nodes(&sim)
            .map_or(vec![], |(_, n)| n.iter().map(|&b| node(&sim, b)).collect());
        let bytes = f32_bytes(nodes.iter().flat_map(|v| [v.x, v.y]));
        array(py, &bytes, "float32", &[nodes.len(), 2])
    }

    /// Particle slots (0 without a particle fluid).
    #[getter]
    fn particle_count(&self) -> usize {
        self.s().environment().fluid().map_or(0, |f| f.len())
    }

    /// Particle positions, `(N, 2)` float32, m: a copy taken now (later steps do not change
    /// it; writing to it does not change the simulation). `(0, 2)` without a particle fluid.
    fn positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let sim = self.s();
        let p = sim.environment().fluid().map_or(&[][..], |f| f.positions());
        array(
            py,
            &f32_bytes(p.iter().flat_map(|v| [v.x, v.y])),
            "float32",
            &[p.len(), 2],
        )
    }

    /// Particle velocities, `(N, 2)` float32, m/s: a copy taken now, rows as `positions()`.
    fn velocities<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let sim = self.s();
        let v = sim
            .environment()
            .fluid()
            .map_or(&[][..], |f| f.velocities());
        array(
            py,
            &f32_bytes(v.iter().flat_map(|v| [v.x, v.y])),
            "float32",
            &[v.len(), 2],
        )
    }

    /// Runs `steps` more steps (default: to the scenario's duration) recording the trajectory
    /// to the CSV file `path` every `record_interval` of the scenario (columns as `shoal run`'s
    /// `trajectory.csv`); returns the run's summary as a dict (distances m, times s). The GIL
    /// is released meanwhile.
    #[pyo3(signature = (path, steps = None))]
    fn run_recorded<'py>(
        &mut self,
        py: Python<'py>,
        path: std::path::PathBuf,
        steps: Option<u64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let steps = steps.unwrap_or(self.scenario_steps.saturating_sub(self.s().steps()));
        let mut recorder = Recorder::new(self.record_interval_steps)
            .and_then(|r| r.with_csv(&path))
            .map_err(sim_error)?;
        let pool = crate::pools::pool(None)?;
        let sim = self.s_mut();
        let summary = py
            .detach(|| {
                pool.install(|| shoal_env::run_recorded(sim, steps, &mut recorder, |_, _| {}))
            })
            .map_err(sim_error)?;
        let json = serde_json::to_string(&summary).map_err(sim_error)?;
        py.import("json")?.call_method1("loads", (json,))
    }

    /// The state drawn by shoal-render: an `(height, width, 3)` uint8 RGB array (no display
    /// needed). The view is `view` m wide, centred on `center` (default: the swimmer);
    /// particles are coloured by speed from 0 to `max_speed` m/s.
    #[pyo3(signature = (width = 480, height = 480, view = 12.0, center = None, max_speed = 2.0))]
    fn frame<'py>(
        &self,
        py: Python<'py>,
        width: u32,
        height: u32,
        view: f32,
        center: Option<(f32, f32)>,
        max_speed: f32,
    ) -> PyResult<Bound<'py, PyAny>> {
        let c = center.map_or(self.s().pose().center, |(x, y)| Vec2::new(x, y));
        let camera = Camera::new(c, view, (width, height))
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let style = RenderStyle {
            colouring: ParticleColouring::BySpeed { max_speed },
            ..RenderStyle::default()
        };
        let frame = shoal::frames::frame_of(&self.s(), &[], &[]);
        let pool = crate::pools::pool(None)?;
        let image = py
            .detach(|| pool.install(|| shoal_render::render(&frame, &camera, &style)))
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        // The background is opaque, so the premultiplied RGBA is plain RGB plus alpha 255.
        let rgb: Vec<u8> = image
            .data()
            .chunks_exact(4)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect();
        array(
            py,
            &rgb,
            "uint8",
            &[image.height() as usize, image.width() as usize, 3],
        )
    }

    fn __repr__(&self) -> String {
        let sim = self.s();
        format!(
            "Simulation(t={} s, {} steps, {} particles)",
            sim.time(),
            sim.steps(),
            sim.environment().fluid().map_or(0, |f| f.len())
        )
    }
}
