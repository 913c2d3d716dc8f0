//! What `borelli statics` and `borelli id` write and render alike: a single result as JSON, line
//! plots against time, and the joint reactions' and torques' CSV columns.

use std::path::Path;

use anyhow::Result;
use borelli_core::loads::Wrench;
use borelli_core::model::CoordinateKind;
use borelli_io::tools::statics::CoordinateRef;
use borelli_io::{write_atomic, WrittenFile};
use serde::Serialize;

use crate::output::{note_replaced, Cell, GlobalArgs};
use crate::plot::{self, LinePlot, Series};

/// A single result written as `dir/file_name` (pretty JSON), when `--output` gives a `dir`.
pub fn write_json_result<T: Serialize>(
    dir: Option<&Path>,
    file_name: &str,
    result: &T,
    global: &GlobalArgs,
) -> Result<Vec<WrittenFile>> {
    let mut files = Vec::new();
    if let Some(dir) = dir {
        let mut bytes = serde_json::to_vec_pretty(result)?;
        bytes.push(b'\n');
        let file = write_atomic(&dir.join(file_name), &bytes, "the result as JSON")?;
        global.note(format!("wrote {}", file.path.display()));
        files.push(file);
    }
    note_replaced(&files, global);
    Ok(files)
}

/// A line plot as SVG, axes not to scale.
pub fn line_plot_svg(
    title: String,
    x_label: String,
    y_label: &str,
    series: Vec<Series>,
) -> Result<String> {
    plot::render_svg(&LinePlot {
        title,
        x_label,
        y_label: y_label.into(),
        series,
        equal_aspect: false,
    })
}

/// The reaction forces of `joints` (index, name) against `time`: Fx, Fy (and Fz unless planar)
/// and |F|, N, ground axes, from `reactions` per sample, per joint.
pub fn reaction_force_series<'a>(
    time: &[f64],
    reactions: &[Vec<Wrench>],
    joints: impl IntoIterator<Item = (usize, &'a String)>,
    planar: bool,
) -> Vec<Series> {
    let components = if planar { 2 } else { 3 };
    let over_time = |label: String, force: &dyn Fn(&[Wrench]) -> f64| Series {
        label,
        points: time
            .iter()
            .zip(reactions)
            .map(|(t, w)| (*t, force(w)))
            .collect(),
    };
    let mut series = Vec::new();
    for (j, name) in joints {
        for (c, label) in ["Fx", "Fy", "Fz"].iter().enumerate().take(components) {
            series.push(over_time(format!("{name} {label}"), &|w| w[j].force[c]));
        }
        series.push(over_time(format!("{name} |F|"), &|w| w[j].force.norm()));
    }
    series
}

/// A reaction's CSV components: index into [`Wrench::components`], name, unit (a planar model's
/// Fx, Fy and Mz only).
fn reaction_components(planar: bool) -> &'static [(usize, &'static str, &'static str)] {
    if planar {
        &[(0, "fx", "n"), (1, "fy", "n"), (5, "mz", "nm")]
    } else {
        &[
            (0, "fx", "n"),
            (1, "fy", "n"),
            (2, "fz", "n"),
            (3, "mx", "nm"),
            (4, "my", "nm"),
            (5, "mz", "nm"),
        ]
    }
}

/// The CSV columns of every joint's reaction: `elbow_reaction_fx_n`, …, `elbow_reaction_force_n`.
pub fn reaction_headers(joints: &[String], planar: bool) -> Vec<String> {
    let mut headers = Vec::new();
    for j in joints {
        for (_, comp, u) in reaction_components(planar) {
            headers.push(format!("{j}_reaction_{comp}_{u}"));
        }
        headers.push(format!("{j}_reaction_force_n"));
    }
    headers
}

/// The CSV cells of every joint's reaction at one sample, in [`reaction_headers`]' order.
pub fn reaction_cells(reactions: &[Wrench], planar: bool) -> Vec<Cell> {
    let mut cells = Vec::new();
    for w in reactions {
        let c = w.components();
        cells.extend(
            reaction_components(planar)
                .iter()
                .map(|(k, _, _)| Cell::Number(c[*k])),
        );
        cells.push(w.force.norm().into());
    }
    cells
}

/// A coordinate's torque column: `elbow_flexion_torque_nm` (N for a length).
pub fn torque_header(c: &CoordinateRef) -> String {
    let u = match c.kind {
        CoordinateKind::Rotational => "nm",
        CoordinateKind::Translational => "n",
    };
    format!("{}_torque_{u}", c.name)
}
