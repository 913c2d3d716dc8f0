//! `borelli model`: what a model holds.

use std::io::Write as _;

use anyhow::Result;
use borelli_core::kinematics::{mobility, MobilityFormula};
use borelli_core::model::{CoordinateFunction, Model, PathPointKind, PointKind};
use borelli_io::model_file::write_model;
use clap::{Args, Subcommand};
use serde_json::{json, Value};

use crate::coordinates::{show, to_user, unit};
use crate::model_arg::ModelArgs;
use crate::output::json_vec3;
use crate::output::{json_num, num, write_atomic, GlobalArgs, Report, Table};

/// Inspect a model: its bodies, joints, coordinates, points and muscles.
#[derive(Debug, Args)]
#[command(after_help = "Examples:
  borelli model info notesbook-arm
  borelli model info notesbook-elbow --subject female --format json
  borelli model mobility notesbook-arm
  borelli model export notesbook-arm > my-arm.toml
  borelli model list")]
pub struct ModelCommand {
    #[command(subcommand)]
    pub command: ModelSubcommand,
}

#[derive(Debug, Subcommand)]
pub enum ModelSubcommand {
    Info(InfoArgs),
    Mobility(MobilityArgs),
    Export(ExportArgs),
    List(ListArgs),
}

/// Mobility (degrees of freedom) of a model by Grübler's planar or Kutzbach's spatial equation, with
/// the counts of links and joints it comes from (NotesBook §4.1.1).
#[derive(Debug, Args)]
#[command(after_help = "Example:
  borelli model mobility notesbook-arm")]
pub struct MobilityArgs {
    #[command(flatten)]
    pub model: ModelArgs,
}

/// Write a model as a Borelli model file (TOML), on stdout or into a file: a starting point for a
/// model of your own.
#[derive(Debug, Args)]
#[command(after_help = "Examples:
  borelli model export notesbook-arm > my-arm.toml
  borelli model export notesbook-arm --subject female --output female-arm.toml")]
pub struct ExportArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Write the model file here instead of on stdout.
    #[arg(long, short, value_name = "FILE")]
    pub output: Option<std::path::PathBuf>,
}

/// Bodies with mass and centre of mass, joints with their type and coordinates with ranges (degrees),
/// the coordinate couplers (which coordinate follows which), points, muscles, nq and nv, and
/// whether the model is planar.
#[derive(Debug, Args)]
#[command(after_help = "Example:
  borelli model info notesbook-arm --subject female")]
pub struct InfoArgs {
    #[command(flatten)]
    pub model: ModelArgs,
}

/// The built-in models.
#[derive(Debug, Args)]
#[command(after_help = "Example:
  borelli model list --format json")]
pub struct ListArgs {}

pub fn run(args: &ModelCommand, global: &GlobalArgs) -> Result<()> {
    match &args.command {
        ModelSubcommand::Info(info) => info_report(&info.model.load()?).print(global.format),
        ModelSubcommand::Mobility(m) => mobility_report(&m.model.load()?).print(global.format),
        ModelSubcommand::Export(e) => export(e, global),
        ModelSubcommand::List(_) => list_report().print(global.format),
    }
}

fn export(args: &ExportArgs, global: &GlobalArgs) -> Result<()> {
    let model = args.model.load()?;
    let text = write_model(&model);
    match &args.output {
        None => {
            let mut out = std::io::stdout().lock();
            match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
                Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
                    Err(anyhow::Error::new(e).context("cannot write to stdout"))
                }
                _ => Ok(()),
            }
        }
        Some(path) => {
            write_atomic(path, text.as_bytes())?;
            let mut t = Table::new("files written", &["file", "content"]);
            let shown = path.display().to_string();
            t.push(vec![
                shown.clone(),
                format!("model file of {}", model.name()),
            ]);
            Report {
                json: json!([{"path": shown, "content": format!("model file of {}", model.name())}]),
                tables: vec![t],
            }
            .print(global.format)
        }
    }
}

fn mobility_report(model: &Model) -> Report {
    let m = mobility(model);
    let mut t = Table::new(
        format!("mobility of {}", model.name()),
        &["quantity", "value"],
    );
    t.push(vec![
        "N (links, ground included)".into(),
        m.links.to_string(),
    ]);
    for (f, count) in m.joints_by_dof.iter().enumerate() {
        if *count > 0 {
            t.push(vec![format!("J{f} ({f}-dof joints)"), count.to_string()]);
        }
    }
    t.push(vec!["equation".into(), m.formula.to_string()]);
    t.push(vec!["mobility (dof)".into(), m.mobility.to_string()]);
    t.notes.push(m.equation());
    Report {
        json: json!({
            "model": model.name(),
            "links": m.links,
            "joints_by_dof": m.joints_by_dof,
            "formula": match m.formula {
                MobilityFormula::Grubler => "grubler",
                MobilityFormula::Kutzbach => "kutzbach",
                #[allow(unreachable_patterns)]
                _ => "other",
            },
            "equation": m.equation(),
            "mobility": m.mobility,
        }),
        tables: vec![t],
    }
}

