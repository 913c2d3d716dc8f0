//! The setup of OpenSim's ScaleTool (`<ScaleTool>`): the subject's mass, the generic model and
//! its marker set (`<GenericModelMaker>`), the measurements and manual scales that scale it
//! (`<ModelScaler>`), and the static trial its markers are placed on (`<MarkerPlacer>`). Relative
//! paths resolve against the setup file's folder, as OpenSim's ScaleTool resolves them (its
//! "path to subject").

use std::path::{Path, PathBuf};

use borelli_core::spatial::Vec3;

use crate::xml_tree::Node;

use super::error::OpenSimFileError;
use super::setup::{coordinate_target, IkCoordinateTask, IkMarkerTask};
use super::text::{found, read_text};
use super::xml::{child, folder_of, Xml};

/// A `<ScaleTool>` setup.
#[derive(Debug, Clone, PartialEq)]
pub struct ScaleSetup {
    /// The tool's `name` attribute: the scaled model's name.
    pub name: String,
    /// `<mass>`, kg: the scaled model's total mass; `None` when absent or not positive (the
    /// masses are then only scaled with the segments' volumes, or kept).
    pub mass: Option<f64>,
    /// `<height>`, mm as OpenSim writes it; for information only.
    pub height: Option<f64>,
    /// `<GenericModelMaker>`.
    pub generic_model: GenericModelSetup,
    /// `<ModelScaler>`; `None` when the setup has none.
    pub model_scaler: Option<ModelScalerSetup>,
    /// `<MarkerPlacer>`; `None` when the setup has none.
    pub marker_placer: Option<MarkerPlacerSetup>,
}

/// `<GenericModelMaker>`: the model to scale and the markers to put on it first.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct GenericModelSetup {
    /// `<model_file>`; `None` for `Unassigned` (a caller must then name the model).
    pub model_file: Option<PathBuf>,
    /// `<marker_set_file>`: a `<MarkerSet>` whose markers replace the model's markers of the same
    /// name and join it otherwise.
    pub marker_set_file: Option<PathBuf>,
}

/// `<ModelScaler>`: how the segments' scale factors are found and what is written.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelScalerSetup {
    /// `<apply>` (default true).
    pub apply: bool,
    /// `<scaling_order>`: `measurements` and `manualScale` in the order they are applied (a
    /// later step overwrites the factors an earlier one set).
    pub scaling_order: Vec<ScalingStep>,
    /// The `<Measurement>`s of `<MeasurementSet>`, in file order.
    pub measurements: Vec<Measurement>,
    /// The `<Scale>`s of `<ScaleSet>`: manual scale factors by segment.
    pub manual_scales: Vec<ManualScale>,
    /// `<marker_file>`: the static trial the measurements are taken on.
    pub marker_file: Option<PathBuf>,
    /// `<time_range>`, s: the frames whose marker distances are averaged.
    pub time_range: Option<(f64, f64)>,
    /// `<preserve_mass_distribution>` (default false): when true the segments' masses are not
    /// scaled by their volumes before the total is brought to the subject's mass.
    pub preserve_mass_distribution: bool,
    /// `<output_model_file>`: the scaled model, before its markers are placed.
    pub output_model_file: Option<PathBuf>,
    /// `<output_scale_file>`: the scale factors applied, as a `<ScaleSet>`.
    pub output_scale_file: Option<PathBuf>,
}

/// One entry of `<scaling_order>`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScalingStep {
    /// `measurements`: factors from marker distances.
    Measurements,
    /// `manualScale`: the `<ScaleSet>`'s factors.
    ManualScale,
}

/// A `<Measurement>`: a factor from marker pairs applied to bodies along axes.
#[derive(Debug, Clone, PartialEq)]
pub struct Measurement {
    /// Its `name`.
    pub name: String,
    /// `<apply>` (default true).
    pub apply: bool,
    /// The `<MarkerPair>`s' `<markers>`: two marker names each.
    pub marker_pairs: Vec<(String, String)>,
    /// The `<BodyScale>`s: the body's name and the axes (`X Y Z`, 0-based) the factor scales.
    pub bodies: Vec<(String, Vec<usize>)>,
}

/// A `<Scale>` of the `<ScaleSet>`.
#[derive(Debug, Clone, PartialEq)]
pub struct ManualScale {
    /// `<segment>`: the body (or frame) it scales.
    pub segment: String,
    /// `<scales>`: X, Y, Z factors.
    pub factors: Vec3,
    /// `<apply>` (default true).
    pub apply: bool,
}

