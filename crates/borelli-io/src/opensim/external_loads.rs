//! ExternalLoads XML: which body each measured load acts on, in which frames its force, point and
//! torque are given, and which columns of a `.mot` data file hold them (FORMATS.md §4); and the
//! loads evaluated at any time of that file.

use std::path::{Path, PathBuf};

use borelli_core::motion::{CubicKnots, CubicSpline, MotionError};
use borelli_core::spatial::Vec3;

use super::error::OpenSimFileError;
use super::storage::{interpolate, read_load_table, Table};
use super::text::read_text;
use super::xml::{child, folder_of, Xml};
use crate::c3d::C3dSettings;
use crate::model_file::Location;

/// An ExternalLoads file: a set of [`ExternalForce`]s and the data file that supplies them.
#[derive(Debug, Clone, PartialEq)]
pub struct ExternalLoads {
    /// The set's `name` attribute.
    pub name: String,
    /// The forces, in file order, disabled ones included.
    pub forces: Vec<ExternalForce>,
    /// `<datafile>` (a `.mot`/`.sto`, or a `.c3d` whose force platforms give the columns), resolved
    /// against the XML file's folder; `None` when absent or empty.
    pub data_file: Option<PathBuf>,
    /// `<external_loads_model_kinematics_file>`, resolved against the XML file's folder, when
    /// given. OpenSim 4 ignores it (it expresses ground points in the body at the current pose
    /// instead); it is read so that a caller can say it is ignored.
    pub model_kinematics_file: Option<PathBuf>,
    /// `<lowpass_cutoff_frequency_for_load_kinematics>`, Hz, when given (ignored by OpenSim 4, as
    /// the kinematics file).
    pub lowpass_cutoff_frequency_for_load_kinematics: Option<f64>,
    /// The file the set was read from, for the errors of [`ExternalLoads::read_data`].
    origin: String,
}

/// One `<ExternalForce>`: a force, its point of application and a free torque on one body, read
/// from the data file's columns `<identifier>x`, `<identifier>y`, `<identifier>z`.
#[derive(Debug, Clone, PartialEq)]
pub struct ExternalForce {
    /// The force's `name` attribute (`right`).
    pub name: String,
    /// Whether the force acts: false when `<isDisabled>` is true or `<appliesForce>` false.
    pub enabled: bool,
    /// The body that receives the load (`calcn_r`).
    pub applied_to_body: String,
    /// The body in whose frame the force and torque are given (default `ground`).
    pub force_expressed_in_body: String,
    /// The body in whose frame the point of application is given (default `ground`).
    pub point_expressed_in_body: String,
    /// Column prefix of the force (`ground_force_v`); `None`: no force.
    pub force_identifier: Option<String>,
    /// Column prefix of the point (`ground_force_p`); `None`: the force acts at the origin of
    /// the applied body.
    pub point_identifier: Option<String>,
    /// Column prefix of the free torque (`ground_torque_`); `None`: no torque.
    pub torque_identifier: Option<String>,
}

/// One force evaluated at a time: what [`LoadData::forces_at`] yields per enabled force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AppliedForce<'a> {
    /// The force's name.
    pub name: &'a str,
    /// The body that receives it.
    pub body: &'a str,
    /// The frame (a body name) `force` and `torque` are expressed in.
    pub force_frame: &'a str,
    /// The frame (a body name) `point` is expressed in.
    pub point_frame: &'a str,
    /// The force, N, in `force_frame`; zero when the force has no force identifier.
    pub force: Vec3,
    /// The point of application, m, in `point_frame`; `None`: the origin of `body`.
    pub point: Option<Vec3>,
    /// The free torque, N·m, in `force_frame`; zero when the force has no torque identifier.
    pub torque: Vec3,
}

/// External loads bound to their data table: every enabled force with the columns of its force,
/// point and torque, ready to evaluate at any time.
#[derive(Debug, Clone)]
pub struct LoadData {
    table: Table,
    origin: String,
    forces: Vec<BoundForce>,
    /// Per table column, its natural cubic spline when [`LoadData::with_cubic_splines`] made
    /// one; empty: linear interpolation.
    splines: Vec<Option<CubicSpline>>,
}

#[derive(Debug, Clone)]
struct BoundForce {
    force: ExternalForce,
    force_columns: Option<[usize; 3]>,
    point_columns: Option<[usize; 3]>,
    torque_columns: Option<[usize; 3]>,
}

