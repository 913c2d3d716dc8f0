//! What a model holds, as values: its bodies, joints, coordinates, couplers, points and muscles
//! ([`model_info`]), its mobility by Grübler's or Kutzbach's equation ([`model_mobility`],
//! NotesBook §4.1.1), and the built-in models a name can pick ([`built_in_models`]).

use borelli_core::kinematics::{mobility, MobilityFormula};
use borelli_core::model::{
    Coordinate, CoordinateFunction, CoordinateKind, Model, PathPointKind, PointKind,
};
use borelli_core::models::registry::BUILT_IN_MODELS;
use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};

use super::units::{to_user, unit};

/// A model's contents, SI throughout (a coordinate's range and default serialize in degrees or
/// metres by its kind).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelInfo {
    /// The model's name.
    pub name: String,
    /// Configuration size.
    pub nq: usize,
    /// Velocity size (degrees of freedom).
    pub nv: usize,
    /// Whether every joint moves in the XY plane.
    pub planar: bool,
    /// Sum of the bodies' masses, kg.
    pub total_mass_kg: f64,
    /// Gravity in the ground frame, m/s².
    pub gravity_m_s2: [f64; 3],
    /// The bodies, ground left out, in tree order.
    pub bodies: Vec<BodyInfo>,
    /// The joints, in tree order.
    pub joints: Vec<JointInfo>,
    /// The coordinates, in the model's order.
    pub coordinates: Vec<CoordinateInfo>,
    /// The coordinates that follow others.
    pub couplers: Vec<CouplerInfo>,
    /// The named points on the bodies.
    pub points: Vec<PointInfo>,
    /// The muscles and their paths.
    pub muscles: Vec<MuscleInfo>,
}

/// A body's inertial properties.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BodyInfo {
    /// Its name.
    pub name: String,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Centre of mass in the body frame, m.
    pub centre_of_mass_m: [f64; 3],
    /// Inertia tensor about the centre of mass, body axes, kg·m², row by row.
    pub inertia_kg_m2: [[f64; 3]; 3],
}

/// A joint: its kind, the bodies it joins and its coordinates.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointInfo {
    /// Its name.
    pub name: String,
    /// `revolute`, `custom`, … ([`borelli_core::model::JointKind::type_name`]).
    #[serde(rename = "type")]
    pub kind: &'static str,
    /// The parent body.
    pub parent: String,
    /// The child body.
    pub child: String,
    /// Degrees of freedom.
    pub dof: usize,
    /// Its coordinates, in order.
    pub coordinates: Vec<String>,
    /// The joint's location in the parent body frame, m.
    pub location_in_parent_m: [f64; 3],
}

/// A coordinate: its joint, range, default and whether it is locked. Serialized with the range
/// and default in the coordinate's unit (`range_deg`, `default_deg`, or `range_m`, `default_m`).
#[derive(Debug, Clone, PartialEq)]
pub struct CoordinateInfo {
    /// Its name.
    pub name: String,
    /// Its joint.
    pub joint: String,
    /// Angle or length.
    pub kind: CoordinateKind,
    /// `[min, max]`, rad or m.
    pub range: [f64; 2],
    /// Default value, rad or m.
    pub default_value: f64,
    /// Held at its default.
    pub locked: bool,
}

impl CoordinateInfo {
    /// `deg` or `m`.
    pub fn unit(&self) -> &'static str {
        unit(self.kind)
    }

    /// `value` (rad or m) in the coordinate's unit (deg or m).
    pub fn user_value(&self, value: f64) -> f64 {
        to_user(self.kind, value)
    }
}

impl Serialize for CoordinateInfo {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let u = self.unit();
        let mut map = s.serialize_map(Some(6))?;
        map.serialize_entry("name", &self.name)?;
        map.serialize_entry("joint", &self.joint)?;
        map.serialize_entry(
            "kind",
            match self.kind {
                CoordinateKind::Rotational => "rotational",
                CoordinateKind::Translational => "translational",
            },
        )?;
        map.serialize_entry(
            &format!("range_{u}"),
            &self.range.map(|v| self.user_value(v)),
        )?;
        map.serialize_entry(
            &format!("default_{u}"),
            &self.user_value(self.default_value),
        )?;
        map.serialize_entry("locked", &self.locked)?;
        map.end()
    }
}

/// A coordinate that follows another, `dependent = function(independent)`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CouplerInfo {
    /// Its name.
    pub name: String,
    /// The coordinate that follows.
    pub dependent: String,
    /// The coordinate it follows.
    pub independent: String,
    /// The function's kind, as OpenSim names its classes ([`function_name`]).
    pub function: &'static str,
}

