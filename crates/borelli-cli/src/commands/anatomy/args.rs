//! The flags of `borelli anatomy`.

use clap::{Args, Subcommand};

/// Anatomy as data: the main joints, joint classification, normal ranges of motion, the muscles that
/// move each joint, and typical accelerations of human activities.
#[derive(Debug, Args)]
#[command(after_help = "Examples:
  borelli anatomy muscles --joint knee --action flexion    # which muscles flex the knee
  borelli anatomy range-of-motion elbow                    # the normal elbow range
  borelli anatomy joint shoulder
  borelli anatomy joints
  borelli anatomy classification
  borelli anatomy accelerations 58.4")]
pub struct AnatomyCommand {
    #[command(subcommand)]
    pub command: AnatomySubcommand,
}

/// `borelli anatomy`'s subcommands.
#[derive(Debug, Subcommand)]
pub enum AnatomySubcommand {
    Joints(JointsArgs),
    Joint(JointArgs),
    RangeOfMotion(RangeArgs),
    Muscles(MusclesArgs),
    Classification(ClassificationArgs),
    Accelerations(AccelerationsArgs),
}

/// The main joints of the body: bones, anatomical type, engineering joint, dof and movements.
#[derive(Debug, Args)]
#[command(after_help = "Example:
  borelli anatomy joints --format json")]
pub struct JointsArgs {}

/// One joint: its bones, type, engineering model, and for each movement the normal range and the
/// muscles that produce it.
///
/// --format csv: the movements table (movement, range, source, muscles).
#[derive(Debug, Args)]
#[command(after_help = "Examples:
  borelli anatomy joint knee
  borelli anatomy joint glenohumeral --format json")]
pub struct JointArgs {
    /// Joint name (knee, elbow, shoulder, hip, ...; anatomical names such as tibiofemoral also work).
    pub name: String,
}

/// Normal ranges of motion from the anatomical position, degrees (AAOS for the upper limb, the Merck
/// Manual for the lower limb, Kurz for the spine; --all-sources for every table).
#[derive(Debug, Args)]
#[command(after_help = "Examples:
  borelli anatomy range-of-motion elbow
  borelli anatomy range-of-motion knee --movement flexion
  borelli anatomy range-of-motion shoulder --all-sources
  borelli anatomy range-of-motion --format csv")]
pub struct RangeArgs {
    /// Joint [default: every joint].
    pub joint: Option<String>,
    /// Only this movement (flexion, extension, abduction, internal_rotation, ...).
    #[arg(long)]
    pub movement: Option<String>,
    /// Every table that lists the motion, not only the preferred one.
    #[arg(long)]
    pub all_sources: bool,
}

/// The muscles that produce a movement at a joint (agonists), or the actions of one muscle.
#[derive(Debug, Args)]
#[command(after_help = "Examples:
  borelli anatomy muscles --joint knee --action flexion
  borelli anatomy muscles --joint shoulder
  borelli anatomy muscles --muscle biceps_brachii")]
pub struct MusclesArgs {
    /// The joint.
    #[arg(long, required_unless_present = "muscle")]
    pub joint: Option<String>,
    /// The movement (flexion, extension, abduction, ...) [default: every movement of the joint].
    #[arg(long, alias = "movement", requires = "joint")]
    pub action: Option<String>,
    /// A muscle or group whose actions to list (biceps_brachii, hamstrings, ...).
    #[arg(long, conflicts_with_all = ["joint", "action"])]
    pub muscle: Option<String>,
}

/// The classification of joints: structural and anatomical classes, axes, and the engineering joint
/// each is modelled as.
#[derive(Debug, Args)]
#[command(after_help = "Example:
  borelli anatomy classification")]
pub struct ClassificationArgs {}

/// Typical accelerations in human activities (Norton 2008, NotesBook §4.1.5), and where an
/// acceleration given in g falls among them.
#[derive(Debug, Args)]
#[command(after_help = "Examples:
  borelli anatomy accelerations
  borelli anatomy accelerations 58.4     # the §4.1.3 softball pitch")]
pub struct AccelerationsArgs {
    /// An acceleration magnitude to place, in g (multiples of 9.80665 m/s²).
    #[arg(value_name = "G")]
    pub g: Option<f64>,
}
