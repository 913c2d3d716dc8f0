//! Anatomy as values, by name: the main joints ([`joints`], [`joint`]), their normal ranges of
//! motion ([`ranges_of_motion`]), the muscles that move them ([`muscles_moving`],
//! [`muscle_actions`]), the classification of joints ([`classification`]) and typical
//! accelerations of human activities ([`accelerations`]), from the core's tables
//! ([`borelli_core::anatomy`], NotesBook ch. 2–4). Ranges of motion keep the degrees their
//! tables print (`excursion_deg`).

use borelli_core::anatomy::acceleration_tolerance::{
    place_acceleration_g, Comparison, ToleranceError, ROLLER_COASTER_LIMIT_G, TYPICAL_ACCELERATIONS,
};
use borelli_core::anatomy::range_of_motion::ALL_TABLES;
use borelli_core::anatomy::{
    actions_of, muscle, muscles_for, range_of_motion, range_of_motion_in, AnatomicalJoint,
    JointInfo, Movement, MuscleInfo, RangeOfMotion, RomSource, CLASSIFICATION, JOINTS,
};
use serde::Serialize;

/// A name the anatomy tables do not hold, or a question they cannot answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AnatomyError {
    /// No joint of that name.
    #[error("no joint named '{name}'; the joints are: {known}")]
    UnknownJoint {
        /// The name given.
        name: String,
        /// The joints' identifiers, comma separated.
        known: String,
    },
    /// No movement of that name.
    #[error("no movement named '{name}'; the movements are: {known}")]
    UnknownMovement {
        /// The name given.
        name: String,
        /// The movements' identifiers, comma separated.
        known: String,
    },
    /// No muscle or group of that name.
    #[error(
        "no muscle or group named '{name}' in the tables; try e.g. biceps_brachii, hamstrings, quadriceps"
    )]
    UnknownMuscle {
        /// The name given.
        name: String,
    },
    /// A movement the joint does not allow.
    #[error("the {joint} has no {movement}; its movements are: {movements}")]
    NoSuchMovement {
        /// The joint's name.
        joint: &'static str,
        /// The movement, as written in prose.
        movement: String,
        /// The joint's movements, comma separated.
        movements: String,
    },
    /// No range-of-motion table lists what was asked.
    #[error("no range-of-motion table lists {what}")]
    NoRange {
        /// What was asked (`flexion of the neck`).
        what: String,
    },
    /// An acceleration that cannot be placed.
    #[error(transparent)]
    Acceleration(#[from] ToleranceError),
}

/// The joint named `name` (its identifier, `knee`, or an anatomical name, `tibiofemoral`).
pub fn find_joint(name: &str) -> Result<&'static JointInfo, AnatomyError> {
    AnatomicalJoint::from_id(name)
        .map(AnatomicalJoint::info)
        .ok_or_else(|| AnatomyError::UnknownJoint {
            name: name.to_string(),
            known: JOINTS.iter().map(|j| j.id).collect::<Vec<_>>().join(", "),
        })
}

/// The movement named `name` (`flexion`, `internal_rotation`, or a synonym).
pub fn find_movement(name: &str) -> Result<Movement, AnatomyError> {
    Movement::from_id(name).ok_or_else(|| AnatomyError::UnknownMovement {
        name: name.to_string(),
        known: Movement::ALL.map(Movement::id).join(", "),
    })
}

/// A main joint of the body.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointSummary {
    /// Identifier (`knee`).
    pub id: &'static str,
    /// Name as a biomechanist writes it (`knee (tibiofemoral)`).
    pub name: &'static str,
    /// The articulating bones.
    pub bones: &'static [&'static str],
    /// Anatomical type (`hinge`).
    pub class: &'static str,
    /// Structural class (`diarthrosis`).
    pub structural_class: &'static str,
    /// The engineering joint it is modelled as (`revolute`).
    pub engineering_joint: &'static str,
    /// Degrees of freedom of that model.
    pub dof: usize,
    /// The movements it allows, by identifier.
    pub movements: Vec<&'static str>,
    /// Remarks.
    pub note: &'static str,
}

