//! Reading an environment's `water` written in part: the fields left out take the paper's
//! water ([`paper_water`]), the documented default, not liquidfun's struct defaults (radius
//! 1 m, density 1 kg/m², a different fluid).

use crate::tank::paper_water;
use glam::Vec2;
use serde::{Deserialize, Deserializer};
use shoal_particles::{ParticleSystemDef, SolverMode, TimeScaling};

/// `ParticleSystemDef` with every field optional, as written.
#[derive(Deserialize)]
#[serde(default, deny_unknown_fields, rename = "ParticleSystemDef")]
#[derive(Default)]
struct PartialWater {
    radius: Option<f32>,
    density: Option<f32>,
    pressure_strength: Option<f32>,
    damping_strength: Option<f32>,
    gravity: Option<Vec2>,
    max_count: Option<usize>,
    iterations: Option<u32>,
    mode: Option<SolverMode>,
    time_scaling: Option<TimeScaling>,
}

/// `deserialize_with` of the environments' `water` fields.
pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<ParticleSystemDef, D::Error> {
    let w = PartialWater::deserialize(d)?;
    let p = paper_water();
    Ok(ParticleSystemDef {
        radius: w.radius.unwrap_or(p.radius),
        density: w.density.unwrap_or(p.density),
        pressure_strength: w.pressure_strength.unwrap_or(p.pressure_strength),
        damping_strength: w.damping_strength.unwrap_or(p.damping_strength),
        gravity: w.gravity.unwrap_or(p.gravity),
        max_count: w.max_count.unwrap_or(p.max_count),
        iterations: w.iterations.unwrap_or(p.iterations),
        mode: w.mode.unwrap_or(p.mode),
        time_scaling: w.time_scaling.unwrap_or(p.time_scaling),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Deserialize)]
    struct Holder {
        #[serde(deserialize_with = "deserialize")]
        water: ParticleSystemDef,
    }

    fn read(text: &str) -> ParticleSystemDef {
        ron::Options::default()
            .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
            .from_str::<Holder>(text)
            .unwrap()
            .water
    }

    #[test]
    fn left_out_fields_are_the_paper_water() {
        let w = read("(water: (mode: LiquidfunOrder))");
        assert_eq!(
            w,
            ParticleSystemDef {
                mode: SolverMode::LiquidfunOrder,
                ..paper_water()
            }
        );
        assert_eq!(read("(water: (radius: 0.2))").radius, 0.2);
        assert_eq!(read("(water: ())"), paper_water());
    }
}
