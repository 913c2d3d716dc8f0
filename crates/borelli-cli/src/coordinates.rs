//! Coordinates on the command line: `COORD=VALUE` and `COORD=FROM..TO`, in degrees for angles and
//! metres for lengths, turned into the model's units (rad or m) for the library
//! (`borelli_io::tools::coordinates`), which checks them against the model's names and ranges.

use borelli_core::model::{Coordinate, CoordinateKind, Model};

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

/// A user value (deg or m) as the model holds it (rad or m).
pub fn from_user(c: &Coordinate, value: f64) -> f64 {
    match c.kind {
        CoordinateKind::Rotational => value.to_radians(),
        CoordinateKind::Translational => value,
    }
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
