//! Reading a URDF file: XML text → links and joints → [`ModelBuilder`] → [`Model`], with every
//! error placed in the file.

use std::collections::HashSet;
use std::path::Path;

use crate::xml_tree::{Document, Node};
use borelli_core::model::{
    BodySpec, CoordinateSpec, JointKind, JointSpec, Model, ModelBuilder, ModelError,
};
use borelli_core::spatial::{rotation_about, Mat3, Transform, Vec3};

use super::error::{UrdfError, UrdfWarning};
use crate::model_file::Location;

/// Name of the joint the reader adds between ground and the root link (Pinocchio's name for its
/// free-flyer root).
pub const ROOT_JOINT: &str = "root_joint";

/// The core's name for the fixed root body of every model.
const GROUND: &str = "ground";

/// Gravity of a URDF model in the ground frame, m/s²: `(0, 0, −9.81)`, the URDF/ROS convention of
/// +Z up (REP 103), where Borelli's own models have +Y superior.
pub const URDF_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// How to read a URDF file.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct UrdfOptions {
    /// Connect the root link to ground by a free joint named [`ROOT_JOINT`] (nq 7, nv 6:
    /// `q = [x y z qx qy qz qw]`, as Pinocchio's free-flyer) instead of a weld. Default `false`
    /// (fixed base, as a robot arm bolted to the floor).
    pub floating_base: bool,
}

/// A model read from a URDF file, with what the reader ignored that changes its meaning.
#[derive(Debug, Clone)]
pub struct UrdfModel {
    /// The validated model.
    pub model: Model,
    /// `<mimic>` joints read as independent joints, revolute or prismatic joints without
    /// `<limit>` read as unbounded; empty for a file the model represents exactly.
    pub warnings: Vec<UrdfWarning>,
}

/// Reads the URDF file at `path` into a model (see [`read_urdf_str`] for what is read and how).
///
/// ```no_run
/// use borelli_io::urdf::{read_urdf_file, UrdfOptions};
/// let urdf = read_urdf_file("humanoid.urdf", &UrdfOptions { floating_base: true })?;
/// assert_eq!((urdf.model.nq(), urdf.model.nv()), (35, 34));
/// # Ok::<(), borelli_io::urdf::UrdfError>(())
/// ```
pub fn read_urdf_file(
    path: impl AsRef<Path>,
    options: &UrdfOptions,
) -> Result<UrdfModel, UrdfError> {
    let path = path.as_ref();
    let file = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|reason| UrdfError::Io {
        file: file.clone(),
        reason,
    })?;
    let text = std::str::from_utf8(&bytes).map_err(|e| {
        let valid = String::from_utf8_lossy(&bytes[..e.valid_up_to()]);
        UrdfError::NotText {
            at: Location::at_offset(file.clone(), &valid, valid.len()),
        }
    })?;
    read_urdf_str(text, &file, options)
}

/// Reads a URDF model from XML `text`; `origin` names it in errors (a path or `<stdin>`).
///
/// - Each `<link>` is a body: `<inertial>` gives the mass (kg), the centre of mass (the inertial
///   `<origin xyz>`, m, link frame) and the inertia about it, turned from the inertial frame into link
///   axes (`I_link = R I Rᵀ`, R from the inertial `<origin rpy>`). A link without `<inertial>` is
///   massless.
/// - Each `<joint>` is a joint whose frame sits at its `<origin xyz rpy>` in the parent link
///   (rpy: fixed-axis roll about X, pitch about Y, yaw about Z, `R = Rz(yaw) Ry(pitch) Rx(roll)`); the
///   child link frame is the joint frame. `revolute` and `continuous` become revolute joints and
///   `prismatic` prismatic ones about `<axis xyz>` (default `1 0 0`), with one coordinate named after
///   the joint, ranged by `<limit lower upper>` (rad or m; continuous joints unbounded); `fixed`
///   becomes a weld, `floating` a free joint, `planar` a planar joint (rotation about Z, translation in
///   X and Y; only a plane normal to Z is supported).
/// - The root link (the child of no joint) is joined to ground by [`ROOT_JOINT`], a weld, or a free
///   joint with [`UrdfOptions::floating_base`].
/// - Gravity is [`URDF_GRAVITY`], `(0, 0, −9.81)` m/s² (+Z up).
/// - Geometry, materials, `<transmission>`, `<gazebo>`, `<dynamics>` and `<safety_controller>` are
///   ignored; a `<mimic>` joint is read as an independent joint and reported in
///   [`UrdfModel::warnings`].
///
/// ```
/// use borelli_io::urdf::{read_urdf_str, UrdfOptions};
/// let text = r#"<robot name="pendulum">
///   <link name="base"/>
///   <link name="rod">
///     <inertial><origin xyz="0 0 -0.5"/><mass value="1"/>
///       <inertia ixx="0.08" ixy="0" ixz="0" iyy="0.08" iyz="0" izz="0.001"/></inertial>
///   </link>
///   <joint name="pivot" type="continuous">
///     <parent link="base"/><child link="rod"/><axis xyz="0 1 0"/>
///   </joint>
/// </robot>"#;
/// let urdf = read_urdf_str(text, "pendulum.urdf", &UrdfOptions::default()).unwrap();
/// assert_eq!(urdf.model.coordinates()[0].name, "pivot");
/// assert_eq!(urdf.model.gravity().z, -9.81);
/// ```
pub fn read_urdf_str(
    text: &str,
    origin: &str,
    options: &UrdfOptions,
) -> Result<UrdfModel, UrdfError> {
    let document = Document::parse(text).map_err(|e| UrdfError::Xml {
        at: Location::at_offset(origin, text, e.offset),
        message: e.message,
    })?;
    let mut reader = Reader {
        text,
        origin,
        places: Vec::new(),
        warnings: Vec::new(),
        line_starts: std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect(),
    };
    let builder = reader.builder(document.root_element(), options)?;
    match builder.build() {
        Ok(model) => Ok(UrdfModel {
            model,
            warnings: reader.warnings,
        }),
        Err(error) => Err(UrdfError::Model {
            at: reader
                .find(&error)
                .map_or_else(|| Location::file(origin), |offset| reader.at_offset(offset)),
            error: Box::new(error),
        }),
    }
}

