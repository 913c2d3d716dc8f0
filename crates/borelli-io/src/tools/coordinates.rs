//! A state given by coordinate names: values, speeds and accelerations set on a model, checked
//! against its names, ranges, locks and couplers, with what a user should know as notes.

use borelli_core::model::{Coordinate, CoordinateId, Model};
use borelli_core::motion::{JointTrajectory, TrajectorySpec};

use super::units::{fixed, to_user, unit};
use super::{Note, ToolError};

/// `a, b, c`, or `(none)`.
pub fn name_list<'a>(items: impl Iterator<Item = &'a str>) -> String {
    let v: Vec<&str> = items.collect();
    if v.is_empty() {
        "(none)".into()
    } else {
        v.join(", ")
    }
}

/// The coordinate of `model` named `name`, or an error naming it and listing the valid names.
pub fn find_coordinate(model: &Model, name: &str) -> Result<CoordinateId, ToolError> {
    model.coordinate_id(name).ok_or_else(|| {
        ToolError::Invalid(format!(
            "model '{}' has no coordinate named '{name}'; its coordinates are: {}",
            model.name(),
            name_list(model.coordinates().iter().map(|c| c.name.as_str()))
        ))
    })
}

/// The index in `q` of a coordinate, or an error when it is part of a quaternion.
pub fn q_index(model: &Model, id: CoordinateId) -> Result<usize, ToolError> {
    let c = model.coordinate(id);
    c.q_index.ok_or_else(|| {
        ToolError::Invalid(format!(
            "coordinate '{}' is a rotation of a ball joint held as a quaternion and cannot be set by angle",
            c.name
        ))
    })
}

/// A note when `value` (rad or m) lies outside the coordinate's range.
pub fn range_note(c: &Coordinate, value: f64) -> Option<Note> {
    let tolerance = 1e-9;
    (value < c.range[0] - tolerance || value > c.range[1] + tolerance).then(|| {
        Note(format!(
            "{} = {} {} is outside its range [{}, {}] {}",
            c.name,
            fixed(to_user(c.kind, value), 1),
            unit(c.kind),
            fixed(to_user(c.kind, c.range[0]), 1),
            fixed(to_user(c.kind, c.range[1]), 1),
            unit(c.kind)
        ))
    })
}

/// Sets the named coordinates (rad or m) in `q` (len nq), then every coupled coordinate from the
/// one it follows ([`Model::enforce_couplers`]); returns a note for every value outside its range
/// or on a locked coordinate. Unknown names, repeated names and coupled coordinates are errors.
pub fn set_coordinates(
    model: &Model,
    q: &mut [f64],
    values: &[(String, f64)],
) -> Result<Vec<Note>, ToolError> {
    let mut notes = Vec::new();
    each_named(
        model,
        values,
        |name| format!("coordinate '{name}' is set more than once"),
        |id, name, value| {
            if let Some(k) = model.coupler_of(id) {
                let coupler = &model.couplers()[k];
                let independent = &model.coordinate(coupler.independent).name;
                return Err(ToolError::Invalid(format!(
                    "coordinate '{name}' follows '{independent}' through coupler '{}' in model '{}'; set '{independent}' instead",
                    coupler.name,
                    model.name(),
                )));
            }
            let c = model.coordinate(id);
            q[q_index(model, id)?] = value;
            notes.extend(range_note(c, value));
            if c.locked {
                notes.push(Note(format!(
                    "{name} is locked in model '{}' at {} {}; set to {} {} anyway",
                    model.name(),
                    fixed(to_user(c.kind, c.default_value), 1),
                    unit(c.kind),
                    fixed(to_user(c.kind, value), 1),
                    unit(c.kind)
                )));
            }
            Ok(())
        },
    )?;
    model.enforce_couplers(q);
    Ok(notes)
}

/// Writes named rates (rad/s or m/s, or their rates per s) into `out` (len nv); `what` names
/// them in messages (`speed`). A locked coordinate's rate is noted as ignored there.
pub fn set_rates(
    model: &Model,
    out: &mut [f64],
    values: &[(String, f64)],
    what: &str,
) -> Result<Vec<Note>, ToolError> {
    let mut notes = Vec::new();
    each_named(
        model,
        values,
        |name| format!("the {what} of coordinate '{name}' is given more than once"),
        |id, name, value| {
            let c = model.coordinate(id);
            if c.locked {
                notes.push(Note(format!(
                    "{name} is locked in model '{}'; its {what} is ignored there",
                    model.name()
                )));
            }
            out[c.v_index] = value;
            Ok(())
        },
    )?;
    Ok(notes)
}

