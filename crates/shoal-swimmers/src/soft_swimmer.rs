//! Any triangulated pseudo-soft body with any controller: the body in its own frame, which
//! edges are actuated, where the sensors sit, and the built swimmer that drives its edges.

use crate::controller::{ControllerState, SoftController};
use crate::error::{invalid, SwimmerResult};
use crate::soft_body::{EdgeDef, EdgeSpring, ScaleDef, SoftBody, SoftBodyDef};
use crate::triangle::{TriangleSwimmerDef, BACK_LEFT, BACK_RIGHT, FRONT};
use glam::Vec2;
use serde::{Deserialize, Serialize};
use shoal_rigid::World;

/// One edge of a soft swimmer.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SoftEdge {
    /// First vertex.
    pub a: usize,
    /// Second vertex.
    pub b: usize,
    /// Natural frequency of the edge's spring, Hz.
    pub frequency_hz: f32,
    /// Damping ratio of the spring (1 = critical).
    pub damping_ratio: f32,
    /// Whether the controller drives this edge's rest length.
    #[serde(default)]
    pub actuated: bool,
    /// Base rest length of an actuated edge, m (the edge's built length when omitted).
    #[serde(default)]
    pub rest_length: Option<f32>,
    /// Length of an exterior edge's two skin scales, m (the body's `scale.length` when
    /// omitted): lets exterior edges of very different lengths all hold scales that fit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale_length: Option<f32>,
}

fn default_radius() -> f32 {
    0.005
}
fn default_mass() -> f32 {
    1.0
}
fn default_group() -> i16 {
    -1
}

/// A soft body in its own frame: placed at a start by rotating it by the start heading and
/// moving its origin to the start centre (so the origin should sit at the node centroid, and
/// +x should point from the centroid towards the `front` vertex).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SoftSwimmerDef {
    /// Vertex positions, body frame, m.
    pub vertices: Vec<Vec2>,
    /// Triangles, counter-clockwise vertex indices.
    pub triangles: Vec<[usize; 3]>,
    /// Every triangle side once, in joint-creation order.
    pub edges: Vec<SoftEdge>,
    /// Vertices carrying a sensor (distance to the gradient source), in controller input order.
    #[serde(default)]
    pub sensors: Vec<usize>,
    /// Vertex whose direction from the centroid is the swimmer's heading.
    #[serde(default)]
    pub front: usize,
    /// Node radius, m (0.005 m in the paper).
    #[serde(default = "default_radius")]
    pub node_radius: f32,
    /// Node mass, kg (1 kg in the paper).
    #[serde(default = "default_mass")]
    pub node_mass: f32,
    /// Skin scales on every exterior edge, as the triangle's (an edge's `scale_length`
    /// overrides their length on that face).
    #[serde(default)]
    pub scale: ScaleDef,
    /// Negative collision group of all the swimmer's fixtures.
    #[serde(default = "default_group")]
    pub collision_group: i16,
}

impl SoftSwimmerDef {
    /// The paper's triangle (`def`, heading +x) as a soft swimmer: edges left, right, back;
    /// left and right actuated about `base_length` (the pacemaker's, m); sensors on the back-left
    /// and back-right nodes. With the same controller it moves exactly as the `Triangle`.
    pub fn triangle(def: &TriangleSwimmerDef, base_length: f32) -> SoftSwimmerDef {
        let body = def.soft_body_def(Vec2::ZERO, 0.0);
        let edge = |e: &EdgeDef| SoftEdge {
            a: e.a,
            b: e.b,
            frequency_hz: e.spring.frequency_hz,
            damping_ratio: e.spring.damping_ratio,
            actuated: e.spring.actuated,
            rest_length: e.spring.actuated.then_some(base_length),
            scale_length: e.scale_length,
        };
        SoftSwimmerDef {
            vertices: body.vertices,
            triangles: body.triangles,
            edges: body.edges.iter().map(edge).collect(),
            sensors: vec![BACK_LEFT, BACK_RIGHT],
            front: FRONT,
            node_radius: def.node_radius,
            node_mass: def.node_mass,
            scale: def.scale,
            collision_group: def.collision_group,
        }
    }

    /// Number of actuated edges.
    pub fn actuated_count(&self) -> usize {
        self.edges.iter().filter(|e| e.actuated).count()
    }

    /// The world-frame definition at centre `center` (m) and heading `heading` (rad).
    pub fn placed(&self, center: Vec2, heading: f32) -> SoftBodyDef {
        let (s, c) = heading.sin_cos();
        let place = |v: Vec2| center + Vec2::new(v.x * c - v.y * s, v.x * s + v.y * c);
        SoftBodyDef {
            vertices: self.vertices.iter().map(|&v| place(v)).collect(),
            triangles: self.triangles.clone(),
            edges: self
                .edges
                .iter()
                .map(|e| EdgeDef {
                    a: e.a,
                    b: e.b,
                    spring: EdgeSpring {
                        frequency_hz: e.frequency_hz,
                        damping_ratio: e.damping_ratio,
                        actuated: e.actuated,
                        max_force: f32::INFINITY,
                    },
                    scale_length: e.scale_length,
                })
                .collect(),
            node_radius: self.node_radius,
            node_mass: self.node_mass,
            scale: self.scale,
            collision_group: self.collision_group,
        }
    }

