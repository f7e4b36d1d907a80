//! Environments named on the command line: a short name for the usual ones, or `NAME=RON` for
//! any `EnvironmentDef` written as in the scenario files (`OpenWater(fill: 2.4)`).

use shoal::env::{EnvironmentDef, MobileTankDef, ParticleCloudDef};

/// `tank` (the paper's 20 m tank), `open` (the default reduced environment), `mobile` (the
/// stepped mobile tank), `cloud` (the paper's cloud), `drag`, or `None` for any other name.
pub fn by_name(name: &str) -> Option<EnvironmentDef> {
    Some(match name {
        "tank" => shoal::experiments::tank(20.0),
        "open" => EnvironmentDef::reduced_default(),
        "mobile" => EnvironmentDef::MobileTank(MobileTankDef::default()),
        "cloud" => EnvironmentDef::Cloud(ParticleCloudDef::default()),
        "drag" => EnvironmentDef::Drag(Default::default()),
        _ => return None,
    })
}

/// Parses `NAME=RON` into the name and the environment, naming the argument in any error.
pub fn named(arg: &str) -> Result<(String, EnvironmentDef), String> {
    let (name, ron_text) = arg
        .split_once('=')
        .ok_or_else(|| format!("{arg:?}: expected NAME=RON"))?;
    if name.is_empty() || name.contains(',') {
        return Err(format!(
            "{arg:?}: NAME must be non-empty and without commas"
        ));
    }
    // The scenario files' RON dialect: `OpenWater(fill: 2.6)` for a variant's struct.
    let env: EnvironmentDef = ron::Options::default()
        .with_default_extension(
            ron::extensions::Extensions::UNWRAP_VARIANT_NEWTYPES
                | ron::extensions::Extensions::IMPLICIT_SOME,
        )
        .from_str(ron_text)
        .map_err(|err| format!("{name}: {err}"))?;
    Ok((name.to_string(), env))
}
