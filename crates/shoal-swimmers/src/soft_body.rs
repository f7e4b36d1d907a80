//! Pseudo-soft bodies from any triangulated structure (docs/model.md §3): a node at every vertex, a
//! damped spring along every edge, and a skin of two overlapping sliding scales on every exterior
//! edge (a revolute joint at each node, a prismatic joint between the pair), so sides change
//! length while the faces stay flat.

use crate::error::{invalid, SwimmerResult};
use glam::Vec2;
use serde::{Deserialize, Serialize};
use shoal_rigid::joints::{DistanceJointDef, JointDef, PrismaticJointDef, RevoluteJointDef};
use shoal_rigid::{
    BodyDef, BodyHandle, BodyType, CircleShape, Filter, FixtureDef, JointHandle, PolygonShape,
    Shape, World,
};

/// Spring of one edge of the structure.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EdgeSpring {
    /// Natural frequency of the edge's spring, Hz.
    pub frequency_hz: f32,
    /// Damping ratio of the edge's spring (1 = critical).
    pub damping_ratio: f32,
    /// Whether a controller drives this edge's rest length.
    pub actuated: bool,
    /// Largest force the edge's spring may exert, N (> 0; infinite = no limit, the paper's
    /// model). An actuator of bounded strength: see `DistanceJointDef::max_force`. Left out of
    /// a scenario, no limit.
    #[serde(
        default = "shoal_rigid::joints::unlimited_force",
        skip_serializing_if = "shoal_rigid::joints::is_unlimited_force"
    )]
    pub max_force: f32,
}

/// One edge of the structure, between vertices `a` and `b`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct EdgeDef {
    /// First vertex index.
    pub a: usize,
    /// Second vertex index.
    pub b: usize,
    /// The edge's spring.
    pub spring: EdgeSpring,
    /// Length of the two skin scales of this edge, m, if it is exterior (`None`: the body's
    /// `scale.length`). Their thickness, mass and overhang are the body's, so a body whose
    /// exterior edges differ by twice or more can still have scales that fit every face.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale_length: Option<f32>,
}

/// Geometry and mass of a skin scale (docs/model.md §3 defaults).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ScaleDef {
    /// Length along the face, m.
    pub length: f32,
    /// Thickness across the face, m.
    pub thickness: f32,
    /// Mass, kg.
    pub mass: f32,
    /// How far the scale reaches behind its node, m (closes the corner).
    pub overhang: f32,
}

impl Default for ScaleDef {
    fn default() -> Self {
        ScaleDef {
            length: 1.5,
            thickness: 0.05,
            mass: 0.25,
            overhang: 0.05,
        }
    }
}

/// A triangulated pseudo-soft body.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SoftBodyDef {
    /// Vertex positions, world frame, m.
    pub vertices: Vec<Vec2>,
    /// Triangles (vertex indices); they define which edges are exterior.
    pub triangles: Vec<[usize; 3]>,
    /// Edges with their springs, in joint-creation order. Every triangle side must be listed.
    pub edges: Vec<EdgeDef>,
    /// Node radius, m (0.005 m in the paper).
    pub node_radius: f32,
    /// Node mass, kg (1 kg in the paper).
    pub node_mass: f32,
    /// Skin scales (an edge's `scale_length` overrides their length on that face).
    pub scale: ScaleDef,
    /// Collision group shared by every fixture of the body; must be negative so that the
    /// swimmer's own parts never collide.
    pub collision_group: i16,
}

/// Handles of a built soft body.
#[derive(Clone, Debug, PartialEq)]
pub struct SoftBody {
    /// Node bodies, one per vertex.
    pub nodes: Vec<BodyHandle>,
    /// Spring joints, one per edge, in `SoftBodyDef::edges` order.
    pub springs: Vec<JointHandle>,
    /// Base rest length of each spring, m (its length when built).
    pub base_lengths: Vec<f32>,
    /// Exterior faces with their scales.
    pub faces: Vec<Face>,
}