/// Calls `apply` with each named value's coordinate, name and value, in order; an unknown name,
/// or a name given again (`repeated` words the error), stops there with an error.
fn each_named(
    model: &Model,
    values: &[(String, f64)],
    repeated: impl Fn(&str) -> String,
    mut apply: impl FnMut(CoordinateId, &str, f64) -> Result<(), ToolError>,
) -> Result<(), ToolError> {
    let mut seen: Vec<&str> = Vec::new();
    for (name, value) in values {
        if seen.contains(&name.as_str()) {
            return Err(ToolError::Invalid(repeated(name)));
        }
        seen.push(name);
        apply(find_coordinate(model, name)?, name, *value)?;
    }
    Ok(())
}

/// `spec` on `model`: the trajectory and the coordinates it drives, in the spec's order, with a
/// note for every end outside its coordinate's range and every locked coordinate it moves.
/// Unknown names, quaternion rotations and coupled coordinates are errors.
pub fn resolve_trajectory(
    model: &Model,
    spec: &TrajectorySpec,
) -> Result<(JointTrajectory, Vec<CoordinateId>, Vec<Note>), ToolError> {
    let mut moving = Vec::new();
    let mut notes = Vec::new();
    for c in &spec.coordinates {
        let id = find_coordinate(model, &c.name)?;
        q_index(model, id)?;
        if let Some(k) = model.coupler_of(id) {
            return Err(ToolError::Invalid(format!(
                "coordinate '{}' follows a coordinate coupler ('{}') in model '{}' and cannot be \
                 driven by a trajectory",
                c.name,
                model.couplers()[k].name,
                model.name()
            )));
        }
        let coord = model.coordinate(id);
        for v in [c.start, c.end] {
            let value = match coord.kind {
                borelli_core::model::CoordinateKind::Rotational => v.to_radians(),
                borelli_core::model::CoordinateKind::Translational => v,
            };
            notes.extend(range_note(coord, value));
        }
        if coord.locked {
            notes.push(Note(format!(
                "{} is locked in model '{}'; moved anyway",
                c.name,
                model.name()
            )));
        }
        moving.push(id);
    }
    let trajectory = spec
        .resolve(model)
        .map_err(|e| ToolError::Invalid(format!("the trajectory {spec}: {e}")))?;
    Ok((trajectory, moving, notes))
}

#[cfg(test)]
mod tests {
    use super::*;
    use borelli_core::models::notesbook_arm::{notesbook_arm, notesbook_elbow, NotesbookSubject};

    #[test]
    fn a_value_outside_its_range_is_set_with_a_note_naming_the_range() {
        let model = notesbook_arm(NotesbookSubject::AdultMale);
        let mut q = model.default_configuration();
        let notes = set_coordinates(
            &model,
            &mut q,
            &[("elbow_flexion".into(), 170f64.to_radians())],
        )
        .unwrap();
        assert_eq!(notes.len(), 1);
        assert!(notes[0].0.contains("[0.0, 145.0] deg"), "{}", notes[0]);
        assert!((q[1] - 170f64.to_radians()).abs() < 1e-12);
    }

    #[test]
    fn unknown_and_repeated_names_are_errors() {
        let model = notesbook_elbow(NotesbookSubject::AdultMale);
        let mut q = model.default_configuration();
        let e = set_coordinates(&model, &mut q, &[("knee".into(), 0.0)]).unwrap_err();
        assert!(e.to_string().contains("elbow_flexion"), "{e}");
        let twice = [("elbow_flexion".into(), 0.1), ("elbow_flexion".into(), 0.2)];
        assert!(set_coordinates(&model, &mut q, &twice).is_err());
        let mut v = vec![0.0; model.nv()];
        let notes =
            set_rates(&model, &mut v, &[("shoulder_flexion".into(), 1.0)], "speed").unwrap();
        assert!(notes[0].0.contains("locked"), "{}", notes[0]);
    }
}