struct Reader<'a> {
    text: &'a str,
    origin: &'a str,
    /// Where each named body, joint and coordinate is defined (byte offsets), to place the model
    /// builder's errors.
    places: Vec<(&'static str, String, usize)>,
    warnings: Vec<UrdfWarning>,
    /// Byte offset of the start of each line, so that naming an item by its line stays cheap in a
    /// large file.
    line_starts: Vec<usize>,
}

/// How errors name the `<link>` or `<joint>` being read: `joint 'elbow' (line 40)`.
struct Item {
    label: String,
}

fn is(node: &Node, tag: &str) -> bool {
    node.is_element() && node.tag_name() == tag
}

fn first_child<'a, 'input>(node: Node<'a, 'input>, tag: &str) -> Option<Node<'a, 'input>> {
    node.children().find(|c| is(c, tag))
}

/// An attribute value as it might be quoted in a message, cut short if long.
fn quoted(value: &str) -> String {
    const MAX: usize = 40;
    if value.chars().count() <= MAX {
        value.to_string()
    } else {
        format!("{}…", value.chars().take(MAX).collect::<String>())
    }
}

impl<'a> Reader<'a> {
    fn at_offset(&self, offset: usize) -> Location {
        Location::at_offset(self.origin, self.text, offset)
    }

    fn at(&self, node: Node) -> Location {
        self.at_offset(node.offset())
    }

    /// The 1-based line on which `node` begins.
    fn line(&self, node: Node) -> usize {
        self.line_starts
            .partition_point(|&start| start <= node.offset())
    }

    /// The place of attribute `name` of `node` (its value), or of the element if absent.
    fn at_attribute(&self, node: Node, name: &str) -> Location {
        node.attribute_offset(name)
            .map_or_else(|| self.at(node), |offset| self.at_offset(offset))
    }

    fn item(&self, kind: &str, name: &str, node: Node) -> Item {
        Item {
            label: format!("{kind} '{name}' (line {})", self.line(node)),
        }
    }

    fn missing(&self, item: &Item, at: Node, element: impl Into<String>) -> UrdfError {
        UrdfError::Missing {
            at: self.at(at),
            item: item.label.clone(),
            element: element.into(),
        }
    }

    fn invalid(&self, item: &Item, at: Location, what: String) -> UrdfError {
        UrdfError::Invalid {
            at,
            item: item.label.clone(),
            what,
        }
    }

    /// The `name` attribute of a `<link>` or `<joint>`.
    fn name_of(&self, node: Node, kind: &str) -> Result<String, UrdfError> {
        node.attribute("name")
            .map(str::to_string)
            .ok_or_else(|| UrdfError::Missing {
                at: self.at(node),
                item: format!("{kind} (line {})", self.line(node)),
                element: format!("<{kind} name=\"…\">"),
            })
    }

