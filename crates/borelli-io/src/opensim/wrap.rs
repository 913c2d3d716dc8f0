//! The wrap surfaces of an `.osim` model: each body's (and ground's) `WrapObjectSet`, as
//! surfaces fixed on bodies of the model.

use crate::xml_tree::Node;
use borelli_core::model::{Quadrant, WrapObjectSpec, WrapShape};
use borelli_core::spatial::{Transform, Vec3};

use super::error::OpenSimFileError;
use super::model::{body_fixed_xyz, objects, Reader};

/// The active wrap surfaces of `node` (a `Body` or the `Ground`) on the model body `body`:
/// `WrapSphere` (`radius`), `WrapCylinder` (`radius`, `length`, axis along its Z),
/// `WrapEllipsoid` (`dimensions`, the semi-axes) and `WrapTorus` (`inner_radius`,
/// `outer_radius`), at `translation` and `xyz_body_rotation` (body-fixed X-Y-Z, rad) in the body,
/// over their `quadrant` (`all` when absent). A surface with `active` false is left out, and its
/// name remembered so that the paths that name it run as OpenSim runs them, without it. Other
/// wrap classes are warnings.
pub(super) fn read_wrap_objects(
    reader: &mut Reader,
    node: Node,
    body: &str,
) -> Result<Vec<WrapObjectSpec>, OpenSimFileError> {
    let xml = reader.xml;
    let mut out = Vec::new();
    for wrap in objects(node, "WrapObjectSet") {
        let name = reader.name(wrap)?;
        let required = |tag: &str| -> Result<f64, OpenSimFileError> {
            xml.number(wrap, tag)?
                .ok_or_else(|| OpenSimFileError::Missing {
                    at: xml.at(wrap),
                    what: format!("<{tag}> of wrap surface '{name}'"),
                })
        };
        let shape = match wrap.tag_name() {
            "WrapSphere" => WrapShape::Sphere {
                radius: required("radius")?,
            },
            "WrapCylinder" => WrapShape::Cylinder {
                radius: required("radius")?,
                length: required("length")?,
            },
            "WrapEllipsoid" => WrapShape::Ellipsoid {
                semi_axes: reader.vec3(wrap, "dimensions")?.ok_or_else(|| {
                    OpenSimFileError::Missing {
                        at: xml.at(wrap),
                        what: format!("<dimensions> of wrap surface '{name}'"),
                    }
                })?,
            },
            "WrapTorus" => WrapShape::Torus {
                inner_radius: required("inner_radius")?,
                outer_radius: required("outer_radius")?,
            },
            other => {
                reader.warn(
                    wrap,
                    format!(
                        "wrap surface on '{body}' is not represented: Borelli does not read \
                         <{other}>, so paths that wrap over it run straight"
                    ),
                );
                reader.unread_wraps.insert(name);
                continue;
            }
        };
        if xml.flag(wrap, "active")? == Some(false) {
            reader.unread_wraps.insert(name);
            continue;
        }
        let quadrant = match xml.text_of(wrap, "quadrant") {
            None => Quadrant::All,
            Some((element, text)) => {
                parse_quadrant(text.trim()).ok_or_else(|| OpenSimFileError::Invalid {
                    at: xml.at(element),
                    expected: "a quadrant: all, x, +x, -x, y, +y, -y, z, +z or -z".into(),
                    found: format!("'{}'", text.trim()),
                })?
            }
        };
        let rotation = reader
            .vec3(wrap, "xyz_body_rotation")?
            .unwrap_or_else(Vec3::zeros);
        let translation = reader
            .vec3(wrap, "translation")?
            .unwrap_or_else(Vec3::zeros);
        reader.place(&name, wrap);
        out.push(WrapObjectSpec {
            name,
            body: body.to_string(),
            pose: Transform {
                rotation: body_fixed_xyz(&rotation),
                translation,
            },
            shape,
            quadrant,
        });
    }
    Ok(out)
}

/// OpenSim's quadrant names (`WrapObject::setupQuadrant`), in any case as the files write them.
fn parse_quadrant(text: &str) -> Option<Quadrant> {
    Quadrant::from_name(&text.to_ascii_lowercase())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quadrants_read_as_opensim_names_them() {
        assert_eq!(parse_quadrant("all"), Some(Quadrant::All));
        assert_eq!(parse_quadrant("x"), Some(Quadrant::Positive(0)));
        assert_eq!(parse_quadrant("+y"), Some(Quadrant::Positive(1)));
        assert_eq!(parse_quadrant("-z"), Some(Quadrant::Negative(2)));
        assert_eq!(parse_quadrant("-w"), None);
        assert_eq!(parse_quadrant("-Z"), Some(Quadrant::Negative(2)));
    }
}
