//! Coordinates on the command line: `COORD=VALUE` and `COORD=FROM..TO`, in degrees for angles and
//! metres for lengths, checked against the model's names and ranges.

use anyhow::{bail, Context, Result};
use borelli_core::model::{Coordinate, CoordinateId, CoordinateKind, Model};
use borelli_core::motion::{JointTrajectory, TrajectorySpec};

use crate::model_arg::names;
use crate::output::GlobalArgs;

/// Parses `COORD=VALUE` (clap value parser).
pub fn parse_set(s: &str) -> Result<(String, f64), String> {
    let (name, value) = s
        .split_once('=')
        .ok_or_else(|| format!("'{s}' is not COORD=VALUE (e.g. elbow_flexion=90)"))?;
    let name = name.trim();
    if name.is_empty() {
        return Err(format!("'{s}' names no coordinate before '='"));
    }
    let value = parse_number(value).map_err(|e| format!("'{s}': {e}"))?;
    Ok((name.to_string(), value))
}

/// Parses `COORD=FROM..TO` (clap value parser).
pub fn parse_range(s: &str) -> Result<(String, f64, f64), String> {
    let (name, range) = s
        .split_once('=')
        .ok_or_else(|| format!("'{s}' is not COORD=FROM..TO (e.g. elbow_flexion=0..145)"))?;
    let name = name.trim();
    if name.is_empty() {
        return Err(format!("'{s}' names no coordinate before '='"));
    }
    let (from, to) = range
        .split_once("..")
        .ok_or_else(|| format!("'{s}' is not COORD=FROM..TO (e.g. elbow_flexion=0..145)"))?;
    let from = parse_number(from).map_err(|e| format!("'{s}': {e}"))?;
    let to = parse_number(to).map_err(|e| format!("'{s}': {e}"))?;
    Ok((name.to_string(), from, to))
}

fn parse_number(s: &str) -> Result<f64, String> {
    let s = s.trim();
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(format!("'{s}' is not a finite number")),
    }
}

/// Named values as the user gives them (degrees for angles, metres for lengths) in the model's
/// units (rad or m), by each coordinate's kind; a name the model lacks passes unchanged, for the
/// library to refuse with the list of names.
pub fn to_model_units(model: &Model, values: &[(String, f64)]) -> Vec<(String, f64)> {
    values
        .iter()
        .map(|(name, v)| {
            let value = model
                .coordinate_id(name)
                .map_or(*v, |id| from_user(model.coordinate(id), *v));
            (name.clone(), value)
        })
        .collect()
}

/// The coordinate of `model` named `name`, or an error naming it and listing the valid names.
pub fn find(model: &Model, name: &str) -> Result<CoordinateId> {
    match model.coordinate_id(name) {
        Some(id) => Ok(id),
        None => bail!(
            "model '{}' has no coordinate named '{name}'; its coordinates are: {}",
            model.name(),
            names(model.coordinates().iter().map(|c| c.name.as_str()))
        ),
    }
}

/// The unit a coordinate is shown in: `deg` or `m`.
pub fn unit(c: &Coordinate) -> &'static str {
    match c.kind {
        CoordinateKind::Rotational => "deg",
        CoordinateKind::Translational => "m",
    }
}

/// A model value (rad or m) as shown to the user (deg or m).
pub fn to_user(c: &Coordinate, value: f64) -> f64 {
    match c.kind {
        CoordinateKind::Rotational => value.to_degrees(),
        CoordinateKind::Translational => value,
    }
}

/// A user value (deg or m) as the model holds it (rad or m).
pub fn from_user(c: &Coordinate, value: f64) -> f64 {
    match c.kind {
        CoordinateKind::Rotational => value.to_radians(),
        CoordinateKind::Translational => value,
    }
}

/// A model value (rad or m) for a table: degrees to 0.1°, metres to the millimetre.
pub fn show(c: &Coordinate, value: f64) -> String {
    match c.kind {
        CoordinateKind::Rotational => crate::output::num(value.to_degrees(), 1),
        CoordinateKind::Translational => crate::output::num(value, 3),
    }
}

/// The JSON key for a coordinate's value: `NAME_deg` or `NAME_m`.
pub fn key(c: &Coordinate) -> String {
    format!("{}_{}", c.name, unit(c))
}

