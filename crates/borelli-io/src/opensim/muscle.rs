//! The muscles of an `.osim` model's `ForceSet`: their physiology (Hill-type parameters, curves,
//! tendon, activation) and the points of their `GeometryPath`s as muscle attachment points of the
//! model.

use std::collections::HashSet;

use crate::xml_tree::Node;
use borelli_core::model::CoordinateFunction;
use borelli_core::model::{
    LocationFunction, ModelBuilder, MovingLocation, MuscleCapacity, MuscleSpec, PathPointKind,
    PathPointSpec, PathWrapSpec, PointKind, PointSpec, WrapMethod,
};
use borelli_core::muscle::{
    ActivationDynamics, CurveSet, DeGroote2016Curves, MusclePhysiology, MuscleTendonParameters,
    TendonModel, Thelen2003Curves, DE_GROOTE_2016_ACTIVATION_TIME_CONSTANT,
    DE_GROOTE_2016_DEACTIVATION_TIME_CONSTANT, DE_GROOTE_2016_TANH_STEEPNESS,
    THELEN_2003_ACTIVATION_TIME_CONSTANT, THELEN_2003_DEACTIVATION_TIME_CONSTANT,
};
use borelli_core::spatial::Vec3;

use super::error::OpenSimFileError;
use super::function::read_function;
use super::model::{objects, resolve_path, CoordinateRef, OsimParts, Reader};
use super::xml::child;

/// τ_act of OpenSim's `Millard2012EquilibriumMuscle` (its `MuscleFirstOrderActivationDynamicModel`), s.
const MILLARD_2012_ACTIVATION_TIME_CONSTANT: f64 = 0.010;
/// τ_deact of OpenSim's `Millard2012EquilibriumMuscle`, s.
const MILLARD_2012_DEACTIVATION_TIME_CONSTANT: f64 = 0.040;

/// Reads the `ForceSet`: every `*Muscle` becomes a model muscle through the points of its path
/// that the core represents, with its physiology (see [`physiology`]) and a capacity of its
/// `max_isometric_force` at its `pennation_angle_at_optimal`, unless `parts` leaves the muscles
/// out: then only their names are returned. Every other force is a warning.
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
) -> Result<Vec<String>, OpenSimFileError> {
    let mut unread = Vec::new();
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
        let physiology = physiology(reader, force, &name)?;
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
        let parameters = &physiology.parameters;
        builder.add_muscle(
            MuscleSpec::through(name, path)
                .with_wraps(wraps)
                .with_capacity(MuscleCapacity {
                    pcsa: None,
                    max_isometric_force: Some(parameters.max_isometric_force),
                    pennation_angle: parameters.pennation_at_optimum,
                })
                .with_physiology(physiology),
        );
    }
    Ok(unread)
}