impl ExternalLoads {
    /// Reads the data file ([`ExternalLoads::data_file`]: a `.mot`/`.sto`, or a `.c3d` whose force
    /// platforms are converted with `c3d`, see [`super::read_load_table`]) and binds the forces to
    /// its columns (see [`ExternalLoads::bind`]).
    pub fn read_data(&self, c3d: &C3dSettings) -> Result<LoadData, OpenSimFileError> {
        let path = self
            .data_file
            .as_ref()
            .ok_or_else(|| OpenSimFileError::Missing {
                at: Location::file(self.origin.clone()),
                what: "<datafile>, the table of the loads".to_string(),
            })?;
        let table = read_load_table(path, c3d)?;
        self.bind(table, &path.display().to_string())
    }

    /// Binds every enabled force to the columns of `table` (named `origin` in errors): each
    /// identifier with `x`, `y`, `z` appended must name a column.
    pub fn bind(&self, table: Table, origin: &str) -> Result<LoadData, OpenSimFileError> {
        let columns = |force: &ExternalForce, role: &str, prefix: &Option<String>| {
            prefix
                .as_ref()
                .map(|prefix| {
                    let mut found = [0; 3];
                    for (slot, axis) in found.iter_mut().zip(["x", "y", "z"]) {
                        let label = format!("{prefix}{axis}");
                        *slot = table.column_index(&label).ok_or_else(|| {
                            OpenSimFileError::Missing {
                                at: Location::file(origin),
                                what: format!(
                                    "column '{label}' ({role}_identifier '{prefix}' of external force '{}' in {})",
                                    force.name, self.origin
                                ),
                            }
                        })?;
                    }
                    Ok(found)
                })
                .transpose()
        };
        let forces = self
            .forces
            .iter()
            .filter(|f| f.enabled)
            .map(|f| {
                Ok(BoundForce {
                    force_columns: columns(f, "force", &f.force_identifier)?,
                    point_columns: columns(f, "point", &f.point_identifier)?,
                    torque_columns: columns(f, "torque", &f.torque_identifier)?,
                    force: f.clone(),
                })
            })
            .collect::<Result<_, OpenSimFileError>>()?;
        Ok(LoadData {
            table,
            origin: origin.to_string(),
            forces,
            splines: Vec::new(),
        })
    }
}

impl LoadData {
    /// The data table.
    pub fn table(&self) -> &Table {
        &self.table
    }

    /// The same loads evaluated, as OpenSim evaluates them, by a natural cubic spline through
    /// each column the forces use instead of linearly (FORMATS.md §4).
    pub fn with_cubic_splines(mut self) -> Result<LoadData, OpenSimFileError> {
        let mut used = vec![false; self.table.columns().len()];
        for bound in &self.forces {
            for columns in [
                bound.force_columns,
                bound.point_columns,
                bound.torque_columns,
            ]
            .into_iter()
            .flatten()
            {
                for column in columns {
                    used[column] = true;
                }
            }
        }
        let used: Vec<usize> = (0..used.len()).filter(|&c| used[c]).collect();
        let mut splines = vec![None; self.table.columns().len()];
        if !used.is_empty() {
            let invalid = |column: usize, e: MotionError| OpenSimFileError::Invalid {
                at: Location::file(self.origin.clone()),
                expected: format!(
                    "a column '{}' a cubic spline can interpolate",
                    self.table.labels()[column]
                ),
                found: e.to_string(),
            };
            // Every column shares the table's times: one elimination of the spline's system,
            // and the columns fitted together.
            let knots = CubicKnots::new(self.table.times()).map_err(|e| invalid(used[0], e))?;
            let values: Vec<&[f64]> = used
                .iter()
                .map(|&c| self.table.columns()[c].as_slice())
                .collect();
            let fitted = knots
                .interpolate_columns(&values)
                .map_err(|(j, e)| invalid(used[j], e))?;
            for (column, spline) in used.into_iter().zip(fitted) {
                splines[column] = Some(spline);
            }
        }
        self.splines = splines;
        Ok(self)
    }

