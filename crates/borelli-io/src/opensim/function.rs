//! OpenSim's `Function` elements (the functions of a `TransformAxis` or of a `MovingPathPoint`
//! coordinate) read as the core's [`CoordinateFunction`]s, each exactly.

use crate::xml_tree::Node;
use borelli_core::model::CoordinateFunction;

use super::error::OpenSimFileError;
use super::text::{found, Numbers};
use super::xml::{child, Xml};

/// The function element `node` (`<LinearFunction>`, `<SimmSpline>`, ...):
///
/// - `Constant`: `<value>` (0 when absent).
/// - `LinearFunction`: `<coefficients>slope intercept</coefficients>`.
/// - `PolynomialFunction`: `<coefficients>` from the highest power down, as OpenSim writes them.
/// - `SimmSpline`: `<x>`, `<y>` knots, OpenSim's Forsythe–Malcolm–Moler spline
///   ([`CoordinateFunction::SimmSpline`]; not a natural spline).
/// - `NaturalCubicSpline`: `<x>`, `<y>` knots.
/// - `MultiplierFunction`: `<function>` times `<scale>` (1 when absent); a multiplied constant is
///   read as the constant it makes.
///
/// Other functions (`PiecewiseLinearFunction`, `GCVSpline`, ...) are an
/// [`OpenSimFileError::Unsupported`] error: the core has no exact equivalent.
pub(super) fn read_function(xml: &Xml, node: Node) -> Result<CoordinateFunction, OpenSimFileError> {
    let tag = node.tag_name();
    let function = match tag {
        "Constant" => CoordinateFunction::Constant {
            value: xml.number(node, "value")?.unwrap_or(0.0),
        },
        "LinearFunction" => {
            let c = list(xml, node, "coefficients")?;
            match c[..] {
                [slope, intercept] => CoordinateFunction::Linear { slope, intercept },
                _ => return Err(count_error(xml, node, "coefficients", "2 numbers", c.len())),
            }
        }
        "PolynomialFunction" => {
            let mut coefficients = list(xml, node, "coefficients")?;
            if coefficients.is_empty() {
                return Err(count_error(
                    xml,
                    node,
                    "coefficients",
                    "at least 1 number",
                    0,
                ));
            }
            coefficients.reverse();
            CoordinateFunction::Polynomial { coefficients }
        }
        "SimmSpline" | "NaturalCubicSpline" => {
            let x = list(xml, node, "x")?;
            let y = list(xml, node, "y")?;
            if tag == "SimmSpline" {
                CoordinateFunction::SimmSpline { x, y }
            } else {
                CoordinateFunction::NaturalCubicSpline { x, y }
            }
        }
        "MultiplierFunction" => {
            let inner = child(node, "function")
                .and_then(|f| f.children().find(Node::is_element))
                .ok_or_else(|| OpenSimFileError::Missing {
                    at: xml.at(node),
                    what: "the <function> of <MultiplierFunction>".into(),
                })?;
            let scale = xml.number(node, "scale")?.unwrap_or(1.0);
            match read_function(xml, inner)? {
                CoordinateFunction::Constant { value } => CoordinateFunction::Constant {
                    value: scale * value,
                },
                function => CoordinateFunction::Multiplier {
                    scale,
                    function: Box::new(function),
                },
            }
        }
        other => {
            return Err(OpenSimFileError::Unsupported {
                at: xml.at(node),
                what: format!("the function <{other}>"),
            })
        }
    };
    function
        .validate()
        .map_err(|what| OpenSimFileError::Invalid {
            at: xml.at(node),
            expected: format!("a valid <{tag}>"),
            found: what,
        })?;
    Ok(function)
}

/// Child `<tag>` of `node` read as whitespace-separated numbers (empty when absent).
pub(super) fn list(xml: &Xml, node: Node, tag: &str) -> Result<Vec<f64>, OpenSimFileError> {
    let Some((element, text)) = xml.text_of(node, tag) else {
        return Ok(Vec::new());
    };
    let numbers: Option<Vec<f64>> = Numbers::new(&text)
        .map(|number| number.ok().filter(|v| v.is_finite()))
        .collect();
    numbers.ok_or_else(|| {
        let bad = text
            .split_whitespace()
            .find(|field| !field.parse::<f64>().is_ok_and(f64::is_finite))
            .unwrap_or_default();
        OpenSimFileError::Invalid {
            at: xml.at(element),
            expected: format!("finite numbers in <{tag}>"),
            found: found(bad),
        }
    })
}

fn count_error(xml: &Xml, node: Node, tag: &str, expected: &str, n: usize) -> OpenSimFileError {
    OpenSimFileError::Invalid {
        at: xml.at(child(node, tag).unwrap_or(node)),
        expected: format!("{expected} in <{tag}>"),
        found: format!("{n}"),
    }
}
