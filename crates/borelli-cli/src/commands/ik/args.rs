//! The flags of `borelli ik`.

use std::path::PathBuf;

use borelli_core::spatial::Vec3;
use clap::{Args, ValueEnum};

use crate::c3d_arg::C3dArgs;
use crate::coordinates;
use crate::model_arg::ModelArgs;

/// Inverse pose kinematics: the coordinates that put a point at a target (and a segment at an
/// angle), with every solution branch, its admissibility against the joint ranges, its residual and
/// whether it is singular. Exits 1 when no solution reaches the targets (the result is printed).
///
/// A planar model whose chain to the point has 2 or 3 free revolute joints is solved in closed form
/// (every branch: elbow down and elbow up); other models numerically from --start.
///
/// With --setup or --markers, a marker trial: every frame solved as OpenSim's IK tool solves it
/// (weighted mean squared marker error plus coordinate tasks, the ranges of clamped coordinates as
/// bounds, locked coordinates held, each frame from the previous and solved to the setup's
/// accuracy), written as a .mot in degrees with the marker errors (.sto) as OpenSim writes them.
#[derive(Debug, Args)]
#[command(after_help = "Examples:
  borelli ik notesbook-arm --target hand_tip=0.085,-0.426 --orientation hand=0
  borelli ik notesbook-arm --subject female --target hand_tip=0.085,-0.426 --orientation hand=0 --format json
  borelli ik two-link-arm --target tip=0.3,-0.4
  borelli ik whole-body --target hand_tip_r=0.3,1.2,0.25
  borelli ik --setup subject01_Setup_IK.xml
  borelli ik arm26.osim --markers arm26_elbow_flex.trc --weights r_acromion=10 --output elbow.mot")]
pub struct IkArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Where a point should be: POINT=x,y (planar) or POINT=x,y,z, m in ground; repeat for more
    /// (numerical solution).
    #[arg(long = "target", value_name = "POINT=X,Y[,Z]", required_unless_present_any = ["setup", "markers"], value_parser = parse_target)]
    pub targets: Vec<(String, Vec3)>,
    /// An OpenSim IK setup (.xml): solve its marker trial with its model, tasks and time range
    /// (paths relative to the setup's folder) and write its output_motion_file and
    /// results_directory/NAME_ik_marker_errors.sto, or --output. MODEL is not used.
    #[arg(long, value_name = "FILE.xml", conflicts_with_all = ["targets", "markers"])]
    pub setup: Option<PathBuf>,
    /// A marker trial (.trc or .c3d) to solve on MODEL, every marker the model also has at weight
    /// 1.
    #[arg(
        long,
        value_name = "FILE.trc|FILE.c3d",
        conflicts_with = "targets",
        requires = "output"
    )]
    pub markers: Option<PathBuf>,
    /// Marker weights for --markers, relative to each other: NAME=W,... (a marker of weight 0 is
    /// reported in the marker errors but not fitted).
    #[arg(long, value_name = "NAME=W,...", value_delimiter = ',', requires = "markers", value_parser = parse_weight)]
    pub weights: Vec<(String, f64)>,
    /// First and last times of the --markers trial, s (inclusive) [default: every frame].
    #[arg(long, num_args = 2, value_names = ["A", "B"], requires = "markers")]
    pub time_range: Option<Vec<f64>>,
    /// The motion file (.mot) a marker trial writes (its folder is created if missing); the
    /// marker errors go beside it as NAME_ik_marker_errors.sto.
    #[arg(long, short, value_name = "FILE.mot")]
    pub output: Option<PathBuf>,
    /// Angle of a segment's X axis about ground +Z, SEGMENT=DEG (planar models).
    #[arg(long, value_name = "SEGMENT=DEG", value_parser = coordinates::parse_set)]
    pub orientation: Option<(String, f64)>,
    /// Solution method.
    #[arg(long, value_enum, default_value_t = Method::Auto)]
    pub method: Method,
    /// Starting guess of the numerical solution: COORD=VALUE (degrees or metres); others at their defaults.
    #[arg(long, value_name = "COORD=VALUE", value_parser = coordinates::parse_set)]
    pub start: Vec<(String, f64)>,
    #[command(flatten)]
    pub c3d: C3dArgs,
}

/// `--method`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Method {
    /// Closed form where the model allows it, else numerical.
    Auto,
    /// Every branch of a planar 2R or 3R chain.
    ClosedForm,
    /// Levenberg–Marquardt from --start.
    Numerical,
}

fn parse_target(s: &str) -> Result<(String, Vec3), String> {
    let (name, xyz) = s
        .split_once('=')
        .ok_or_else(|| format!("'{s}' is not POINT=X,Y[,Z] (e.g. hand_tip=0.085,-0.426)"))?;
    let name = name.trim();
    if name.is_empty() {
        return Err(format!("'{s}' names no point before '='"));
    }
    let values: Vec<f64> = xyz
        .split(',')
        .map(|v| {
            v.trim()
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("'{s}': '{}' is not a finite number", v.trim()))
        })
        .collect::<Result<_, _>>()?;
    match values.as_slice() {
        [x, y] => Ok((name.to_string(), Vec3::new(*x, *y, 0.0))),
        [x, y, z] => Ok((name.to_string(), Vec3::new(*x, *y, *z))),
        _ => Err(format!("'{s}' needs 2 or 3 coordinates, x,y[,z] in m")),
    }
}

fn parse_weight(s: &str) -> Result<(String, f64), String> {
    let (name, weight) = s
        .split_once('=')
        .ok_or_else(|| format!("'{s}' is not NAME=W (e.g. R.ASIS=10)"))?;
    let weight: f64 = weight
        .trim()
        .parse()
        .ok()
        .filter(|w: &f64| w.is_finite() && *w >= 0.0)
        .ok_or_else(|| format!("'{s}': the weight must be a number ≥ 0"))?;
    Ok((name.trim().to_string(), weight))
}