/// `<MarkerPlacer>`: the static trial the scaled model is posed in and its markers moved onto.
#[derive(Debug, Clone, PartialEq)]
pub struct MarkerPlacerSetup {
    /// `<apply>` (default true).
    pub apply: bool,
    /// The `IKMarkerTask`s of `<IKTaskSet>`, in file order.
    pub marker_tasks: Vec<IkMarkerTask>,
    /// The `IKCoordinateTask`s of `<IKTaskSet>`, in file order.
    pub coordinate_tasks: Vec<IkCoordinateTask>,
    /// `<marker_file>`: the static trial.
    pub marker_file: Option<PathBuf>,
    /// `<coordinate_file>`: values of `from_file` coordinate tasks.
    pub coordinate_file: Option<PathBuf>,
    /// `<time_range>`, s: the frames averaged into the one pose solved.
    pub time_range: Option<(f64, f64)>,
    /// `<output_motion_file>`: the static pose.
    pub output_motion_file: Option<PathBuf>,
    /// `<output_model_file>`: the scaled model with its markers placed.
    pub output_model_file: Option<PathBuf>,
    /// `<output_marker_file>`: the placed markers as a `<MarkerSet>`.
    pub output_marker_file: Option<PathBuf>,
    /// `<max_marker_movement>`, in the marker file's units: the most a marker may move over the
    /// averaged frames; `None` for a negative value (OpenSim's default −1, no limit).
    pub max_marker_movement: Option<f64>,
}

/// Reads the ScaleTool setup file at `path` (see [`read_scale_setup_str`]).
///
/// ```no_run
/// let setup = borelli_io::opensim::read_scale_setup_file("subject01_Setup_Scale.xml")?;
/// assert_eq!(setup.mass, Some(72.6));
/// # Ok::<(), borelli_io::opensim::OpenSimFileError>(())
/// ```
pub fn read_scale_setup_file(path: impl AsRef<Path>) -> Result<ScaleSetup, OpenSimFileError> {
    let path = path.as_ref();
    let (text, file) = read_text(path)?;
    read_scale_setup_str(&text, &file, &folder_of(path))
}

/// Reads a `<ScaleTool>` setup from XML `text`; `origin` names it in errors and relative paths
/// resolve against `folder`. Absent settings take OpenSim's defaults; an empty or `Unassigned`
/// path is `None`. Sets kept in other files (`file="…"`) are not read (an error says so).
pub fn read_scale_setup_str(
    text: &str,
    origin: &str,
    folder: &Path,
) -> Result<ScaleSetup, OpenSimFileError> {
    let xml = Xml::parse(text, origin)?;
    let tool = xml.tool("ScaleTool")?;
    let generic_model = match child(tool, "GenericModelMaker") {
        Some(maker) => GenericModelSetup {
            model_file: xml.path(maker, "model_file", folder),
            marker_set_file: xml.path(maker, "marker_set_file", folder),
        },
        None => GenericModelSetup::default(),
    };
    let model_scaler = child(tool, "ModelScaler")
        .map(|scaler| read_model_scaler(&xml, scaler, folder))
        .transpose()?;
    let marker_placer = child(tool, "MarkerPlacer")
        .map(|placer| read_marker_placer(&xml, placer, folder))
        .transpose()?;
    Ok(ScaleSetup {
        name: tool.attribute("name").unwrap_or_default().to_string(),
        mass: xml.number(tool, "mass")?.filter(|&m| m > 0.0),
        height: xml.number(tool, "height")?,
        generic_model,
        model_scaler,
        marker_placer,
    })
}

/// The element children of `<objects>` in `set` (an empty list without one); an error for a set
/// kept in another file.
fn set_objects<'d, 'a>(
    xml: &Xml<'a>,
    set: Node<'d, 'a>,
) -> Result<Vec<Node<'d, 'a>>, OpenSimFileError> {
    if set.attribute("file").is_some_and(|f| !f.trim().is_empty()) {
        return Err(OpenSimFileError::Unsupported {
            at: xml.at(set),
            what: format!("a <{}> read from another file (file=\"…\")", set.tag_name()),
        });
    }
    Ok(child(set, "objects")
        .into_iter()
        .flat_map(|objects| objects.children().filter(Node::is_element))
        .collect())
}

fn read_model_scaler(
    xml: &Xml,
    scaler: Node,
    folder: &Path,
) -> Result<ModelScalerSetup, OpenSimFileError> {
    let mut scaling_order = Vec::new();
    if let Some((element, order)) = xml.text_of(scaler, "scaling_order") {
        for step in order.split_whitespace() {
            scaling_order.push(match step {
                "measurements" => ScalingStep::Measurements,
                "manualScale" => ScalingStep::ManualScale,
                other => {
                    return Err(OpenSimFileError::Invalid {
                        at: xml.at(element),
                        expected: "'measurements' or 'manualScale' in <scaling_order>".into(),
                        found: found(other),
                    })
                }
            });
        }
    }
    let mut measurements = Vec::new();
    if let Some(set) = child(scaler, "MeasurementSet") {
        for measurement in set_objects(xml, set)? {
            measurements.push(read_measurement(xml, measurement)?);
        }
    }
    let mut manual_scales = Vec::new();
    if let Some(set) = child(scaler, "ScaleSet") {
        for scale in set_objects(xml, set)? {
            let factors = xml_vec3(xml, scale, "scales")?.unwrap_or(Vec3::new(1.0, 1.0, 1.0));
            manual_scales.push(ManualScale {
                segment: xml
                    .text_of(scale, "segment")
                    .map(|(_, s)| s.into_owned())
                    .unwrap_or_default(),
                factors,
                apply: xml.flag(scale, "apply")?.unwrap_or(true),
            });
        }
    }
    Ok(ModelScalerSetup {
        apply: xml.flag(scaler, "apply")?.unwrap_or(true),
        scaling_order,
        measurements,
        manual_scales,
        marker_file: xml.path(scaler, "marker_file", folder),
        time_range: xml.pair(scaler, "time_range")?,
        preserve_mass_distribution: xml
            .flag(scaler, "preserve_mass_distribution")?
            .unwrap_or(false),
        output_model_file: xml.path(scaler, "output_model_file", folder),
        output_scale_file: xml.path(scaler, "output_scale_file", folder),
    })
}

