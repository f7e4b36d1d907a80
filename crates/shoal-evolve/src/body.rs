//! Morphology genes: vertex positions in a bounding box, triangulated (Delaunay, with the
//! `spade` crate), and per vertex pair an actuation gene and a spring gene.
//!
//! Genes, in order: `x[i]`, `y[i]` for every vertex (body frame, m, inside the box); then for
//! every vertex pair `i < j` in order, `actuation[i-j]` in [0, 1] (the edge is actuated when its
//! gene exceeds 0.5) and `spring_hz[i-j]`. A pair's genes are used only when the triangulation
//! makes it an edge, so every genome has the same length whatever body it gives.
//!
//! **Repair or failure.** Decoding repairs what has one right answer: the body is moved so that
//! its node centroid is the origin; the front vertex is the one furthest along +x; the scales
//! are sized to fit the exterior edges (reach halfway between half the longest exterior edge
//! and the shortest). Everything else is scored as failed, never repaired: coincident or too
//! close vertices, all vertices on a line, degenerate triangles, or exterior edges so unequal
//! (the longest more than twice the shortest) that no one scale size fits them.

use crate::encoding::{gene, Gene, Reader};
use crate::error::{invalid, EvolveResult};
use glam::Vec2;
use serde::{Deserialize, Serialize};
use shoal_swimmers::soft_body::ScaleDef;
use shoal_swimmers::{SoftEdge, SoftSwimmerDef};
use spade::{DelaunayTriangulation, Point2, Triangulation};

/// Morphology genes for a body of `vertices` nodes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BodyEncoding {
    /// Number of vertices (3 to 16).
    pub vertices: usize,
    /// Half-width and half-height of the box the vertices lie in, m.
    pub half_extent: Vec2,
    /// Bounds of each edge's spring frequency, Hz.
    pub spring_hz: (f32, f32),
    /// Damping ratio of every spring.
    pub damping_ratio: f32,
    /// Node radius, m.
    pub node_radius: f32,
    /// Node mass, kg.
    pub node_mass: f32,
    /// Scale thickness, m.
    pub scale_thickness: f32,
    /// Scale mass, kg.
    pub scale_mass: f32,
    /// Vertices carrying sensors (none by default).
    pub sensors: Vec<usize>,
}

impl Default for BodyEncoding {
    fn default() -> Self {
        BodyEncoding {
            vertices: 5,
            half_extent: Vec2::new(1.5, 1.5),
            spring_hz: (5.0, 100.0),
            damping_ratio: 1.0,
            node_radius: 0.005,
            node_mass: 1.0,
            scale_thickness: 0.05,
            scale_mass: 0.25,
            sensors: vec![],
        }
    }
}

impl BodyEncoding {
    /// Vertex pairs `i < j`, in gene order.
    pub fn pairs(&self) -> Vec<(usize, usize)> {
        let n = self.vertices;
        (0..n)
            .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
            .collect()
    }

    /// The genes, in genome order.
    pub fn genes(&self) -> Vec<Gene> {
        let h = self.half_extent;
        let mut g = Vec::new();
        for i in 0..self.vertices {
            g.push(gene(format!("x[{i}]"), (-h.x, h.x)));
            g.push(gene(format!("y[{i}]"), (-h.y, h.y)));
        }
        for (i, j) in self.pairs() {
            g.push(gene(format!("actuation[{i}-{j}]"), (0.0, 1.0)));
            g.push(gene(format!("spring_hz[{i}-{j}]"), self.spring_hz));
        }
        g
    }

    /// Checks the encoding's own fields.
    pub fn validate(&self) -> EvolveResult<()> {
        if !(3..=16).contains(&self.vertices) {
            return Err(invalid(
                "encoding.body.vertices",
                self.vertices,
                "must be in 3..=16",
            ));
        }
        if !(self.half_extent.is_finite() && self.half_extent.min_element() > 0.0) {
            return Err(invalid(
                "encoding.body.half_extent",
                self.half_extent,
                "must be finite and > 0",
            ));
        }
        if self.spring_hz.0.is_nan() || self.spring_hz.0 <= 0.0 {
            return Err(invalid(
                "encoding.body.spring_hz",
                self.spring_hz,
                "must be > 0",
            ));
        }
        if let Some(&s) = self.sensors.iter().find(|&&s| s >= self.vertices) {
            return Err(invalid("encoding.body.sensors", s, "must be < vertices"));
        }
        Ok(())
    }

