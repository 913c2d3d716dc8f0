//! The muscles of an `.osim` model's `ForceSet`: Hill-type parameters and curve sets, and the
//! points of their `GeometryPath`s as muscle attachment points of the model.

use std::collections::HashSet;

use crate::xml_tree::Node;
use borelli_core::model::CoordinateFunction;
use borelli_core::model::{
    LocationFunction, ModelBuilder, MovingLocation, MuscleCapacity, MuscleSpec, PathPointKind,
    PathPointSpec, PathWrapSpec, PointKind, PointSpec, WrapMethod,
};
use borelli_core::muscle::{
    ActivationDynamics, CurveSet, DeGroote2016Curves, MuscleTendonParameters, TendonModel,
    Thelen2003Curves, DE_GROOTE_2016_TANH_STEEPNESS,
};
use borelli_core::spatial::Vec3;

use super::error::OpenSimFileError;
use super::function::read_function;
use super::model::{objects, resolve_path, CoordinateRef, OsimParts, Reader};
use super::xml::child;

/// Which OpenSim muscle class a muscle is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum OsimMuscleKind {
    /// `Thelen2003Muscle`.
    Thelen2003,
    /// `Millard2012EquilibriumMuscle`.
    Millard2012Equilibrium,
    /// `DeGrooteFregly2016Muscle`.
    DeGrooteFregly2016,
    /// Another class whose name ends in `Muscle`, read by the properties every muscle has.
    Other(String),
}

/// A muscle of an `.osim` model: its Hill-type parameters and what the file says of its curves
/// and activation.
#[derive(Debug, Clone, PartialEq)]
pub struct OsimMuscle {
    /// The muscle's name, also its name in the model.
    pub name: String,
    /// The OpenSim class.
    pub kind: OsimMuscleKind,
    /// `max_isometric_force` (N), `optimal_fiber_length` (m), `tendon_slack_length` (m),
    /// `pennation_angle_at_optimal` (rad, 0 when absent), `max_contraction_velocity`
    /// (optimal fibre lengths per second, 10 when absent).
    pub parameters: MuscleTendonParameters,
    /// Thelen 2003 curves with the file's `KshapeActive`, `KshapePassive`, `FmaxMuscleStrain`,
    /// `FmaxTendonStrain`, `Af` and `Flen` (OpenSim's defaults 0.45, 5, 0.6, 0.033, 0.25, 1.8 for
    /// those absent); De Groote 2016 curves with the file's `passive_fiber_strain_at_one_norm_force`
    /// and `tendon_strain_at_one_norm_force`; `None` for classes whose curves Borelli lacks
    /// (Millard 2012's quintic Bézier curves), with a warning.
    pub curves: Option<CurveSet>,
    /// Activation dynamics with the file's `activation_time_constant` and
    /// `deactivation_time_constant`: Thelen 2003's law for Thelen and Millard muscles (OpenSim's
    /// first-order activation of both), De Groote 2016's for De Groote–Fregly muscles; `None` for
    /// other classes.
    pub activation: Option<ActivationDynamics>,
    /// Rigid when the file sets `ignore_tendon_compliance`, otherwise compliant.
    pub tendon: TendonModel,
}