fn read_measurement(xml: &Xml, node: Node) -> Result<Measurement, OpenSimFileError> {
    let name = node.attribute("name").unwrap_or_default().to_string();
    let mut marker_pairs = Vec::new();
    if let Some(set) = child(node, "MarkerPairSet") {
        for pair in set_objects(xml, set)? {
            let (element, markers) =
                xml.text_of(pair, "markers")
                    .ok_or_else(|| OpenSimFileError::Missing {
                        at: xml.at(pair),
                        what: format!("<markers> of a MarkerPair of measurement '{name}'"),
                    })?;
            match markers.split_whitespace().collect::<Vec<_>>()[..] {
                [a, b] => marker_pairs.push((a.to_string(), b.to_string())),
                _ => {
                    return Err(OpenSimFileError::Invalid {
                        at: xml.at(element),
                        expected: "two marker names in <markers>".into(),
                        found: found(&markers),
                    })
                }
            }
        }
    }
    let mut bodies = Vec::new();
    if let Some(set) = child(node, "BodyScaleSet") {
        for body in set_objects(xml, set)? {
            let mut axes = Vec::new();
            if let Some((element, text)) = xml.text_of(body, "axes") {
                for axis in text.split_whitespace() {
                    axes.push(match axis {
                        "X" | "x" => 0,
                        "Y" | "y" => 1,
                        "Z" | "z" => 2,
                        other => {
                            return Err(OpenSimFileError::Invalid {
                                at: xml.at(element),
                                expected: "X, Y or Z in <axes>".into(),
                                found: found(other),
                            })
                        }
                    });
                }
            }
            bodies.push((body.attribute("name").unwrap_or_default().to_string(), axes));
        }
    }
    Ok(Measurement {
        apply: xml.flag(node, "apply")?.unwrap_or(true),
        name,
        marker_pairs,
        bodies,
    })
}

fn read_marker_placer(
    xml: &Xml,
    placer: Node,
    folder: &Path,
) -> Result<MarkerPlacerSetup, OpenSimFileError> {
    let mut marker_tasks = Vec::new();
    let mut coordinate_tasks = Vec::new();
    if let Some(set) = child(placer, "IKTaskSet") {
        for task in set_objects(xml, set)? {
            let name = task.attribute("name").unwrap_or_default().to_string();
            let apply = xml.flag(task, "apply")?.unwrap_or(true);
            let weight = xml.number(task, "weight")?.unwrap_or(1.0);
            match task.tag_name() {
                "IKMarkerTask" => marker_tasks.push(IkMarkerTask {
                    name,
                    apply,
                    weight,
                }),
                "IKCoordinateTask" => coordinate_tasks.push(IkCoordinateTask {
                    target: coordinate_target(xml, task)?,
                    name,
                    apply,
                    weight,
                }),
                other => {
                    return Err(OpenSimFileError::WrongDocument {
                        at: xml.at(task),
                        expected: "<IKMarkerTask> or <IKCoordinateTask> in <IKTaskSet>".into(),
                        found: other.to_string(),
                    })
                }
            }
        }
    }
    Ok(MarkerPlacerSetup {
        apply: xml.flag(placer, "apply")?.unwrap_or(true),
        marker_tasks,
        coordinate_tasks,
        marker_file: xml.path(placer, "marker_file", folder),
        coordinate_file: xml.path(placer, "coordinate_file", folder),
        time_range: xml.pair(placer, "time_range")?,
        output_motion_file: xml.path(placer, "output_motion_file", folder),
        output_model_file: xml.path(placer, "output_model_file", folder),
        output_marker_file: xml.path(placer, "output_marker_file", folder),
        max_marker_movement: xml
            .number(placer, "max_marker_movement")?
            .filter(|&m| m >= 0.0),
    })
}

/// Child `<tag>` of `node` as three finite numbers.
pub(super) fn xml_vec3(xml: &Xml, node: Node, tag: &str) -> Result<Option<Vec3>, OpenSimFileError> {
    let Some((element, text)) = xml.text_of(node, tag) else {
        return Ok(None);
    };
    let numbers: Vec<f64> = text
        .split_whitespace()
        .map(str::parse)
        .collect::<Result<_, _>>()
        .unwrap_or_default();
    match numbers[..] {
        [x, y, z] if numbers.iter().all(|v| v.is_finite()) => Ok(Some(Vec3::new(x, y, z))),
        _ => Err(OpenSimFileError::Invalid {
            at: xml.at(element),
            expected: format!("three finite numbers in <{tag}>"),
            found: found(&text),
        }),
    }
}
