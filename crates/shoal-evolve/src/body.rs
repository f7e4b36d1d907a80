//! Morphology genes: vertex positions in a bounding box, triangulated (Delaunay, with the
//! `spade` crate), and per vertex pair an actuation gene and a spring gene.
//!
//! Genes, in order: `x[i]`, `y[i]` for every vertex (body frame, m, inside the box); then for
//! every vertex pair `i < j` in order, `actuation[i-j]` in [0, 1] (the edge is actuated when its
//! gene exceeds 0.5) and `spring_hz[i-j]`. A pair's genes are used only when the triangulation
//! makes it an edge, so every genome has the same length whatever body it gives.
//!
//! **Repair or failure.** Decoding repairs what has one right answer: the body is moved so that
//! its node centroid is the origin; the front vertex is the one furthest along +x; each exterior
//! edge's scales are sized to that edge (its own `scale_length`, see [`fit_reach`]), so any
//! triangulated body gets scales that fit, however unequal its exterior edges. Everything else
//! is scored as failed, never repaired: coincident or too close vertices, all vertices on a
//! line, degenerate triangles.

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

    /// The body of the next genes of `r` (clipped already), or why it is not a body. `stroke`
    /// is the largest amplitude of an actuated edge as a fraction of its length (0 if unknown):
    /// the scales of actuated exterior edges are sized to fit over that stroke.
    pub(crate) fn decode(&self, r: &mut Reader, stroke: f32) -> EvolveResult<SoftSwimmerDef> {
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
                    scale_length: None,
                });
            }
        }
        // Exterior edges belong to one triangle; each gets scales sized to itself.
        let exterior: Vec<usize> = (0..edges.len())
            .filter(|&k| {
                let e = &edges[k];
                triangles
                    .iter()
                    .filter(|t| t.contains(&e.a) && t.contains(&e.b))
                    .count()
                    == 1
            })
            .collect();
        let length = |e: &SoftEdge| vertices[e.a].distance(vertices[e.b]);
        let shortest = exterior
            .iter()
            .map(|&k| length(&edges[k]))
            .fold(f32::INFINITY, f32::min);
        // Closes the corners; a tenth of the shortest edge keeps it from dominating small faces.
        let overhang = 0.05f32.min(0.1 * shortest);
        let mut longest_scale = 0.0f32;
        for &k in &exterior {
            let f = if edges[k].actuated { stroke } else { 0.0 };
            let scale = fit_reach(length(&edges[k]), f) + overhang;
            edges[k].scale_length = Some(scale);
            longest_scale = longest_scale.max(scale);
        }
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
            // Every exterior edge names its own scale length; the body's is the longest, so the
            // definition reads sensibly on its own.
            scale: ScaleDef {
                length: longest_scale,
                thickness: self.scale_thickness,
                mass: self.scale_mass,
                overhang,
            },
            collision_group: -1,
        };
        // What the checks above do not catch (nodes closer than two radii, slivers) is the
        // genome's failure too, named as such.
        def.placed(Vec2::ZERO, 0.0)
            .validate()
            .map_err(|e| invalid("genome.body", e.to_string(), "is not a valid soft body"))?;
        Ok(def)
    }
}

