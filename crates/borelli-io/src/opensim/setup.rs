//! The setup files of OpenSim's inverse kinematics, inverse dynamics and analyze tools (FORMATS.md
//! §5, §6): which model, data and time range, the IK tasks' weights, the muscle analysis' lists.
//! Relative paths resolve against the setup file's folder, as OpenSim's tools resolve them.

use std::path::{Path, PathBuf};

use crate::xml_tree::Node;

use super::error::OpenSimFileError;
use super::text::{found, read_text};
use super::xml::{child, folder_of, Xml};

/// An `<InverseKinematicsTool>` setup.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSetup {
    /// The tool's `name` attribute.
    pub name: String,
    /// `<model_file>`, the `.osim` model.
    pub model_file: Option<PathBuf>,
    /// `<marker_file>`, the marker trajectories (`.trc`, or `.c3d`).
    pub marker_file: Option<PathBuf>,
    /// `<coordinate_file>`, coordinate values for `from_file` coordinate tasks.
    pub coordinate_file: Option<PathBuf>,
    /// `<time_range>`, s: the first and last times solved (inclusive); `None`: every frame.
    pub time_range: Option<(f64, f64)>,
    /// `<output_motion_file>`, the `.mot` the tool writes.
    pub output_motion_file: Option<PathBuf>,
    /// `<results_directory>`, where the tool writes its marker errors,
    /// `<name>_ik_marker_errors.sto` (default the setup file's folder).
    pub results_directory: PathBuf,
    /// `<accuracy>`, the solver's tolerance (OpenSim's default 1e-5).
    pub accuracy: f64,
    /// `<constraint_weight>`: the penalty weight of the model's constraints; infinite (OpenSim's
    /// default) means they are enforced exactly. Borelli's IK enforces the model's couplers
    /// exactly whatever the weight (the `ik` command notes a finite one).
    pub constraint_weight: f64,
    /// The `IKMarkerTask`s of `<IKTaskSet>`, in file order.
    pub marker_tasks: Vec<IkMarkerTask>,
    /// The `IKCoordinateTask`s of `<IKTaskSet>`, in file order.
    pub coordinate_tasks: Vec<IkCoordinateTask>,
}

/// An `<IKMarkerTask>`: how much one marker counts in the least-squares fit.
#[derive(Debug, Clone, PartialEq)]
pub struct IkMarkerTask {
    /// The marker's name.
    pub name: String,
    /// `<apply>`: whether the marker takes part (default true).
    pub apply: bool,
    /// `<weight>`, relative to the other markers' (default 1).
    pub weight: f64,
}

/// An `<IKCoordinateTask>`: a penalty holding one coordinate near a target.
#[derive(Debug, Clone, PartialEq)]
pub struct IkCoordinateTask {
    /// The coordinate's name.
    pub name: String,
    /// `<apply>`: whether the task takes part (default true).
    pub apply: bool,
    /// `<weight>` (default 1).
    pub weight: f64,
    /// `<value_type>` and `<value>`: the target.
    pub target: CoordinateTarget,
}

/// Where an IK coordinate task's target value comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CoordinateTarget {
    /// `default_value` (OpenSim's default): the model coordinate's default value.
    DefaultValue,
    /// `manual_value`: the task's `<value>`, in the coordinate's model units (rad or m).
    ManualValue(f64),
    /// `from_file`: the coordinate's column in [`IkSetup::coordinate_file`].
    FromFile,
}

