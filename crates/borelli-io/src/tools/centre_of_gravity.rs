//! The centre of gravity of a whole model or of chosen segments in one pose, by names
//! (NotesBook §5.1, the composite formula `P_CG = Σ mᵢ pᵢ / Σ mᵢ`), in ground and in a segment's
//! frame.

use borelli_core::kinematics::{forward_kinematics, segment_centre_of_mass};
use borelli_core::model::{BodyId, Data, Model};
use borelli_core::statics;
use serde::Serialize;

use super::coordinates::{name_list, set_coordinates};
use super::{Note, ToolError};

/// A centre of gravity and the segments it gathers.
#[derive(Debug, Clone, Serialize)]
pub struct CentreOfGravity {
    /// The model's name.
    pub model: String,
    /// Σ mᵢ of the segments, kg.
    pub mass_kg: f64,
    /// In ground, m.
    pub centre_of_gravity_m: [f64; 3],
    /// In the frame of a segment, when one was asked for.
    pub in_frame: Option<CentreInFrame>,
    /// Every segment gathered, with its mass and centre of mass in ground.
    pub segments: Vec<SegmentMass>,
    /// Values outside their ranges, locked coordinates set anyway.
    pub warnings: Vec<Note>,
}

/// The centre of gravity in a segment's frame.
#[derive(Debug, Clone, Serialize)]
pub struct CentreInFrame {
    /// The segment.
    pub segment: String,
    /// In its frame, m.
    pub centre_of_gravity_m: [f64; 3],
}

/// A segment's share.
#[derive(Debug, Clone, Serialize)]
pub struct SegmentMass {
    /// The segment.
    pub segment: String,
    /// Its mass, kg.
    pub mass_kg: f64,
    /// Its centre of mass in ground, m.
    pub cg_m: [f64; 3],
}

fn segment(model: &Model, name: &str) -> Result<BodyId, ToolError> {
    match model.body_id(name) {
        Some(b) if b.0 > 0 => Ok(b),
        _ => Err(ToolError::Invalid(format!(
            "model '{}' has no segment named '{name}'; its segments are: {}",
            model.name(),
            name_list(model.bodies().iter().skip(1).map(|b| b.name.as_str()))
        ))),
    }
}