    /// Attribute `attr` of `node` as `N` finite numbers separated by white space; `None` when absent.
    fn numbers<const N: usize>(
        &self,
        item: &Item,
        node: Node,
        attr: &str,
    ) -> Result<Option<[f64; N]>, UrdfError> {
        let Some(value) = node.attribute(attr) else {
            return Ok(None);
        };
        let tag = node.tag_name();
        let written = || format!("<{tag} {attr}=\"{}\">", quoted(value));
        let at = || self.at_attribute(node, attr);
        let words: Vec<&str> = value.split_whitespace().collect();
        if words.len() != N {
            let what = match N {
                1 => format!("{} must be one number", written()),
                _ => format!(
                    "{} has {} number{}, expected {N}",
                    written(),
                    words.len(),
                    if words.len() == 1 { "" } else { "s" }
                ),
            };
            return Err(self.invalid(item, at(), what));
        }
        let mut out = [0.0; N];
        for (slot, word) in out.iter_mut().zip(&words) {
            match word.parse::<f64>() {
                Ok(x) if x.is_finite() => *slot = x,
                Ok(_) => {
                    let what = format!("{}: '{}' is not a finite number", written(), quoted(word));
                    return Err(self.invalid(item, at(), what));
                }
                Err(_) => {
                    let what = format!("{}: '{}' is not a number", written(), quoted(word));
                    return Err(self.invalid(item, at(), what));
                }
            }
        }
        Ok(Some(out))
    }

    fn number(&self, item: &Item, node: Node, attr: &str) -> Result<Option<f64>, UrdfError> {
        Ok(self.numbers::<1>(item, node, attr)?.map(|[x]| x))
    }

    /// A number that must be there: `<tag attr="…">` is missing otherwise.
    fn required_number(&self, item: &Item, node: Node, attr: &str) -> Result<f64, UrdfError> {
        let tag = node.tag_name();
        self.number(item, node, attr)?
            .ok_or_else(|| self.missing(item, node, format!("<{tag} {attr}=\"…\">")))
    }

    /// The `<origin xyz rpy>` child of `node` (identity when absent, each attribute zero when absent).
    fn origin(&self, item: &Item, node: Node) -> Result<Transform, UrdfError> {
        let Some(origin) = first_child(node, "origin") else {
            return Ok(Transform::identity());
        };
        let xyz = self.numbers::<3>(item, origin, "xyz")?.unwrap_or([0.0; 3]);
        let [roll, pitch, yaw] = self.numbers::<3>(item, origin, "rpy")?.unwrap_or([0.0; 3]);
        Ok(Transform {
            rotation: rpy_rotation(roll, pitch, yaw),
            translation: Vec3::from(xyz),
        })
    }

    fn builder(&mut self, robot: Node, options: &UrdfOptions) -> Result<ModelBuilder, UrdfError> {
        if !is(&robot, "robot") {
            return Err(UrdfError::NotUrdf {
                at: self.at(robot),
                found: robot.tag_name().to_string(),
            });
        }
        let name = robot.attribute("name").map_or_else(
            || {
                Path::new(self.origin)
                    .file_stem()
                    .map_or_else(|| "robot".to_string(), |s| s.to_string_lossy().into_owned())
            },
            str::to_string,
        );
        let mut builder = ModelBuilder::new(name);
        builder.set_gravity(Vec3::from(URDF_GRAVITY));

        let mut links: Vec<(String, Node)> = Vec::new();
        for node in robot.children().filter(|c| is(c, "link")) {
            let body = self.link(node)?;
            self.places.push(("body", body.name.clone(), node.offset()));
            links.push((body.name.clone(), node));
            builder.add_body(body);
        }
        if links.is_empty() {
            return Err(UrdfError::NoLinks { at: self.at(robot) });
        }
        let defined: HashSet<&str> = links.iter().map(|(n, _)| n.as_str()).collect();

        let mut joints = Vec::new();
        let mut children = HashSet::new();
        for node in robot.children().filter(|c| is(c, "joint")) {
            let joint = self.joint(node, &defined)?;
            children.insert(joint.child.clone());
            joints.push(joint);
        }

        let roots: Vec<&(String, Node)> = links
            .iter()
            .filter(|(n, _)| !children.contains(n.as_str()))
            .collect();
        if roots.len() > 1 {
            return Err(UrdfError::MultipleRoots {
                at: self.at(roots[1].1),
                roots: roots
                    .iter()
                    .map(|(n, node)| format!("'{n}' (line {})", self.line(*node)))
                    .collect(),
            });
        }
        // Without a root every link is some joint's child: the joints close a loop, which the
        // model builder reports with the links on it.
        if let Some((root, node)) = roots.first() {
            let kind = if options.floating_base {
                JointKind::Free
            } else {
                JointKind::Weld
            };
            // First, so that a file joint of the same name is the one reported as defined twice.
            self.places
                .insert(0, ("joint", ROOT_JOINT.to_string(), node.offset()));
            builder.add_joint(JointSpec::new(ROOT_JOINT, kind, GROUND, root.clone()));
        }
        for joint in joints {
            builder.add_joint(joint);
        }
        Ok(builder)
    }