    /// The body of the next genes of `r` (clipped already), or why it is not a body.
    pub(crate) fn decode(&self, r: &mut Reader) -> EvolveResult<SoftSwimmerDef> {
        let n = self.vertices;
        let raw: Vec<Vec2> = (0..n).map(|_| Vec2::new(r.next(), r.next())).collect();
        let genes: Vec<(f32, f32)> = self.pairs().iter().map(|_| (r.next(), r.next())).collect();
        let points: Vec<Point2<f64>> = raw
            .iter()
            .map(|p| Point2::new(p.x as f64, p.y as f64))
            .collect();
        let dt = DelaunayTriangulation::<Point2<f64>>::bulk_load_stable(points)
            .map_err(|e| invalid("genome.body", format!("{e:?}"), "cannot be triangulated"))?;
        if dt.num_vertices() < n {
            return Err(invalid("genome.body", n, "has coincident vertices"));
        }
        let mut triangles: Vec<[usize; 3]> = dt
            .inner_faces()
            .map(|f| f.vertices().map(|v| v.fix().index()))
            .collect();
        if triangles.is_empty() {
            return Err(invalid("genome.body", n, "has all its vertices on a line"));
        }
        triangles.sort_unstable();
        let centroid = raw.iter().copied().sum::<Vec2>() / n as f32;
        let vertices: Vec<Vec2> = raw.iter().map(|&p| p - centroid).collect();
        let pairs = self.pairs();
        let mut edges = Vec::new();
        for (p, &(i, j)) in pairs.iter().enumerate() {
            if triangles.iter().any(|t| t.contains(&i) && t.contains(&j)) {
                edges.push(SoftEdge {
                    a: i,
                    b: j,
                    frequency_hz: genes[p].1,
                    damping_ratio: self.damping_ratio,
                    actuated: genes[p].0 > 0.5,
                    rest_length: None,
                });
            }
        }
        // Exterior edges belong to one triangle; size the scales between half the longest and
        // the shortest (docs above).
        let exterior: Vec<f32> = edges
            .iter()
            .filter(|e| {
                triangles
                    .iter()
                    .filter(|t| t.contains(&e.a) && t.contains(&e.b))
                    .count()
                    == 1
            })
            .map(|e| vertices[e.a].distance(vertices[e.b]))
            .collect();
        let shortest = exterior.iter().copied().fold(f32::INFINITY, f32::min);
        let longest = exterior.iter().copied().fold(0.0f32, f32::max);
        if longest >= 2.0 * shortest {
            return Err(invalid(
                "genome.body",
                (shortest, longest),
                "exterior edges too unequal for one scale size (longest must be < 2 x shortest)",
            ));
        }
        let overhang = 0.05f32.min(0.1 * shortest);
        let reach = 0.5 * (0.5 * longest + shortest);
        let front = (0..n)
            .max_by(|&a, &b| vertices[a].x.total_cmp(&vertices[b].x))
            .unwrap_or(0);
        let def = SoftSwimmerDef {
            vertices,
            triangles,
            edges,
            sensors: self.sensors.clone(),
            front,
            node_radius: self.node_radius,
            node_mass: self.node_mass,
            scale: ScaleDef {
                length: reach + overhang,
                thickness: self.scale_thickness,
                mass: self.scale_mass,
                overhang,
            },
            collision_group: -1,
        };
        def.placed(Vec2::ZERO, 0.0).validate()?;
        Ok(def)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::encoding::{BodyOscillatorEncoding, Encoding};

    #[test]
    fn random_genomes_give_valid_bodies_or_named_failures_never_panics() {
        let e = Encoding::BodyAndOscillators(BodyOscillatorEncoding::default());
        e.validate().unwrap();
        let genes = e.genes();
        let mut seed = 11u64;
        let (mut ok, mut failed) = (0, 0);
        for _ in 0..500 {
            let g: Vec<f64> = genes
                .iter()
                .map(|b| {
                    seed = seed
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    b.lo + (b.hi - b.lo) * ((seed >> 11) as f64 / (1u64 << 53) as f64)
                })
                .collect();
            match e.decode(&g) {
                Ok(shoal_env::SwimmerSpec::SoftBody { body, controller }) => {
                    body.validate(&controller).unwrap();
                    assert!(body.vertices.len() == 5);
                    ok += 1;
                }
                Ok(_) => unreachable!("bodies decode to soft bodies"),
                Err(err) => {
                    assert!(err.to_string().contains("genome.body"), "{err}");
                    failed += 1;
                }
            }
        }
        // Random points in a box often give a hull with a short side: both outcomes occur.
        assert!(ok > 0 && failed > 0, "ok {ok}, failed {failed}");
    }

    #[test]
    fn a_square_decodes_to_two_triangles_centred() {
        let e = BodyEncoding {
            vertices: 4,
            ..BodyEncoding::default()
        };
        let mut g = vec![0.0f32, 0.0, 2.0, 0.0, 2.0, 1.6, 0.0, 1.6];
        // All pairs actuated at 50 Hz.
        for _ in e.pairs() {
            g.extend([1.0, 50.0]);
        }
        let def = e.decode(&mut Reader(&g)).unwrap();
        assert_eq!(def.triangles.len(), 2);
        assert_eq!(def.edges.len(), 5);
        assert!(def.vertices.iter().copied().sum::<Vec2>().length() < 1e-6);
        assert!(def
            .edges
            .iter()
            .all(|e| e.actuated && e.frequency_hz == 50.0));
    }
}
