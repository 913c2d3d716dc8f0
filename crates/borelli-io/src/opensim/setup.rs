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

/// An `<AnalyzeTool>` setup (OpenSim's AnalyzeTool: the model's states along a coordinates file,
/// each analysis of its `<AnalysisSet>` recording them).
#[derive(Debug, Clone, PartialEq)]
pub struct AnalyzeSetup {
    /// The tool's `name` attribute: the first part of every results file's name.
    pub name: String,
    /// `<model_file>`, the `.osim` model.
    pub model_file: Option<PathBuf>,
    /// `<coordinates_file>`, the motion (`.mot`/`.sto`, IK output).
    pub coordinates_file: Option<PathBuf>,
    /// `<external_loads_file>`, the ExternalLoads XML (ground reactions).
    pub external_loads_file: Option<PathBuf>,
    /// `<force_set_files>`: force sets (residual and reserve actuators) added to the model's.
    pub force_set_files: Vec<PathBuf>,
    /// `<replace_force_set>`: the force sets replace the model's forces instead of joining them
    /// (default false).
    pub replace_force_set: bool,
    /// `<initial_time>` and `<final_time>`, s; `None` when either is absent: the whole motion.
    pub time_range: Option<(f64, f64)>,
    /// `<lowpass_cutoff_frequency_for_coordinates>`, Hz; `None` for OpenSim's −1 (not filtered).
    pub lowpass_cutoff_frequency_for_coordinates: Option<f64>,
    /// `<results_directory>` (default: the setup's folder).
    pub results_directory: PathBuf,
    /// The analyses Borelli runs, in file order, those switched off (`<on>false`) left out.
    pub analyses: Vec<Analysis>,
    /// The tags of the other analyses in the set (`<BodyKinematics>`), which Borelli does not run.
    pub other_analyses: Vec<String>,
}

impl AnalyzeSetup {
    /// The first `<MuscleAnalysis>`.
    pub fn muscle_analysis(&self) -> Option<&MuscleAnalysisSetup> {
        self.analyses.iter().find_map(|a| match a {
            Analysis::Muscle(m) => Some(m),
            _ => None,
        })
    }

    /// The tags of every analysis in the set, as written (`<JointReaction>`).
    pub fn analysis_tags(&self) -> Vec<String> {
        self.analyses
            .iter()
            .map(|a| format!("<{}>", a.tag()))
            .chain(self.other_analyses.iter().map(|t| format!("<{t}>")))
            .collect()
    }
}

/// An analysis of an AnalyzeTool that Borelli runs.
#[derive(Debug, Clone, PartialEq)]
pub enum Analysis {
    /// `<MuscleAnalysis>`.
    Muscle(MuscleAnalysisSetup),
    /// `<StaticOptimization>`.
    StaticOptimization(StaticOptimizationSetup),
    /// `<JointReaction>`.
    JointReaction(JointReactionSetup),
}

impl Analysis {
    /// The analysis' element name.
    pub fn tag(&self) -> &'static str {
        match self {
            Analysis::Muscle(_) => "MuscleAnalysis",
            Analysis::StaticOptimization(_) => "StaticOptimization",
            Analysis::JointReaction(_) => "JointReaction",
        }
    }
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

/// A `<StaticOptimization>`: the activations of least effort `Σ |aᵢ|^p` that produce the
/// motion's generalized forces.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticOptimizationSetup {
    /// The analysis' `name` attribute (`StaticOptimization`), the middle part of its files' names.
    pub name: String,
    /// `<activation_exponent>` p (default 2).
    pub activation_exponent: f64,
    /// `<use_muscle_physiology>`: a muscle's strength is its force–length–velocity capacity at
    /// the pose, not its maximum isometric force (default true).
    pub use_muscle_physiology: bool,
    /// `<optimizer_convergence_criterion>` (default 1e-4): OpenSim's optimizer tolerance.
    /// Borelli's solver converges to rounding whatever it says.
    pub convergence_criterion: f64,
    /// `<start_time>`, `<end_time>` of the analysis, s, when both are given.
    pub time_range: Option<(f64, f64)>,
    /// `<step_interval>`: every n-th frame is analysed (default 1).
    pub step_interval: usize,
}

/// A `<JointReaction>`: the loads the named joints carry from a forces file's muscle and
/// actuator forces.
#[derive(Debug, Clone, PartialEq)]
pub struct JointReactionSetup {
    /// The analysis' `name` attribute (`JointReaction`), the middle part of its file's name.
    pub name: String,
    /// `<forces_file>`: the actuators' forces per frame (a static optimization's `_force.sto`),
    /// against the setup's folder.
    pub forces_file: Option<PathBuf>,
    /// `<joint_names>`; empty for `all`.
    pub joint_names: Vec<String>,
    /// `<apply_on_bodies>`: `child` or `parent` per joint (one word for all; default `child`).
    pub apply_on_bodies: Vec<String>,
    /// `<express_in_frame>`: `ground`, `child`, `parent` or a body name per joint (one word for
    /// all; default `ground`).
    pub express_in_frame: Vec<String>,
    /// `<start_time>`, `<end_time>` of the analysis, s, when both are given.
    pub time_range: Option<(f64, f64)>,
}

/// Reads the AnalyzeTool setup file at `path` (see [`read_analyze_setup_str`]).
pub fn read_analyze_setup_file(path: impl AsRef<Path>) -> Result<AnalyzeSetup, OpenSimFileError> {
    let path = path.as_ref();
    let (text, file) = read_text(path)?;
    read_analyze_setup_str(&text, &file, &folder_of(path))
}