/// An `<InverseDynamicsTool>` setup.
#[derive(Debug, Clone, PartialEq)]
pub struct IdSetup {
    /// The tool's `name` attribute.
    pub name: String,
    /// `<model_file>`, the `.osim` model.
    pub model_file: Option<PathBuf>,
    /// `<coordinates_file>`, the `.mot` of coordinate values (IK output).
    pub coordinates_file: Option<PathBuf>,
    /// `<external_loads_file>`, the ExternalLoads XML.
    pub external_loads_file: Option<PathBuf>,
    /// `<time_range>`, s; `None`: the whole coordinates file.
    pub time_range: Option<(f64, f64)>,
    /// `<lowpass_cutoff_frequency_for_coordinates>`, Hz; `None` when absent or negative (OpenSim's
    /// default −1), which means the coordinates are not filtered.
    pub lowpass_cutoff_frequency_for_coordinates: Option<f64>,
    /// `<forces_to_exclude>`: force names, group names or the keywords `All`, `Muscles`,
    /// `Actuators`, as written.
    pub forces_to_exclude: Vec<String>,
    /// `<results_directory>`, where the tool writes (default the setup file's folder).
    pub results_directory: PathBuf,
    /// `<output_gen_force_file>`, inside [`IdSetup::results_directory`] when relative.
    pub output_gen_force_file: Option<PathBuf>,
}

/// Reads the IK setup file at `path` (see [`read_ik_setup_str`]).
///
/// ```no_run
/// let setup = borelli_io::opensim::read_ik_setup_file("subject01_Setup_IK.xml")?;
/// assert_eq!(setup.time_range, Some((0.4, 1.6)));
/// # Ok::<(), borelli_io::opensim::OpenSimFileError>(())
/// ```
pub fn read_ik_setup_file(path: impl AsRef<Path>) -> Result<IkSetup, OpenSimFileError> {
    let path = path.as_ref();
    let (text, file) = read_text(path)?;
    read_ik_setup_str(&text, &file, &folder_of(path))
}

/// Reads an `<InverseKinematicsTool>` setup from XML `text`; `origin` names it in errors and
/// relative paths resolve against `folder`. Absent settings take OpenSim's defaults; an empty or
/// `Unassigned` path is `None`. An `<IKTaskSet file="…">` kept in another file is not read (an
/// error says so).
pub fn read_ik_setup_str(
    text: &str,
    origin: &str,
    folder: &Path,
) -> Result<IkSetup, OpenSimFileError> {
    let xml = Xml::parse(text, origin)?;
    let tool = xml.tool("InverseKinematicsTool")?;
    let mut marker_tasks = Vec::new();
    let mut coordinate_tasks = Vec::new();
    if let Some(set) = child(tool, "IKTaskSet") {
        if set.attribute("file").is_some() {
            return Err(OpenSimFileError::Unsupported {
                at: xml.at(set),
                what: "an <IKTaskSet> read from another file (file=\"…\")".to_string(),
            });
        }
        let tasks = child(set, "objects")
            .into_iter()
            .flat_map(|objects| objects.children().filter(Node::is_element));
        for task in tasks {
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
                    target: coordinate_target(&xml, task)?,
                    name,
                    apply,
                    weight,
                }),
                other => {
                    return Err(OpenSimFileError::WrongDocument {
                        at: xml.at(task),
                        expected: "<IKMarkerTask> or <IKCoordinateTask> in <IKTaskSet>".to_string(),
                        found: other.to_string(),
                    })
                }
            }
        }
    }
    Ok(IkSetup {
        name: tool.attribute("name").unwrap_or_default().to_string(),
        model_file: xml.path(tool, "model_file", folder),
        marker_file: xml.path(tool, "marker_file", folder),
        coordinate_file: xml.path(tool, "coordinate_file", folder),
        time_range: xml.pair(tool, "time_range")?,
        output_motion_file: xml.path(tool, "output_motion_file", folder),
        results_directory: xml
            .path(tool, "results_directory", folder)
            .unwrap_or_else(|| folder.to_path_buf()),
        accuracy: xml.number(tool, "accuracy")?.unwrap_or(1e-5),
        constraint_weight: xml
            .number(tool, "constraint_weight")?
            .unwrap_or(f64::INFINITY),
        marker_tasks,
        coordinate_tasks,
    })
}

