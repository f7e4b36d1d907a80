//! Genomes and their encodings: a genome is a flat `f64` vector; an [`Encoding`] maps it to a
//! [`SwimmerSpec`] (and back, for the encodings that are invertible), with a name and bounds per
//! gene.
//!
//! **Bounds and repair.** Every gene has closed bounds `[lo, hi]`. Decoding clips each gene into
//! its bounds first (optimisers may step outside them), so every finite genome of the right
//! length decodes; a genome of the wrong length or with a non-finite gene is refused
//! ([`EvolveError::Invalid`]), and an evaluation scores it as failed. Bodies that clipping cannot
//! make valid are scored as failed too (see [`crate::body`]).

use crate::body::BodyEncoding;
use crate::error::{invalid, EvolveResult};
use crate::jet::JetEncoding;
use serde::{Deserialize, Serialize};
use shoal_env::SwimmerSpec;
use shoal_swimmers::triangle::TriangleSwimmerDef;
use shoal_swimmers::{
    Affine, Ctrnn, CtrnnOutput, EdgeDrive, Modulated, ModulatedEdge, Oscillators, Rhythm,
    SensorInput, SoftController, SoftSwimmerDef, StrokeShape,
};
use std::f32::consts::PI;

/// One gene: its name (as in the gene tables of `docs/evolution.md`) and bounds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Gene {
    /// Name, e.g. `amplitude[0]`.
    pub name: String,
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
}

pub(crate) fn gene(name: impl Into<String>, (lo, hi): (f32, f32)) -> Gene {
    Gene {
        name: name.into(),
        lo: lo as f64,
        hi: hi as f64,
    }
}

/// How genomes become swimmers.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Encoding {
    /// Oscillator genes for a fixed body.
    Gait(GaitEncoding),
    /// Sensor-modulated oscillator genes for a fixed body.
    SensorController(SensorControllerEncoding),
    /// CTRNN genes for a fixed body.
    Ctrnn(CtrnnEncoding),
    /// A body and its oscillators, evolved together.
    BodyAndOscillators(BodyOscillatorEncoding),
    /// The jet swimmer's chamber geometry, motor limit and stroke.
    Jet(JetEncoding),
}

impl Encoding {
    /// The genes, in genome order.
    pub fn genes(&self) -> Vec<Gene> {
        match self {
            Encoding::Gait(e) => e.genes(),
            Encoding::SensorController(e) => e.genes(),
            Encoding::Ctrnn(e) => e.genes(),
            Encoding::BodyAndOscillators(e) => e.genes(),
            Encoding::Jet(e) => e.genes(),
        }
    }

    /// Genome length.
    pub fn len(&self) -> usize {
        self.genes().len()
    }

    /// Whether the genome is empty (never, for a valid encoding).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Checks the encoding's own fields (bounds ordered and finite, the fixed body valid).
    pub fn validate(&self) -> EvolveResult<()> {
        for g in self.genes() {
            if !(g.lo.is_finite() && g.hi.is_finite() && g.lo <= g.hi) {
                return Err(invalid(
                    format!("encoding.{}", g.name),
                    (g.lo, g.hi),
                    "bounds must be finite with lo <= hi",
                ));
            }
        }
        match self {
            Encoding::Gait(e) => e.body.placed(glam::Vec2::ZERO, 0.0).validate()?,
            Encoding::SensorController(e) => e.body.placed(glam::Vec2::ZERO, 0.0).validate()?,
            Encoding::Ctrnn(e) => {
                e.body.placed(glam::Vec2::ZERO, 0.0).validate()?;
                if e.neurons < e.body.actuated_count() {
                    return Err(invalid(
                        "encoding.neurons",
                        e.neurons,
                        "must be at least the number of actuated edges (one output neuron each)",
                    ));
                }
            }
            Encoding::BodyAndOscillators(e) => e.body.validate()?,
            Encoding::Jet(e) => e.validate()?,
        }
        Ok(())
    }

