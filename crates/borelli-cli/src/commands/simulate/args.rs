//! The flags of `borelli simulate`.

use std::path::PathBuf;

use borelli_core::motion::{MotionError, ProfileKind, TrajectorySpec};
use clap::Args;

use crate::coordinates;
use crate::model_arg::ModelArgs;

/// Simulate a motion: trajectory.csv, plots (coordinates, end-point path, muscle lengths and angles vs
/// time) and animation.svg, written into the output directory; prints the files written.
///
/// Without --move every unlocked coordinate goes from its minimum to its maximum at once (the
/// NotesBook's FPK trajectory, §4.2.1); with --move only the named coordinates move and the others
/// stay at their defaults. --trajectory also takes a whole motion as KIND:COORD=FROM..TO[,…]:DURATION.
#[derive(Debug, Args)]
#[command(after_help = "Examples:
  borelli simulate                                   # NotesBook §4.2.1 FPK sweep of the male arm
  borelli simulate notesbook-arm --subject female --output female-fpk
  borelli simulate notesbook-arm --trajectory cycloidal --move elbow_flexion=0..145 --duration 2
  borelli simulate notesbook-arm --trajectory cycloidal:elbow_flexion=10..145:2s
  borelli simulate notesbook-arm --subject female --trajectory ipk --output female-ipk
  borelli simulate whole-body --move knee_angle_r=0..90 --move hip_flexion_r=0..60")]
pub struct SimulateArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Time profile: linear, cycloidal or quintic; or a whole motion,
    /// KIND:COORD=FROM..TO[,COORD=FROM..TO…]:DURATION (degrees, metres, seconds); or ipk, the
    /// end point along Cartesian offsets solved in closed form (planar 2R or 3R chains, a 2R
    /// chain following X,Y only; §4.2.2).
    #[arg(long, value_name = "PROFILE|SPEC|ipk", default_value = "linear", value_parser = parse_trajectory)]
    pub trajectory: TrajectoryArg,
    /// ipk: start pose of the end point, X,Y,PHI (m, m, deg) [default: 0.085,-0.426,0, NotesBook §4.2.2].
    #[arg(long, value_name = "X,Y,PHI", value_parser = parse_pose, allow_hyphen_values = true)]
    pub ipk_start: Option<[f64; 3]>,
    /// ipk: offset added at each step, DX,DY,DPHI (m, m, deg) [default: 0.010,0.005,0.5].
    #[arg(long, value_name = "DX,DY,DPHI", value_parser = parse_pose, allow_hyphen_values = true)]
    pub ipk_step: Option<[f64; 3]>,
    /// Move a coordinate: COORD=FROM..TO in degrees (metres for translations); repeat for more.
    #[arg(long = "move", value_name = "COORD=FROM..TO", value_parser = coordinates::parse_range)]
    pub moves: Vec<(String, f64, f64)>,
    /// Number of samples, first and last included [default: 60; ipk: 48, the NotesBook's steps].
    #[arg(long, value_parser = clap::value_parser!(u32).range(2..=100_000))]
    pub samples: Option<u32>,
    /// Duration of the motion, s [default: 3, the NotesBook's artificial FPK time; ipk: 2].
    #[arg(long, value_name = "S", value_parser = positive)]
    pub duration: Option<f64>,
    /// Directory the files are written into (created if missing; files of an earlier run are
    /// replaced, and a note says which).
    #[arg(
        long,
        short,
        value_name = "DIR",
        default_value = "borelli-output/simulate"
    )]
    pub output: PathBuf,
    /// Point whose path is plotted and traced [default: hand_tip, tip, or the model's last landmark].
    #[arg(long, value_name = "POINT")]
    pub point: Option<String>,
}

/// The --trajectory argument: a profile for the --move coordinates, or a complete motion.
#[derive(Debug, Clone)]
pub enum TrajectoryArg {
    Profile(ProfileKind),
    Spec(TrajectorySpec),
    Ipk,
}

fn parse_trajectory(s: &str) -> Result<TrajectoryArg, String> {
    if s.trim().eq_ignore_ascii_case("ipk") {
        Ok(TrajectoryArg::Ipk)
    } else if s.contains(':') {
        s.parse()
            .map(TrajectoryArg::Spec)
            .map_err(|e| e.to_string())
    } else {
        s.parse().map(TrajectoryArg::Profile).map_err(|e| match e {
            MotionError::BadSpec { reason, .. } => format!("'{s}': {reason}"),
            other => other.to_string(),
        })
    }
}

fn parse_pose(s: &str) -> Result<[f64; 3], String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>().ok().filter(|v| v.is_finite()))
        .collect::<Option<_>>()
        .ok_or_else(|| format!("'{s}' is not three numbers X,Y,PHI"))?;
    <[f64; 3]>::try_from(v).map_err(|_| format!("'{s}' is not three numbers X,Y,PHI"))
}

fn positive(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("'{s}' is not a positive number of seconds")),
    }
}