    fn link(&self, node: Node) -> Result<BodySpec, UrdfError> {
        let name = self.name_of(node, "link")?;
        if name == GROUND {
            return Err(UrdfError::ReservedName { at: self.at(node) });
        }
        let item = self.item("link", &name, node);
        let Some(inertial) = first_child(node, "inertial") else {
            return Ok(BodySpec {
                name,
                mass: 0.0,
                centre_of_mass: Vec3::zeros(),
                inertia: Mat3::zeros(),
            });
        };
        let frame = self.origin(&item, inertial)?;
        let mass_node = first_child(inertial, "mass")
            .ok_or_else(|| self.missing(&item, inertial, "<inertial><mass value=\"…\">"))?;
        let mass = self.required_number(&item, mass_node, "value")?;
        let inertia_node = first_child(inertial, "inertia").ok_or_else(|| {
            self.missing(
                &item,
                inertial,
                "<inertial><inertia ixx=\"…\" ixy=\"…\" ixz=\"…\" iyy=\"…\" iyz=\"…\" izz=\"…\">",
            )
        })?;
        let mut c = [0.0; 6];
        for (slot, attr) in c.iter_mut().zip(["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]) {
            *slot = self.required_number(&item, inertia_node, attr)?;
        }
        let [ixx, ixy, ixz, iyy, iyz, izz] = c;
        let in_inertial_axes = Mat3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
        let r = frame.rotation;
        Ok(BodySpec {
            name,
            mass,
            centre_of_mass: frame.translation,
            inertia: r * in_inertial_axes * r.transpose(),
        })
    }

    fn joint(&mut self, node: Node, links: &HashSet<&str>) -> Result<JointSpec, UrdfError> {
        let name = self.name_of(node, "joint")?;
        let item = self.item("joint", &name, node);
        let joint_type = node
            .attribute("type")
            .ok_or_else(|| self.missing(&item, node, "<joint type=\"…\">"))?;
        let link_of = |role: &'static str| -> Result<String, UrdfError> {
            let element = first_child(node, role)
                .ok_or_else(|| self.missing(&item, node, format!("<{role} link=\"…\">")))?;
            let link = element
                .attribute("link")
                .ok_or_else(|| self.missing(&item, element, format!("<{role} link=\"…\">")))?;
            if !links.contains(link) {
                return Err(UrdfError::UnknownLink {
                    at: self.at_attribute(element, "link"),
                    joint: name.clone(),
                    role,
                    link: link.to_string(),
                });
            }
            Ok(link.to_string())
        };
        let parent = link_of("parent")?;
        let child = link_of("child")?;
        let parent_offset = self.origin(&item, node)?;

        let axis_node = first_child(node, "axis");
        let axis = match axis_node {
            Some(a) => Some(Vec3::from(
                self.numbers::<3>(&item, a, "xyz")?
                    .ok_or_else(|| self.missing(&item, a, "<axis xyz=\"…\">"))?,
            )),
            None => None,
        };
        let axis_or_x = axis.unwrap_or_else(Vec3::x);
        let kind = match joint_type {
            "revolute" | "continuous" => JointKind::Revolute { axis: axis_or_x },
            "prismatic" => JointKind::Prismatic { axis: axis_or_x },
            "fixed" => JointKind::Weld,
            "floating" => JointKind::Free,
            "planar" => {
                if let (Some(a), Some(n)) = (axis, axis_node) {
                    let along_z = a.z > 0.0 && a.x.hypot(a.y) <= 1e-12 * a.z;
                    if !along_z {
                        return Err(UrdfError::Unsupported {
                            at: self.at_attribute(n, "xyz"),
                            item: item.label.clone(),
                            what: format!(
                                "a planar joint moves in the plane normal to its axis; only the plane normal to Z (<axis xyz=\"0 0 1\">) is supported, not <axis xyz=\"{}\">",
                                quoted(n.attribute("xyz").unwrap_or_default())
                            ),
                        });
                    }
                }
                JointKind::Planar
            }
            other => {
                return Err(UrdfError::UnknownJointType {
                    at: self.at_attribute(node, "type"),
                    joint: name.clone(),
                    found: quoted(other),
                })
            }
        };

        let coordinates = match joint_type {
            "revolute" | "prismatic" => {
                let range = match first_child(node, "limit") {
                    Some(limit) => [
                        self.number(&item, limit, "lower")?.unwrap_or(0.0),
                        self.number(&item, limit, "upper")?.unwrap_or(0.0),
                    ],
                    None => {
                        self.warnings.push(UrdfWarning {
                            at: self.at(node),
                            message: format!(
                                "{}: a {joint_type} joint without <limit>; its coordinate is unbounded",
                                item.label
                            ),
                        });
                        [f64::NEG_INFINITY, f64::INFINITY]
                    }
                };
                vec![CoordinateSpec::new(name.clone(), range)]
            }
            "continuous" => vec![CoordinateSpec::unbounded(name.clone())],
            _ => vec![],
        };
        if let Some(mimic) = first_child(node, "mimic") {
            let leader = mimic.attribute("joint").unwrap_or("?");
            self.warnings.push(UrdfWarning {
                at: self.at(mimic),
                message: format!(
                    "{}: <mimic joint=\"{}\"> ignored; the joint moves independently of '{}'",
                    item.label,
                    quoted(leader),
                    quoted(leader)
                ),
            });
        }
        self.places.push(("joint", name.clone(), node.offset()));
        for c in &coordinates {
            self.places
                .push(("coordinate", c.name.clone(), node.offset()));
        }
        Ok(JointSpec {
            name,
            kind,
            parent,
            child,
            parent_offset,
            child_offset: Transform::identity(),
            coordinates,
        })
    }