    /// The swimmer of `genome`.
    pub fn decode(&self, genome: &[f64]) -> EvolveResult<SwimmerSpec> {
        let genes = self.genes();
        if genome.len() != genes.len() {
            return Err(invalid(
                "genome",
                genome.len(),
                format!(
                    "has the wrong length: the encoding has {} genes",
                    genes.len()
                ),
            ));
        }
        if let Some(i) = genome.iter().position(|g| !g.is_finite()) {
            return Err(invalid(
                format!("genome[{i}] ({})", genes[i].name),
                genome[i],
                "must be finite",
            ));
        }
        let clipped: Vec<f32> = genome
            .iter()
            .zip(&genes)
            .map(|(&g, b)| g.clamp(b.lo, b.hi) as f32)
            .collect();
        let mut r = Reader(&clipped);
        match self {
            Encoding::Gait(e) => Ok(e.decode(&mut r)),
            Encoding::SensorController(e) => Ok(e.decode(&mut r)),
            Encoding::Ctrnn(e) => Ok(e.decode(&mut r)),
            Encoding::BodyAndOscillators(e) => e.decode(&mut r),
            Encoding::Jet(e) => Ok(e.decode(&mut r)),
        }
    }

    /// The genome of `spec`, for the invertible encodings (gait, sensor controller, CTRNN, jet)
    /// when `spec` has the encoding's body and controller form; `None` otherwise. Genes decoded
    /// from a genome within bounds encode back to the same genome up to f32 rounding (genomes
    /// are f64, swimmers f32; the jet's `chambers` gene comes back as the middle of its
    /// interval).
    pub fn encode(&self, spec: &SwimmerSpec) -> Option<Vec<f64>> {
        let (body, controller) = match (self, spec) {
            (Encoding::Jet(e), SwimmerSpec::Jet { body, controller }) => {
                return e.encode(body, controller)
            }
            (_, SwimmerSpec::SoftBody { body, controller }) => (body, controller),
            _ => return None,
        };
        let genes = match (self, controller) {
            (Encoding::Gait(e), SoftController::Oscillators(o)) if *body == e.body => e.encode(o),
            (Encoding::SensorController(e), SoftController::Modulated(m)) if *body == e.body => {
                e.encode(m)
            }
            (Encoding::Ctrnn(e), SoftController::Ctrnn(c)) if *body == e.body => e.encode(c),
            _ => None,
        }?;
        (genes.len() == self.len()).then_some(genes)
    }

    /// The centre of every gene's bounds: a neutral starting genome.
    pub fn center(&self) -> Vec<f64> {
        self.genes().iter().map(|g| 0.5 * (g.lo + g.hi)).collect()
    }
}

/// Reads clipped genes in order.
pub(crate) struct Reader<'a>(pub(crate) &'a [f32]);

impl Reader<'_> {
    pub(crate) fn next(&mut self) -> f32 {
        let (first, rest) = self.0.split_first().expect("gene count checked in decode");
        self.0 = rest;
        *first
    }
}

fn default_triangle() -> SoftSwimmerDef {
    SoftSwimmerDef::triangle(&TriangleSwimmerDef::default(), 2.0)
}

/// Oscillator genes for a fixed body. Genes, in order: the angular frequency (if `frequency`
/// is given), the stroke's contraction fraction (if `asymmetry` is given; a sine stroke
/// otherwise), then one amplitude per actuated edge, then one phase per actuated edge.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GaitEncoding {
    /// The body (the paper's triangle by default).
    pub body: SoftSwimmerDef,
    /// Fixed parts of the pacemaker: its start time, and its frequency when not evolved.
    pub rhythm: Rhythm,
    /// Bounds of the angular frequency, rad/s (fixed at the rhythm's when `None`).
    pub frequency: Option<(f32, f32)>,
    /// Bounds of the stroke's contraction fraction (sine stroke when `None`).
    pub asymmetry: Option<(f32, f32)>,
    /// Bounds of each amplitude, m.
    pub amplitude: (f32, f32),
    /// Bounds of each phase, rad.
    pub phase: (f32, f32),
}

impl Default for GaitEncoding {
    fn default() -> Self {
        GaitEncoding {
            body: default_triangle(),
            rhythm: Rhythm::default(),
            frequency: Some((30.0, 150.0)),
            asymmetry: Some((0.2, 0.8)),
            amplitude: (0.0, 0.7),
            phase: (-PI, PI),
        }
    }
}

