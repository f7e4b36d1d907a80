//! The jet swimmer's genes: its chamber geometry, motor limit and stroke.
//!
//! The apex angle is not a gene of its own: it follows from the long side `L` and the base
//! width `b` as `2 atan(b / (2 sqrt(L² − b²/4)))` ([`JetSwimmerDef::apex_angle`]). Genes are the
//! definition's own fields so that the paper's jet is an exact genome (every one of its values
//! is an f32 that an f64 gene holds exactly).

use crate::encoding::{gene, Gene, Reader};
use crate::error::{invalid, EvolveResult};
use serde::{Deserialize, Serialize};
use shoal_env::SwimmerSpec;
use shoal_swimmers::jet::{JetController, JetStroke, JetSwimmerDef};
use shoal_swimmers::StrokeShape;

/// Genes of the jet swimmer. Each gene is optional (`None`: the field keeps the value of
/// `body` or `controller`); in genome order: `long_side`, `base_width`, `rest_spacing`,
/// `max_motor_torque`, `angular_frequency`, `amplitude_fraction`, `contraction_fraction`
/// (an asymmetric stroke; `None` keeps `controller.shape`), and `chambers` (when
/// `chambers` is set: which chambers stroke, see [`JetEncoding::stroke_of`]). Masses, vertex
/// circles, collision group, start time and PI gains are fixed at `body`'s and `controller`'s.
/// The triangles keep their mass as their size changes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct JetEncoding {
    /// The fixed parts of the body, and the values of the genes left out (the paper's jet).
    pub body: JetSwimmerDef,
    /// The fixed parts of the controller (the paper's).
    pub controller: JetController,
    /// Bounds of each triangle's long side (the arm), m.
    pub long_side: Option<(f32, f32)>,
    /// Bounds of each triangle's base width, m.
    pub base_width: Option<(f32, f32)>,
    /// Bounds of the chambers' rest angle, rad.
    pub rest_spacing: Option<(f32, f32)>,
    /// Bounds of the chamber motors' torque limit, N m.
    pub max_motor_torque: Option<(f32, f32)>,
    /// Bounds of the stroke's angular frequency, rad/s.
    pub frequency: Option<(f32, f32)>,
    /// Bounds of the stroke amplitude as a fraction of the rest spacing (below 1: at 1 a
    /// closing chamber's walls meet).
    pub amplitude_fraction: Option<(f32, f32)>,
    /// Bounds of the asymmetric stroke's contraction fraction (`None`: `controller.shape`).
    pub asymmetry: Option<(f32, f32)>,
    /// Whether which chambers stroke is a gene (else `controller.stroke`).
    pub chambers: bool,
}

/// Bounds of the `chambers` gene: `[0, 1)` both, `[1, 2)` left only, `[2, 3]` right only.
pub const CHAMBERS_BOUNDS: (f32, f32) = (0.0, 3.0);

impl Default for JetEncoding {
    fn default() -> Self {
        JetEncoding {
            body: JetSwimmerDef::default(),
            controller: JetController::default(),
            long_side: Some((2.0, 4.0)),
            base_width: Some((0.1, 0.6)),
            rest_spacing: Some((0.1, 0.5)),
            max_motor_torque: Some((100.0, 1000.0)),
            frequency: Some((15.0, 90.0)),
            amplitude_fraction: Some((0.1, 0.95)),
            asymmetry: Some((0.2, 0.8)),
            chambers: false,
        }
    }
}

impl JetEncoding {
    /// The paper's jet as an encoding whose genes all keep their paper values at the genome
    /// [`JetEncoding::encode`] gives: a sine stroke with both chambers.
    pub fn paper() -> JetEncoding {
        JetEncoding {
            asymmetry: None,
            ..JetEncoding::default()
        }
    }

    /// Which chambers a `chambers` gene drives.
    pub fn stroke_of(gene: f32) -> JetStroke {
        if gene < 1.0 {
            JetStroke::Both
        } else if gene < 2.0 {
            JetStroke::LeftOnly
        } else {
            JetStroke::RightOnly
        }
    }

    fn gene_of(stroke: JetStroke) -> f32 {
        match stroke {
            JetStroke::Both => 0.5,
            JetStroke::LeftOnly => 1.5,
            JetStroke::RightOnly => 2.5,
        }
    }