/// One exterior face: its edge and its two scales.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Face {
    /// Index into `SoftBodyDef::edges`.
    pub edge: usize,
    /// Vertex at the face's first end.
    pub a: usize,
    /// Vertex at the face's second end.
    pub b: usize,
    /// Scale hanging on node `a`.
    pub scale_a: BodyHandle,
    /// Scale hanging on node `b`.
    pub scale_b: BodyHandle,
    /// Joints: revolute at `a`, revolute at `b`, prismatic between the scales.
    pub joints: [JointHandle; 3],
}

impl SoftBodyDef {
    /// Checks indices, positivity and the collision group.
    pub fn validate(&self) -> SwimmerResult<()> {
        let n = self.vertices.len();
        if n < 3 {
            return Err(invalid(
                "SoftBodyDef.vertices",
                n,
                "needs at least 3 vertices",
            ));
        }
        for v in &self.vertices {
            if !v.is_finite() {
                return Err(invalid("SoftBodyDef.vertices", v, "must be finite"));
            }
        }
        for t in &self.triangles {
            if t.iter().any(|&i| i >= n) || t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
                return Err(invalid(
                    "SoftBodyDef.triangles",
                    t,
                    "indices must be distinct and < vertex count",
                ));
            }
        }
        for e in &self.edges {
            if e.a >= n || e.b >= n || e.a == e.b {
                return Err(invalid(
                    "SoftBodyDef.edges",
                    (e.a, e.b),
                    "indices must be distinct and < vertex count",
                ));
            }
            if !(e.spring.frequency_hz.is_finite() && e.spring.frequency_hz >= 0.0) {
                return Err(invalid(
                    "EdgeSpring.frequency_hz",
                    e.spring.frequency_hz,
                    "must be finite and >= 0",
                ));
            }
            if !(e.spring.damping_ratio.is_finite() && e.spring.damping_ratio >= 0.0) {
                return Err(invalid(
                    "EdgeSpring.damping_ratio",
                    e.spring.damping_ratio,
                    "must be finite and >= 0",
                ));
            }
            if e.spring.max_force.is_nan() || e.spring.max_force <= 0.0 {
                return Err(invalid(
                    "EdgeSpring.max_force",
                    e.spring.max_force,
                    "must be > 0 (infinite for no limit)",
                ));
            }
        }
        for (i, e) in self.edges.iter().enumerate() {
            if let Some(l) = e.scale_length {
                if !(l.is_finite() && l > 0.0 && l > self.scale.overhang) {
                    return Err(invalid(
                        "SoftBodyDef.edges.scale_length",
                        (i, l),
                        "must be finite and longer than the scale overhang",
                    ));
                }
            }
        }
        for t in &self.triangles {
            for k in 0..3 {
                if self.edge_index(t[k], t[(k + 1) % 3]).is_none() {
                    return Err(invalid(
                        "SoftBodyDef.edges",
                        (t[k], t[(k + 1) % 3]),
                        "triangle side has no edge",
                    ));
                }
            }
        }
        positive("SoftBodyDef.node_radius", self.node_radius)?;
        positive("SoftBodyDef.node_mass", self.node_mass)?;
        positive("ScaleDef.length", self.scale.length)?;
        positive("ScaleDef.thickness", self.scale.thickness)?;
        positive("ScaleDef.mass", self.scale.mass)?;
        if !(self.scale.overhang.is_finite()
            && self.scale.overhang >= 0.0
            && self.scale.overhang < self.scale.length)
        {
            return Err(invalid(
                "ScaleDef.overhang",
                self.scale.overhang,
                "must be in [0, length)",
            ));
        }
        if self.collision_group >= 0 {
            return Err(invalid(
                "SoftBodyDef.collision_group",
                self.collision_group,
                "must be negative so the swimmer's parts never collide",
            ));
        }
        self.validate_geometry()
    }

    /// The shape checks: every triangle counter-clockwise with a real area, every edge a side of
    /// one or two triangles and listed once, the structure connected, the exterior boundary one
    /// simple polygon, nodes apart by at least two radii, and scales that fit their faces (each
    /// reaches less than the face's length, the pair together more, so they overlap and slide).
    fn validate_geometry(&self) -> SwimmerResult<()> {
        let v = &self.vertices;
        if self.triangles.is_empty() {
            return Err(invalid(
                "SoftBodyDef.triangles",
                0,
                "needs at least one triangle",
            ));
        }
        // The body's size, measured from its first vertex: the body may sit anywhere in the
        // world, and its triangles' areas do not grow with the distance from the origin.
        let first = v.first().copied().unwrap_or_default();
        let extent = v
            .iter()
            .fold(0.0f32, |m, p| m.max((*p - first).abs().max_element()))
            .max(1e-3);
        for (i, t) in self.triangles.iter().enumerate() {
            let (a, b, c) = (v[t[0]], v[t[1]], v[t[2]]);
            let twice_area = (b - a).perp_dot(c - a);
            // Relative to the body's size: below this the triangle is a sliver no spring holds.
            let min_area = 1e-6 * extent * extent;
            if twice_area.abs() <= min_area {
                return Err(invalid(
                    "SoftBodyDef.triangles",
                    i,
                    "is degenerate (no area)",
                ));
            }
            if twice_area < 0.0 {
                return Err(invalid(
                    "SoftBodyDef.triangles",
                    i,
                    "is inverted (vertices must run counter-clockwise)",
                ));
            }
        }
        for (i, e) in self.edges.iter().enumerate() {
            if self.edges[..i]
                .iter()
                .any(|f| (f.a, f.b) == (e.a, e.b) || (f.a, f.b) == (e.b, e.a))
            {
                return Err(invalid("SoftBodyDef.edges", i, "repeats an earlier edge"));
            }
            let owners = self.owners(e.a, e.b);
            if owners == 0 {
                return Err(invalid(
                    "SoftBodyDef.edges",
                    i,
                    "is not a side of any triangle",
                ));
            }
            if owners > 2 {
                return Err(invalid(
                    "SoftBodyDef.edges",
                    i,
                    "is a side of more than two triangles",
                ));
            }
            if owners == 2 && e.scale_length.is_some() {
                return Err(invalid(
                    "SoftBodyDef.edges.scale_length",
                    i,
                    "is only for exterior edges (an interior edge has no scales)",
                ));
            }
        }
        // Connected: a flood fill over the edges reaches every vertex.
        let n = v.len();
        let mut seen = vec![false; n];
        let mut stack = vec![0usize];
        seen[0] = true;
        while let Some(k) = stack.pop() {
            for e in &self.edges {
                for (x, y) in [(e.a, e.b), (e.b, e.a)] {
                    if x == k && !seen[y] {
                        seen[y] = true;
                        stack.push(y);
                    }
                }
            }
        }
        if let Some(lost) = seen.iter().position(|s| !s) {
            return Err(invalid(
                "SoftBodyDef.vertices",
                lost,
                "is not connected to vertex 0 by edges",
            ));
        }
        for i in 0..n {
            for j in i + 1..n {
                if v[i].distance(v[j]) < 2.0 * self.node_radius {
                    return Err(invalid(
                        "SoftBodyDef.vertices",
                        (i, j),
                        "are closer than two node radii",
                    ));
                }
            }
        }
        self.validate_boundary()?;
        for (ei, _) in self.exterior_edges() {
            let e = self.edges[ei];
            let len = v[e.a].distance(v[e.b]);
            if !self.scales_fit(ei, len) {
                return Err(invalid(
                    "SoftBodyDef.edges",
                    (ei, (e.a, e.b), len, self.edge_scale(ei).length),
                    "exterior edge (index, vertices, length, scale length) does not fit its scales: need scale length - overhang < edge length < 2 (scale length - overhang)",
                ));
            }
        }
        Ok(())
    }

    /// The scales of exterior edge `ei` (< `edges.len()`): the body's, with the edge's own
    /// length if it has one.
    pub fn edge_scale(&self, ei: usize) -> ScaleDef {
        ScaleDef {
            length: self.edges[ei].scale_length.unwrap_or(self.scale.length),
            ..self.scale
        }
    }

    /// Whether exterior edge `ei` (< `edges.len()`) at length `len` (m) fits its scales: each
    /// reaches less than the edge (else it pokes past the far node), the pair together more (so
    /// they overlap and slide).
    pub fn scales_fit(&self, ei: usize, len: f32) -> bool {
        let s = self.edge_scale(ei);
        let reach = s.length - s.overhang;
        reach < len && 2.0 * reach > len
    }

    /// Whether edge `i` (< `edges.len()`) is exterior (a side of exactly one triangle).
    pub fn is_exterior(&self, i: usize) -> bool {
        self.owners(self.edges[i].a, self.edges[i].b) == 1
    }

    fn owners(&self, a: usize, b: usize) -> usize {
        self.triangles
            .iter()
            .filter(|t| t.contains(&a) && t.contains(&b))
            .count()
    }

    /// The exterior edges must form one closed loop through distinct vertices whose sides do not
    /// cross.
    fn validate_boundary(&self) -> SwimmerResult<()> {
        let ext: Vec<(usize, usize)> = self
            .exterior_edges()
            .iter()
            .map(|&(i, _)| (self.edges[i].a, self.edges[i].b))
            .collect();
        let mut degree = vec![0usize; self.vertices.len()];
        for &(a, b) in &ext {
            degree[a] += 1;
            degree[b] += 1;
        }
        if let Some(k) = degree.iter().position(|&d| d != 0 && d != 2) {
            return Err(invalid(
                "SoftBodyDef.vertices",
                k,
                "is pinched: the exterior boundary passes through it more than once",
            ));
        }
        // Walk the loop from the first exterior edge; it must use every exterior edge.
        let (start, mut at) = ext[0];
        let mut prev = start;
        let mut walked = 1;
        while at != start {
            let next = ext
                .iter()
                .find_map(|&(a, b)| {
                    if a == at && b != prev {
                        Some(b)
                    } else if b == at && a != prev {
                        Some(a)
                    } else {
                        None
                    }
                })
                .expect("every boundary vertex has degree 2");
            prev = at;
            at = next;
            walked += 1;
        }
        if walked != ext.len() {
            return Err(invalid(
                "SoftBodyDef.edges",
                ext.len(),
                "exterior edges form more than one loop (the body has a hole or is in pieces)",
            ));
        }
        let p = &self.vertices;
        for (i, &(a, b)) in ext.iter().enumerate() {
            for &(c, d) in &ext[i + 1..] {
                if a == c || a == d || b == c || b == d {
                    continue;
                }
                if segments_cross(p[a], p[b], p[c], p[d]) {
                    return Err(invalid(
                        "SoftBodyDef.edges",
                        ((a, b), (c, d)),
                        "exterior edges cross: the boundary is not a simple polygon",
                    ));
                }
            }
        }
        Ok(())
    }

    fn edge_index(&self, a: usize, b: usize) -> Option<usize> {
        self.edges
            .iter()
            .position(|e| (e.a == a && e.b == b) || (e.a == b && e.b == a))
    }

    /// Exterior edges (sides of exactly one triangle) in `edges` order, each with the vertex of
    /// its triangle that is not on it (to orient the outward normal).
    fn exterior_edges(&self) -> Vec<(usize, usize)> {
        let mut out = Vec::new();
        for (i, e) in self.edges.iter().enumerate() {
            let owners: Vec<&[usize; 3]> = self
                .triangles
                .iter()
                .filter(|t| t.contains(&e.a) && t.contains(&e.b))
                .collect();
            if owners.len() == 1 {
                let apex = *owners[0].iter().find(|&&v| v != e.a && v != e.b).unwrap();
                out.push((i, apex));
            }
        }
        out
    }

    /// Builds the body in `world`. Order (it matters to Box2D's order-dependent solver):
    /// nodes; then the two scales of each exterior face (at `a`, then at `b`); then the spring
    /// joints in `edges` order; then per face the revolute at `a`, the revolute at `b` and the
    /// prismatic.
    pub fn build(&self, world: &mut World) -> SwimmerResult<SoftBody> {
        self.validate()?;
        let filter = Filter {
            group_index: self.collision_group,
            ..Filter::default()
        };
        let node_shape = Shape::Circle(CircleShape::new(Vec2::ZERO, self.node_radius)?);
        let node_density =
            self.node_mass / (std::f32::consts::PI * self.node_radius * self.node_radius);
        let mut nodes = Vec::with_capacity(self.vertices.len());
        for &p in &self.vertices {
            let body = world.create_body(&BodyDef {
                body_type: BodyType::Dynamic,
                position: p,
                allow_sleep: false,
                ..BodyDef::default()
            })?;
            world.create_fixture(body, &fixture(node_shape, node_density, filter))?;
            nodes.push(body);
        }

        let exterior = self.exterior_edges();
        let mut scale_pairs = Vec::with_capacity(exterior.len());
        for &(ei, _) in &exterior {
            // Each scale keeps the body's mass whatever its length, so sizing the scales to
            // their faces leaves the body's mass as it was.
            let s = self.edge_scale(ei);
            let scale_shape = Shape::Polygon(PolygonShape::new_oriented_box(
                0.5 * s.length,
                0.5 * s.thickness,
                Vec2::new(0.5 * s.length - s.overhang, 0.0),
                0.0,
            )?);
            let scale_density = s.mass / (s.length * s.thickness);
            let e = self.edges[ei];
            let (pa, pb) = (self.vertices[e.a], self.vertices[e.b]);
            let angle_ab = (pb - pa).y.atan2((pb - pa).x);
            let mut make = |at: Vec2, angle: f32| -> SwimmerResult<BodyHandle> {
                let body = world.create_body(&BodyDef {
                    body_type: BodyType::Dynamic,
                    position: at,
                    angle,
                    allow_sleep: false,
                    ..BodyDef::default()
                })?;
                world.create_fixture(body, &fixture(scale_shape, scale_density, filter))?;
                Ok(body)
            };
            let scale_a = make(pa, angle_ab)?;
            let scale_b = make(pb, angle_ab + std::f32::consts::PI)?;
            scale_pairs.push((scale_a, scale_b));
        }

        let mut springs = Vec::with_capacity(self.edges.len());
        let mut base_lengths = Vec::with_capacity(self.edges.len());
        for e in &self.edges {
            let length = self.vertices[e.a].distance(self.vertices[e.b]);
            springs.push(world.create_joint(&JointDef::Distance(DistanceJointDef {
                body_a: nodes[e.a],
                body_b: nodes[e.b],
                local_anchor_a: Vec2::ZERO,
                local_anchor_b: Vec2::ZERO,
                length,
                frequency_hz: e.spring.frequency_hz,
                damping_ratio: e.spring.damping_ratio,
                max_force: e.spring.max_force,
                collide_connected: false,
            }))?);
            base_lengths.push(length);
        }

        let mut faces = Vec::with_capacity(exterior.len());
        for (&(ei, _), &(scale_a, scale_b)) in exterior.iter().zip(&scale_pairs) {
            let e = self.edges[ei];
            let (pa, pb) = (self.vertices[e.a], self.vertices[e.b]);
            let angle_ab = (pb - pa).y.atan2((pb - pa).x);
            let rev_a = world.create_joint(&JointDef::Revolute(revolute_at_body_origins(
                world, nodes[e.a], scale_a,
            )))?;
            let rev_b = world.create_joint(&JointDef::Revolute(revolute_at_body_origins(
                world, nodes[e.b], scale_b,
            )))?;
            // Prismatic: anchor at the face midpoint, axis along the face, in scale A's frame
            // (scale A's x axis is the face direction, so the local axis is +x).
            let mid = 0.5 * (pa + pb);
            let xf_a = world.body(scale_a).transform();
            let xf_b = world.body(scale_b).transform();
            let prismatic = world.create_joint(&JointDef::Prismatic(PrismaticJointDef {
                local_anchor_a: xf_a.apply_inv(mid),
                local_anchor_b: xf_b.apply_inv(mid),
                local_axis_a: Vec2::X,
                reference_angle: (angle_ab + std::f32::consts::PI) - angle_ab,
                ..PrismaticJointDef::new(scale_a, scale_b)
            }))?;
            faces.push(Face {
                edge: ei,
                a: e.a,
                b: e.b,
                scale_a,
                scale_b,
                joints: [rev_a, rev_b, prismatic],
            });
        }
        Ok(SoftBody {
            nodes,
            springs,
            base_lengths,
            faces,
        })
    }
}