impl GaitEncoding {
    fn genes(&self) -> Vec<Gene> {
        let k = self.body.actuated_count();
        let mut g = Vec::new();
        if let Some(b) = self.frequency {
            g.push(gene("angular_frequency", b));
        }
        if let Some(b) = self.asymmetry {
            g.push(gene("contraction_fraction", b));
        }
        g.extend((0..k).map(|i| gene(format!("amplitude[{i}]"), self.amplitude)));
        g.extend((0..k).map(|i| gene(format!("phase[{i}]"), self.phase)));
        g
    }

    fn decode(&self, r: &mut Reader) -> SwimmerSpec {
        let mut rhythm = self.rhythm;
        if self.frequency.is_some() {
            rhythm.angular_frequency = r.next();
        }
        if self.asymmetry.is_some() {
            rhythm.shape = StrokeShape::Asymmetric {
                contraction_fraction: r.next(),
            };
        }
        let k = self.body.actuated_count();
        let amplitudes: Vec<f32> = (0..k).map(|_| r.next()).collect();
        let edges = amplitudes
            .into_iter()
            .map(|amplitude| EdgeDrive {
                amplitude,
                phase: r.next(),
            })
            .collect();
        SwimmerSpec::SoftBody {
            body: self.body.clone(),
            controller: SoftController::Oscillators(Oscillators { rhythm, edges }),
        }
    }

    fn encode(&self, o: &Oscillators) -> Option<Vec<f64>> {
        let mut g = Vec::new();
        if self.frequency.is_some() {
            g.push(o.rhythm.angular_frequency as f64);
        } else if o.rhythm.angular_frequency != self.rhythm.angular_frequency {
            return None;
        }
        match (self.asymmetry, o.rhythm.shape) {
            (
                Some(_),
                StrokeShape::Asymmetric {
                    contraction_fraction,
                },
            ) => g.push(contraction_fraction as f64),
            (None, StrokeShape::Sine) => {}
            _ => return None,
        }
        g.extend(o.edges.iter().map(|e| e.amplitude as f64));
        g.extend(o.edges.iter().map(|e| e.phase as f64));
        Some(g)
    }
}

/// Sensor-modulated oscillator genes for a fixed body with sensors. Per actuated edge, in edge
/// order: the amplitude's bias, its weight on each sensor's distance, the phase's bias, its
/// weight on each sensor's distance. Amplitudes are clamped to `[0, amplitude_bias.1]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SensorControllerEncoding {
    /// The body (the paper's triangle, sensors on the back nodes, by default).
    pub body: SoftSwimmerDef,
    /// The pacemaker (fixed).
    pub rhythm: Rhythm,
    /// Bounds of each amplitude bias, m.
    pub amplitude_bias: (f32, f32),
    /// Bounds of each amplitude weight, m per m of sensor distance.
    pub amplitude_weight: (f32, f32),
    /// Bounds of each phase bias, rad.
    pub phase_bias: (f32, f32),
    /// Bounds of each phase weight, rad per m.
    pub phase_weight: (f32, f32),
}

impl Default for SensorControllerEncoding {
    fn default() -> Self {
        SensorControllerEncoding {
            body: default_triangle(),
            rhythm: Rhythm::default(),
            amplitude_bias: (0.0, 0.7),
            amplitude_weight: (-0.2, 0.2),
            phase_bias: (-PI, PI),
            phase_weight: (-2.0, 2.0),
        }
    }
}

impl SensorControllerEncoding {
    fn genes(&self) -> Vec<Gene> {
        let (k, s) = (self.body.actuated_count(), self.body.sensors.len());
        let mut g = Vec::new();
        for e in 0..k {
            g.push(gene(format!("amplitude_bias[{e}]"), self.amplitude_bias));
            g.extend(
                (0..s).map(|j| gene(format!("amplitude_weight[{e}][{j}]"), self.amplitude_weight)),
            );
            g.push(gene(format!("phase_bias[{e}]"), self.phase_bias));
            g.extend((0..s).map(|j| gene(format!("phase_weight[{e}][{j}]"), self.phase_weight)));
        }
        g
    }