/// A muscle's physiology from the properties of its class, OpenSim's defaults for those absent:
///
/// - parameters: `max_isometric_force` (N), `optimal_fiber_length` and `tendon_slack_length` (m,
///   required), `pennation_angle_at_optimal` (rad, default 0), `max_contraction_velocity`
///   (optimal fibre lengths per second, default 10);
/// - curves: for a `Thelen2003Muscle`, Thelen 2003 curves with its `KshapeActive`,
///   `KshapePassive`, `FmaxMuscleStrain`, `FmaxTendonStrain`, `Af` and `Flen` (OpenSim's defaults
///   0.45, 5, 0.6, 0.033, 0.25, 1.8); for a `DeGrooteFregly2016Muscle`, De Groote 2016 curves
///   with its `passive_fiber_strain_at_one_norm_force` and `tendon_strain_at_one_norm_force`
///   (0.6, 0.049); none for a `Millard2012EquilibriumMuscle`, whose quintic Bézier curves Borelli
///   does not have, nor for another class (each with a warning);
/// - tendon: rigid when `ignore_tendon_compliance` is true, otherwise compliant;
/// - activation: Thelen 2003's law for Thelen and Millard muscles (OpenSim's first-order
///   activation of both; default τ_act, τ_deact 15 and 50 ms for Thelen, 10 and 40 ms for
///   Millard), De Groote 2016's for De Groote–Fregly muscles (15 and 60 ms, tanh steepness 10),
///   with the file's `activation_time_constant` and `deactivation_time_constant`; none for another
///   class, nor when `ignore_activation_dynamics` is true (activation then equals excitation, which
///   none of Borelli's laws is), with a warning.
fn physiology(
    reader: &mut Reader,
    node: Node,
    name: &str,
) -> Result<MusclePhysiology, OpenSimFileError> {
    let xml = reader.xml;
    let tag = node.tag_name();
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
    let or = |tag: &str, default: f64| -> Result<f64, OpenSimFileError> {
        Ok(xml.number(node, tag)?.unwrap_or(default))
    };
    let thelen_activation = |activation: f64, deactivation: f64| {
        ActivationDynamics::thelen_2003(
            or("activation_time_constant", activation)?,
            or("deactivation_time_constant", deactivation)?,
        )
        .map_err(|e| invalid(e.to_string()))
    };
    let (curves, mut activation) = match tag {
        "Thelen2003Muscle" => (
            Some(CurveSet::Thelen2003(Thelen2003Curves {
                active_shape: or("KshapeActive", 0.45)?,
                passive_shape: or("KshapePassive", 5.0)?,
                passive_strain_at_one_norm_force: or("FmaxMuscleStrain", 0.6)?,
                tendon_strain_at_one_norm_force: or("FmaxTendonStrain", 0.033)?,
                force_velocity_curvature: or("Af", 0.25)?,
                lengthening_plateau: or("Flen", 1.8)?,
            })),
            Some(thelen_activation(
                THELEN_2003_ACTIVATION_TIME_CONSTANT,
                THELEN_2003_DEACTIVATION_TIME_CONSTANT,
            )?),
        ),
        "DeGrooteFregly2016Muscle" => (
            Some(CurveSet::DeGroote2016(DeGroote2016Curves {
                passive_strain_at_one_norm_force: or(
                    "passive_fiber_strain_at_one_norm_force",
                    0.6,
                )?,
                tendon_strain_at_one_norm_force: or("tendon_strain_at_one_norm_force", 0.049)?,
            })),
            Some(
                ActivationDynamics::de_groote_2016(
                    or(
                        "activation_time_constant",
                        DE_GROOTE_2016_ACTIVATION_TIME_CONSTANT,
                    )?,
                    or(
                        "deactivation_time_constant",
                        DE_GROOTE_2016_DEACTIVATION_TIME_CONSTANT,
                    )?,
                    DE_GROOTE_2016_TANH_STEEPNESS,
                )
                .map_err(|e| invalid(e.to_string()))?,
            ),
        ),
        "Millard2012EquilibriumMuscle" => (
            None,
            Some(thelen_activation(
                MILLARD_2012_ACTIVATION_TIME_CONSTANT,
                MILLARD_2012_DEACTIVATION_TIME_CONSTANT,
            )?),
        ),
        _ => (None, None),
    };
    if curves.is_none() {
        let read = if activation.is_some() {
            "its parameters, tendon and activation are read, its curves are not"
        } else {
            "its parameters and tendon are read, its curves and activation are not"
        };
        reader.warn(
            node,
            format!("Borelli has no curve set for <{tag}>: {read}; a simulation chooses them"),
        );
    }
    if activation.is_some() && xml.flag(node, "ignore_activation_dynamics")? == Some(true) {
        activation = None;
        reader.warn(
            node,
            "ignores activation dynamics (activation equals excitation), which no activation \
             law of Borelli's reproduces: its activation is not read"
                .into(),
        );
    }
    let tendon = if xml.flag(node, "ignore_tendon_compliance")? == Some(true) {
        TendonModel::Rigid
    } else {
        TendonModel::Compliant
    };
    let physiology = MusclePhysiology {
        parameters,
        curves,
        tendon,
        activation,
    };
    physiology.validate().map_err(|e| invalid(e.to_string()))?;
    Ok(physiology)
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