impl JointSummary {
    fn of(j: &JointInfo) -> Self {
        JointSummary {
            id: j.id,
            name: j.name,
            bones: j.bones,
            class: j.class.id(),
            structural_class: j.class.structural_class().id(),
            engineering_joint: j.engineering.id(),
            dof: j.dof,
            movements: j.movements.iter().map(|m| m.id()).collect(),
            note: j.note,
        }
    }
}

/// The main joints of the body.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Joints {
    /// In the table's order.
    pub joints: Vec<JointSummary>,
}

/// The main joints of the body ([`JOINTS`]).
pub fn joints() -> Joints {
    Joints {
        joints: JOINTS.iter().map(JointSummary::of).collect(),
    }
}

/// A normal excursion of a joint in one direction from the anatomical position.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RangeEntry {
    /// The joint's identifier.
    pub joint: &'static str,
    /// The movement's identifier.
    pub movement: &'static str,
    /// Excursion from 0° (anatomical position) as the table prints it, degrees.
    pub excursion_deg: f64,
    /// The table (`AAOS`, `Merck`, …).
    pub source: &'static str,
    /// Its citation.
    pub citation: &'static str,
    /// How the value was read.
    pub note: &'static str,
}

impl RangeEntry {
    fn of(r: &RangeOfMotion) -> Self {
        RangeEntry {
            joint: r.joint.id(),
            movement: r.movement.id(),
            excursion_deg: r.excursion_deg,
            source: source_id(r.source),
            citation: r.source.citation(),
            note: r.note,
        }
    }
}

/// The short name of a range-of-motion table: `AAOS`, `AMA`, `Merck`, `VA 38 CFR`, `Kurz`.
pub fn source_id(s: RomSource) -> &'static str {
    match s {
        RomSource::AaosNorkinWhite => "AAOS",
        RomSource::AmaNorkinWhite => "AMA",
        RomSource::MerckManual => "Merck",
        RomSource::Va38Cfr => "VA 38 CFR",
        RomSource::Kurz => "Kurz",
        #[allow(unreachable_patterns)]
        _ => "other",
    }
}

/// A muscle or group, by identifier and name.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MuscleEntry {
    /// Identifier (`biceps_brachii`).
    pub id: &'static str,
    /// Name as a biomechanist writes it.
    pub name: String,
    /// For a group, its members' identifiers.
    pub members: &'static [&'static str],
}

impl MuscleEntry {
    fn of(m: &MuscleInfo) -> Self {
        MuscleEntry {
            id: m.id,
            name: m.name(),
            members: m.members,
        }
    }
}

/// One movement of a joint: its normal range and the muscles that produce it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MovementDetail {
    /// The movement's identifier.
    pub movement: &'static str,
    /// Its normal range in the preferred table, when one lists it.
    pub range_of_motion: Option<RangeEntry>,
    /// The agonists.
    pub muscles: Vec<MuscleEntry>,
}

/// One joint, its movements, their ranges and agonists.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointDetail {
    /// The joint.
    #[serde(flatten)]
    pub joint: JointSummary,
    /// Per movement, in the joint's order.
    pub by_movement: Vec<MovementDetail>,
}

/// The joint named `name` with, for each movement, its normal range and agonists.
///
/// ```
/// let knee = borelli_io::tools::anatomy::joint("tibiofemoral")?;
/// assert_eq!(knee.joint.id, "knee");
/// let flexion = knee.by_movement.iter().find(|m| m.movement == "flexion").unwrap();
/// assert!(flexion.muscles.iter().any(|m| m.id == "hamstrings"));
/// # Ok::<(), borelli_io::tools::anatomy::AnatomyError>(())
/// ```
pub fn joint(name: &str) -> Result<JointDetail, AnatomyError> {
    let j = find_joint(name)?;
    let by_movement = j
        .movements
        .iter()
        .map(|&m| MovementDetail {
            movement: m.id(),
            range_of_motion: range_of_motion(j.joint, m).map(RangeEntry::of),
            muscles: muscles_for(j.joint, m)
                .into_iter()
                .map(MuscleEntry::of)
                .collect(),
        })
        .collect();
    Ok(JointDetail {
        joint: JointSummary::of(j),
        by_movement,
    })
}