    /// Every enabled force at `time` (s), in file order: each column interpolated linearly
    /// between the two rows around `time` (by its cubic spline after
    /// [`LoadData::with_cubic_splines`]), so a 60 Hz motion can read a 600 Hz force-plate file
    /// whose time column is rounded. A time up to half a sample step beyond either end takes the
    /// end row (linear) or the end interval's cubic (spline); further out is an error.
    pub fn forces_at(&self, time: f64) -> Result<Vec<AppliedForce<'_>>, OpenSimFileError> {
        let mut forces = Vec::with_capacity(self.forces.len());
        self.visit_forces_at(time, |_, force| forces.push(force))?;
        Ok(forces)
    }

    /// The forces of [`LoadData::forces_at`], each handed to `visit` with its index in file
    /// order, without collecting them: a solve over many frames allocates nothing.
    pub fn visit_forces_at<'a>(
        &'a self,
        time: f64,
        mut visit: impl FnMut(usize, AppliedForce<'a>),
    ) -> Result<(), OpenSimFileError> {
        let times = self.table.times();
        let (row, fraction) =
            self.table
                .bracket(time)
                .ok_or_else(|| OpenSimFileError::OutsideTimeRange {
                    file: self.origin.clone(),
                    time,
                    first: times.first().copied().unwrap_or(f64::NAN),
                    last: times.last().copied().unwrap_or(f64::NAN),
                })?;
        let columns = self.table.columns();
        let value = |column: usize| match self.splines.get(column) {
            Some(Some(spline)) => spline.evaluate(time),
            _ => interpolate(&columns[column], row, fraction),
        };
        let vector = |indices: [usize; 3]| Vec3::from_fn(|axis, _| value(indices[axis]));
        for (index, bound) in self.forces.iter().enumerate() {
            visit(
                index,
                AppliedForce {
                    name: &bound.force.name,
                    body: &bound.force.applied_to_body,
                    force_frame: &bound.force.force_expressed_in_body,
                    point_frame: &bound.force.point_expressed_in_body,
                    force: bound.force_columns.map_or_else(Vec3::zeros, vector),
                    point: bound.point_columns.map(vector),
                    torque: bound.torque_columns.map_or_else(Vec3::zeros, vector),
                },
            );
        }
        Ok(())
    }
}

/// Reads the ExternalLoads file at `path`; relative paths in it resolve against its folder (see
/// [`read_external_loads_str`]).
///
/// ```no_run
/// let loads = borelli_io::opensim::read_external_loads_file("subject01_walk1_grf.xml")?;
/// let data = loads.read_data(&borelli_io::c3d::C3dSettings::default())?;
/// for force in data.forces_at(0.5)? {
///     println!("{} on {}: {} N", force.name, force.body, force.force);
/// }
/// # Ok::<(), borelli_io::opensim::OpenSimFileError>(())
/// ```
pub fn read_external_loads_file(path: impl AsRef<Path>) -> Result<ExternalLoads, OpenSimFileError> {
    let path = path.as_ref();
    let (text, file) = read_text(path)?;
    read_external_loads_str(&text, &file, &folder_of(path))
}

/// Reads an ExternalLoads set from XML `text` (`<ExternalLoads>`, alone or in an
/// `<OpenSimDocument>`); `origin` names it in errors and relative paths resolve against `folder`.
///
/// Every `<ExternalForce>` of `<objects>` needs `<applied_to_body>`; the frames default to
/// `ground`; values are trimmed (`<applied_to_body> calcn_r </applied_to_body>`); an empty or
/// `Unassigned` identifier means the quantity is absent.
pub fn read_external_loads_str(
    text: &str,
    origin: &str,
    folder: &Path,
) -> Result<ExternalLoads, OpenSimFileError> {
    let xml = Xml::parse(text, origin)?;
    let set = xml.tool("ExternalLoads")?;
    let mut forces = Vec::new();
    if let Some(objects) = child(set, "objects") {
        for element in objects
            .children()
            .filter(|c| c.has_tag_name("ExternalForce"))
        {
            let name = element.attribute("name").unwrap_or_default().to_string();
            let item = format!("external force '{name}'");
            let frame = |tag| {
                xml.text_of(element, tag)
                    .map_or_else(|| "ground".to_string(), |(_, t)| t.into_owned())
            };
            let identifier = |tag| {
                xml.text_of(element, tag)
                    .map(|(_, t)| t.into_owned())
                    .filter(|t| t != "Unassigned")
            };
            let disabled = xml.flag(element, "isDisabled")?.unwrap_or(false);
            let applies = xml.flag(element, "appliesForce")?.unwrap_or(true);
            forces.push(ExternalForce {
                enabled: applies && !disabled,
                applied_to_body: xml.required(element, "applied_to_body", &item)?,
                force_expressed_in_body: frame("force_expressed_in_body"),
                point_expressed_in_body: frame("point_expressed_in_body"),
                force_identifier: identifier("force_identifier"),
                point_identifier: identifier("point_identifier"),
                torque_identifier: identifier("torque_identifier"),
                name,
            });
        }
    }
    Ok(ExternalLoads {
        name: set.attribute("name").unwrap_or_default().to_string(),
        forces,
        data_file: xml.path(set, "datafile", folder),
        model_kinematics_file: xml.path(set, "external_loads_model_kinematics_file", folder),
        lowpass_cutoff_frequency_for_load_kinematics: xml
            .number(set, "lowpass_cutoff_frequency_for_load_kinematics")?,
        origin: origin.to_string(),
    })
}