/// The reach (scale length minus overhang, m) for an exterior edge of length `length` (m) whose
/// rest length swings by `stroke` × `length` either side: the middle of the range that fits over
/// the whole stroke, `(1 + stroke) length / 2 < reach < (1 - stroke) length`, i.e.
/// `(3 - stroke) length / 4` (0.75 `length` for a passive edge). That range is empty from
/// `stroke` = 1/3 on; the middle then splits the misfit equally between the two ends, and the
/// scales still fit the edge at rest for any `stroke` < 1.
pub fn fit_reach(length: f32, stroke: f32) -> f32 {
    0.25 * (3.0 - stroke.clamp(0.0, 1.0)) * length
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::encoding::{BodyOscillatorEncoding, Encoding};
    use shoal_env::{EnvironmentDef, Simulation, StepSettings, SwimmerSpec};
    use shoal_swimmers::SoftController;

    fn lcg_genome(e: &Encoding, seed: &mut u64) -> Vec<f64> {
        e.genes()
            .iter()
            .map(|b| {
                *seed = seed
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                b.lo + (b.hi - b.lo) * ((*seed >> 11) as f64 / (1u64 << 53) as f64)
            })
            .collect()
    }

    #[test]
    fn random_genomes_give_valid_bodies_or_named_failures_never_panics() {
        for vertices in [5, 4, 8, 12, 16] {
            let e = Encoding::BodyAndOscillators(BodyOscillatorEncoding {
                body: BodyEncoding {
                    vertices,
                    ..BodyEncoding::default()
                },
                ..BodyOscillatorEncoding::default()
            });
            e.validate().unwrap();
            let mut seed = 11u64;
            let mut ok = 0;
            for k in 0..500 {
                match e.decode(&lcg_genome(&e, &mut seed)) {
                    Ok(spec) => {
                        check_scales_fit_the_stroke(&spec, vertices);
                        // Some of them run: tiny scales on short edges must not upset the solver.
                        if vertices == 5 && k % 25 == 0 {
                            let env = EnvironmentDef::NoFluid.build().unwrap();
                            let s = StepSettings::default();
                            let mut sim =
                                Simulation::new(&spec, Vec2::ZERO, 0.0, env, Vec2::ZERO, s)
                                    .unwrap();
                            sim.run(200).unwrap();
                            assert!(sim.pose().center.is_finite(), "genome {k}");
                        }
                        ok += 1;
                    }
                    Err(err) => assert!(err.to_string().contains("genome.body"), "{err}"),
                }
            }
            println!("{vertices} vertices: {ok} of 500 genomes give a valid body");
            // Measured on these genomes: 500 valid at 5 vertices (115 when one scale size had to
            // fit every exterior edge), 499, 499, 499, 497 at 4, 8, 12, 16. What still fails is
            // genuine — two vertices within two node radii, which uniform points in the box give
            // about once in 500 genomes — so the floor sits a little below the measurements.
            assert!(ok >= 490, "{vertices} vertices: only {ok} of 500 valid");
        }
    }

    /// The decoded swimmer is valid, and every exterior edge's scales fit it over its whole
    /// stroke (the rest length swings by the amplitude either side of the built length).
    fn check_scales_fit_the_stroke(spec: &SwimmerSpec, vertices: usize) {
        let SwimmerSpec::SoftBody { body, controller } = spec else {
            unreachable!("bodies decode to soft bodies")
        };
        body.validate(controller).unwrap();
        assert_eq!(body.vertices.len(), vertices);
        let SoftController::Oscillators(o) = controller else {
            unreachable!("bodies decode with oscillators")
        };
        let placed = body.placed(Vec2::ZERO, 0.0);
        let mut drives = o.edges.iter();
        for (i, edge) in body.edges.iter().enumerate() {
            let amplitude = if edge.actuated {
                drives.next().unwrap().amplitude
            } else {
                0.0
            };
            if placed.is_exterior(i) {
                let l = body.vertices[edge.a].distance(body.vertices[edge.b]);
                for len in [l - amplitude, l, l + amplitude] {
                    assert!(placed.scales_fit(i, len), "edge {i} at {len} m");
                }
            }
        }
    }

    /// A 4-vertex genome at `corners` (m), all pairs passive at 50 Hz.
    fn quad_genome(corners: [(f32, f32); 4]) -> (BodyEncoding, Vec<f32>) {
        let e = BodyEncoding {
            vertices: 4,
            ..BodyEncoding::default()
        };
        let mut g: Vec<f32> = corners.iter().flat_map(|&(x, y)| [x, y]).collect();
        for _ in e.pairs() {
            g.extend([0.0, 50.0]);
        }
        (e, g)
    }

    #[test]
    fn real_failures_are_still_named_failures() {
        let cases = [
            (
                [(0.0, 0.0), (1.0, 0.0), (1.0, 0.0), (0.0, 1.0)],
                "coincident",
            ),
            (
                [(0.0, 0.0), (0.5, 0.0), (1.0, 0.0), (1.5, 0.0)],
                "on a line",
            ),
            (
                [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (1.003, 1.0)],
                "closer than two node radii",
            ),
        ];
        for (corners, want) in cases {
            let (e, g) = quad_genome(corners);
            let err = e.decode(&mut Reader(&g), 0.0).unwrap_err().to_string();
            assert!(
                err.contains("genome.body") && err.contains(want),
                "{want}: {err}"
            );
        }
    }

    #[test]
    fn a_body_with_very_unequal_exterior_edges_gets_scales_and_runs() {
        // A 2 m x 0.5 m rectangle: exterior edges of 2 m and 0.5 m, which no one scale size
        // fits (it would need reach < 0.5 m and 2 reach > 2 m).
        let (e, mut g) = quad_genome([(-1.0, -0.25), (1.0, -0.25), (1.0, 0.25), (-1.0, 0.25)]);
        // Actuate the two long sides (pairs 0-1 and 2-3).
        for (p, (i, j)) in e.pairs().into_iter().enumerate() {
            if (i, j) == (0, 1) || (i, j) == (2, 3) {
                g[8 + 2 * p] = 1.0;
            }
        }
        let body = e.decode(&mut Reader(&g), 0.3).unwrap();
        let placed = body.placed(Vec2::ZERO, 0.0);
        for (i, edge) in body.edges.iter().enumerate() {
            let l = body.vertices[edge.a].distance(body.vertices[edge.b]);
            let want = fit_reach(l, if edge.actuated { 0.3 } else { 0.0 }) + body.scale.overhang;
            if placed.is_exterior(i) {
                assert_eq!(edge.scale_length, Some(want), "edge {i}");
            } else {
                assert_eq!(edge.scale_length, None, "interior edge {i}");
            }
        }
        // Strokes of 0.3 of the long sides' length, 200 steps in each environment.
        let controller = SoftController::Oscillators(shoal_swimmers::Oscillators {
            rhythm: shoal_swimmers::Rhythm::default(),
            edges: vec![
                shoal_swimmers::EdgeDrive {
                    amplitude: 0.6,
                    phase: 0.0,
                };
                body.actuated_count()
            ],
        });
        let spec = SwimmerSpec::SoftBody { body, controller };
        for env in [EnvironmentDef::NoFluid, EnvironmentDef::reduced_default()] {
            let mut sim = Simulation::new(
                &spec,
                Vec2::ZERO,
                0.0,
                env.build().unwrap(),
                Vec2::new(5.0, 0.0),
                StepSettings::default(),
            )
            .unwrap();
            sim.run(200).unwrap();
            assert!(sim.pose().center.is_finite() && sim.pose().heading.is_finite());
        }
    }

    #[test]
    fn fit_reach_fits_the_whole_stroke_below_a_third() {
        for stroke in [0.0f32, 0.1, 0.3, 0.33] {
            let r = fit_reach(1.0, stroke);
            assert!(
                r < 1.0 - stroke && 2.0 * r > 1.0 + stroke,
                "stroke {stroke}"
            );
        }
        // From a third on no reach fits both ends; the edge at rest still fits.
        let r = fit_reach(1.0, 0.5);
        assert!(r < 1.0 && 2.0 * r > 1.0);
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
        let def = e.decode(&mut Reader(&g), 0.0).unwrap();
        assert_eq!(def.triangles.len(), 2);
        assert_eq!(def.edges.len(), 5);
        assert!(def.vertices.iter().copied().sum::<Vec2>().length() < 1e-6);
        assert!(def
            .edges
            .iter()
            .all(|e| e.actuated && e.frequency_hz == 50.0));
    }
}