/// Reads the `ForceSet`: every `*Muscle` becomes a model muscle through the points of its path
/// that the core represents, and an [`OsimMuscle`] (unless `parts` leaves the muscles out: then
/// only its name is returned, second); every other force is a warning.
///
/// Path points: each becomes a muscle attachment point at its `location` in its
/// `socket_parent_frame`, named as in the file (or `muscle/point` when that name is taken). A
/// `PathPoint` is fixed; a `ConditionalPathPoint` takes part while its `socket_coordinate` lies in
/// its `range`; a `MovingPathPoint` moves with the coordinates of its `x_location`, `y_location`
/// and `z_location` functions (its point's location is where it lies at their default values).
/// Each `PathWrap` wraps the path over its `wrap_object` between the path points of its 1-based
/// `range` (`-1` for the first or last point), with its `method`; a method other than `hybrid`
/// on an ellipsoid is a warning (Borelli wraps ellipsoids by the hybrid method). A wrap over a
/// surface left out of the model (inactive, as OpenSim leaves it out too, or of a class not
/// read) is dropped. A muscle left with fewer than two points that are always active is not
/// added, with a warning.
pub(super) fn read_force_set(
    reader: &mut Reader,
    model: Node,
    builder: &mut ModelBuilder,
    point_names: &mut HashSet<String>,
    parts: OsimParts,
) -> Result<(Vec<OsimMuscle>, Vec<String>), OpenSimFileError> {
    let (mut muscles, mut unread) = (Vec::new(), Vec::new());
    for force in objects(model, "ForceSet") {
        let tag = force.tag_name();
        if tag.ends_with("Muscle") && !parts.muscles {
            unread.push(force.attribute("name").unwrap_or(tag).to_string());
            continue;
        }
        if !tag.ends_with("Muscle") {
            reader.warn(
                force,
                "is not represented: Borelli reads the muscles of a ForceSet only".into(),
            );
            continue;
        }
        let name = reader.name(force)?;
        reader.place(&name, force);
        let muscle = muscle(reader, force, name.clone())?;
        let points = path_points(reader, force, &name, point_names)?;
        let wraps = path_wraps(reader, force, &name, points.len())?;
        let always = points
            .iter()
            .filter(|(_, k)| !matches!(k, PathPointKind::Conditional { .. }))
            .count();
        if always < 2 {
            reader.warn(
                force,
                format!(
                    "is not added to the model: only {always} of its path points are always \
                     active and can be represented"
                ),
            );
            continue;
        }
        let mut path = Vec::with_capacity(points.len());
        for (point, kind) in points {
            path.push(PathPointSpec {
                point: point.name.clone(),
                kind,
            });
            builder.add_point(point);
        }
        builder.add_muscle(
            MuscleSpec::through(name, path)
                .with_wraps(wraps)
                .with_capacity(MuscleCapacity {
                    pcsa: None,
                    max_isometric_force: Some(muscle.parameters.max_isometric_force),
                    pennation_angle: muscle.parameters.pennation_at_optimum,
                }),
        );
        muscles.push(muscle);
    }
    Ok((muscles, unread))
}

fn muscle(reader: &mut Reader, node: Node, name: String) -> Result<OsimMuscle, OpenSimFileError> {
    let xml = reader.xml;
    let tag = node.tag_name();
    let kind = match tag {
        "Thelen2003Muscle" => OsimMuscleKind::Thelen2003,
        "Millard2012EquilibriumMuscle" => OsimMuscleKind::Millard2012Equilibrium,
        "DeGrooteFregly2016Muscle" => OsimMuscleKind::DeGrooteFregly2016,
        other => OsimMuscleKind::Other(other.to_string()),
    };
    let required = |tag: &str| -> Result<f64, OpenSimFileError> {
        xml.number(node, tag)?
            .ok_or_else(|| OpenSimFileError::Missing {
                at: xml.at(node),
                what: format!("<{tag}> of muscle '{name}'"),
            })
    };
    let parameters = MuscleTendonParameters {
        max_isometric_force: required("max_isometric_force")?,
        optimal_fibre_length: required("optimal_fiber_length")?,
        tendon_slack_length: required("tendon_slack_length")?,
        pennation_at_optimum: xml
            .number(node, "pennation_angle_at_optimal")?
            .unwrap_or(0.0),
        max_contraction_velocity: xml
            .number(node, "max_contraction_velocity")?
            .unwrap_or(10.0),
    };
    let invalid = |what: String| OpenSimFileError::Invalid {
        at: xml.at(node),
        expected: format!("valid parameters of muscle '{name}'"),
        found: what,
    };
    parameters.validate().map_err(|e| invalid(e.to_string()))?;
    let or = |tag: &str, default: f64| -> Result<f64, OpenSimFileError> {
        Ok(xml.number(node, tag)?.unwrap_or(default))
    };
    let (curves, activation) = match kind {
        OsimMuscleKind::Thelen2003 => (
            Some(CurveSet::Thelen2003(Thelen2003Curves {
                active_shape: or("KshapeActive", 0.45)?,
                passive_shape: or("KshapePassive", 5.0)?,
                passive_strain_at_one_norm_force: or("FmaxMuscleStrain", 0.6)?,
                tendon_strain_at_one_norm_force: or("FmaxTendonStrain", 0.033)?,
                force_velocity_curvature: or("Af", 0.25)?,
                lengthening_plateau: or("Flen", 1.8)?,
            })),
            Some(
                ActivationDynamics::thelen_2003(
                    or("activation_time_constant", 0.01)?,
                    or("deactivation_time_constant", 0.04)?,
                )
                .map_err(|e| invalid(e.to_string()))?,
            ),
        ),
        OsimMuscleKind::DeGrooteFregly2016 => (
            Some(CurveSet::DeGroote2016(DeGroote2016Curves {
                passive_strain_at_one_norm_force: or(
                    "passive_fiber_strain_at_one_norm_force",
                    0.6,
                )?,
                tendon_strain_at_one_norm_force: or("tendon_strain_at_one_norm_force", 0.049)?,
            })),
            Some(
                ActivationDynamics::de_groote_2016(
                    or("activation_time_constant", 0.015)?,
                    or("deactivation_time_constant", 0.060)?,
                    DE_GROOTE_2016_TANH_STEEPNESS,
                )
                .map_err(|e| invalid(e.to_string()))?,
            ),
        ),
        OsimMuscleKind::Millard2012Equilibrium => (
            None,
            Some(
                ActivationDynamics::thelen_2003(
                    or("activation_time_constant", 0.01)?,
                    or("deactivation_time_constant", 0.04)?,
                )
                .map_err(|e| invalid(e.to_string()))?,
            ),
        ),
        OsimMuscleKind::Other(_) => (None, None),
    };
    if let Some(curves) = &curves {
        curves.validate().map_err(|e| invalid(e.to_string()))?;
    } else {
        reader.warn(
            node,
            format!(
                "Borelli has no curve set for <{tag}>: its parameters and path are read, its \
                 curves are not"
            ),
        );
    }
    let tendon = if xml.flag(node, "ignore_tendon_compliance")? == Some(true) {
        TendonModel::Rigid
    } else {
        TendonModel::Compliant
    };
    Ok(OsimMuscle {
        name,
        kind,
        parameters,
        curves,
        activation,
        tendon,
    })
}