/// The target of an `<IKCoordinateTask>` from its `<value_type>` and `<value>`.
pub(super) fn coordinate_target(
    xml: &Xml,
    task: Node,
) -> Result<CoordinateTarget, OpenSimFileError> {
    let Some((element, value_type)) = xml.text_of(task, "value_type") else {
        return Ok(CoordinateTarget::DefaultValue);
    };
    match &*value_type {
        "default_value" => Ok(CoordinateTarget::DefaultValue),
        "manual_value" => Ok(CoordinateTarget::ManualValue(
            xml.number(task, "value")?.unwrap_or(0.0),
        )),
        "from_file" => Ok(CoordinateTarget::FromFile),
        _ => Err(OpenSimFileError::Invalid {
            at: xml.at(element),
            expected: "default_value, manual_value or from_file in <value_type>".to_string(),
            found: found(&value_type),
        }),
    }
}

/// Reads the ID setup file at `path` (see [`read_id_setup_str`]).
///
/// ```no_run
/// let setup = borelli_io::opensim::read_id_setup_file("subject01_Setup_InverseDynamics.xml")?;
/// assert_eq!(setup.lowpass_cutoff_frequency_for_coordinates, Some(6.0));
/// # Ok::<(), borelli_io::opensim::OpenSimFileError>(())
/// ```
pub fn read_id_setup_file(path: impl AsRef<Path>) -> Result<IdSetup, OpenSimFileError> {
    let path = path.as_ref();
    let (text, file) = read_text(path)?;
    read_id_setup_str(&text, &file, &folder_of(path))
}

/// Reads an `<InverseDynamicsTool>` setup from XML `text`; `origin` names it in errors and
/// relative paths resolve against `folder` (the output file against the results directory).
/// Absent settings take OpenSim's defaults; an empty or `Unassigned` path is `None`.
/// `<input_directory>` is not read: OpenSim 4's tool does not use it for the files above.
pub fn read_id_setup_str(
    text: &str,
    origin: &str,
    folder: &Path,
) -> Result<IdSetup, OpenSimFileError> {
    let xml = Xml::parse(text, origin)?;
    let tool = xml.tool("InverseDynamicsTool")?;
    let results_directory = xml
        .path(tool, "results_directory", folder)
        .unwrap_or_else(|| folder.to_path_buf());
    Ok(IdSetup {
        name: tool.attribute("name").unwrap_or_default().to_string(),
        model_file: xml.path(tool, "model_file", folder),
        coordinates_file: xml.path(tool, "coordinates_file", folder),
        external_loads_file: xml.path(tool, "external_loads_file", folder),
        time_range: xml.pair(tool, "time_range")?,
        lowpass_cutoff_frequency_for_coordinates: xml
            .number(tool, "lowpass_cutoff_frequency_for_coordinates")?
            .filter(|&f| f >= 0.0),
        forces_to_exclude: xml
            .text_of(tool, "forces_to_exclude")
            .map(|(_, names)| names.split_whitespace().map(str::to_string).collect())
            .unwrap_or_default(),
        output_gen_force_file: xml.path(tool, "output_gen_force_file", &results_directory),
        results_directory,
    })
}

/// An `<AnalyzeTool>` setup with its `<MuscleAnalysis>` (OpenSim's AnalyzeTool: the model's
/// states along a coordinates file, an analysis recording each).
#[derive(Debug, Clone, PartialEq)]
pub struct AnalyzeSetup {
    /// The tool's `name` attribute: the first part of every results file's name.
    pub name: String,
    /// `<model_file>`, the `.osim` model.
    pub model_file: Option<PathBuf>,
    /// `<coordinates_file>`, the motion (`.mot`/`.sto`, IK output).
    pub coordinates_file: Option<PathBuf>,
    /// `<initial_time>` and `<final_time>`, s; `None` when either is absent: the whole motion.
    pub time_range: Option<(f64, f64)>,
    /// `<lowpass_cutoff_frequency_for_coordinates>`, Hz; `None` for OpenSim's −1 (not filtered).
    pub lowpass_cutoff_frequency_for_coordinates: Option<f64>,
    /// `<results_directory>` (default: the setup's folder).
    pub results_directory: PathBuf,
    /// The first `<MuscleAnalysis>` of `<AnalysisSet>`.
    pub muscle_analysis: MuscleAnalysisSetup,
}

