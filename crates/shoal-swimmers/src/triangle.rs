//! The paper's triangular swimmer (docs/model.md §3): an equilateral pseudo-soft triangle whose left
//! and right sides are actuated springs and whose back side is passive.

use crate::chemotaxis::SensorReading;
use crate::error::{invalid, SwimmerResult};
use crate::soft_body::{EdgeDef, EdgeSpring, ScaleDef, SoftBody, SoftBodyDef};
use glam::Vec2;
use serde::{Deserialize, Serialize};
use shoal_rigid::World;

/// Index of the front node.
pub const FRONT: usize = 0;
/// Index of the back-left node (left sensor).
pub const BACK_LEFT: usize = 1;
/// Index of the back-right node (right sensor).
pub const BACK_RIGHT: usize = 2;
/// Edge index of the left side (front to back-left).
pub const LEFT_SIDE: usize = 0;
/// Edge index of the right side (front to back-right).
pub const RIGHT_SIDE: usize = 1;
/// Edge index of the back side.
pub const BACK_SIDE: usize = 2;

/// Parameters of the triangular swimmer; defaults are the paper's.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TriangleSwimmerDef {
    /// Side length at rest, m.
    pub side: f32,
    /// Spring of the left and right sides (actuated).
    pub actuated_spring: EdgeSpring,
    /// Spring of the back side (passive).
    pub passive_spring: EdgeSpring,
    /// Node radius, m.
    pub node_radius: f32,
    /// Node mass, kg.
    pub node_mass: f32,
    /// Skin scales.
    pub scale: ScaleDef,
    /// Negative collision group of all the swimmer's fixtures.
    pub collision_group: i16,
}

impl Default for TriangleSwimmerDef {
    fn default() -> Self {
        TriangleSwimmerDef {
            side: 2.0,
            actuated_spring: EdgeSpring {
                frequency_hz: 100.0,
                damping_ratio: 1.0,
                actuated: true,
                max_force: f32::INFINITY,
            },
            passive_spring: EdgeSpring {
                frequency_hz: 10.0,
                damping_ratio: 1.0,
                actuated: false,
                max_force: f32::INFINITY,
            },
            node_radius: 0.005,
            node_mass: 1.0,
            scale: ScaleDef::default(),
            collision_group: -1,
        }
    }
}

impl TriangleSwimmerDef {
    /// Circumradius of the triangle, m.
    pub fn circumradius(&self) -> f32 {
        self.side / 3.0f32.sqrt()
    }

    /// The soft-body definition with centroid `center` (m) and heading `heading` (rad, the
    /// direction from the centroid to the front node; left turns are positive).
    pub fn soft_body_def(&self, center: Vec2, heading: f32) -> SoftBodyDef {
        let r = self.circumradius();
        let dir = |a: f32| Vec2::new(a.cos(), a.sin());
        let third = 2.0 * std::f32::consts::PI / 3.0;
        SoftBodyDef {
            vertices: vec![
                center + r * dir(heading),
                center + r * dir(heading + third),
                center + r * dir(heading - third),
            ],
            triangles: vec![[FRONT, BACK_LEFT, BACK_RIGHT]],
            edges: vec![
                EdgeDef {
                    a: FRONT,
                    b: BACK_LEFT,
                    spring: self.actuated_spring,
                    scale_length: None,
                },
                EdgeDef {
                    a: FRONT,
                    b: BACK_RIGHT,
                    spring: self.actuated_spring,
                    scale_length: None,
                },
                EdgeDef {
                    a: BACK_LEFT,
                    b: BACK_RIGHT,
                    spring: self.passive_spring,
                    scale_length: None,
                },
            ],
            node_radius: self.node_radius,
            node_mass: self.node_mass,
            scale: self.scale,
            collision_group: self.collision_group,
        }
    }