    /// The `nth` definition of item `name` of `kind`.
    fn nth(&self, kind: &str, name: &str, nth: usize) -> Option<usize> {
        self.places
            .iter()
            .filter(|(k, n, _)| *k == kind && n == name)
            .nth(nth)
            .map(|&(_, _, offset)| offset)
    }

    /// The offset of an item written as `kind 'name'` in a core error message.
    fn described(&self, item: &str) -> Option<usize> {
        let (kind, rest) = item.split_once(' ')?;
        let name = rest.strip_prefix('\'')?.strip_suffix('\'')?;
        self.nth(kind, name, 0)
    }

    /// Where the element of the item a core error names begins.
    fn find(&self, error: &ModelError) -> Option<usize> {
        match error {
            ModelError::DuplicateName { kind, name } => {
                self.nth(kind, name, 1).or_else(|| self.nth(kind, name, 0))
            }
            ModelError::UnknownBody { item, .. }
            | ModelError::UnknownPoint { item, .. }
            | ModelError::BadValue { item, .. } => self.described(item),
            ModelError::TwoParents { second, .. } => self.nth("joint", second, 0),
            ModelError::MissingParent { body }
            | ModelError::BadMass { body, .. }
            | ModelError::BadInertia { body, .. } => self.nth("body", body, 0),
            ModelError::Cycle { bodies } => {
                let first = bodies.split(" → ").next()?;
                self.nth("body", first, 0)
            }
            ModelError::BadJoint { joint, .. } => self.nth("joint", joint, 0),
            ModelError::BadRange { coordinate, .. } => self.nth("coordinate", coordinate, 0),
            _ => None,
        }
    }
}

/// URDF's `rpy`: fixed-axis rotations about X (roll), then Y (pitch), then Z (yaw),
/// `R = Rz(yaw) · Ry(pitch) · Rx(roll)` (URDF specification, `<origin>`).
pub(crate) fn rpy_rotation(roll: f64, pitch: f64, yaw: f64) -> Mat3 {
    rotation_about(&Vec3::z(), yaw)
        * rotation_about(&Vec3::y(), pitch)
        * rotation_about(&Vec3::x(), roll)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn yaw_of_a_quarter_turn_maps_x_to_y() {
        assert_relative_eq!(
            rpy_rotation(0.0, 0.0, FRAC_PI_2) * Vec3::x(),
            Vec3::y(),
            epsilon = 1e-15
        );
    }

    /// Roll is applied first about the fixed X axis, then pitch about the fixed Y axis: x ↦ −z by the
    /// pitch alone, and the roll leaves x where it is.
    #[test]
    fn roll_then_pitch_about_fixed_axes() {
        let r = rpy_rotation(FRAC_PI_2, FRAC_PI_2, 0.0);
        assert_relative_eq!(r * Vec3::x(), -Vec3::z(), epsilon = 1e-15);
        // y is rolled to z, then pitched to x.
        assert_relative_eq!(r * Vec3::y(), Vec3::x(), epsilon = 1e-15);
    }
}