    fn decode(&self, r: &mut Reader) -> SwimmerSpec {
        let (k, s) = (self.body.actuated_count(), self.body.sensors.len());
        let mut affine = |clamp: Option<(f32, f32)>| {
            let bias = r.next();
            let weights = (0..s).map(|_| r.next()).collect();
            Affine {
                bias,
                weights,
                input: SensorInput::Distance,
                min: clamp.map(|c| c.0),
                max: clamp.map(|c| c.1),
            }
        };
        let edges = (0..k)
            .map(|_| {
                let amplitude = affine(Some((0.0, self.amplitude_bias.1)));
                let phase = affine(None);
                ModulatedEdge { amplitude, phase }
            })
            .collect();
        SwimmerSpec::SoftBody {
            body: self.body.clone(),
            controller: SoftController::Modulated(Modulated {
                rhythm: self.rhythm,
                edges,
            }),
        }
    }

    fn encode(&self, m: &Modulated) -> Option<Vec<f64>> {
        let s = self.body.sensors.len();
        let mut g = Vec::new();
        for e in &m.edges {
            for a in [&e.amplitude, &e.phase] {
                if a.weights.len() != s || a.input != SensorInput::Distance {
                    return None;
                }
                g.push(a.bias as f64);
                g.extend(a.weights.iter().map(|&w| w as f64));
            }
        }
        Some(g)
    }
}

/// CTRNN genes for a fixed body. Neuron `k < actuated edges` drives actuated edge `k`. Genes,
/// in order: `tau[i]`, `bias[i]`, `gain[i]` for every neuron; `weight[j][i]` (from `j` to `i`,
/// row by row); `input[i][k]` for every neuron and sensor; `clock_sin[i]`, `clock_cos[i]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CtrnnEncoding {
    /// The body (the paper's triangle with its two sensors by default).
    pub body: SoftSwimmerDef,
    /// Number of neurons (at least the number of actuated edges).
    pub neurons: usize,
    /// Bounds of the time constants, s (the lower bound must be at least 10 time steps).
    pub tau: (f32, f32),
    /// Bounds of the biases.
    pub bias: (f32, f32),
    /// Bounds of the gains.
    pub gain: (f32, f32),
    /// Bounds of the connection weights.
    pub weight: (f32, f32),
    /// Bounds of the sensor weights (per metre of distance).
    pub input_weight: (f32, f32),
    /// Bounds of the clock weights.
    pub clock_weight: (f32, f32),
    /// Angular frequency of the clock inputs, rad/s (the paper's pacemaker: 90).
    pub clock_frequency: f32,
    /// Largest rest-length excursion of an output, m.
    pub output_amplitude: f32,
    /// Time before which rest lengths stay at their base, s.
    pub start_time: f32,
}

impl Default for CtrnnEncoding {
    fn default() -> Self {
        CtrnnEncoding {
            body: default_triangle(),
            neurons: 4,
            tau: (0.01, 0.5),
            bias: (-5.0, 5.0),
            gain: (0.2, 5.0),
            weight: (-8.0, 8.0),
            input_weight: (-2.0, 2.0),
            clock_weight: (-5.0, 5.0),
            clock_frequency: 90.0,
            output_amplitude: 0.5,
            start_time: 0.7,
        }
    }
}

impl CtrnnEncoding {
    fn genes(&self) -> Vec<Gene> {
        let (n, s) = (self.neurons, self.body.sensors.len());
        let mut g = Vec::new();
        for i in 0..n {
            g.push(gene(format!("tau[{i}]"), self.tau));
            g.push(gene(format!("bias[{i}]"), self.bias));
            g.push(gene(format!("gain[{i}]"), self.gain));
        }
        for j in 0..n {
            g.extend((0..n).map(|i| gene(format!("weight[{j}][{i}]"), self.weight)));
        }
        for i in 0..n {
            g.extend((0..s).map(|k| gene(format!("input[{i}][{k}]"), self.input_weight)));
        }
        for i in 0..n {
            g.push(gene(format!("clock_sin[{i}]"), self.clock_weight));
            g.push(gene(format!("clock_cos[{i}]"), self.clock_weight));
        }
        g
    }