    /// Checks the geometry: a triangle of positive side whose nodes do not overlap and whose
    /// scales fit on its sides (the soft body then checks springs, masses and the collision
    /// group). A degenerate swimmer would otherwise build and run, meaninglessly.
    pub fn validate(&self) -> SwimmerResult<()> {
        let positive = |field: &'static str, v: f32| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(invalid(field, v, "must be finite and > 0"))
            }
        };
        positive("TriangleSwimmerDef.side", self.side)?;
        positive("TriangleSwimmerDef.node_radius", self.node_radius)?;
        positive("TriangleSwimmerDef.node_mass", self.node_mass)?;
        positive("TriangleSwimmerDef.scale.length", self.scale.length)?;
        positive("TriangleSwimmerDef.scale.thickness", self.scale.thickness)?;
        positive("TriangleSwimmerDef.scale.mass", self.scale.mass)?;
        if 2.0 * self.node_radius >= self.side {
            return Err(invalid(
                "TriangleSwimmerDef.node_radius",
                self.node_radius,
                "must be below half the side: the nodes would overlap",
            ));
        }
        if !(self.scale.overhang >= 0.0 && self.scale.overhang < self.scale.length) {
            return Err(invalid(
                "TriangleSwimmerDef.scale.overhang",
                self.scale.overhang,
                "must be in [0, scale.length)",
            ));
        }
        if self.scale.length - self.scale.overhang >= self.side {
            return Err(invalid(
                "TriangleSwimmerDef.scale.length",
                self.scale.length,
                "minus the overhang must be shorter than the side: the scale would reach past \
                 the far node",
            ));
        }
        if self.scale.thickness >= self.side {
            return Err(invalid(
                "TriangleSwimmerDef.scale.thickness",
                self.scale.thickness,
                "must be below the side",
            ));
        }
        for (field, spring) in [
            ("TriangleSwimmerDef.actuated_spring", self.actuated_spring),
            ("TriangleSwimmerDef.passive_spring", self.passive_spring),
        ] {
            if !(spring.frequency_hz.is_finite()
                && spring.frequency_hz >= 0.0
                && spring.damping_ratio.is_finite()
                && spring.damping_ratio >= 0.0)
            {
                return Err(invalid(
                    field,
                    (spring.frequency_hz, spring.damping_ratio),
                    "frequency_hz and damping_ratio must be finite and >= 0",
                ));
            }
        }
        if self.collision_group >= 0 {
            return Err(invalid(
                "TriangleSwimmerDef.collision_group",
                self.collision_group,
                "must be negative so the swimmer's parts never collide",
            ));
        }
        Ok(())
    }

    /// Builds the swimmer in `world`.
    pub fn build(
        &self,
        world: &mut World,
        center: Vec2,
        heading: f32,
    ) -> SwimmerResult<TriangleSwimmer> {
        self.validate()?;
        let def = self.soft_body_def(center, heading);
        let body = def.build(world)?;
        Ok(TriangleSwimmer { def, body })
    }
}

/// A built triangular swimmer.
#[derive(Clone, Debug, PartialEq)]
pub struct TriangleSwimmer {
    /// The soft-body definition it was built from.
    pub def: SoftBodyDef,
    /// Its bodies and joints.
    pub body: SoftBody,
}

impl TriangleSwimmer {
    /// Centroid of the three nodes, m.
    pub fn center(&self, world: &World) -> Vec2 {
        self.body.centroid(world)
    }

    /// Position of node `i`, m.
    pub fn node(&self, world: &World, i: usize) -> Vec2 {
        world.body(self.body.nodes[i]).position()
    }

    /// Heading: angle of (front node − centroid), rad.
    pub fn heading(&self, world: &World) -> f32 {
        let d = self.node(world, FRONT) - self.center(world);
        d.y.atan2(d.x)
    }

    /// Distances from the back-left and back-right nodes to `source`, m.
    pub fn sensors(&self, world: &World, source: Vec2) -> SensorReading {
        SensorReading {
            left: self.node(world, BACK_LEFT).distance(source),
            right: self.node(world, BACK_RIGHT).distance(source),
        }
    }

    /// Current lengths of the left, right and back sides, m.
    pub fn side_lengths(&self, world: &World) -> [f32; 3] {
        [LEFT_SIDE, RIGHT_SIDE, BACK_SIDE].map(|i| self.body.side_length(world, &self.def, i))
    }

    /// Sets the rest lengths of the actuated left and right sides, m.
    pub fn set_actuation(&self, world: &mut World, left: f32, right: f32) -> SwimmerResult<()> {
        self.body.set_rest_length(world, LEFT_SIDE, left)?;
        self.body.set_rest_length(world, RIGHT_SIDE, right)
    }
}