fn fixture(shape: Shape, density: f32, filter: Filter) -> FixtureDef {
    FixtureDef {
        density,
        filter,
        ..FixtureDef::new(shape)
    }
}

/// Whether segments `ab` and `cd` (sharing no endpoint) intersect, touching included.
fn segments_cross(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> bool {
    let side = |p: Vec2, q: Vec2, r: Vec2| (q - p).perp_dot(r - p);
    let (d1, d2) = (side(a, b, c), side(a, b, d));
    let (d3, d4) = (side(c, d, a), side(c, d, b));
    d1 * d2 <= 0.0 && d3 * d4 <= 0.0 && {
        // Collinear segments: cross only if their boxes overlap.
        let (lo1, hi1) = (a.min(b), a.max(b));
        let (lo2, hi2) = (c.min(d), c.max(d));
        lo1.x <= hi2.x && lo2.x <= hi1.x && lo1.y <= hi2.y && lo2.y <= hi1.y
    }
}

fn positive(field: &'static str, v: f32) -> SwimmerResult<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, v, "must be finite and > 0"))
    }
}

/// A revolute joint pinning `body` to `node` at the node's origin (no limits, no motor).
fn revolute_at_body_origins(world: &World, node: BodyHandle, body: BodyHandle) -> RevoluteJointDef {
    let xf_node = world.body(node).transform();
    let xf_body = world.body(body).transform();
    RevoluteJointDef {
        local_anchor_a: Vec2::ZERO,
        local_anchor_b: xf_body.apply_inv(xf_node.p),
        reference_angle: world.body(body).angle() - world.body(node).angle(),
        ..RevoluteJointDef::new(node, body)
    }
}