fn point_kind(kind: PointKind) -> &'static str {
    match kind {
        PointKind::MuscleAttachment => "muscle attachment",
        PointKind::Marker => "marker",
        PointKind::Landmark => "landmark",
        #[allow(unreachable_patterns)]
        _ => "other",
    }
}

fn list_report() -> Report {
    let mut t = Table::new("built-in models", &["name", "subjects", "description"]);
    let mut items = Vec::new();
    for m in &borelli_core::models::registry::BUILT_IN_MODELS {
        let subjects: &[&str] = if m.has_female {
            &["male", "female"]
        } else {
            &["male"]
        };
        t.push(vec![
            m.name.to_string(),
            subjects.join(", "),
            m.description.to_string(),
        ]);
        items.push(json!({"name": m.name, "subjects": subjects, "description": m.description}));
    }
    Report {
        json: Value::Array(items),
        tables: vec![t],
    }
}

fn info_report(model: &Model) -> Report {
    let mut summary = Table::new(model.name(), &["quantity", "value"]);
    summary.push(vec!["nq".into(), model.nq().to_string()]);
    summary.push(vec!["nv".into(), model.nv().to_string()]);
    summary.push(vec!["planar".into(), model.is_planar().to_string()]);
    summary.push(vec!["total mass (kg)".into(), num(model.total_mass(), 3)]);

    let mut bodies = Table::new(
        "bodies",
        &["name", "mass (kg)", "com x (m)", "com y (m)", "com z (m)"],
    );
    let mut bodies_json = Vec::new();
    for b in model.bodies().iter().skip(1) {
        let c = &b.centre_of_mass;
        bodies.push(vec![
            b.name.clone(),
            num(b.mass, 3),
            num(c.x, 4),
            num(c.y, 4),
            num(c.z, 4),
        ]);
        let i = &b.inertia;
        bodies_json.push(json!({
            "name": b.name,
            "mass_kg": json_num(b.mass),
            "centre_of_mass_m": json_vec3(c),
            "inertia_kg_m2": (0..3).map(|r| (0..3).map(|k| json_num(i[(r, k)])).collect::<Vec<_>>()).collect::<Vec<_>>(),
        }));
    }

    let mut joints = Table::new(
        "joints",
        &["name", "type", "parent", "child", "coordinates"],
    );
    let mut joints_json = Vec::new();
    for j in model.joints() {
        let coords: Vec<&str> = j
            .v_range()
            .map(|k| model.coordinates()[k].name.as_str())
            .collect();
        let parent = &model.body(j.parent).name;
        let child = &model.body(j.child).name;
        joints.push(vec![
            j.name.clone(),
            j.kind.type_name().into(),
            parent.clone(),
            child.clone(),
            coords.join(", "),
        ]);
        joints_json.push(json!({
            "name": j.name,
            "type": j.kind.type_name(),
            "parent": parent,
            "child": child,
            "dof": j.nv(),
            "coordinates": coords,
            "location_in_parent_m": json_vec3(&j.parent_offset.translation),
        }));
    }

    let mut coords = Table::new(
        "coordinates",
        &["name", "joint", "unit", "min", "max", "default", "locked"],
    );
    let mut coords_json = Vec::new();
    for c in model.coordinates() {
        let u = unit(c);
        let joint = &model.joints()[c.joint.0].name;
        coords.push(vec![
            c.name.clone(),
            joint.clone(),
            u.into(),
            show(c, c.range[0]),
            show(c, c.range[1]),
            show(c, c.default_value),
            if c.locked { "locked" } else { "" }.into(),
        ]);
        let mut entry = serde_json::Map::new();
        entry.insert("name".into(), json!(c.name));
        entry.insert("joint".into(), json!(joint));
        entry.insert(
            "kind".into(),
            json!(if u == "deg" {
                "rotational"
            } else {
                "translational"
            }),
        );
        entry.insert(
            format!("range_{u}"),
            json!([
                json_num(to_user(c, c.range[0])),
                json_num(to_user(c, c.range[1]))
            ]),
        );
        entry.insert(
            format!("default_{u}"),
            json_num(to_user(c, c.default_value)),
        );
        entry.insert("locked".into(), json!(c.locked));
        coords_json.push(Value::Object(entry));
    }

    let mut points = Table::new(
        "points (body frame)",
        &["name", "body", "kind", "x (m)", "y (m)", "z (m)"],
    );
    let mut points_json = Vec::new();
    for p in model.points() {
        let body = &model.body(p.body).name;
        let l = &p.location;
        points.push(vec![
            p.name.clone(),
            body.clone(),
            point_kind(p.kind).into(),
            num(l.x, 4),
            num(l.y, 4),
            num(l.z, 4),
        ]);
        points_json.push(json!({
            "name": p.name,
            "body": body,
            "kind": point_kind(p.kind),
            "location_m": json_vec3(l),
        }));
    }

    let mut muscles = Table::new("muscles", &["name", "path"]);
    let mut muscles_json = Vec::new();
    for m in model.muscles() {
        let path: Vec<&str> = m
            .path
            .iter()
            .map(|p| model.point(p.point).name.as_str())
            .collect();
        let shown: Vec<String> = m
            .path
            .iter()
            .zip(&path)
            .map(|(p, name)| match &p.kind {
                PathPointKind::Fixed => name.to_string(),
                PathPointKind::Conditional { coordinate, range } => format!(
                    "{name} (while {} in [{}, {}])",
                    model.coordinate(*coordinate).name,
                    num(range[0], 4),
                    num(range[1], 4)
                ),
                PathPointKind::Moving { .. } => format!("{name} (moving)"),
            })
            .collect();
        let kinds: Vec<&str> = m
            .path
            .iter()
            .map(|p| match p.kind {
                PathPointKind::Fixed => "fixed",
                PathPointKind::Conditional { .. } => "conditional",
                PathPointKind::Moving { .. } => "moving",
            })
            .collect();
        let wraps: Vec<&str> = m
            .wraps
            .iter()
            .map(|w| model.wrap_object(w.wrap_object).name.as_str())
            .collect();
        let mut row = shown.join(" → ");
        if !wraps.is_empty() {
            row.push_str(&format!(" (wraps over {})", wraps.join(", ")));
        }
        muscles.push(vec![m.name.clone(), row]);
        muscles_json.push(json!({
            "name": m.name,
            "path": path,
            "point_kinds": kinds,
            "wraps": wraps,
        }));
    }

    let mut couplers = Table::new(
        "coordinate couplers",
        &["name", "dependent", "follows", "function"],
    );
    let mut couplers_json = Vec::new();
    for c in model.couplers() {
        let (dependent, independent) = (
            &model.coordinate(c.dependent).name,
            &model.coordinate(c.independent).name,
        );
        let function = function_name(&c.function);
        couplers.push(vec![
            c.name.clone(),
            dependent.clone(),
            independent.clone(),
            function.into(),
        ]);
        couplers_json.push(json!({
            "name": c.name,
            "dependent": dependent,
            "independent": independent,
            "function": function,
        }));
    }

    let mut tables = vec![summary, bodies, joints, coords];
    if !model.couplers().is_empty() {
        tables.push(couplers);
    }
    if !model.points().is_empty() {
        tables.push(points);
    }
    if !model.muscles().is_empty() {
        tables.push(muscles);
    }
    Report {
        json: json!({
            "name": model.name(),
            "nq": model.nq(),
            "nv": model.nv(),
            "planar": model.is_planar(),
            "total_mass_kg": json_num(model.total_mass()),
            "gravity_m_s2": json_vec3(&model.gravity()),
            "bodies": bodies_json,
            "joints": joints_json,
            "coordinates": coords_json,
            "couplers": couplers_json,
            "points": points_json,
            "muscles": muscles_json,
        }),
        tables,
    }
}

/// What a coupler's function is, as OpenSim names its classes.
fn function_name(function: &CoordinateFunction) -> &'static str {
    match function {
        CoordinateFunction::Constant { .. } => "constant",
        CoordinateFunction::Linear { .. } => "linear",
        CoordinateFunction::Polynomial { .. } => "polynomial",
        CoordinateFunction::LinearCombination { .. } => "linear combination",
        CoordinateFunction::NaturalCubicSpline { .. } => "natural cubic spline",
        CoordinateFunction::SimmSpline { .. } => "SIMM spline",
        CoordinateFunction::Multiplier { .. } => "multiplier",
    }
}
