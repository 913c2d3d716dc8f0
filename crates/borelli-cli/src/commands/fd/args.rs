//! `borelli fd`'s flags.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use crate::coordinates::parse_set;
use crate::flags::coordinates::StateArgs;
use crate::flags::LoadArgs;
use crate::model_arg::ModelArgs;
use crate::parse::{parse_excitation, ExcitationArg};

/// Forward dynamics: simulate the motion from an initial state under joint torques, muscle tensions
/// or excitations, and loads (NotesBook §6.1).
///
/// The initial state is given by --set (deg) and --speed (deg/s); coordinates not named start at
/// their defaults, at rest. Locked coordinates stay at their value. --torque applies a constant
/// generalized force to a coordinate (N·m, or N for a translation), --tension a constant tension
/// along a muscle's path (N); --load, --local-load and --couple apply external loads at points
/// of the model. Beyond its range a coordinate meets a stiff, damped spring
/// (1000 N·m/rad, 20 N·m·s/rad; --no-limits to leave it out).
///
/// --excitation drives the model's muscles instead (NotesBook ch. 3): each muscle's neural
/// excitation u(t) raises its activation through first-order dynamics, and a Hill-type unit turns
/// activation and the path's length and speed into the tendon force applied along the path. Each
/// muscle is simulated with the physiology its model gives it (parameters, curves, tendon,
/// activation: the NotesBook biceps and triceps with Holzbaur et al. 2005 parameters, Thelen 2003
/// curves, a rigid tendon and Thelen 2003 activation; an OpenSim muscle as its file describes it;
/// a model-file muscle by its [muscles.physiology] table); --curves, --tendon and --activation
/// replace the model's choice for every muscle, and the summary says what was used. Muscles not
/// named are driven at zero excitation: relaxed, with their passive force and the 1 % activation
/// floor.
///
/// Writes fd.csv (time, coordinates in degrees, speeds, the driven muscles' excitation,
/// activation, tendon force and fibre length, energies), coordinates.svg, energy.svg,
/// animation.svg and, with --excitation, muscle_forces.svg and activations.svg into --output, and
/// prints the energy drift per second: the change of kinetic + potential − work of the applied
/// forces, limit springs and muscles, which the exact motion keeps constant.
#[derive(Debug, Args)]
#[command(mut_arg("model", |a| a.default_value("notesbook-elbow")))]
#[command(after_help = "Examples:
  borelli fd                                              # the NotesBook elbow falls from 10° onto its limit
  borelli fd notesbook-elbow --set elbow_flexion=90 --tension biceps=200 --duration 0.5
  borelli fd notesbook-elbow --set elbow_flexion=90 --excitation biceps=step:0.1:1 --duration 0.5
  borelli fd notesbook-elbow --set elbow_flexion=90 --excitation triceps=pulse:0.1:0.3:0.5 --tendon compliant
  borelli fd notesbook-elbow --excitation 'biceps=table:0,0;0.2,1;0.5,0' --activation linear --activation-time-constant 0.04
  borelli fd arm26.osim --set r_elbow_flex=90 --excitation BIClong=step:0.1:1 --duration 0.3
  borelli fd notesbook-arm --set shoulder_flexion=-30 --set elbow_flexion=60 --integrator rk4 --step 0.0005
  borelli fd two-link-arm --torque shoulder_flexion=20 --duration 2 --output swing --format json")]
