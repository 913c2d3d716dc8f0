//! A `<ForceSet>` of ideal actuators, as an AnalyzeTool's `<force_set_files>` adds them to a
//! model (the residual and reserve actuators of static optimization and CMC):
//! `CoordinateActuator` (`coordinate`), `PointActuator` (`body`, `point`, `point_is_global`,
//! `direction`, `force_is_global`) and `TorqueActuator` (`bodyA`, `bodyB`, `axis`,
//! `torque_is_global`), each with `optimal_force`, `min_control` and `max_control`; an entry of
//! `<defaults>` gives the values an object of its class leaves out, as in OpenSim.

use std::path::Path;

use borelli_core::loads::{Actuator, ActuatorKind};
use borelli_core::model::{BodyId, Model};
use borelli_core::spatial::Vec3;

use crate::xml_tree::Node;

use super::error::OpenSimFileError;
use super::text::{found, read_text};
use super::xml::{child, Xml};

/// The actuators of a force-set file bound to a model, and the objects left out.
#[derive(Debug, Clone, PartialEq)]
pub struct ActuatorSet {
    /// The actuators, in file order (the order of the results' columns).
    pub actuators: Vec<Actuator>,
    /// Objects that are not one of the three actuators (or are disabled): `"<Class> name"`.
    pub skipped: Vec<String>,
}

/// Reads the force-set file at `path` for `model` (see [`read_actuators_str`]).
pub fn read_actuators_file(
    path: impl AsRef<Path>,
    model: &Model,
) -> Result<ActuatorSet, OpenSimFileError> {
    let (text, file) = read_text(path.as_ref())?;
    read_actuators_str(&text, &file, model)
}

/// Reads a `<ForceSet>` (alone or in `<OpenSimDocument>`) from `text` (named `origin` in
/// errors) and binds its actuators to `model`'s bodies and coordinates. An actuator naming a
/// body or coordinate the model does not have, a direction or axis of zero length, or a
/// non-positive `optimal_force` is an error naming the element; a disabled one
/// (`<isDisabled>true` or `<appliesForce>false`) is skipped.
pub fn read_actuators_str(
    text: &str,
    origin: &str,
    model: &Model,
) -> Result<ActuatorSet, OpenSimFileError> {
    let xml = Xml::parse(text, origin)?;
    let set = xml.tool("ForceSet")?;
    let defaults: Vec<Node> = child(set, "defaults")
        .into_iter()
        .flat_map(|d| d.children().filter(Node::is_element))
        .collect();
    let reader = Reader {
        xml: &xml,
        model,
        defaults,
    };
    let mut actuators = Vec::new();
    let mut skipped = Vec::new();
    for object in child(set, "objects")
        .into_iter()
        .flat_map(|o| o.children().filter(Node::is_element))
    {
        let name = object.attribute("name").unwrap_or_default().to_string();
        let disabled = reader.flag(object, "isDisabled")?.unwrap_or(false)
            || !reader.flag(object, "appliesForce")?.unwrap_or(true);
        let kind = match object.tag_name() {
            _ if disabled => None,
            "CoordinateActuator" => Some(reader.coordinate_actuator(object, &name)?),
            "PointActuator" => Some(reader.point_actuator(object, &name)?),
            "TorqueActuator" => Some(reader.torque_actuator(object, &name)?),
            _ => None,
        };
        let Some(kind) = kind else {
            skipped.push(format!("{} {name}", object.tag_name()));
            continue;
        };
        let optimal_force = reader.number(object, "optimal_force")?.unwrap_or(1.0);
        if !(optimal_force.is_finite() && optimal_force > 0.0) {
            return Err(OpenSimFileError::Invalid {
                at: xml.at(child(object, "optimal_force").unwrap_or(object)),
                expected: format!("a positive <optimal_force> for actuator '{name}'"),
                found: optimal_force.to_string(),
            });
        }
        let min_control = reader
            .number(object, "min_control")?
            .unwrap_or(f64::NEG_INFINITY);
        let max_control = reader
            .number(object, "max_control")?
            .unwrap_or(f64::INFINITY);
        if min_control.is_nan() || max_control.is_nan() || min_control > max_control {
            return Err(OpenSimFileError::Invalid {
                at: xml.at(object),
                expected: format!("min_control ≤ max_control for actuator '{name}'"),
                found: format!("{min_control} and {max_control}"),
            });
        }
        actuators.push(Actuator {
            name,
            kind,
            optimal_force,
            min_control,
            max_control,
        });
    }
    Ok(ActuatorSet { actuators, skipped })
}

/// Reads an object's properties, falling back on the `<defaults>` entry of its class.
struct Reader<'x, 'a> {
    xml: &'x Xml<'a>,
    model: &'x Model,
    defaults: Vec<Node<'x, 'a>>,
}