    pub(crate) fn genes(&self) -> Vec<Gene> {
        let mut g = Vec::new();
        for (name, b) in [
            ("long_side", self.long_side),
            ("base_width", self.base_width),
            ("rest_spacing", self.rest_spacing),
            ("max_motor_torque", self.max_motor_torque),
            ("angular_frequency", self.frequency),
            ("amplitude_fraction", self.amplitude_fraction),
            ("contraction_fraction", self.asymmetry),
        ] {
            if let Some(b) = b {
                g.push(gene(name, b));
            }
        }
        if self.chambers {
            g.push(gene("chambers", CHAMBERS_BOUNDS));
        }
        g
    }

    pub(crate) fn decode(&self, r: &mut Reader) -> SwimmerSpec {
        let (mut body, mut controller) = (self.body, self.controller);
        let mut next = |b: Option<(f32, f32)>, field: &mut f32| {
            if b.is_some() {
                *field = r.next();
            }
        };
        next(self.long_side, &mut body.long_side);
        next(self.base_width, &mut body.base_width);
        next(self.rest_spacing, &mut body.rest_spacing);
        next(self.max_motor_torque, &mut body.max_motor_torque);
        next(self.frequency, &mut controller.angular_frequency);
        next(self.amplitude_fraction, &mut controller.amplitude_fraction);
        let mut contraction_fraction = 0.0;
        next(self.asymmetry, &mut contraction_fraction);
        if self.asymmetry.is_some() {
            controller.shape = StrokeShape::Asymmetric {
                contraction_fraction,
            };
        }
        if self.chambers {
            controller.stroke = JetEncoding::stroke_of(r.next());
        }
        SwimmerSpec::Jet { body, controller }
    }

    /// The genes of a jet whose fixed parts are this encoding's (`None` otherwise). The
    /// `chambers` gene comes back as the middle of its stroke's interval.
    pub(crate) fn encode(&self, body: &JetSwimmerDef, c: &JetController) -> Option<Vec<f64>> {
        let mut g = Vec::new();
        let (mut b, mut k) = (self.body, self.controller);
        let mut take = |bounds: Option<(f32, f32)>, mine: &mut f32, theirs: f32| {
            if bounds.is_some() {
                g.push(theirs as f64);
                *mine = theirs;
            }
        };
        take(self.long_side, &mut b.long_side, body.long_side);
        take(self.base_width, &mut b.base_width, body.base_width);
        take(self.rest_spacing, &mut b.rest_spacing, body.rest_spacing);
        take(
            self.max_motor_torque,
            &mut b.max_motor_torque,
            body.max_motor_torque,
        );
        take(
            self.frequency,
            &mut k.angular_frequency,
            c.angular_frequency,
        );
        take(
            self.amplitude_fraction,
            &mut k.amplitude_fraction,
            c.amplitude_fraction,
        );
        if self.asymmetry.is_some() {
            let StrokeShape::Asymmetric {
                contraction_fraction,
            } = c.shape
            else {
                return None;
            };
            g.push(contraction_fraction as f64);
            k.shape = c.shape;
        }
        if self.chambers {
            g.push(JetEncoding::gene_of(c.stroke) as f64);
            k.stroke = c.stroke;
        }
        (b == *body && k == *c).then_some(g)
    }

    /// Every corner of the bounds box (`2^genes` genomes; at most 256).
    pub fn corners(&self) -> Vec<Vec<f64>> {
        let genes = self.genes();
        (0..1usize << genes.len())
            .map(|mask| {
                genes
                    .iter()
                    .enumerate()
                    .map(|(i, g)| if mask >> i & 1 == 1 { g.hi } else { g.lo })
                    .collect()
            })
            .collect()
    }