/// Reads an `<AnalyzeTool>` setup from XML `text`; `origin` names it in errors and relative paths
/// resolve against `folder`. The analyses of `<AnalysisSet>` `<objects>` that Borelli runs are
/// read (`<MuscleAnalysis>`, `<StaticOptimization>`, `<JointReaction>`), the others named in
/// [`AnalyzeSetup::other_analyses`]; lists of names are separated by spaces (`all`, the default,
/// for every one). Absent settings take OpenSim's defaults. A set with no analysis at all is an
/// error.
pub fn read_analyze_setup_str(
    text: &str,
    origin: &str,
    folder: &Path,
) -> Result<AnalyzeSetup, OpenSimFileError> {
    let xml = Xml::parse(text, origin)?;
    let tool = xml.tool("AnalyzeTool")?;
    let objects: Vec<Node> = child(tool, "AnalysisSet")
        .and_then(|set| child(set, "objects"))
        .into_iter()
        .flat_map(|o| o.children().filter(Node::is_element))
        .collect();
    if objects.is_empty() {
        return Err(OpenSimFileError::Missing {
            at: xml.at(tool),
            what: "an analysis (<MuscleAnalysis>, <StaticOptimization>, <JointReaction>) in \
                   <AnalysisSet><objects>"
                .to_string(),
        });
    }
    let names = |node: Node, tag: &str| {
        let names: Vec<String> = xml
            .text_of(node, tag)
            .map(|(_, text)| text.split_whitespace().map(str::to_string).collect())
            .unwrap_or_default();
        if names.iter().any(|n| n.eq_ignore_ascii_case("all")) {
            Vec::new()
        } else {
            names
        }
    };
    let words = |node: Node, tag: &str| -> Vec<String> {
        xml.text_of(node, tag)
            .map(|(_, text)| text.split_whitespace().map(str::to_string).collect())
            .unwrap_or_default()
    };
    let range = |node: Node, first: &str, last: &str| -> Result<_, OpenSimFileError> {
        Ok(match (xml.number(node, first)?, xml.number(node, last)?) {
            (Some(a), Some(b)) => Some((a, b)),
            _ => None,
        })
    };
    let mut analyses = Vec::new();
    let mut other_analyses = Vec::new();
    for analysis in objects {
        if !xml.flag(analysis, "on")?.unwrap_or(true) {
            continue;
        }
        let name = |default: &str| analysis.attribute("name").unwrap_or(default).to_string();
        match analysis.tag_name() {
            "MuscleAnalysis" => analyses.push(Analysis::Muscle(MuscleAnalysisSetup {
                name: name("MuscleAnalysis"),
                muscles: names(analysis, "muscle_list"),
                moment_arm_coordinates: names(analysis, "moment_arm_coordinate_list"),
                compute_moments: xml.flag(analysis, "compute_moments")?.unwrap_or(true),
            })),
            "StaticOptimization" => {
                let step = xml.number(analysis, "step_interval")?.unwrap_or(1.0);
                if !(step >= 1.0 && step.fract() == 0.0) {
                    return Err(OpenSimFileError::Invalid {
                        at: xml.at(child(analysis, "step_interval").unwrap_or(analysis)),
                        expected: "a whole number ≥ 1 in <step_interval>".to_string(),
                        found: step.to_string(),
                    });
                }
                let exponent = xml.number(analysis, "activation_exponent")?.unwrap_or(2.0);
                if !(exponent.is_finite() && exponent >= 1.0) {
                    return Err(OpenSimFileError::Invalid {
                        at: xml.at(child(analysis, "activation_exponent").unwrap_or(analysis)),
                        expected: "a number ≥ 1 in <activation_exponent>".to_string(),
                        found: exponent.to_string(),
                    });
                }
                analyses.push(Analysis::StaticOptimization(StaticOptimizationSetup {
                    name: name("StaticOptimization"),
                    activation_exponent: exponent,
                    use_muscle_physiology: xml
                        .flag(analysis, "use_muscle_physiology")?
                        .unwrap_or(true),
                    convergence_criterion: xml
                        .number(analysis, "optimizer_convergence_criterion")?
                        .unwrap_or(1e-4),
                    time_range: range(analysis, "start_time", "end_time")?,
                    step_interval: step as usize,
                }))
            }
            "JointReaction" => analyses.push(Analysis::JointReaction(JointReactionSetup {
                name: name("JointReaction"),
                forces_file: xml.path(analysis, "forces_file", folder),
                joint_names: names(analysis, "joint_names"),
                apply_on_bodies: words(analysis, "apply_on_bodies"),
                express_in_frame: words(analysis, "express_in_frame"),
                time_range: range(analysis, "start_time", "end_time")?,
            })),
            other => other_analyses.push(other.to_string()),
        }
    }
    Ok(AnalyzeSetup {
        name: tool.attribute("name").unwrap_or_default().to_string(),
        model_file: xml.path(tool, "model_file", folder),
        coordinates_file: xml.path(tool, "coordinates_file", folder),
        external_loads_file: xml.path(tool, "external_loads_file", folder),
        force_set_files: xml
            .text_of(tool, "force_set_files")
            .map(|(_, text)| {
                text.split_whitespace()
                    .filter(|f| *f != "Unassigned")
                    .map(|f| folder.join(f))
                    .collect()
            })
            .unwrap_or_default(),
        replace_force_set: xml.flag(tool, "replace_force_set")?.unwrap_or(false),
        time_range: range(tool, "initial_time", "final_time")?,
        lowpass_cutoff_frequency_for_coordinates: xml
            .number(tool, "lowpass_cutoff_frequency_for_coordinates")?
            .filter(|&f| f > 0.0),
        results_directory: xml
            .path(tool, "results_directory", folder)
            .unwrap_or_else(|| folder.to_path_buf()),
        analyses,
        other_analyses,
    })
}
