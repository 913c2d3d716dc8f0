//! `borelli fd`: forward dynamics (NotesBook §6.1, "given the muscle actuation forces, calculate the
//! motion"): a simulation from an initial state under joint torques, muscle tensions or muscle
//! excitations (NotesBook ch. 3: excitation → activation → Hill-type tendon force), and loads, with
//! the joint limits as stiff springs, written as fd.csv, plots of the coordinates, the energy and
//! the muscles, and an animation; the energy drift per second measures the integration error.

use std::fs;
use std::path::PathBuf;

use anyhow::{anyhow, bail, Context, Result};
use borelli_core::dynamics::{
    simulate, DormandPrinceSettings, Drive, Inputs, IntegrationError, Integrator, LimitSprings,
    MuscleDrive, Rk4Settings, Simulation, SimulationError, SimulationSettings,
};
use borelli_core::kinematics::{
    forward_kinematics, forward_kinematics_acceleration, point_acceleration, KinematicsError,
};
use borelli_core::mechanics::acceleration_peaks;
use borelli_core::model::{Coordinate, Data, Model, PointKind};
use borelli_core::muscle::{
    ActivationDynamics, ActivationLaw, CurveSet, Excitation, TendonModel,
    THELEN_2003_ACTIVATION_TIME_CONSTANT,
};
use borelli_core::spatial::Vec3;
use borelli_io::tools::forward_dynamics::{
    muscle_drives, ChoiceSource, Missing, MuscleDriveError, PhysiologyOverrides,
};
use clap::{Args, ValueEnum};
use serde_json::{json, Map, Value};

use crate::animation::{self, Animation, Skeleton};
use crate::coordinates::{self, to_user, unit};
use crate::model_arg::{end_point, names, ModelArgs};
use crate::output::json_vec3;
use crate::output::{csv_bytes, json_num, num, write_atomic, GlobalArgs, Report, Table};
use crate::parse::{parse_excitation, parse_load, ExcitationArg};
use crate::plot::{self, LinePlot, Series};

/// Forward dynamics: simulate the motion from an initial state under joint torques, muscle tensions
/// or excitations, and loads (NotesBook §6.1).
///
/// The initial state is given by --set (deg) and --speed (deg/s); coordinates not named start at
/// their defaults, at rest. Locked coordinates stay at their value. --torque applies a constant
/// generalized force to a coordinate (N·m, or N for a translation), --tension a constant tension
/// along a muscle's path (N). Beyond its range a coordinate meets a stiff, damped spring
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
    /// Initial value of a coordinate: COORD=VALUE in degrees (metres for translations); repeat for more.
    #[arg(long = "set", value_name = "COORD=DEG", value_parser = coordinates::parse_set)]
    pub set: Vec<(String, f64)>,
    /// Initial speed of a coordinate: COORD=VALUE in deg/s (m/s for translations); repeat for more.
    #[arg(long = "speed", value_name = "COORD=DEG/S", value_parser = coordinates::parse_set, allow_hyphen_values = true)]
    pub speed: Vec<(String, f64)>,
    /// A constant joint torque: COORD=VALUE in N·m (N for translations); repeat for more.
    #[arg(long = "torque", value_name = "COORD=N·M", value_parser = coordinates::parse_set, allow_hyphen_values = true)]
    pub torque: Vec<(String, f64)>,
    /// A constant muscle tension along its path: MUSCLE=VALUE in N (≥ 0); repeat for more.
    #[arg(long = "tension", value_name = "MUSCLE=N", value_parser = coordinates::parse_set)]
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
    /// An external force at a point of the model, ground axes: POINT=FX,FY[,FZ] in N; repeat for more.
    #[arg(long = "load", value_name = "POINT=FX,FY[,FZ]", value_parser = parse_load, allow_hyphen_values = true)]
    pub loads: Vec<(String, [f64; 3])>,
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

/// Where a driven muscle's curves, tendon or activation dynamics come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Source {
    /// The muscle's physiology in the model.
    Model,
    /// A flag given on the command line, in place of the model's.
    Flag(&'static str),
}

impl Source {
    fn word(self) -> &'static str {
        match self {
            Source::Model => "model",
            Source::Flag(flag) => flag,
        }
    }
}