/// The representable points of a muscle's path, origin first, each with how it takes part;
/// warnings for the others and for its wraps.
fn path_points(
    reader: &mut Reader,
    node: Node,
    muscle: &str,
    point_names: &mut HashSet<String>,
) -> Result<Vec<(PointSpec, PathPointKind<String>)>, OpenSimFileError> {
    let xml = reader.xml;
    let Some(path) = child(node, "GeometryPath") else {
        return Ok(Vec::new());
    };
    let path_name = path.attribute("name").unwrap_or("geometrypath");
    let owner = format!("/forceset/{muscle}/{path_name}");
    let mut points = Vec::new();
    for point in objects(path, "PathPointSet") {
        let tag = point.tag_name();
        let name = reader.name(point)?;
        let socket = xml.required(point, "socket_parent_frame", "a path point")?;
        let point_owner = format!("{owner}/{name}");
        let (body, pose) = reader.frame_in_body(&point_owner, &socket, point)?;
        let location = reader.vec3(point, "location")?.unwrap_or_else(Vec3::zeros);
        let (location, kind) = match tag {
            "PathPoint" => (location, PathPointKind::Fixed),
            "ConditionalPathPoint" => {
                let coordinate =
                    coordinate_socket(reader, point, &point_owner, "socket_coordinate")?;
                let (lo, hi) =
                    xml.pair(point, "range")?
                        .ok_or_else(|| OpenSimFileError::Missing {
                            at: xml.at(point),
                            what: format!("<range> of ConditionalPathPoint '{name}'"),
                        })?;
                (
                    location,
                    PathPointKind::Conditional {
                        coordinate: coordinate.name,
                        range: [lo, hi],
                    },
                )
            }
            "MovingPathPoint" => moving_point(reader, point, &point_owner, location, pose)?,
            other => {
                reader.warn(
                    point,
                    format!("of muscle '{muscle}' is left out of its path: <{other}> is not read"),
                );
                continue;
            }
        };
        let point_name = if point_names.contains(&name) {
            format!("{muscle}/{name}")
        } else {
            name
        };
        point_names.insert(point_name.clone());
        reader.place(&point_name, point);
        points.push((
            PointSpec {
                name: point_name,
                body,
                location: pose.transform_point(&location),
                kind: PointKind::MuscleAttachment,
            },
            kind,
        ));
    }
    Ok(points)
}