/// A named point fixed on a body.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointInfo {
    /// Its name.
    pub name: String,
    /// Its body.
    pub body: String,
    /// `muscle attachment`, `marker` or `landmark`.
    pub kind: &'static str,
    /// Location in the body frame, m.
    pub location_m: [f64; 3],
}

/// A muscle's path.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MuscleInfo {
    /// Its name.
    pub name: String,
    /// The path's points, origin first.
    pub path: Vec<String>,
    /// Per path point: `fixed`, `conditional` or `moving`.
    pub point_kinds: Vec<&'static str>,
    /// The wrap surfaces the path wraps over, in order.
    pub wraps: Vec<String>,
    /// Per path point, for a conditional one: the coordinate and range (rad or m) in which it
    /// takes part in the path.
    #[serde(skip)]
    pub active_while: Vec<Option<(String, [f64; 2])>>,
}

/// Everything `model` holds, by name.
///
/// ```
/// use borelli_io::{load_model, ModelOptions};
/// let arm = load_model("notesbook-arm", &ModelOptions::default())?.model;
/// let info = borelli_io::tools::model_info::model_info(&arm);
/// assert_eq!((info.nv, info.bodies.len(), info.muscles.len()), (3, 3, 2));
/// # Ok::<(), borelli_io::LoadError>(())
/// ```
pub fn model_info(model: &Model) -> ModelInfo {
    let v3 = |v: &borelli_core::spatial::Vec3| [v.x, v.y, v.z];
    let bodies = model
        .bodies()
        .iter()
        .skip(1)
        .map(|b| BodyInfo {
            name: b.name.clone(),
            mass_kg: b.mass,
            centre_of_mass_m: v3(&b.centre_of_mass),
            inertia_kg_m2: std::array::from_fn(|r| std::array::from_fn(|k| b.inertia[(r, k)])),
        })
        .collect();
    let joints = model
        .joints()
        .iter()
        .map(|j| JointInfo {
            name: j.name.clone(),
            kind: j.kind.type_name(),
            parent: model.body(j.parent).name.clone(),
            child: model.body(j.child).name.clone(),
            dof: j.nv(),
            coordinates: j
                .v_range()
                .map(|k| model.coordinates()[k].name.clone())
                .collect(),
            location_in_parent_m: v3(&j.parent_offset.translation),
        })
        .collect();
    let coordinates = model
        .coordinates()
        .iter()
        .map(|c: &Coordinate| CoordinateInfo {
            name: c.name.clone(),
            joint: model.joints()[c.joint.0].name.clone(),
            kind: c.kind,
            range: c.range,
            default_value: c.default_value,
            locked: c.locked,
        })
        .collect();
    let couplers = model
        .couplers()
        .iter()
        .map(|c| CouplerInfo {
            name: c.name.clone(),
            dependent: model.coordinate(c.dependent).name.clone(),
            independent: model.coordinate(c.independent).name.clone(),
            function: function_name(&c.function),
        })
        .collect();
    let points = model
        .points()
        .iter()
        .map(|p| PointInfo {
            name: p.name.clone(),
            body: model.body(p.body).name.clone(),
            kind: point_kind(p.kind),
            location_m: v3(&p.location),
        })
        .collect();
    let muscles = model
        .muscles()
        .iter()
        .map(|m| MuscleInfo {
            name: m.name.clone(),
            path: m
                .path
                .iter()
                .map(|p| model.point(p.point).name.clone())
                .collect(),
            point_kinds: m
                .path
                .iter()
                .map(|p| match p.kind {
                    PathPointKind::Fixed => "fixed",
                    PathPointKind::Conditional { .. } => "conditional",
                    PathPointKind::Moving { .. } => "moving",
                })
                .collect(),
            wraps: m
                .wraps
                .iter()
                .map(|w| model.wrap_object(w.wrap_object).name.clone())
                .collect(),
            active_while: m
                .path
                .iter()
                .map(|p| match &p.kind {
                    PathPointKind::Conditional { coordinate, range } => {
                        Some((model.coordinate(*coordinate).name.clone(), *range))
                    }
                    _ => None,
                })
                .collect(),
        })
        .collect();
    ModelInfo {
        name: model.name().to_string(),
        nq: model.nq(),
        nv: model.nv(),
        planar: model.is_planar(),
        total_mass_kg: model.total_mass(),
        gravity_m_s2: v3(&model.gravity()),
        bodies,
        joints,
        coordinates,
        couplers,
        points,
        muscles,
    }
}

/// What a point is for: `muscle attachment`, `marker` or `landmark`.
pub fn point_kind(kind: PointKind) -> &'static str {
    match kind {
        PointKind::MuscleAttachment => "muscle attachment",
        PointKind::Marker => "marker",
        PointKind::Landmark => "landmark",
        #[allow(unreachable_patterns)]
        _ => "other",
    }
}