/// How one driven muscle is simulated, and where each choice comes from, for the outputs.
#[derive(Debug, Clone, Copy, PartialEq)]
struct DriveChoice {
    curves: CurveSet,
    curves_from: Source,
    tendon: TendonModel,
    tendon_from: Source,
    activation: ActivationDynamics,
    activation_from: Source,
}

impl DriveChoice {
    /// `Thelen2003 curves (model), rigid tendon (--tendon), Thelen2003 activation, τ_act 0.015 s,
    /// τ_deact 0.05 s (model)`.
    fn describe(&self) -> String {
        let a = &self.activation;
        let activation = match a.law() {
            ActivationLaw::Linear => {
                format!("linear activation, τ {} s", a.activation_time_constant())
            }
            _ => format!(
                "{:?} activation, τ_act {} s, τ_deact {} s",
                a.law(),
                a.activation_time_constant(),
                a.deactivation_time_constant()
            ),
        };
        format!(
            "{} curves ({}), {} tendon ({}), {activation} ({})",
            self.curves.name(),
            self.curves_from.word(),
            tendon_word(self.tendon),
            self.tendon_from.word(),
            self.activation_from.word()
        )
    }

    fn json(&self) -> Value {
        let a = &self.activation;
        let mut v = json!({
            "curves": self.curves.name(),
            "curves_from": self.curves_from.word(),
            "tendon": tendon_word(self.tendon),
            "tendon_from": self.tendon_from.word(),
            "activation": format!("{:?}", a.law()),
            "activation_time_constant_s": a.activation_time_constant(),
            "deactivation_time_constant_s": a.deactivation_time_constant(),
            "activation_from": self.activation_from.word(),
        });
        if a.law() == ActivationLaw::DeGroote2016 {
            v["tanh_steepness"] = json!(a.tanh_steepness());
        }
        v
    }
}

/// The muscles a simulation drives, and how, for the outputs.
struct MuscleSetup {
    drives: Vec<MuscleDrive>,
    /// Per driven muscle, the pattern as given (`rest` when not named).
    patterns: Vec<String>,
    /// Per driven muscle, its curves, tendon and activation.
    choices: Vec<DriveChoice>,
}

/// The muscles --excitation drives ([`muscle_drives`]): every muscle of the model, each with its
/// physiology from the model, its curves, tendon or activation replaced by --curves, --tendon or
/// --activation when given.
fn muscle_setup(args: &FdArgs, model: &Model) -> Result<Option<MuscleSetup>> {
    if args.excitation.is_empty() {
        for (given, flag) in [
            (args.curves.is_some(), "--curves"),
            (args.tendon.is_some(), "--tendon"),
            (args.activation.is_some(), "--activation"),
            (
                args.activation_time_constant.is_some(),
                "--activation-time-constant",
            ),
        ] {
            if given {
                bail!("{flag} describes the muscles --excitation drives; give --excitation MUSCLE=PATTERN");
            }
        }
        return Ok(None);
    }
    if !args.tension.is_empty() {
        bail!("--tension and --excitation both set the muscles' forces; give one of them");
    }
    let overrides = PhysiologyOverrides {
        curves: args.curves.map(|c| match c {
            CurvesArg::Thelen2003 => CurveSet::thelen2003(),
            CurvesArg::Degroote2016 => CurveSet::de_groote2016(),
        }),
        tendon: args.tendon.map(|t| match t {
            TendonArg::Rigid => TendonModel::Rigid,
            TendonArg::Compliant => TendonModel::Compliant,
        }),
        activation: match args.activation {
            None => None,
            Some(ActivationArg::Thelen2003) => Some(ActivationDynamics::thelen_2003_default()),
            Some(ActivationArg::Degroote2016) => Some(ActivationDynamics::de_groote_2016_default()),
            Some(ActivationArg::Linear) => Some(ActivationDynamics::linear(
                args.activation_time_constant
                    .unwrap_or(THELEN_2003_ACTIVATION_TIME_CONSTANT),
            )?),
        },
    };
    if args.activation_time_constant.is_some() && args.activation != Some(ActivationArg::Linear) {
        bail!("--activation-time-constant sets the linear law's τ; add --activation linear");
    }
    let excitations: Vec<(String, Excitation)> = args
        .excitation
        .iter()
        .map(|e| (e.muscle.clone(), e.excitation.clone()))
        .collect();
    let driven = muscle_drives(model, &excitations, &overrides).map_err(|e| match &e {
        MuscleDriveError::Lacks {
            missing: Missing::Curves,
            ..
        } => anyhow!("{e} with --curves thelen2003 or --curves degroote2016"),
        MuscleDriveError::Lacks {
            missing: Missing::Activation,
            ..
        } => anyhow!("{e} with --activation thelen2003, degroote2016 or linear"),
        MuscleDriveError::UnknownMuscle { .. } | MuscleDriveError::Twice { .. } => {
            anyhow!("--excitation: {e}")
        }
        _ => anyhow!(e),
    })?;
    let patterns = model
        .muscles()
        .iter()
        .map(|muscle| {
            args.excitation
                .iter()
                .find(|e| e.muscle == muscle.name)
                .map_or_else(|| "rest".to_string(), |e| e.pattern.clone())
        })
        .collect();
    let source = |from: ChoiceSource, flag: &'static str| match from {
        ChoiceSource::Model => Source::Model,
        ChoiceSource::Override => Source::Flag(flag),
    };
    let choices = driven
        .iter()
        .map(|d| DriveChoice {
            curves: d.drive.unit.curves,
            curves_from: source(d.curves_from, "--curves"),
            tendon: d.drive.unit.tendon,
            tendon_from: source(d.tendon_from, "--tendon"),
            activation: d.drive.activation_dynamics,
            activation_from: source(d.activation_from, "--activation"),
        })
        .collect();
    let drives = driven.into_iter().map(|d| d.drive).collect();
    Ok(Some(MuscleSetup {
        drives,
        patterns,
        choices,
    }))
}