impl<'x, 'a> Reader<'x, 'a> {
    /// The node holding `tag` for `object`: the object itself, or its class's default.
    fn holder(&self, object: Node<'x, 'a>, tag: &str) -> Node<'x, 'a> {
        if self.xml.text_of(object, tag).is_some() {
            return object;
        }
        self.defaults
            .iter()
            .copied()
            .find(|d| d.tag_name() == object.tag_name() && self.xml.text_of(*d, tag).is_some())
            .unwrap_or(object)
    }

    fn number(&self, object: Node<'x, 'a>, tag: &str) -> Result<Option<f64>, OpenSimFileError> {
        self.xml.number(self.holder(object, tag), tag)
    }

    fn flag(&self, object: Node<'x, 'a>, tag: &str) -> Result<Option<bool>, OpenSimFileError> {
        self.xml.flag(self.holder(object, tag), tag)
    }

    fn text(&self, object: Node<'x, 'a>, tag: &str) -> Option<(Node<'x, 'a>, String)> {
        self.xml
            .text_of(self.holder(object, tag), tag)
            .map(|(node, text)| (node, text.into_owned()))
    }

    fn vec3(
        &self,
        object: Node<'x, 'a>,
        tag: &str,
        default: Vec3,
    ) -> Result<Vec3, OpenSimFileError> {
        let Some((node, text)) = self.text(object, tag) else {
            return Ok(default);
        };
        let numbers: Vec<f64> = text
            .split_whitespace()
            .map(str::parse)
            .collect::<Result<_, _>>()
            .unwrap_or_default();
        match numbers[..] {
            [x, y, z] if numbers.iter().all(|v| v.is_finite()) => Ok(Vec3::new(x, y, z)),
            _ => Err(OpenSimFileError::Invalid {
                at: self.xml.at(node),
                expected: format!("three finite numbers in <{tag}>"),
                found: found(&text),
            }),
        }
    }

    fn unit(&self, object: Node<'x, 'a>, tag: &str, name: &str) -> Result<Vec3, OpenSimFileError> {
        let v = self.vec3(object, tag, Vec3::new(1.0, 0.0, 0.0))?;
        let length = v.norm();
        if length < 1e-12 {
            return Err(OpenSimFileError::Invalid {
                at: self.xml.at(child(object, tag).unwrap_or(object)),
                expected: format!("a non-zero <{tag}> for actuator '{name}'"),
                found: "a zero vector".to_string(),
            });
        }
        Ok(v / length)
    }

    fn body(
        &self,
        object: Node<'x, 'a>,
        tag: &str,
        name: &str,
        absent: Option<BodyId>,
    ) -> Result<BodyId, OpenSimFileError> {
        let Some((node, body)) = self.text(object, tag) else {
            return absent.ok_or_else(|| OpenSimFileError::Missing {
                at: self.xml.at(object),
                what: format!("<{tag}> of actuator '{name}'"),
            });
        };
        // OpenSim 4 writes socket paths (`/bodyset/pelvis`); the body is the last part.
        let short = body.rsplit('/').next().unwrap_or(&body);
        self.model
            .body_id(short)
            .ok_or_else(|| OpenSimFileError::Invalid {
                at: self.xml.at(node),
                expected: format!(
                    "a body of model '{}' in <{tag}> of actuator '{name}'",
                    self.model.name()
                ),
                found: found(&body),
            })
    }

    fn coordinate_actuator(
        &self,
        object: Node<'x, 'a>,
        name: &str,
    ) -> Result<ActuatorKind, OpenSimFileError> {
        let Some((node, coordinate)) = self.text(object, "coordinate") else {
            return Err(OpenSimFileError::Missing {
                at: self.xml.at(object),
                what: format!("<coordinate> of actuator '{name}'"),
            });
        };
        let coordinate =
            self.model
                .coordinate_id(&coordinate)
                .ok_or_else(|| OpenSimFileError::Invalid {
                    at: self.xml.at(node),
                    expected: format!(
                        "a coordinate of model '{}' in <coordinate> of actuator '{name}'",
                        self.model.name()
                    ),
                    found: found(&coordinate),
                })?;
        Ok(ActuatorKind::Coordinate { coordinate })
    }

    fn point_actuator(
        &self,
        object: Node<'x, 'a>,
        name: &str,
    ) -> Result<ActuatorKind, OpenSimFileError> {
        Ok(ActuatorKind::Point {
            body: self.body(object, "body", name, None)?,
            point: self.vec3(object, "point", Vec3::zeros())?,
            point_in_ground: self.flag(object, "point_is_global")?.unwrap_or(false),
            direction: self.unit(object, "direction", name)?,
            force_in_ground: self.flag(object, "force_is_global")?.unwrap_or(false),
        })
    }

    fn torque_actuator(
        &self,
        object: Node<'x, 'a>,
        name: &str,
    ) -> Result<ActuatorKind, OpenSimFileError> {
        Ok(ActuatorKind::Torque {
            body: self.body(object, "bodyA", name, None)?,
            reaction_body: self.body(object, "bodyB", name, Some(BodyId(0)))?,
            axis: self.unit(object, "axis", name)?,
            axis_in_ground: self.flag(object, "torque_is_global")?.unwrap_or(true),
        })
    }
}
