//! The flags of `borelli id`.

use std::path::PathBuf;

use clap::Args;

use crate::c3d_arg::C3dArgs;
use crate::flags::{DynamicStateArgs, LoadArgs, MuscleMethodArgs, TrajectoryArgs};
use crate::model_arg::ModelArgs;

/// Inverse dynamics: the joint torques and joint reactions that produce a motion (NotesBook §6.2).
///
/// The state is given by --set (angle, deg), --speed (deg/s) and --acceleration (deg/s²); metres,
/// m/s and m/s² for translations. Coordinates not named are at their default value, at rest.
/// Torques are the generalized forces an actuator at each joint supplies, reactions the force and
/// moment each joint applies to the segments it carries, ground axes, about the joint centre.
///
/// With --method the muscles replace the actuators: the inertial loads −(I a + v × I v) join
/// gravity and the loads in the statics equilibrium equations, solved by single (--muscle), pinv,
/// nnls, pretension (--antagonist-tension) or static-opt (--exponent); the reactions are then the
/// joint structure's (the NotesBook's F_E).
///
/// Along --trajectory KIND:COORD=FROM..TO:DURATION the same at every sample, written as id.csv and
/// plots of torques (or tensions) and reactions against time.
///
/// For a measured trial, --setup runs OpenSim's InverseDynamicsTool setup, or an .osim MODEL with
/// --coordinates, --external-loads and --lowpass: the residual generalized forces at every frame,
/// written as OpenSim's .sto, with a summary of the largest |τ| per coordinate.
#[derive(Debug, Args)]
#[command(mut_arg("model", |a| a.default_value("notesbook-elbow")))]
#[command(after_help = "Examples:
  borelli id notesbook-elbow --set elbow_flexion=31 --speed elbow_flexion=361.5 --acceleration elbow_flexion=3192 --load hand_tip=0,-22.24
  borelli id notesbook-elbow --set elbow_flexion=31 --speed elbow_flexion=361.5 --acceleration elbow_flexion=3192 --load hand_tip=0,-22.24 --method single --muscle biceps
  borelli id --trajectory cycloidal:elbow_flexion=10..145:0.5s --load hand_tip=0,-22.24 --method pretension --antagonist-tension 80
  borelli id two-link-arm --set shoulder_flexion=30 --acceleration elbow_flexion=100 --format json
  borelli id --setup subject01_Setup_InverseDynamics.xml --coordinates OutputReference/subject01_walk1_ik.mot
  borelli id subject01_simbody.osim --coordinates walk1_ik.mot --external-loads subject01_walk1_grf.xml --lowpass 6 --output id.sto")]
pub struct IdArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub state: DynamicStateArgs,
    #[command(flatten)]
    pub loads: LoadArgs,
    #[command(flatten)]
    pub methods: MuscleMethodArgs,
    #[command(flatten)]
    pub motion: TrajectoryArgs,
    /// Directory the files are written into (created if missing) [default: borelli-output/id along
    /// a motion; in one state nothing is written unless given, then id.json]. For a measured trial
    /// (--setup, --coordinates): the .sto file of generalized forces [default: the setup's
    /// results_directory/output_gen_force_file; without --setup nothing is written].
    #[arg(long, short, value_name = "DIR|FILE.sto")]
    pub output: Option<PathBuf>,
    /// Run an OpenSim InverseDynamicsTool setup (.xml) as OpenSim 4 does: its model, coordinates,
    /// external loads, low-pass cutoff and time range, paths relative to the setup file.
    #[arg(long, value_name = "SETUP.xml", conflicts_with_all = STATE_FLAGS)]
    pub setup: Option<PathBuf>,
    /// A measured trial's coordinates (.mot, IK output), with an .osim MODEL or replacing the
    /// setup's coordinates_file.
    #[arg(long, value_name = "FILE.mot", conflicts_with_all = STATE_FLAGS)]
    pub coordinates: Option<PathBuf>,
    /// With --coordinates and an .osim MODEL: the ExternalLoads XML (ground reaction forces; its
    /// datafile a .mot or a .c3d, see --c3d-axes).
    #[arg(
        long,
        value_name = "FILE.xml",
        requires = "coordinates",
        conflicts_with = "setup"
    )]
    pub external_loads: Option<PathBuf>,
    /// With --coordinates and an .osim MODEL: low-pass cutoff for the coordinates, Hz (OpenSim's
    /// padded, zero-phase third-order Butterworth filter) [default: not filtered].
    #[arg(
        long,
        value_name = "HZ",
        requires = "coordinates",
        conflicts_with = "setup"
    )]
    pub lowpass: Option<f64>,
    #[command(flatten)]
    pub c3d: C3dArgs,
}

/// The flags of one state or a synthetic motion, which a measured trial does not take.
const STATE_FLAGS: [&str; 13] = [
    "set",
    "speed",
    "acceleration",
    "loads",
    "local_loads",
    "couples",
    "no_gravity",
    "method",
    "muscle",
    "antagonist_tension",
    "exponent",
    "contraction",
    "trajectory",
];