    fn decode(&self, r: &mut Reader) -> SwimmerSpec {
        let (n, s) = (self.neurons, self.body.sensors.len());
        let (mut tau, mut bias, mut gain) = (vec![], vec![], vec![]);
        for _ in 0..n {
            tau.push(r.next());
            bias.push(r.next());
            gain.push(r.next());
        }
        let weights = (0..n).map(|_| (0..n).map(|_| r.next()).collect()).collect();
        let input_weights = (0..n).map(|_| (0..s).map(|_| r.next()).collect()).collect();
        let (mut clock_sin, mut clock_cos) = (vec![], vec![]);
        for _ in 0..n {
            clock_sin.push(r.next());
            clock_cos.push(r.next());
        }
        let outputs = (0..self.body.actuated_count())
            .map(|neuron| CtrnnOutput {
                neuron,
                amplitude: self.output_amplitude,
            })
            .collect();
        SwimmerSpec::SoftBody {
            body: self.body.clone(),
            controller: SoftController::Ctrnn(Ctrnn {
                tau,
                bias,
                gain,
                weights,
                input_weights,
                input: SensorInput::Distance,
                clock_frequency: self.clock_frequency,
                clock_sin,
                clock_cos,
                initial_state: vec![],
                outputs,
                start_time: self.start_time,
            }),
        }
    }

    fn encode(&self, c: &Ctrnn) -> Option<Vec<f64>> {
        let n = self.neurons;
        if c.size() != n || c.clock_sin.len() != n || c.clock_cos.len() != n {
            return None;
        }
        let mut g = Vec::new();
        for i in 0..n {
            g.extend([c.tau[i], c.bias[i], c.gain[i]].map(|x| x as f64));
        }
        for row in &c.weights {
            g.extend(row.iter().map(|&w| w as f64));
        }
        for row in &c.input_weights {
            g.extend(row.iter().map(|&w| w as f64));
        }
        for i in 0..n {
            g.extend([c.clock_sin[i], c.clock_cos[i]].map(|x| x as f64));
        }
        Some(g)
    }
}

/// A body and its oscillators evolved together: the [`BodyEncoding`]'s genes, then the angular
/// frequency, then an amplitude and a phase per vertex pair (`i < j`, in order), used when that
/// pair is an actuated edge of the decoded body.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BodyOscillatorEncoding {
    /// The morphology genes.
    pub body: BodyEncoding,
    /// Fixed parts of the pacemaker (start time, stroke shape).
    pub rhythm: Rhythm,
    /// Bounds of the angular frequency, rad/s.
    pub frequency: (f32, f32),
    /// Bounds of each amplitude as a fraction of its edge's length.
    pub amplitude_fraction: (f32, f32),
    /// Bounds of each phase, rad.
    pub phase: (f32, f32),
}

impl Default for BodyOscillatorEncoding {
    fn default() -> Self {
        BodyOscillatorEncoding {
            body: BodyEncoding::default(),
            rhythm: Rhythm::default(),
            frequency: (30.0, 150.0),
            amplitude_fraction: (0.0, 0.3),
            phase: (-PI, PI),
        }
    }
}

impl BodyOscillatorEncoding {
    fn genes(&self) -> Vec<Gene> {
        let mut g = self.body.genes();
        g.push(gene("angular_frequency", self.frequency));
        for (i, j) in self.body.pairs() {
            g.push(gene(
                format!("amplitude_fraction[{i}-{j}]"),
                self.amplitude_fraction,
            ));
            g.push(gene(format!("phase[{i}-{j}]"), self.phase));
        }
        g
    }