    /// Checks that every genome decodes to a valid jet: the stroke's bounds against the
    /// controller's ranges, and the body at every corner of the bounds box (each of the body's
    /// checks is monotone in every gene, so its worst case is a corner). Errors name the gene
    /// bounds and the corner.
    pub(crate) fn validate(&self) -> EvolveResult<()> {
        self.body.validate()?;
        let open_unit = |name: &str, b: Option<(f32, f32)>| match b {
            Some((lo, hi)) if !(lo > 0.0 && hi < 1.0) => Err(invalid(
                format!("encoding.{name}"),
                (lo, hi),
                "bounds must lie inside (0, 1)",
            )),
            _ => Ok(()),
        };
        open_unit("amplitude_fraction", self.amplitude_fraction)?;
        open_unit("asymmetry", self.asymmetry)?;
        if let Some((lo, hi)) = self.frequency {
            // Finite: checked with every gene's bounds first.
            if lo < 0.0 {
                return Err(invalid(
                    "encoding.frequency",
                    (lo, hi),
                    "lower bound must be >= 0 rad/s",
                ));
            }
        }
        let genes = self.genes();
        for corner in self.corners() {
            let clipped: Vec<f32> = corner.iter().map(|&g| g as f32).collect();
            let SwimmerSpec::Jet { body, .. } = self.decode(&mut Reader(&clipped)) else {
                unreachable!("a jet encoding decodes to jets")
            };
            if let Err(e) = body.validate() {
                let at: Vec<String> = genes
                    .iter()
                    .zip(&corner)
                    .filter(|(g, _)| {
                        [
                            "long_side",
                            "base_width",
                            "rest_spacing",
                            "max_motor_torque",
                        ]
                        .contains(&g.name.as_str())
                    })
                    .map(|(g, v)| format!("{} = {v}", g.name))
                    .collect();
                return Err(invalid(
                    "encoding",
                    at.join(", "),
                    format!("bounds give an invalid jet at this corner: {e}"),
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::encoding::Encoding;

    fn full() -> JetEncoding {
        JetEncoding {
            chambers: true,
            ..JetEncoding::default()
        }
    }

    #[test]
    fn the_papers_genes_decode_to_the_papers_jet_exactly() {
        let e = Encoding::Jet(JetEncoding::paper());
        let paper = SwimmerSpec::Jet {
            body: JetSwimmerDef::default(),
            controller: JetController::default(),
        };
        let genes = e
            .encode(&paper)
            .expect("the paper's jet has the paper encoding's form");
        // The paper's values, written out: 3 m arms, 0.3 m base, pi/12 chambers, 500 N m,
        // 45 rad/s, 0.9 of the rest spacing.
        let written = [
            3.0,
            0.3f32 as f64,
            (std::f32::consts::PI / 12.0) as f64,
            500.0,
            45.0,
            0.9f32 as f64,
        ];
        assert_eq!(genes, written);
        assert_eq!(e.decode(&genes).unwrap(), paper);
        // The default encoding differs only by its asymmetric stroke gene.
        let d = Encoding::Jet(JetEncoding::default());
        assert_eq!(
            d.encode(&paper),
            None,
            "a sine stroke has no contraction gene"
        );
    }

    #[test]
    fn round_trips_and_survives_ron() {
        let e = Encoding::Jet(full());
        e.validate().unwrap();
        let genes = e.genes();
        let names: Vec<&str> = genes.iter().map(|g| g.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "long_side",
                "base_width",
                "rest_spacing",
                "max_motor_torque",
                "angular_frequency",
                "amplitude_fraction",
                "contraction_fraction",
                "chambers"
            ]
        );
        let mut seed = 11u64;
        for _ in 0..50 {
            let g: Vec<f64> = genes
                .iter()
                .map(|b| {
                    seed = seed
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    b.lo + (b.hi - b.lo) * ((seed >> 11) as f64 / (1u64 << 53) as f64)
                })
                .collect();
            let spec = e.decode(&g).unwrap();
            let back = e.encode(&spec).expect("invertible");
            // Continuous genes pass through f32 (relative 2^-24 of the bound); the chambers
            // gene comes back as the middle of its interval.
            for ((a, b), gene) in g.iter().zip(&back).zip(&genes).take(7) {
                assert!((a - b).abs() <= 1e-7 * gene.hi.abs(), "{}", gene.name);
            }
            assert_eq!(back[7], g[7].floor().min(2.0) + 0.5);
            assert_eq!(e.decode(&back).unwrap(), spec);
        }
        let text = ron::to_string(&e).unwrap();
        assert_eq!(ron::from_str::<Encoding>(&text).unwrap(), e);
        // The short form of a run file.
        let short: Encoding = ron::from_str("Jet((chambers: true))").unwrap();
        assert_eq!(short, e);
    }

    #[test]
    fn fixed_parts_must_match_to_encode() {
        let e = Encoding::Jet(JetEncoding::paper());
        let body = JetSwimmerDef {
            triangle_mass: 1.0,
            ..JetSwimmerDef::default()
        };
        let other = SwimmerSpec::Jet {
            body,
            controller: JetController::default(),
        };
        assert_eq!(e.encode(&other), None);
        let controller = JetController {
            stroke: JetStroke::LeftOnly,
            ..JetController::default()
        };
        let left = SwimmerSpec::Jet {
            body: JetSwimmerDef::default(),
            controller,
        };
        assert_eq!(
            e.encode(&left),
            None,
            "the stroke is fixed unless `chambers`"
        );
        let with = Encoding::Jet(JetEncoding {
            chambers: true,
            ..JetEncoding::paper()
        });
        assert_eq!(with.encode(&left).unwrap()[6], 1.5);
    }

    #[test]
    fn chambers_gene_intervals() {
        assert_eq!(JetEncoding::stroke_of(0.0), JetStroke::Both);
        assert_eq!(JetEncoding::stroke_of(0.999), JetStroke::Both);
        assert_eq!(JetEncoding::stroke_of(1.0), JetStroke::LeftOnly);
        assert_eq!(JetEncoding::stroke_of(2.0), JetStroke::RightOnly);
        assert_eq!(JetEncoding::stroke_of(3.0), JetStroke::RightOnly);
    }

    #[test]
    fn bad_genomes_are_refused_and_out_of_bounds_genes_clipped() {
        let e = Encoding::Jet(JetEncoding::default());
        let mut g = e.center();
        assert!(e
            .decode(&g[1..])
            .unwrap_err()
            .to_string()
            .contains("wrong length"));
        let mut long = g.clone();
        long.push(0.0);
        assert!(e.decode(&long).is_err());
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut b = g.clone();
            b[1] = bad;
            let err = e.decode(&b).unwrap_err().to_string();
            assert!(err.contains("genome[1] (base_width)"), "{err}");
        }
        g[0] = 100.0;
        g[5] = -3.0;
        let SwimmerSpec::Jet { body, controller } = e.decode(&g).unwrap() else {
            panic!("jets decode to jets")
        };
        assert_eq!(body.long_side, 4.0);
        assert_eq!(controller.amplitude_fraction, 0.1);
    }

    #[test]
    fn bounds_that_allow_an_invalid_jet_are_refused_naming_them() {
        let wide = Encoding::Jet(JetEncoding {
            long_side: Some((0.2, 4.0)),
            ..JetEncoding::default()
        });
        let err = wide.validate().unwrap_err().to_string();
        // At 0.2 m arms a 0.6 m base is wider than two arms.
        assert!(err.contains("long_side = 0.2"), "{err}");
        assert!(err.contains("JetSwimmerDef.base_width"), "{err}");
        let thin = Encoding::Jet(JetEncoding {
            base_width: Some((0.01, 0.6)),
            ..JetEncoding::default()
        });
        let err = thin.validate().unwrap_err().to_string();
        assert!(err.contains("JetSwimmerDef.vertex_diameter"), "{err}");
        let spread = Encoding::Jet(JetEncoding {
            rest_spacing: Some((0.1, 1.4)),
            ..JetEncoding::default()
        });
        let err = spread.validate().unwrap_err().to_string();
        assert!(err.contains("JetSwimmerDef.rest_spacing"), "{err}");
        let shut = Encoding::Jet(JetEncoding {
            amplitude_fraction: Some((0.1, 1.0)),
            ..JetEncoding::default()
        });
        let err = shut.validate().unwrap_err().to_string();
        assert!(err.contains("encoding.amplitude_fraction"), "{err}");
        let weak = Encoding::Jet(JetEncoding {
            max_motor_torque: Some((0.0, 1000.0)),
            ..JetEncoding::default()
        });
        let err = weak.validate().unwrap_err().to_string();
        assert!(err.contains("JetSwimmerDef.max_motor_torque"), "{err}");
    }
}