fn positive(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("'{s}' is not a positive number")),
    }
}

/// Samples beyond this make files nobody opens.
const MAX_SAMPLES: f64 = 200_000.0;

pub fn run(args: &FdArgs, global: &GlobalArgs) -> Result<()> {
    let model = args.model.load()?;
    let mut q = model.default_configuration();
    for w in coordinates::apply(&model, &mut q, &args.set)? {
        global.note(w);
    }
    let mut v = vec![0.0; model.nv()];
    let speeds = crate::coordinates::to_model_units(&model, &args.speed);
    let speed_notes = borelli_io::tools::coordinates::set_rates(&model, &mut v, &speeds, "speed")
        .context("--speed")?;
    crate::output::notes(global, &speed_notes);
    let mut torques = vec![0.0; model.nv()];
    let mut seen: Vec<&str> = Vec::new();
    for (name, value) in &args.torque {
        if seen.contains(&name.as_str()) {
            bail!("--torque: coordinate '{name}' is given more than once");
        }
        seen.push(name);
        let id =
            coordinates::find(&model, name).with_context(|| format!("--torque {name}={value}"))?;
        let c = model.coordinate(id);
        if c.locked {
            global.note(format!(
                "{name} is locked in model '{}'; --torque {name}={value} moves nothing",
                model.name()
            ));
        }
        torques[c.v_index] = *value;
    }
    let mut tensions = vec![0.0; model.muscles().len()];
    let mut seen: Vec<&str> = Vec::new();
    for (name, value) in &args.tension {
        if seen.contains(&name.as_str()) {
            bail!("--tension: muscle '{name}' is given more than once");
        }
        seen.push(name);
        let Some(m) = model.muscle_id(name) else {
            bail!(
                "model '{}' has no muscle named '{name}'; its muscles are: {}",
                model.name(),
                names(model.muscles().iter().map(|m| m.name.as_str()))
            );
        };
        if *value < 0.0 {
            bail!("--tension {name}={value}: a muscle can only pull (tension ≥ 0 N)");
        }
        tensions[m.0] = *value;
    }
    let point_loads: Vec<borelli_io::tools::loads::PointLoad> = args
        .loads
        .iter()
        .map(|(point, [fx, fy, fz])| {
            borelli_io::tools::loads::PointLoad::force(
                point,
                borelli_core::spatial::Vec3::new(*fx, *fy, *fz),
            )
        })
        .collect();
    let loads = borelli_io::tools::loads::resolve_loads(&model, &point_loads).context("--load")?;
    let mut muscles = muscle_setup(args, &model)?;
    let step = args.step.unwrap_or(match args.integrator {
        IntegratorArg::Rk4 => Rk4Settings::default().step,
        IntegratorArg::Dopri5 => DormandPrinceSettings::default().max_step,
    });
    let interval = args.interval.unwrap_or(match args.integrator {
        IntegratorArg::Rk4 => step.max(0.01),
        IntegratorArg::Dopri5 => 0.01,
    });
    if args.duration / interval > MAX_SAMPLES {
        bail!(
            "--duration {} s at --interval {interval} s is more than {MAX_SAMPLES} samples; lengthen the interval",
            args.duration
        );
    }
    let integrator = match args.integrator {
        IntegratorArg::Rk4 => {
            if args.duration / step > 1e8 {
                bail!(
                    "--duration {} s at --step {step} s is more than 10⁸ steps",
                    args.duration
                );
            }
            Integrator::Rk4(Rk4Settings { step })
        }
        IntegratorArg::Dopri5 => Integrator::DormandPrince(DormandPrinceSettings {
            relative_tolerance: args.tolerance,
            absolute_tolerance: args.tolerance * 1e-2,
            max_step: step,
            ..Default::default()
        }),
    };
    let settings = SimulationSettings {
        duration: args.duration,
        output_interval: interval,
        integrator,
        limits: if args.no_limits {
            LimitSprings::disabled()
        } else {
            LimitSprings::default()
        },
    };
    let inputs = Inputs {
        torques: (!args.torque.is_empty()).then(|| Drive::Constant(torques.clone())),
        tensions: (!args.tension.is_empty()).then(|| Drive::Constant(tensions.clone())),
        muscles: muscles
            .as_mut()
            .map(|m| std::mem::take(&mut m.drives))
            .unwrap_or_default(),
        loads,
    };
    let run = match simulate(&model, &q, &v, inputs, &settings) {
        Ok(run) => run,
        Err(e) => {
            let muscle_failed = matches!(
                e,
                SimulationError::Integration(IntegrationError::Dynamics {
                    source: KinematicsError::Muscle { .. },
                    ..
                })
            );
            let hint = if muscle_failed && matches!(settings.integrator, Integrator::Rk4(_)) {
                "; a compliant tendon is stiff: use --integrator dopri5 or a smaller --step"
            } else {
                ""
            };
            return Err(anyhow::Error::new(e).context(format!(
                "simulating {} for {} s{hint}",
                model.name(),
                args.duration
            )));
        }
    };
    report(
        args,
        global,
        &model,
        &run,
        &settings,
        &torques,
        &tensions,
        muscles.as_ref(),
    )
}