/// The centre of gravity of `segments` (every segment when empty) of `model` with the named
/// coordinates at `values` (rad or m; every other at its default): in ground and, with `frame`,
/// in that segment's frame, m. An error when the segments have no mass.
///
/// ```
/// use borelli_core::models::notesbook_arm::{notesbook_arm, NotesbookSubject};
/// use borelli_io::tools::centre_of_gravity::centre_of_gravity;
/// // NotesBook §5.1 example 3: the horizontal male arm's centre of gravity, 29.2 cm from the shoulder.
/// let cg = centre_of_gravity(&notesbook_arm(NotesbookSubject::AdultMale), &[], &[], None).unwrap();
/// assert!((cg.centre_of_gravity_m[0] - 0.292).abs() < 6e-4);
/// ```
pub fn centre_of_gravity(
    model: &Model,
    values: &[(String, f64)],
    segments: &[String],
    frame: Option<&str>,
) -> Result<CentreOfGravity, ToolError> {
    let mut q = model.default_configuration();
    let warnings = set_coordinates(model, &mut q, values)?;
    let bodies = segments
        .iter()
        .map(|s| segment(model, s))
        .collect::<Result<Vec<_>, _>>()?;
    let frame = frame
        .map(|f| segment(model, f).map(|b| (f, b)))
        .transpose()?;
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &q).map_err(|e| ToolError::Invalid(e.to_string()))?;
    let Some((world, local)) =
        statics::centre_of_gravity(model, &data, &bodies, frame.map(|(_, b)| b))
    else {
        return Err(ToolError::Invalid(
            "the chosen segments have no mass, so they have no centre of gravity".into(),
        ));
    };
    let chosen: Vec<BodyId> = if bodies.is_empty() {
        (1..model.bodies().len()).map(BodyId).collect()
    } else {
        bodies
    };
    let array = |v: borelli_core::spatial::Vec3| [v.x, v.y, v.z];
    Ok(CentreOfGravity {
        model: model.name().to_string(),
        mass_kg: chosen.iter().map(|&b| model.body(b).mass).sum(),
        centre_of_gravity_m: array(world),
        in_frame: frame.zip(local).map(|((name, _), p)| CentreInFrame {
            segment: name.to_string(),
            centre_of_gravity_m: array(p),
        }),
        segments: chosen
            .iter()
            .map(|&b| SegmentMass {
                segment: model.body(b).name.clone(),
                mass_kg: model.body(b).mass,
                cg_m: array(segment_centre_of_mass(model, &data, b)),
            })
            .collect(),
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use borelli_core::models::notesbook_arm::{notesbook_arm, NotesbookSubject};

    /// NotesBook §5.1 example 3: the male arm held horizontal has its centre of gravity 29.2 cm
    /// from the shoulder, on the arm's line.
    #[test]
    fn the_horizontal_male_arm_has_its_centre_of_gravity_29_2_cm_from_the_shoulder() {
        let arm = notesbook_arm(NotesbookSubject::AdultMale);
        let cg = centre_of_gravity(&arm, &[], &[], Some("upper_arm")).unwrap();
        assert!((cg.centre_of_gravity_m[0] - 0.292).abs() < 6e-4);
        assert!(cg.centre_of_gravity_m[1].abs() < 1e-12);
        let total: f64 = cg.segments.iter().map(|s| s.mass_kg).sum();
        assert!((cg.mass_kg - total).abs() < 1e-12);
        // The upper arm's frame is ground's at zero shoulder flexion.
        let local = cg.in_frame.unwrap().centre_of_gravity_m;
        assert!((local[0] - cg.centre_of_gravity_m[0]).abs() < 1e-12);
    }

    /// The forearm and hand with the elbow at 90°: 2.285 kg at (0.315, 0.1779) m, each segment's
    /// centre on the vertical forearm (the README tour's numbers).
    #[test]
    fn the_forearm_and_hand_at_a_right_angle_gather_their_centres_by_mass() {
        let arm = notesbook_arm(NotesbookSubject::AdultMale);
        let cg = centre_of_gravity(
            &arm,
            &[("elbow_flexion".into(), 90f64.to_radians())],
            &["forearm".into(), "hand".into()],
            None,
        )
        .unwrap();
        // NotesBook §5.1–5.2: the forearm (m₂, centre c₂ from the elbow) and the hand (m₃, c₃ from
        // the wrist, L₂ beyond the elbow) stand vertical above the elbow, L₁ ahead of the shoulder.
        let p = borelli_core::models::notesbook_arm::arm_parameters(NotesbookSubject::AdultMale);
        let (m2, m3) = (p.mass[1], p.mass[2]);
        let expected_y =
            (m2 * p.centre_of_mass[1] + m3 * (p.length[1] + p.centre_of_mass[2])) / (m2 + m3);
        assert!((cg.mass_kg - 2.285).abs() < 1e-9);
        assert!((cg.mass_kg - (m2 + m3)).abs() < 1e-12);
        let [f, h] = [&cg.segments[0], &cg.segments[1]];
        let y = (f.mass_kg * f.cg_m[1] + h.mass_kg * h.cg_m[1]) / cg.mass_kg;
        assert!((cg.centre_of_gravity_m[1] - y).abs() < 1e-12);
        assert!((cg.centre_of_gravity_m[0] - p.length[0]).abs() < 1e-9);
        assert!((cg.centre_of_gravity_m[1] - expected_y).abs() < 1e-9);
        let e = centre_of_gravity(&arm, &[], &["shin".into()], None).unwrap_err();
        assert!(e.to_string().contains("'shin'"), "{e}");
    }
}