pub struct FdArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub state: StateArgs,
    /// A constant joint torque: COORD=VALUE in N·m (N for translations); repeat for more.
    #[arg(long = "torque", value_name = "COORD=N·M", value_parser = parse_set, allow_hyphen_values = true)]
    pub torque: Vec<(String, f64)>,
    /// A constant muscle tension along its path: MUSCLE=VALUE in N (≥ 0); repeat for more.
    #[arg(long = "tension", value_name = "MUSCLE=N", value_parser = parse_set)]
    pub tension: Vec<(String, f64)>,
    /// Drive a muscle by its excitation: MUSCLE=PATTERN, repeat for more muscles. PATTERN is
    /// step:ONSET:LEVEL (0 before ONSET s, LEVEL from then), pulse:ONSET:OFFSET:LEVEL (LEVEL from
    /// ONSET until OFFSET s), ramp:START:END:LEVEL (0 until START, rising linearly to LEVEL at END,
    /// held), or table:T,U;T,U;… (linear between the points, held before the first and after the
    /// last; quote it, the shell splits at ';'). Levels in [0, 1], times in s.
    #[arg(long = "excitation", value_name = "MUSCLE=PATTERN", value_parser = parse_excitation)]
    pub excitation: Vec<ExcitationArg>,
    /// With --excitation: the normalized force–length, force–velocity and tendon curves of every
    /// muscle, with the published parameters, in place of each muscle's own [default: each
    /// muscle's own; a muscle whose source's curves Borelli lacks, such as an OpenSim Millard 2012
    /// muscle's, needs this flag].
    #[arg(long, value_enum)]
    pub curves: Option<CurvesArg>,
    /// With --excitation: every muscle's tendon, in place of each muscle's own [default: each
    /// muscle's own: rigid for the NotesBook biceps and triceps, compliant for an OpenSim muscle
    /// unless it ignores tendon compliance]. A compliant tendon's fibre length is a state of the
    /// simulation and stiff: use dopri5, or rk4 with --step 0.0001 or less.
    #[arg(long, value_enum)]
    pub tendon: Option<TendonArg>,
    /// With --excitation: every muscle's excitation-to-activation dynamics, in place of each
    /// muscle's own [default: each muscle's own, with its time constants; thelen2003: τ_act 15 ms,
    /// τ_deact 50 ms; degroote2016: 15 and 60 ms; linear: --activation-time-constant].
    #[arg(long, value_enum)]
    pub activation: Option<ActivationArg>,
    /// With --activation linear: the time constant τ of da/dt = (u − a)/τ, s [default: 0.015].
    #[arg(long, value_name = "S", value_parser = positive)]
    pub activation_time_constant: Option<f64>,
    #[command(flatten)]
    pub loads: LoadArgs,
    /// Simulated time, s.
    #[arg(long, value_name = "S", default_value_t = 1.0, value_parser = positive)]
    pub duration: f64,
    /// rk4: the integration step, s [default: 0.001]; dopri5: the largest step, s [default: 0.1,
    /// and never past a sample].
    #[arg(long, value_name = "S", value_parser = positive)]
    pub step: Option<f64>,
    /// Time between the samples written and plotted, s [default: 0.01, or --step if longer].
    #[arg(long, value_name = "S", value_parser = positive)]
    pub interval: Option<f64>,
    /// The integrator.
    #[arg(long, value_enum, default_value_t = IntegratorArg::Dopri5)]
    pub integrator: IntegratorArg,
    /// dopri5: relative tolerance (the absolute one is 100 times smaller).
    #[arg(long, value_name = "RTOL", default_value_t = 1e-8, value_parser = positive)]
    pub tolerance: f64,
    /// Leave out the joint-limit springs.
    #[arg(long)]
    pub no_limits: bool,
    /// Directory the files are written into (created if missing).
    #[arg(long, short, value_name = "DIR", default_value = "borelli-output/fd")]
    pub output: PathBuf,
}

/// `--integrator`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum IntegratorArg {
    /// Classical Runge–Kutta, fixed step (--step).
    Rk4,
    /// Dormand–Prince 5(4), adaptive step (--tolerance).
    Dopri5,
}

/// `--curves`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CurvesArg {
    /// Thelen (2003), OpenSim's Thelen2003Muscle.
    Thelen2003,
    /// De Groote et al. (2016), OpenSim's DeGrooteFregly2016Muscle.
    Degroote2016,
}

/// `--tendon`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum TendonArg {
    /// Inextensible at its slack length.
    Rigid,
    /// Elastic, on the curve set's force–strain curve.
    Compliant,
}

/// `--activation`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ActivationArg {
    /// Thelen 2003 / Winters 1995: activation-dependent time constants, switched.
    Thelen2003,
    /// De Groote et al. 2016: the two time constants blended by a tanh.
    Degroote2016,
    /// da/dt = (u − a)/τ, one time constant.
    Linear,
}

fn positive(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("'{s}' is not a positive number")),
    }
}