#[allow(clippy::too_many_arguments)]
fn report(
    args: &FdArgs,
    global: &GlobalArgs,
    model: &Model,
    run: &Simulation,
    settings: &SimulationSettings,
    torques: &[f64],
    tensions: &[f64],
    muscles: Option<&MuscleSetup>,
) -> Result<()> {
    let drift = run.energy_drift();
    let balance = run.energy_balance();
    let shown: Vec<&Coordinate> = model
        .coordinates()
        .iter()
        .filter(|c| c.q_index.is_some())
        .collect();
    let moving: Vec<&Coordinate> = shown.iter().copied().filter(|c| !c.locked).collect();
    let n = run.times.len();

    let mut headers = vec!["time_s".to_string()];
    for c in &shown {
        headers.push(coordinates::key(c));
    }
    for c in model.coordinates() {
        headers.push(format!("{}_speed_{}_s", c.name, unit(c)));
    }
    let driven: Vec<&str> = run
        .driven_muscles
        .iter()
        .map(|&m| model.muscle(m).name.as_str())
        .collect();
    for name in &driven {
        for quantity in [
            "excitation",
            "activation",
            "tendon_force_n",
            "fibre_length_m",
        ] {
            headers.push(format!("{name}_{quantity}"));
        }
    }
    for h in [
        "kinetic_energy_j",
        "potential_energy_j",
        "total_energy_j",
        "applied_work_j",
        "limit_work_j",
    ] {
        headers.push(h.into());
    }
    if muscles.is_some() {
        headers.push("muscle_work_j".into());
    }
    headers.push("energy_balance_j".into());
    let f = |v: f64| {
        if v.is_finite() {
            format!("{v:.9}")
        } else {
            String::new()
        }
    };
    let rows: Vec<Vec<String>> = (0..n)
        .map(|i| {
            let mut row = vec![f(run.times[i])];
            for c in &shown {
                row.push(f(c.q_index.map_or(f64::NAN, |k| to_user(c, run.q[i][k]))));
            }
            for c in model.coordinates() {
                row.push(f(to_user(c, run.v[i][c.v_index])));
            }
            for (k, m) in run.driven_muscles.iter().enumerate() {
                row.extend([
                    f(run.excitations[i][k]),
                    f(run.activations[i][k]),
                    f(run.tensions[i][m.0]),
                    f(run.fibre_lengths[i][k]),
                ]);
            }
            row.extend([
                f(run.kinetic_energy[i]),
                f(run.potential_energy[i]),
                f(run.total_energy[i]),
                f(run.applied_work[i]),
                f(run.limit_work[i]),
            ]);
            if muscles.is_some() {
                row.push(f(run.muscle_work[i]));
            }
            row.push(f(balance[i]));
            row
        })
        .collect();

    let dir = &args.output;
    fs::create_dir_all(dir)
        .with_context(|| format!("cannot create directory {}", dir.display()))?;
    let mut written: Vec<(PathBuf, String)> = Vec::new();
    let mut write = |name: &str, bytes: &[u8], content: &str| -> Result<()> {
        let path = dir.join(name);
        write_atomic(&path, bytes)?;
        written.push((path, content.to_string()));
        Ok(())
    };
    write(
        "fd.csv",
        &csv_bytes(&headers, &rows)?,
        if muscles.is_some() {
            "time, coordinates (deg, m), speeds, muscle excitations, activations, tendon forces and fibre lengths, energies"
        } else {
            "time, coordinates (deg, m), speeds, energies"
        },
    )?;
    let title = format!("{}, {}", model.name(), settings.integrator.name());
    let over_time = |label: &str, value: &dyn Fn(usize) -> f64| Series {
        label: label.to_string(),
        points: (0..n).map(|i| (run.times[i], value(i))).collect(),
    };
    let y_label = if moving.iter().all(|c| unit(c) == "deg") {
        "angle (deg)"
    } else {
        "value (deg or m)"
    };
    write(
        "coordinates.svg",
        plot::render_svg(&LinePlot {
            title: format!("Coordinates — {title}"),
            x_label: "time (s)".into(),
            y_label: y_label.into(),
            series: moving
                .iter()
                .map(|c| {
                    let k = c.q_index.unwrap_or_default();
                    over_time(&c.name, &|i| to_user(c, run.q[i][k]))
                })
                .collect(),
            equal_aspect: false,
        })?
        .as_bytes(),
        "coordinates vs time",
    )?;
    let mut energy_series = vec![
        over_time("kinetic", &|i| run.kinetic_energy[i]),
        over_time("potential", &|i| run.potential_energy[i]),
        over_time("total", &|i| run.total_energy[i]),
        over_time("work of applied forces", &|i| run.applied_work[i]),
        over_time("work of limit springs", &|i| run.limit_work[i]),
    ];
    if muscles.is_some() {
        energy_series.push(over_time("work of muscles", &|i| run.muscle_work[i]));
    }
    energy_series.push(over_time("total − work", &|i| balance[i]));
    write(
        "energy.svg",
        plot::render_svg(&LinePlot {
            title: format!("Energy — {title}"),
            x_label: "time (s)".into(),
            y_label: "energy (J)".into(),
            series: energy_series,
            equal_aspect: false,
        })?
        .as_bytes(),
        "kinetic, potential and total energy and the work done vs time",
    )?;
    if muscles.is_some() {
        write(
            "muscle_forces.svg",
            plot::render_svg(&LinePlot {
                title: format!("Tendon forces — {title}"),
                x_label: "time (s)".into(),
                y_label: "tendon force (N)".into(),
                series: run
                    .driven_muscles
                    .iter()
                    .zip(&driven)
                    .map(|(m, name)| over_time(name, &|i| run.tensions[i][m.0]))
                    .collect(),
                equal_aspect: false,
            })?
            .as_bytes(),
            "tendon force of each driven muscle vs time",
        )?;
        let mut series = Vec::with_capacity(2 * driven.len());
        for (k, name) in driven.iter().enumerate() {
            series.push(over_time(&format!("{name} excitation"), &|i| {
                run.excitations[i][k]
            }));
            series.push(over_time(&format!("{name} activation"), &|i| {
                run.activations[i][k]
            }));
        }
        write(
            "activations.svg",
            plot::render_svg(&LinePlot {
                title: format!("Excitation and activation — {title}"),
                x_label: "time (s)".into(),
                y_label: "excitation, activation (0–1)".into(),
                series,
                equal_aspect: false,
            })?
            .as_bytes(),
            "excitation and activation of each driven muscle vs time",
        )?;
    }
    let end = end_point(model, None)?;
    let skeleton = Skeleton::of(model, end);
    let mut data = Data::new(model);
    let mut frames = Vec::with_capacity(n);
    for q in &run.q {
        forward_kinematics(model, &mut data, q)?;
        frames.push(skeleton.positions(model, &data));
    }
    let animation = animation::render_svg(&Animation {
        title: format!("{title}, {n} samples, {} s", num(settings.duration, 2)),
        skeleton: &skeleton,
        time: run.times.clone(),
        frames,
        planar: model.is_planar(),
    });
    write(
        "animation.svg",
        animation.as_bytes(),
        "stick-figure animation (animated SVG)",
    )?;

    // Stdout.
    let mut summary =
        Table::with_headers(format!("forward dynamics of {}", model.name()), Vec::new());
    let step_words = match settings.integrator {
        Integrator::Rk4(s) => format!("rk4, step {} s", s.step),
        Integrator::DormandPrince(s) => format!(
            "dopri5, rtol {:e}, atol {:e}, largest step {} s",
            s.relative_tolerance, s.absolute_tolerance, s.max_step
        ),
    };
    summary.push(vec!["integrator".into(), step_words]);
    summary.push(vec![
        "duration".into(),
        format!(
            "{} s, {n} samples every {} s",
            num(settings.duration, 3),
            settings.output_interval
        ),
    ]);
    summary.push(vec![
        "steps".into(),
        format!(
            "{} accepted, {} rejected, {} evaluations",
            run.stats.steps, run.stats.rejected_steps, run.stats.evaluations
        ),
    ]);
    summary.push(vec![
        "limit springs".into(),
        if settings.limits.enabled {
            format!(
                "{} N·m/rad, {} N·m·s/rad beyond each range",
                settings.limits.rotational_stiffness, settings.limits.rotational_damping
            )
        } else {
            "none (--no-limits)".into()
        },
    ]);
    if let Some(m) = muscles {
        // One row when every driven muscle is simulated alike, else one per kind of muscle.
        let mut kinds: Vec<(String, Vec<&str>)> = Vec::new();
        for (choice, name) in m.choices.iter().zip(&driven) {
            let description = choice.describe();
            match kinds.iter_mut().find(|(d, _)| *d == description) {
                Some((_, names)) => names.push(name),
                None => kinds.push((description, vec![name])),
            }
        }
        let single = kinds.len() == 1;
        for (description, names) in kinds {
            let label = if single {
                "muscles".to_string()
            } else {
                format!("muscles {}", names.join(", "))
            };
            summary.push(vec![label, description]);
        }
    }
    summary.push(vec![
        "energy drift".into(),
        format!(
            "{:.3e} J/s ({:.3e} of {} J per second); largest deviation {:.3e} J",
            drift.per_second,
            drift.relative_per_second,
            num(drift.scale, 3),
            drift.max_deviation
        ),
    ]);
    let peaks = acceleration_peak_table(model, run)?;
    let mut finals = Table::new(
        "final state",
        &[
            "coordinate",
            "start",
            "end",
            "min",
            "max",
            "speed at end",
            "unit",
        ],
    );
    for c in &moving {
        let k = c.q_index.unwrap_or_default();
        let values: Vec<f64> = run.q.iter().map(|q| to_user(c, q[k])).collect();
        let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        finals.push(vec![
            c.name.clone(),
            num(values[0], 2),
            num(values[n - 1], 2),
            num(lo, 2),
            num(hi, 2),
            num(to_user(c, run.v[n - 1][c.v_index]), 2),
            format!("{u}, {u}/s", u = unit(c)),
        ]);
    }
    let mut muscle_table = Table::new(
        "driven muscles",
        &[
            "muscle",
            "excitation",
            "peak activation",
            "peak tendon force (N)",
            "fibre length start, end (mm)",
        ],
    );
    let mut muscle_json = Map::new();
    if let Some(setup) = muscles {
        for (k, (m, name)) in run.driven_muscles.iter().zip(&driven).enumerate() {
            let peak = |x: &dyn Fn(usize) -> f64| (0..n).map(x).fold(f64::NEG_INFINITY, f64::max);
            let fibre_mm = |i: usize| 1e3 * run.fibre_lengths[i][k];
            muscle_table.push(vec![
                name.to_string(),
                setup.patterns[k].clone(),
                num(peak(&|i| run.activations[i][k]), 3),
                num(peak(&|i| run.tensions[i][m.0]), 1),
                format!("{}, {}", num(fibre_mm(0), 1), num(fibre_mm(n - 1), 1)),
            ]);
            let column = |x: &dyn Fn(usize) -> f64| {
                json!((0..n).map(|i| json_num(x(i))).collect::<Vec<_>>())
            };
            muscle_json.insert(
                name.to_string(),
                json!({
                    "excitation": column(&|i| run.excitations[i][k]),
                    "activation": column(&|i| run.activations[i][k]),
                    "tendon_force_n": column(&|i| run.tensions[i][m.0]),
                    "fibre_length_m": column(&|i| run.fibre_lengths[i][k]),
                }),
            );
        }
    }
    let mut files = Table::new(
        format!("files written to {}", dir.display()),
        &["file", "content"],
    );
    for (p, c) in &written {
        files.push(vec![p.display().to_string(), c.clone()]);
    }

    let mut coords = Map::new();
    for c in &shown {
        let k = c.q_index.unwrap_or_default();
        coords.insert(
            coordinates::key(c),
            json!(run
                .q
                .iter()
                .map(|q| json_num(to_user(c, q[k])))
                .collect::<Vec<_>>()),
        );
    }
    let mut speeds = Map::new();
    let mut accelerations = Map::new();
    let mut applied = Map::new();
    let mut limit = Map::new();
    for c in model.coordinates() {
        let k = c.v_index;
        let u = unit(c);
        speeds.insert(
            format!("{}_{u}_s", c.name),
            json!(run
                .v
                .iter()
                .map(|v| json_num(to_user(c, v[k])))
                .collect::<Vec<_>>()),
        );
        accelerations.insert(
            format!("{}_{u}_s2", c.name),
            json!(run
                .a
                .iter()
                .map(|a| json_num(to_user(c, a[k])))
                .collect::<Vec<_>>()),
        );
        applied.insert(
            c.name.clone(),
            json!(run.tau.iter().map(|t| json_num(t[k])).collect::<Vec<_>>()),
        );
        limit.insert(
            c.name.clone(),
            json!(run
                .limit_tau
                .iter()
                .map(|t| json_num(t[k]))
                .collect::<Vec<_>>()),
        );
    }
    let series = |x: &[f64]| json!(x.iter().map(|v| json_num(*v)).collect::<Vec<_>>());
    let json = json!({
        "model": model.name(),
        "integrator": settings.integrator.name(),
        "settings": {
            "duration_s": settings.duration,
            "output_interval_s": settings.output_interval,
            "step_s": match settings.integrator {
                Integrator::Rk4(s) => s.step,
                Integrator::DormandPrince(s) => s.max_step,
            },
            "tolerance": matches!(settings.integrator, Integrator::DormandPrince(_)).then_some(args.tolerance),
            "limit_springs": settings.limits.enabled,
            "muscles": muscles.map(|m| driven.iter().zip(&m.choices)
                .map(|(name, choice)| (name.to_string(), choice.json())).collect::<Map<_, _>>()),
        },
        "inputs": {
            "torques": model.coordinates().iter().filter(|c| torques[c.v_index] != 0.0)
                .map(|c| (c.name.clone(), json_num(torques[c.v_index]))).collect::<Map<_, _>>(),
            "tensions_n": model.muscles().iter().enumerate().filter(|(m, _)| tensions[*m] != 0.0)
                .map(|(m, muscle)| (muscle.name.clone(), json_num(tensions[m]))).collect::<Map<_, _>>(),
            "loads": args.loads.iter().map(|(p, f)| json!({"point": p, "force_n": f})).collect::<Vec<_>>(),
            "excitations": muscles.map(|m| driven.iter().zip(&m.patterns)
                .map(|(name, p)| (name.to_string(), json!(p))).collect::<Map<_, _>>()),
        },
        "stats": {
            "steps": run.stats.steps,
            "rejected_steps": run.stats.rejected_steps,
            "evaluations": run.stats.evaluations,
        },
        "peak_accelerations": peaks.1,
        "energy_drift": {
            "per_second_j_s": json_num(drift.per_second),
            "relative_per_second": json_num(drift.relative_per_second),
            "max_deviation_j": json_num(drift.max_deviation),
            "scale_j": json_num(drift.scale),
        },
        "series": {
            "time_s": series(&run.times),
            "coordinates": Value::Object(coords),
            "speeds": Value::Object(speeds),
            "accelerations": Value::Object(accelerations),
            "applied_generalized_forces": Value::Object(applied),
            "limit_generalized_forces": Value::Object(limit),
            "kinetic_energy_j": series(&run.kinetic_energy),
            "potential_energy_j": series(&run.potential_energy),
            "total_energy_j": series(&run.total_energy),
            "applied_work_j": series(&run.applied_work),
            "limit_work_j": series(&run.limit_work),
            "muscle_work_j": series(&run.muscle_work),
            "muscles": Value::Object(muscle_json),
            "linear_momentum_kg_m_s": run.momentum.iter().map(|m| json_vec3(&m.linear)).collect::<Vec<_>>(),
            "angular_momentum_about_com_kg_m2_s": run.momentum.iter().map(|m| json_vec3(&m.angular)).collect::<Vec<_>>(),
            "centre_of_mass_m": run.momentum.iter().map(|m| json_vec3(&m.centre_of_mass)).collect::<Vec<_>>(),
        },
        "files": written.iter().map(|(p, c)| json!({"path": p.display().to_string(), "content": c})).collect::<Vec<_>>(),
    });
    global.note(format!(
        "energy drift {:.3e} J/s ({:.3e} /s relative)",
        drift.per_second, drift.relative_per_second
    ));
    let mut tables = vec![summary, finals];
    if muscles.is_some() {
        tables.push(muscle_table);
    }
    tables.extend([peaks.0, files]);
    Report { json, tables }.print(global.format)
}