/// Normal ranges of motion.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RangesOfMotion {
    /// The joint asked for, by identifier; `None` for every joint.
    pub joint: Option<&'static str>,
    /// The joint's name.
    #[serde(skip)]
    pub joint_name: Option<&'static str>,
    /// The movement asked for; `None` for every movement.
    pub movement: Option<&'static str>,
    /// Whether every table that lists a motion is given, not only the preferred one.
    pub all_sources: bool,
    /// The excursions.
    pub ranges: Vec<RangeEntry>,
}

/// The normal ranges of motion of `joint` (every joint when `None`), in `movement` only when
/// given, from the preferred table of each motion (AAOS for the upper limb, the Merck Manual for
/// the lower limb, Kurz for the spine) or, with `all_sources`, from every table that lists it.
///
/// ```
/// let elbow = borelli_io::tools::anatomy::ranges_of_motion(Some("elbow"), Some("flexion"), false)?;
/// assert_eq!(elbow.ranges[0].excursion_deg, 150.0);
/// # Ok::<(), borelli_io::tools::anatomy::AnatomyError>(())
/// ```
pub fn ranges_of_motion(
    joint: Option<&str>,
    movement: Option<&str>,
    all_sources: bool,
) -> Result<RangesOfMotion, AnatomyError> {
    let chosen: Vec<&JointInfo> = match joint {
        Some(name) => vec![find_joint(name)?],
        None => JOINTS.iter().collect(),
    };
    let wanted = movement.map(find_movement).transpose()?;
    let mut ranges = Vec::new();
    for j in &chosen {
        for &m in j.movements {
            if wanted.is_some_and(|x| x != m) {
                continue;
            }
            if all_sources {
                ranges.extend(
                    ALL_TABLES
                        .iter()
                        .filter_map(|t| range_of_motion_in(t, j.joint, m))
                        .map(RangeEntry::of),
                );
            } else if let Some(r) = range_of_motion(j.joint, m) {
                ranges.push(RangeEntry::of(r));
            }
        }
    }
    if ranges.is_empty() {
        let what = match (joint, movement) {
            (Some(j), Some(m)) => format!("{m} of the {j}"),
            (Some(j), None) => format!("the {j}"),
            (None, Some(m)) => m.to_string(),
            (None, None) => "any joint".into(),
        };
        return Err(AnatomyError::NoRange { what });
    }
    let one = joint.map(|_| chosen[0]);
    Ok(RangesOfMotion {
        joint: one.map(|j| j.id),
        joint_name: one.map(|j| j.name),
        movement: wanted.map(Movement::id),
        all_sources,
        ranges,
    })
}

/// The agonists of one movement.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MovementMuscles {
    /// The movement's identifier.
    pub movement: &'static str,
    /// The muscles that produce it.
    pub muscles: Vec<MuscleEntry>,
}

/// The muscles that move a joint, by movement.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointMuscles {
    /// The joint's identifier.
    pub joint: &'static str,
    /// The joint's name.
    #[serde(skip)]
    pub joint_name: &'static str,
    /// Per movement.
    pub movements: Vec<MovementMuscles>,
}