    fn decode(&self, r: &mut Reader) -> EvolveResult<SwimmerSpec> {
        // The largest amplitude any gene can give, as a fraction of the edge: the scales are
        // sized to fit over it.
        let stroke = self
            .amplitude_fraction
            .0
            .abs()
            .max(self.amplitude_fraction.1.abs());
        let body = self.body.decode(r, stroke)?;
        let mut rhythm = self.rhythm;
        rhythm.angular_frequency = r.next();
        let pairs = self.body.pairs();
        let drives: Vec<(f32, f32)> = pairs.iter().map(|_| (r.next(), r.next())).collect();
        let edges = body
            .edges
            .iter()
            .filter(|e| e.actuated)
            .map(|e| {
                let p = pairs
                    .iter()
                    .position(|&(i, j)| (i, j) == (e.a.min(e.b), e.a.max(e.b)))
                    .expect("decoded edges join vertex pairs");
                let length = body.vertices[e.a].distance(body.vertices[e.b]);
                EdgeDrive {
                    amplitude: drives[p].0 * length,
                    phase: drives[p].1,
                }
            })
            .collect();
        Ok(SwimmerSpec::SoftBody {
            body,
            controller: SoftController::Oscillators(Oscillators { rhythm, edges }),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*seed >> 11) as f64 / (1u64 << 53) as f64
    }

    fn random_genome(e: &Encoding, seed: &mut u64) -> Vec<f64> {
        e.genes()
            .iter()
            .map(|g| g.lo + (g.hi - g.lo) * lcg(seed))
            .collect()
    }

    #[test]
    fn invertible_encodings_round_trip_and_survive_ron() {
        let encodings = [
            Encoding::Gait(GaitEncoding::default()),
            Encoding::Gait(GaitEncoding {
                frequency: None,
                asymmetry: None,
                ..GaitEncoding::default()
            }),
            Encoding::SensorController(SensorControllerEncoding::default()),
            Encoding::Ctrnn(CtrnnEncoding::default()),
        ];
        let mut seed = 7;
        for e in &encodings {
            e.validate().unwrap();
            for _ in 0..20 {
                let g = random_genome(e, &mut seed);
                let spec = e.decode(&g).unwrap();
                let back = e.encode(&spec).expect("invertible");
                // Genes pass through f32: equal to f32 rounding (relative 2^-24 of each bound).
                for ((a, b), gene) in g.iter().zip(&back).zip(e.genes()) {
                    let scale = gene.lo.abs().max(gene.hi.abs());
                    assert!((a - b).abs() <= 1e-7 * scale, "{}: {a} vs {b}", gene.name);
                }
                // And decoding the f32-exact genome again gives the same swimmer exactly.
                assert_eq!(e.decode(&back).unwrap(), spec);
            }
            let text = ron::to_string(e).unwrap();
            let again: Encoding = ron::from_str(&text).unwrap();
            assert_eq!(&again, e);
        }
    }

    #[test]
    fn out_of_bounds_genes_are_clipped_and_bad_genomes_refused() {
        let e = Encoding::Gait(GaitEncoding::default());
        let mut g = e.center();
        g[2] = 100.0; // amplitude[0] above its bound 0.7
        let SwimmerSpec::SoftBody {
            controller: SoftController::Oscillators(o),
            ..
        } = e.decode(&g).unwrap()
        else {
            panic!("a gait decodes to oscillators")
        };
        assert_eq!(o.edges[0].amplitude, 0.7);
        assert!(e
            .decode(&g[1..])
            .unwrap_err()
            .to_string()
            .contains("wrong length"));
        g[3] = f64::NAN;
        let err = e.decode(&g).unwrap_err().to_string();
        assert!(err.contains("genome[3] (amplitude[1])"), "{err}");
    }

    #[test]
    fn decoded_specs_are_valid_swimmers() {
        let mut seed = 3;
        for e in [
            Encoding::Gait(GaitEncoding::default()),
            Encoding::SensorController(SensorControllerEncoding::default()),
            Encoding::Ctrnn(CtrnnEncoding::default()),
        ] {
            for _ in 0..10 {
                let SwimmerSpec::SoftBody { body, controller } =
                    e.decode(&random_genome(&e, &mut seed)).unwrap()
                else {
                    panic!("soft bodies only")
                };
                body.validate(&controller).unwrap();
                controller.check_step(1e-3).unwrap();
            }
        }
    }
}