/// The index in `q` of a coordinate, or an error when it is part of a quaternion.
pub fn q_index(model: &Model, id: CoordinateId) -> Result<usize> {
    let c = model.coordinate(id);
    match c.q_index {
        Some(i) => Ok(i),
        None => bail!(
            "coordinate '{}' is a rotation of a ball joint held as a quaternion and cannot be set by angle",
            c.name
        ),
    }
}

/// Sets the named coordinates (user units) in `q`, then every coupled coordinate from the one it
/// follows ([`Model::enforce_couplers`]); returns a warning for every value outside its range or
/// on a locked coordinate. Unknown names, repeated names and coupled coordinates are errors.
pub fn apply(model: &Model, q: &mut [f64], sets: &[(String, f64)]) -> Result<Vec<String>> {
    let mut warnings = Vec::new();
    let mut seen: Vec<&str> = Vec::new();
    for (name, value) in sets {
        if seen.contains(&name.as_str()) {
            bail!("coordinate '{name}' is set more than once");
        }
        seen.push(name);
        let id = find(model, name)?;
        if let Some(k) = model.coupler_of(id) {
            let coupler = &model.couplers()[k];
            bail!(
                "coordinate '{name}' follows '{}' through coupler '{}' in model '{}'; set '{}' instead",
                model.coordinate(coupler.independent).name,
                coupler.name,
                model.name(),
                model.coordinate(coupler.independent).name
            );
        }
        let c = model.coordinate(id);
        q[q_index(model, id)?] = from_user(c, *value);
        if let Some(w) = range_warning(c, from_user(c, *value)) {
            warnings.push(w);
        }
        if c.locked {
            warnings.push(format!(
                "{name} is locked in model '{}' at {} {}; set to {value} {} anyway",
                model.name(),
                crate::output::num(to_user(c, c.default_value), 1),
                unit(c),
                unit(c)
            ));
        }
    }
    model.enforce_couplers(q);
    Ok(warnings)
}

/// A warning when `value` (rad or m) lies outside the coordinate's range.
pub fn range_warning(c: &Coordinate, value: f64) -> Option<String> {
    let tolerance = 1e-9;
    (value < c.range[0] - tolerance || value > c.range[1] + tolerance).then(|| {
        format!(
            "{} = {} {} is outside its range [{}, {}] {}",
            c.name,
            crate::output::num(to_user(c, value), 1),
            unit(c),
            crate::output::num(to_user(c, c.range[0]), 1),
            crate::output::num(to_user(c, c.range[1]), 1),
            unit(c)
        )
    })
}

/// The trajectory on the model, with a note for every end outside its coordinate's range.
pub fn resolve_trajectory(
    model: &Model,
    spec: &TrajectorySpec,
    global: &GlobalArgs,
) -> Result<(JointTrajectory, Vec<CoordinateId>)> {
    let mut moving = Vec::new();
    for c in &spec.coordinates {
        let id = find(model, &c.name)?;
        q_index(model, id)?;
        if let Some(k) = model.coupler_of(id) {
            bail!(
                "coordinate '{}' follows a coordinate coupler ('{}') in model '{}' and cannot be \
                 driven by a trajectory",
                c.name,
                model.couplers()[k].name,
                model.name()
            );
        }
        let coord = model.coordinate(id);
        for v in [c.start, c.end] {
            if let Some(w) = range_warning(coord, from_user(coord, v)) {
                global.note(w);
            }
        }
        if coord.locked {
            global.note(format!(
                "{} is locked in model '{}'; moved anyway",
                c.name,
                model.name()
            ));
        }
        moving.push(id);
    }
    let trajectory = spec
        .resolve(model)
        .with_context(|| format!("--trajectory {spec}"))?;
    Ok((trajectory, moving))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_parses_name_and_value() {
        assert_eq!(
            parse_set("elbow_flexion=-90.5"),
            Ok(("elbow_flexion".into(), -90.5))
        );
        assert!(parse_set("elbow_flexion")
            .unwrap_err()
            .contains("elbow_flexion"));
        assert!(parse_set("elbow_flexion=abc").unwrap_err().contains("abc"));
        assert!(parse_set("=3").is_err());
    }

    #[test]
    fn range_parses_negative_ends() {
        assert_eq!(
            parse_range("shoulder_flexion=-140..90"),
            Ok(("shoulder_flexion".into(), -140.0, 90.0))
        );
        assert!(parse_range("shoulder_flexion=-140").is_err());
    }
}