/// The muscles that produce `movement` at `joint` (every movement of the joint when `None`).
///
/// ```
/// let knee = borelli_io::tools::anatomy::muscles_moving("knee", Some("flexion"))?;
/// assert!(knee.movements[0].muscles.iter().any(|m| m.id == "gastrocnemius"));
/// # Ok::<(), borelli_io::tools::anatomy::AnatomyError>(())
/// ```
pub fn muscles_moving(joint: &str, movement: Option<&str>) -> Result<JointMuscles, AnatomyError> {
    let j = find_joint(joint)?;
    let movements: Vec<Movement> = match movement {
        Some(name) => {
            let m = find_movement(name)?;
            if !j.movements.contains(&m) {
                return Err(AnatomyError::NoSuchMovement {
                    joint: j.name,
                    movement: m.display_name(),
                    movements: j
                        .movements
                        .iter()
                        .map(|m| m.id())
                        .collect::<Vec<_>>()
                        .join(", "),
                });
            }
            vec![m]
        }
        None => j.movements.to_vec(),
    };
    Ok(JointMuscles {
        joint: j.id,
        joint_name: j.name,
        movements: movements
            .into_iter()
            .map(|m| MovementMuscles {
                movement: m.id(),
                muscles: muscles_for(j.joint, m)
                    .into_iter()
                    .map(MuscleEntry::of)
                    .collect(),
            })
            .collect(),
    })
}

/// A movement a muscle produces at a joint.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MuscleAction {
    /// The joint's identifier.
    pub joint: &'static str,
    /// The movement's identifier.
    pub movement: &'static str,
}

/// What one muscle or group does.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MuscleActions {
    /// Its identifier.
    pub muscle: &'static str,
    /// Its name.
    pub name: String,
    /// For a group, its members' identifiers.
    pub members: &'static [&'static str],
    /// The movements it produces.
    pub actions: Vec<MuscleAction>,
}

/// The actions of the muscle or group named `name` (`biceps_brachii`, `hamstrings`).
pub fn muscle_actions(name: &str) -> Result<MuscleActions, AnatomyError> {
    let info = muscle(name).ok_or_else(|| AnatomyError::UnknownMuscle {
        name: name.to_string(),
    })?;
    Ok(MuscleActions {
        muscle: info.id,
        name: info.name(),
        members: info.members,
        actions: actions_of(info.id)
            .into_iter()
            .map(|(j, m)| MuscleAction {
                joint: j.id(),
                movement: m.id(),
            })
            .collect(),
    })
}

/// One anatomical joint type and how it is modelled.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointType {
    /// Identifier (`hinge`).
    #[serde(rename = "type")]
    pub id: &'static str,
    /// Structural class.
    pub structural_class: &'static str,
    /// The tissue that joins the bones.
    pub tissue: &'static str,
    /// Other names.
    pub synonyms: &'static [&'static str],
    /// The anatomists' axial class (`uniaxial`), synovial joints only.
    pub axial_class: Option<String>,
    /// The engineering joint.
    pub engineering_joint: &'static str,
    /// Its degrees of freedom.
    pub dof: usize,
    /// Example joints.
    pub examples: &'static [&'static str],
    /// Remarks.
    pub note: &'static str,
}

/// The classification of joints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Classification {
    /// One entry per anatomical type.
    pub types: Vec<JointType>,
}

/// The classification of joints ([`CLASSIFICATION`], NotesBook §2.2).
pub fn classification() -> Classification {
    Classification {
        types: CLASSIFICATION
            .iter()
            .map(|c| JointType {
                id: c.id,
                structural_class: c.structural.id(),
                tissue: c.structural.tissue(),
                synonyms: c.synonyms,
                axial_class: c.axial.map(|a| format!("{a:?}").to_lowercase()),
                engineering_joint: c.engineering.id(),
                dof: c.engineering.dof(),
                examples: c.examples,
                note: c.note,
            })
            .collect(),
    }
}

/// One activity of the typical-accelerations table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Activity {
    /// The activity.
    pub activity: &'static str,
    /// Its accelerations as printed, g.
    pub printed: &'static str,
    /// The largest magnitude it reaches, g.
    pub peak_g: f64,
    /// How the acceleration placed compares with it (`exceeds`, `within`, `below`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub comparison: Option<&'static str>,
}

