//! Units at the boundary of a serialized result: results hold SI values (rad, m, N, s), and their
//! serialized form gives angles in degrees under names that say so (`angle_deg`), and a
//! coordinate's value in degrees or metres by its kind (`elbow_flexion_deg`, `pelvis_tx_m`).
//! Non-finite numbers serialize as `null`.

use borelli_core::model::{Coordinate, CoordinateKind};
use serde::ser::{SerializeMap, SerializeSeq};
use serde::{Serialize, Serializer};

/// Serializes an angle held in radians as degrees (`#[serde(serialize_with = "degrees")]`).
pub fn degrees<S: Serializer>(radians: &f64, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_f64(radians.to_degrees())
}

/// Named values serialized as one object `{name: value, …}` in their order
/// (`#[serde(serialize_with = "by_name")]` on a `Vec<(String, T)>`).
pub fn by_name<S: Serializer, T: Serialize>(
    items: &[(String, T)],
    s: S,
) -> Result<S::Ok, S::Error> {
    let mut map = s.serialize_map(Some(items.len()))?;
    for (name, value) in items {
        map.serialize_entry(name, value)?;
    }
    map.end()
}

/// [`degrees`] for an optional angle, `null` when absent.
pub fn degrees_option<S: Serializer>(radians: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
    match radians {
        Some(r) => s.serialize_some(&r.to_degrees()),
        None => s.serialize_none(),
    }
}

/// [`degrees`] for a list of angles.
pub fn degrees_list<S: Serializer>(radians: &[f64], s: S) -> Result<S::Ok, S::Error> {
    let mut seq = s.serialize_seq(Some(radians.len()))?;
    for r in radians {
        seq.serialize_element(&r.to_degrees())?;
    }
    seq.end()
}

/// `deg` for a rotational coordinate, `m` for a translational one.
pub fn unit(kind: CoordinateKind) -> &'static str {
    match kind {
        CoordinateKind::Rotational => "deg",
        CoordinateKind::Translational => "m",
    }
}

/// A model value (rad or m) in the unit it is shown in (deg or m).
pub fn to_user(kind: CoordinateKind, value: f64) -> f64 {
    match kind {
        CoordinateKind::Rotational => value.to_degrees(),
        CoordinateKind::Translational => value,
    }
}

/// A value (rad or m) of a named coordinate.
#[derive(Debug, Clone, PartialEq)]
pub struct CoordinateValue {
    /// The coordinate's name.
    pub name: String,
    /// Angle or length.
    pub kind: CoordinateKind,
    /// rad or m.
    pub value: f64,
}

impl CoordinateValue {
    /// `coordinate` at `value` (rad or m).
    pub fn of(coordinate: &Coordinate, value: f64) -> Self {
        CoordinateValue {
            name: coordinate.name.clone(),
            kind: coordinate.kind,
            value,
        }
    }

    /// `NAME_deg` or `NAME_m`.
    pub fn key(&self) -> String {
        format!("{}_{}", self.name, unit(self.kind))
    }

    /// The value in degrees or metres.
    pub fn user_value(&self) -> f64 {
        to_user(self.kind, self.value)
    }
}

/// Named coordinate values, serialized as one object `{"elbow_flexion_deg": 90.0, …}` in the
/// model's order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CoordinateValues(pub Vec<CoordinateValue>);

impl Serialize for CoordinateValues {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for c in &self.0 {
            map.serialize_entry(&c.key(), &c.user_value())?;
        }
        map.end()
    }
}

/// Values by name, serialized as one object `{"biceps": …, "triceps": …}` in the order held.
#[derive(Debug, Clone, PartialEq)]
pub struct Named<T>(pub Vec<(String, T)>);

impl<T> Default for Named<T> {
    fn default() -> Self {
        Named(Vec::new())
    }
}

impl<T> Named<T> {
    /// The value named `name`.
    pub fn get(&self, name: &str) -> Option<&T> {
        self.0.iter().find(|(n, _)| n == name).map(|(_, v)| v)
    }
}

impl<T: Serialize> Serialize for Named<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for (name, value) in &self.0 {
            map.serialize_entry(name, value)?;
        }
        map.end()
    }
}

impl CoordinateValues {
    /// The value (rad or m) of the coordinate named `name`.
    pub fn get(&self, name: &str) -> Option<&CoordinateValue> {
        self.0.iter().find(|c| c.name == name)
    }
}

/// `x` with `decimals` places, without `-0.0`: a value that rounds to zero is zero.
pub fn fixed(x: f64, decimals: usize) -> String {
    let s = format!("{x:.decimals$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coordinates_serialize_in_degrees_or_metres_under_names_that_say_which() {
        let values = CoordinateValues(vec![
            CoordinateValue {
                name: "elbow_flexion".into(),
                kind: CoordinateKind::Rotational,
                value: std::f64::consts::FRAC_PI_2,
            },
            CoordinateValue {
                name: "pelvis_tx".into(),
                kind: CoordinateKind::Translational,
                value: 0.25,
            },
        ]);
        assert_eq!(
            serde_json::to_string(&values).unwrap(),
            r#"{"elbow_flexion_deg":90.0,"pelvis_tx_m":0.25}"#
        );
    }
}