/// A `<MuscleAnalysis>`: which muscles, about which coordinates, and whether their moments too.
#[derive(Debug, Clone, PartialEq)]
pub struct MuscleAnalysisSetup {
    /// The analysis' `name` attribute (`MuscleAnalysis`), the middle part of its files' names.
    pub name: String,
    /// `<muscle_list>`; empty for `all`.
    pub muscles: Vec<String>,
    /// `<moment_arm_coordinate_list>`; empty for `all`.
    pub moment_arm_coordinates: Vec<String>,
    /// `<compute_moments>` (default true).
    pub compute_moments: bool,
}

/// Reads the AnalyzeTool setup file at `path` (see [`read_analyze_setup_str`]).
pub fn read_analyze_setup_file(path: impl AsRef<Path>) -> Result<AnalyzeSetup, OpenSimFileError> {
    let path = path.as_ref();
    let (text, file) = read_text(path)?;
    read_analyze_setup_str(&text, &file, &folder_of(path))
}

/// Reads an `<AnalyzeTool>` setup from XML `text`; `origin` names it in errors and relative paths
/// resolve against `folder`. The tool must have a `<MuscleAnalysis>` in `<AnalysisSet>`
/// `<objects>`, whose `<muscle_list>` and `<moment_arm_coordinate_list>` are names separated by
/// spaces (`all`, the default, for every one). Absent settings take OpenSim's defaults.
pub fn read_analyze_setup_str(
    text: &str,
    origin: &str,
    folder: &Path,
) -> Result<AnalyzeSetup, OpenSimFileError> {
    let xml = Xml::parse(text, origin)?;
    let tool = xml.tool("AnalyzeTool")?;
    let objects = child(tool, "AnalysisSet").and_then(|set| child(set, "objects"));
    let analysis = objects
        .and_then(|objects| child(objects, "MuscleAnalysis"))
        .ok_or_else(|| {
            let found: Vec<String> = objects
                .into_iter()
                .flat_map(|o| o.children().filter(Node::is_element))
                .map(|a| format!("<{}>", a.tag_name()))
                .collect();
            match found.as_slice() {
                [] => OpenSimFileError::Missing {
                    at: xml.at(tool),
                    what: "<MuscleAnalysis> in <AnalysisSet><objects>".to_string(),
                },
                _ => OpenSimFileError::Unsupported {
                    at: xml.at(tool),
                    what: format!(
                        "an <AnalyzeTool> running {} (Borelli runs its <MuscleAnalysis>)",
                        found.join(", ")
                    ),
                },
            }
        })?;
    let names = |tag: &str| {
        let names: Vec<String> = xml
            .text_of(analysis, tag)
            .map(|(_, text)| text.split_whitespace().map(str::to_string).collect())
            .unwrap_or_default();
        if names.iter().any(|n| n.eq_ignore_ascii_case("all")) {
            Vec::new()
        } else {
            names
        }
    };
    let time_range = match (
        xml.number(tool, "initial_time")?,
        xml.number(tool, "final_time")?,
    ) {
        (Some(first), Some(last)) => Some((first, last)),
        _ => None,
    };
    Ok(AnalyzeSetup {
        name: tool.attribute("name").unwrap_or_default().to_string(),
        model_file: xml.path(tool, "model_file", folder),
        coordinates_file: xml.path(tool, "coordinates_file", folder),
        time_range,
        lowpass_cutoff_frequency_for_coordinates: xml
            .number(tool, "lowpass_cutoff_frequency_for_coordinates")?
            .filter(|&f| f > 0.0),
        results_directory: xml
            .path(tool, "results_directory", folder)
            .unwrap_or_else(|| folder.to_path_buf()),
        muscle_analysis: MuscleAnalysisSetup {
            name: analysis
                .attribute("name")
                .unwrap_or("MuscleAnalysis")
                .to_string(),
            muscles: names("muscle_list"),
            moment_arm_coordinates: names("moment_arm_coordinate_list"),
            compute_moments: xml.flag(analysis, "compute_moments")?.unwrap_or(true),
        },
    })
}