/// An acceleration set against the table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlacedAcceleration {
    /// Its magnitude, g.
    pub g: f64,
    /// Its magnitude, m/s².
    pub m_s2: f64,
    /// Above the roller-coaster design limit.
    pub exceeds_roller_coaster_limit: bool,
    /// Above every activity of the table.
    pub exceeds_every_activity: bool,
    /// The activities whose largest acceleration it exceeds.
    #[serde(skip)]
    pub exceeded: Vec<&'static str>,
}

/// Typical accelerations in human activities, and where one acceleration falls among them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Accelerations {
    /// In the table's order.
    pub activities: Vec<Activity>,
    /// The roller-coaster design limit, g.
    pub roller_coaster_limit_g: f64,
    /// The acceleration placed, when one was given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub placed: Option<PlacedAcceleration>,
}

/// Typical accelerations in human activities (Norton 2008, NotesBook §4.1.5) and, when `g` is
/// given (multiples of 9.80665 m/s²), how that magnitude compares with each.
///
/// ```
/// let pitch = borelli_io::tools::anatomy::accelerations(Some(58.4))?; // the §4.1.3 softball pitch
/// assert!(pitch.placed.unwrap().exceeds_every_activity);
/// # Ok::<(), borelli_io::tools::anatomy::AnatomyError>(())
/// ```
pub fn accelerations(g: Option<f64>) -> Result<Accelerations, AnatomyError> {
    let placement = g.map(place_acceleration_g).transpose()?;
    let activities = TYPICAL_ACCELERATIONS
        .iter()
        .enumerate()
        .map(|(k, a)| Activity {
            activity: a.activity,
            printed: a.printed,
            peak_g: a.peak_g(),
            comparison: placement.as_ref().map(|p| match p.activities[k].1 {
                Comparison::Exceeds => "exceeds",
                Comparison::Within => "within",
                Comparison::Below => "below",
                #[allow(unreachable_patterns)]
                _ => "other",
            }),
        })
        .collect();
    Ok(Accelerations {
        activities,
        roller_coaster_limit_g: ROLLER_COASTER_LIMIT_G,
        placed: placement.map(|p| PlacedAcceleration {
            g: p.g,
            m_s2: p.metres_per_second_squared,
            exceeds_roller_coaster_limit: p.exceeds_roller_coaster_limit,
            exceeds_every_activity: p.exceeds_all(),
            exceeded: p.exceeded(),
        }),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_elbow_flexes_150_degrees_in_the_aaos_table() {
        let r = ranges_of_motion(Some("humeroulnar"), None, false).unwrap();
        assert_eq!(r.joint, Some("elbow"));
        let flexion = r.ranges.iter().find(|r| r.movement == "flexion").unwrap();
        assert_eq!((flexion.excursion_deg, flexion.source), (150.0, "AAOS"));
        let every = ranges_of_motion(Some("elbow"), Some("flexion"), true).unwrap();
        assert!(every.ranges.len() > 1);
    }

    #[test]
    fn unknown_names_and_impossible_movements_are_refused_naming_them() {
        let e = joint("kneee").unwrap_err();
        assert!(e.to_string().contains("kneee") && e.to_string().contains("knee,"));
        let e = muscles_moving("knee", Some("pronation")).unwrap_err();
        assert!(matches!(e, AnatomyError::NoSuchMovement { .. }), "{e}");
        assert!(matches!(
            muscle_actions("tail").unwrap_err(),
            AnatomyError::UnknownMuscle { .. }
        ));
        assert!(accelerations(Some(f64::NAN)).is_err());
    }

    #[test]
    fn a_58_g_pitch_exceeds_the_roller_coaster_limit() {
        let a = accelerations(Some(58.4)).unwrap();
        let placed = a.placed.unwrap();
        assert!((placed.m_s2 - 58.4 * 9.80665).abs() < 1e-9);
        assert!(placed.exceeds_roller_coaster_limit);
        assert!(a.activities.iter().all(|x| x.comparison == Some("exceeds")));
    }
}