    /// Checks the body (every [`SoftBodyDef::validate`] rule), the sensors, the front vertex,
    /// the base rest lengths (an exterior edge's scales must fit it at its base rest length
    /// too, the length it strokes about) and the controller against it.
    pub fn validate(&self, controller: &SoftController) -> SwimmerResult<()> {
        let placed = self.placed(Vec2::ZERO, 0.0);
        placed.validate()?;
        let n = self.vertices.len();
        if let Some(&s) = self.sensors.iter().find(|&&s| s >= n) {
            return Err(invalid(
                "SoftSwimmerDef.sensors",
                s,
                "must be < vertex count",
            ));
        }
        if self.front >= n {
            return Err(invalid(
                "SoftSwimmerDef.front",
                self.front,
                "must be < vertex count",
            ));
        }
        for (i, e) in self.edges.iter().enumerate() {
            if let Some(r) = e.rest_length {
                if !e.actuated {
                    return Err(invalid(
                        "SoftSwimmerDef.edges.rest_length",
                        i,
                        "is only for actuated edges",
                    ));
                }
                if !(r.is_finite() && r > 0.0) {
                    return Err(invalid(
                        "SoftSwimmerDef.edges.rest_length",
                        r,
                        "must be finite and > 0",
                    ));
                }
                if placed.is_exterior(i) && !placed.scales_fit(i, r) {
                    return Err(invalid(
                        "SoftSwimmerDef.edges.rest_length",
                        (i, r, placed.edge_scale(i).length),
                        "(edge, rest length, scale length) does not fit the edge's scales: need scale length - overhang < rest length < 2 (scale length - overhang)",
                    ));
                }
            }
        }
        controller.validate(self.sensors.len(), self.actuated_count())
    }

    /// Builds the swimmer in `world` at `center` (m), heading `heading` (rad).
    pub fn build(
        &self,
        controller: &SoftController,
        world: &mut World,
        center: Vec2,
        heading: f32,
    ) -> SwimmerResult<SoftSwimmer> {
        self.validate(controller)?;
        let def = self.placed(center, heading);
        let body = def.build(world)?;
        let actuated: Vec<usize> = (0..self.edges.len())
            .filter(|&i| self.edges[i].actuated)
            .collect();
        let base = actuated
            .iter()
            .map(|&i| self.edges[i].rest_length.unwrap_or(body.base_lengths[i]))
            .collect();
        let k = actuated.len();
        Ok(SoftSwimmer {
            def,
            body,
            sensor_nodes: self.sensors.clone(),
            front: self.front,
            base,
            actuated,
            state: controller.new_state(),
            controller: controller.clone(),
            sensors: vec![0.0; self.sensors.len()],
            rest: vec![0.0; k],
            drives: vec![(0.0, 0.0); k],
        })
    }
}

/// A built soft swimmer with its controller and the buffers its step reuses.
#[derive(Clone, Debug)]
pub struct SoftSwimmer {
    /// World-frame definition it was built from.
    pub def: SoftBodyDef,
    /// Bodies and joints.
    pub body: SoftBody,
    /// Vertex of each sensor.
    pub sensor_nodes: Vec<usize>,
    /// Front vertex.
    pub front: usize,
    /// Edge index of each actuated edge.
    pub actuated: Vec<usize>,
    /// Base rest length of each actuated edge, m.
    pub base: Vec<f32>,
    /// The controller.
    pub controller: SoftController,
    /// Its state.
    pub state: ControllerState,
    /// Last sensor readings, m.
    pub sensors: Vec<f32>,
    /// Last rest lengths set on the actuated edges, m.
    pub rest: Vec<f32>,
    /// Last amplitude and phase per actuated edge (zeros for a CTRNN).
    pub drives: Vec<(f32, f32)>,
}

impl SoftSwimmer {
    /// Position of vertex `i`'s node, m.
    pub fn node(&self, world: &World, i: usize) -> Vec2 {
        world.body(self.body.nodes[i]).position()
    }

    /// Centroid of the nodes, m.
    pub fn center(&self, world: &World) -> Vec2 {
        self.body.centroid(world)
    }

    /// Heading: angle of (front node − centroid), rad.
    pub fn heading(&self, world: &World) -> f32 {
        let d = self.node(world, self.front) - self.center(world);
        d.y.atan2(d.x)
    }

    /// Reads the sensors at the step's start time `t` (s) and sets the actuated edges' rest
    /// lengths for the step of length `dt` (s). Allocates nothing.
    pub fn control(
        &mut self,
        world: &mut World,
        source: Vec2,
        t: f32,
        dt: f32,
    ) -> SwimmerResult<()> {
        for (s, &v) in self.sensors.iter_mut().zip(&self.sensor_nodes) {
            *s = world.body(self.body.nodes[v]).position().distance(source);
        }
        self.controller.rest_lengths(
            &mut self.state,
            t,
            dt,
            &self.sensors,
            &self.base,
            &mut self.rest,
            &mut self.drives,
        );
        for (&edge, &rest) in self.actuated.iter().zip(&self.rest) {
            if !(rest.is_finite() && rest > 0.0) {
                return Err(invalid(
                    "SoftSwimmer.rest_length",
                    (edge, rest),
                    "controller asked for a rest length that is not finite and > 0",
                ));
            }
            self.body.set_rest_length(world, edge, rest)?;
        }
        Ok(())
    }
}