fn tendon_word(tendon: TendonModel) -> &'static str {
    match tendon {
        TendonModel::Rigid => "rigid",
        TendonModel::Compliant => "compliant",
    }
}

/// Every landmark's (and every marker's) peak acceleration over the motion, in g, set against the
/// NotesBook's table of accelerations in human activities (§4.1.5, Norton 2008).
fn acceleration_peak_table(model: &Model, run: &Simulation) -> Result<(Table, Value)> {
    let mut data = Data::new(model);
    let points: Vec<_> = model
        .points()
        .iter()
        .filter(|p| p.kind != PointKind::MuscleAttachment)
        .collect();
    let mut series: Vec<Vec<Vec3>> = vec![Vec::with_capacity(run.times.len()); points.len()];
    for ((q, v), a) in run.q.iter().zip(&run.v).zip(&run.a) {
        forward_kinematics_acceleration(model, &mut data, q, v, a)?;
        for (s, p) in series.iter_mut().zip(&points) {
            s.push(point_acceleration(&data, p.body, &p.location));
        }
    }
    let named: Vec<(&str, &[Vec3])> = points
        .iter()
        .zip(&series)
        .map(|(p, s)| (p.name.as_str(), s.as_slice()))
        .collect();
    let peaks = acceleration_peaks(&named)?;
    let mut t = Table::new(
        "peak accelerations (NotesBook §4.1.5 table)",
        &["point", "peak (g)", "at time (s)", "exceeds"],
    );
    let mut json = Vec::new();
    for p in &peaks {
        let exceeded = p.placement.exceeded();
        let words = if p.placement.exceeds_all() {
            "every activity in the table".to_string()
        } else if exceeded.is_empty() {
            "none".to_string()
        } else {
            exceeded.join(", ")
        };
        t.push(vec![
            p.name.clone(),
            num(p.g(), 2),
            num(run.times[p.sample], 3),
            words.clone(),
        ]);
        json.push(json!({"point": p.name, "peak_g": json_num(p.g()), "time_s": json_num(run.times[p.sample]), "exceeds": words, "above_roller_coaster_limit": p.placement.exceeds_roller_coaster_limit}));
    }
    t.notes.push(
        "accelerations relative to the ground, gravity not included; g = 9.80665 m/s²".into(),
    );
    Ok((t, Value::Array(json)))
}