/// The `PathWrapSet` of a muscle whose path has `points` points, as wraps of the model.
fn path_wraps(
    reader: &mut Reader,
    node: Node,
    muscle: &str,
    points: usize,
) -> Result<Vec<PathWrapSpec>, OpenSimFileError> {
    let xml = reader.xml;
    let Some(path) = child(node, "GeometryPath") else {
        return Ok(Vec::new());
    };
    let mut wraps = Vec::new();
    for wrap in objects(path, "PathWrapSet") {
        let (_, object) =
            xml.text_of(wrap, "wrap_object")
                .ok_or_else(|| OpenSimFileError::Missing {
                    at: xml.at(wrap),
                    what: format!("<wrap_object> of a PathWrap of muscle '{muscle}'"),
                })?;
        let object = object.trim().to_string();
        if reader.unread_wraps.contains(&object) {
            continue;
        }
        let method = match xml
            .text_of(wrap, "method")
            .map(|(n, t)| (n, t.trim().to_string()))
        {
            None => WrapMethod::Hybrid,
            Some((_, m)) if m == "hybrid" => WrapMethod::Hybrid,
            Some((_, m)) if m == "midpoint" => WrapMethod::Midpoint,
            Some((_, m)) if m == "axial" => WrapMethod::Axial,
            Some((element, m)) => {
                return Err(OpenSimFileError::Invalid {
                    at: xml.at(element),
                    expected: "a wrap method: hybrid, midpoint or axial".into(),
                    found: format!("'{m}'"),
                })
            }
        };
        if method != WrapMethod::Hybrid {
            reader.warn(
                wrap,
                format!(
                    "muscle '{muscle}' asks for the {method:?} method over '{object}': Borelli \
                     wraps ellipsoids by the hybrid method (other shapes have one method)"
                ),
            );
        }
        // OpenSim's 1-based range; below 1 means the first (or last) point.
        let range = match xml.pair(wrap, "range")? {
            None => None,
            Some((a, b)) if a < 1.0 && b < 1.0 => None,
            Some((a, b)) => {
                let last = points.saturating_sub(1);
                let start = if a < 1.0 { 0 } else { a as usize - 1 };
                let end = if b < 1.0 { last } else { b as usize - 1 };
                Some([start, end])
            }
        };
        wraps.push(PathWrapSpec {
            wrap_object: object,
            range,
            method,
        });
    }
    Ok(wraps)
}

/// The coordinate a path point's `<tag>` socket names, by component path (relative to `owner`)
/// or, as older files write it, by name.
fn coordinate_socket(
    reader: &Reader,
    node: Node,
    owner: &str,
    tag: &str,
) -> Result<CoordinateRef, OpenSimFileError> {
    let xml = reader.xml;
    let socket = xml.required(node, tag, "a path point")?;
    let path = resolve_path(owner, &socket);
    reader
        .coordinates
        .get(&path)
        .or_else(|| reader.coordinates.values().find(|c| c.name == socket))
        .cloned()
        .ok_or_else(|| OpenSimFileError::Invalid {
            at: xml.at(child(node, tag).unwrap_or(node)),
            expected: "the path of a coordinate".into(),
            found: format!("'{socket}'"),
        })
}

/// A `MovingPathPoint`: its `x_location`, `y_location` and `z_location` functions of the
/// coordinates their sockets name (a missing function keeps that component of `location`), in
/// the frame at `pose` on its body; and where it lies at the coordinates' default values.
fn moving_point(
    reader: &Reader,
    node: Node,
    owner: &str,
    location: Vec3,
    pose: borelli_core::spatial::Transform,
) -> Result<(Vec3, PathPointKind<String>), OpenSimFileError> {
    let xml = reader.xml;
    let read = |i: usize,
                axis: &str|
     -> Result<(LocationFunction<String>, f64), OpenSimFileError> {
        let Some(function_node) = child(node, &format!("{axis}_location"))
            .and_then(|l| l.children().find(Node::is_element))
        else {
            let function = CoordinateFunction::Constant { value: location[i] };
            return Ok((
                LocationFunction {
                    coordinate: None,
                    function,
                },
                location[i],
            ));
        };
        let function = read_function(xml, function_node)?;
        let (coordinate, value) = if function.arity() == 0 {
            (None, function.evaluate(&[], &mut []))
        } else {
            let c = coordinate_socket(reader, node, owner, &format!("socket_{axis}_coordinate"))?;
            let value = function.evaluate(&[c.default_value], &mut [0.0]);
            (Some(c.name), value)
        };
        Ok((
            LocationFunction {
                coordinate,
                function,
            },
            value,
        ))
    };
    let ((x, x0), (y, y0), (z, z0)) = (read(0, "x")?, read(1, "y")?, read(2, "z")?);
    let at_default = Vec3::new(x0, y0, z0);
    Ok((
        at_default,
        PathPointKind::Moving(Box::new(MovingLocation {
            frame: pose,
            location: [x, y, z],
        })),
    ))
}