/// What a coupler's function is, as OpenSim names its classes (`linear`, `natural cubic spline`,
/// `SIMM spline`, …).
pub fn function_name(function: &CoordinateFunction) -> &'static str {
    match function {
        CoordinateFunction::Constant { .. } => "constant",
        CoordinateFunction::Linear { .. } => "linear",
        CoordinateFunction::Polynomial { .. } => "polynomial",
        CoordinateFunction::LinearCombination { .. } => "linear combination",
        CoordinateFunction::NaturalCubicSpline { .. } => "natural cubic spline",
        CoordinateFunction::SimmSpline { .. } => "SIMM spline",
        CoordinateFunction::Multiplier { .. } => "multiplier",
    }
}

/// A model's mobility and the counts of links and joints it comes from (NotesBook §4.1.1):
/// Grübler's `M_P = 3(N − 1) − 2J1 − J2` for a planar model, Kutzbach's
/// `M_S = 6(N − 1) − 5J1 − 4J2 − 3J3 − 2J4 − J5` otherwise.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelMobility {
    /// The model's name.
    pub model: String,
    /// `N`: links, ground included.
    pub links: usize,
    /// `J0 … J6`: joints by degrees of freedom (index = dof).
    pub joints_by_dof: [usize; 7],
    /// The equation that applies (serialized `grubler` or `kutzbach`).
    #[serde(serialize_with = "formula_id")]
    pub formula: MobilityFormula,
    /// The equation with the counts put in (`M_P = 3(4 − 1) − 2(3) = 3`).
    pub equation: String,
    /// `M`, dof.
    pub mobility: i64,
}

fn formula_id<S: Serializer>(formula: &MobilityFormula, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(match formula {
        MobilityFormula::Grubler => "grubler",
        MobilityFormula::Kutzbach => "kutzbach",
        #[allow(unreachable_patterns)]
        _ => "other",
    })
}

/// The mobility of `model` ([`borelli_core::kinematics::mobility`]).
///
/// ```
/// use borelli_io::{load_model, ModelOptions};
/// let arm = load_model("notesbook-arm", &ModelOptions::default())?.model;
/// let m = borelli_io::tools::model_info::model_mobility(&arm);
/// assert_eq!((m.links, m.mobility), (4, 3));
/// # Ok::<(), borelli_io::LoadError>(())
/// ```
pub fn model_mobility(model: &Model) -> ModelMobility {
    let m = mobility(model);
    ModelMobility {
        model: model.name().to_string(),
        links: m.links,
        joints_by_dof: m.joints_by_dof,
        formula: m.formula,
        equation: m.equation(),
        mobility: m.mobility,
    }
}

/// The built-in models.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BuiltInModels {
    /// In the order they are listed.
    pub models: Vec<BuiltInModelInfo>,
}

/// One built-in model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BuiltInModelInfo {
    /// The name a user gives.
    pub name: &'static str,
    /// Its subjects: `male`, and `female` when it has one.
    pub subjects: Vec<&'static str>,
    /// Whether it scales to the subject's height and mass.
    pub scaled: bool,
    /// What it is and where it comes from.
    pub description: &'static str,
}

/// Every built-in model ([`borelli_core::models::registry::BUILT_IN_MODELS`]).
pub fn built_in_models() -> BuiltInModels {
    BuiltInModels {
        models: BUILT_IN_MODELS
            .iter()
            .map(|m| BuiltInModelInfo {
                name: m.name,
                subjects: if m.has_female {
                    vec!["male", "female"]
                } else {
                    vec!["male"]
                },
                scaled: m.scaled,
                description: m.description,
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{load_model, ModelOptions};

    #[test]
    fn the_notesbook_arm_holds_its_appendix_d_segments_and_a_mobility_of_three() {
        let arm = load_model("notesbook-arm", &ModelOptions::default())
            .unwrap()
            .model;
        let info = model_info(&arm);
        assert_eq!(info.bodies[1].name, "forearm");
        assert_eq!(info.bodies[1].mass_kg, 1.696);
        assert!((info.total_mass_kg - 5.232).abs() < 1e-12);
        let json = serde_json::to_value(&info.coordinates[0]).unwrap();
        assert_eq!(json["name"], "shoulder_flexion");
        assert!((json["range_deg"][0].as_f64().unwrap() + 140.0).abs() < 1e-9);
        let m = model_mobility(&arm);
        assert_eq!(m.joints_by_dof[1], 3);
        assert_eq!(m.equation, "M_P = 3(4 − 1) − 2(3) = 3");
        assert_eq!(serde_json::to_value(&m).unwrap()["formula"], "grubler");
    }
}