impl SoftBody {
    /// Current length of edge `i`, m (distance between its node centres).
    pub fn side_length(&self, world: &World, def: &SoftBodyDef, i: usize) -> f32 {
        let e = def.edges[i];
        world
            .body(self.nodes[e.a])
            .position()
            .distance(world.body(self.nodes[e.b]).position())
    }

    /// Sets the rest length of spring `i`, m.
    pub fn set_rest_length(&self, world: &mut World, i: usize, length: f32) -> SwimmerResult<()> {
        let joint = world.joint_mut(self.springs[i]);
        let spring = joint
            .as_distance_mut()
            .ok_or_else(|| invalid("SoftBody.springs", i, "is not a distance joint"))?;
        spring.set_length(length)?;
        Ok(())
    }

    /// Every body of the soft body: nodes then scales.
    pub fn bodies(&self) -> impl Iterator<Item = BodyHandle> + '_ {
        self.nodes
            .iter()
            .copied()
            .chain(self.faces.iter().flat_map(|f| [f.scale_a, f.scale_b]))
    }

    /// Centroid of the nodes, m.
    pub fn centroid(&self, world: &World) -> Vec2 {
        let sum: Vec2 = self.nodes.iter().map(|&n| world.body(n).position()).sum();
        sum / self.nodes.len() as f32
    }
}
