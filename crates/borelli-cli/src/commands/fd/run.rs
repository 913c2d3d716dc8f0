//! `borelli fd`: the flags turned into a simulation setup in SI, simulated by the library, its
//! time series, plots and animation written into the output folder and the files listed.

use std::path::Path;

use anyhow::{anyhow, bail, Result};
use borelli_core::dynamics::{DormandPrinceSettings, Integrator, LimitSprings, Rk4Settings};
use borelli_core::model::CoordinateKind;
use borelli_core::muscle::{
    ActivationDynamics, CurveSet, TendonModel, THELEN_2003_ACTIVATION_TIME_CONSTANT,
};
use borelli_io::tools::forward_dynamics::{
    forward_dynamics, ExcitationPattern, ForwardDynamicsError, ForwardDynamicsRun,
    ForwardDynamicsSetup, Missing, MuscleDriveError, PhysiologyOverrides,
};
use borelli_io::tools::units::to_user;
use borelli_io::{write_atomic, WrittenFile};

use super::args::{ActivationArg, CurvesArg, FdArgs, IntegratorArg, TendonArg};
use super::render::{series_table, FdOutput};
use crate::animation::{self, Animation};
use crate::output::{note_replaced, notes, num, print, GlobalArgs, ProgressDisplay};
use crate::plot::{self, LinePlot, Series};

pub fn run(args: &FdArgs, global: &GlobalArgs) -> Result<()> {
    if args.loads.no_gravity {
        bail!("--no-gravity applies to statics; a simulation keeps the segments' weights (the model's gravity)");
    }
    let model = args.model.load()?;
    let setup = ForwardDynamicsSetup {
        initial_values: args.state.pose.values(&model),
        initial_speeds: args.state.speeds(&model),
        torques: args.torque.clone(),
        tensions: args.tension.clone(),
        excitations: args
            .excitation
            .iter()
            .map(|e| ExcitationPattern {
                muscle: e.muscle.clone(),
                excitation: e.excitation.clone(),
                pattern: e.pattern.clone(),
            })
            .collect(),
        overrides: overrides(args)?,
        loads: args.loads.point_loads(),
        duration: args.duration,
        output_interval: args.interval.unwrap_or(match args.integrator {
            IntegratorArg::Rk4 => step(args).max(0.01),
            IntegratorArg::Dopri5 => 0.01,
        }),
        integrator: match args.integrator {
            IntegratorArg::Rk4 => Integrator::Rk4(Rk4Settings { step: step(args) }),
            IntegratorArg::Dopri5 => Integrator::DormandPrince(DormandPrinceSettings {
                relative_tolerance: args.tolerance,
                absolute_tolerance: args.tolerance * 1e-2,
                max_step: step(args),
                ..Default::default()
            }),
        },
        limits: if args.no_limits {
            LimitSprings::disabled()
        } else {
            LimitSprings::default()
        },
    };
    let result = {
        let progress = ProgressDisplay::new(global, "fd", "samples");
        let result = forward_dynamics(&model, &setup, &mut progress.callback());
        result
    };
    let (fd, run_notes) = result.map_err(flag_error)?;
    notes(global, &run_notes);
    let files = write_files(&args.output, &fd)?;
    note_replaced(&files, global);
    global.note(format!(
        "energy drift {:.3e} J/s ({:.3e} /s relative)",
        fd.energy_drift.per_second, fd.energy_drift.relative_per_second
    ));
    print(
        &FdOutput {
            run: &fd,
            output: &args.output,
            files,
        },
        global,
    )
}

/// rk4: the integration step; dopri5: the largest step, s.
fn step(args: &FdArgs) -> f64 {
    args.step.unwrap_or(match args.integrator {
        IntegratorArg::Rk4 => Rk4Settings::default().step,
        IntegratorArg::Dopri5 => DormandPrinceSettings::default().max_step,
    })
}

/// --curves, --tendon and --activation, which describe the muscles --excitation drives.
fn overrides(args: &FdArgs) -> Result<PhysiologyOverrides> {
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
    }
    if !args.tension.is_empty() && !args.excitation.is_empty() {
        bail!("--tension and --excitation both set the muscles' forces; give one of them");
    }
    if args.activation_time_constant.is_some() && args.activation != Some(ActivationArg::Linear) {
        bail!("--activation-time-constant sets the linear law's τ; add --activation linear");
    }
    Ok(PhysiologyOverrides {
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
    })
}

/// The library's error with the flag that gives what is missing.
fn flag_error(e: ForwardDynamicsError) -> anyhow::Error {
    match &e {
        ForwardDynamicsError::Muscles(m) => match m {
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
        },
        ForwardDynamicsError::Simulation {
            stiff_muscle: true, ..
        } => {
            anyhow!("{e}; a compliant tendon is stiff: use --integrator dopri5 or a smaller --step")
        }
        _ => anyhow!(e),
    }
}

/// Writes the time series, the plots and the animation into `dir`, in that order.
fn write_files(dir: &Path, fd: &ForwardDynamicsRun) -> Result<Vec<WrittenFile>> {
    let r = &fd.simulation;
    let n = r.times.len();
    let mut files = Vec::new();
    let mut write = |name: &str, bytes: &[u8], content: &str| -> Result<()> {
        files.push(write_atomic(&dir.join(name), bytes, content.to_string())?);
        Ok(())
    };
    write(
        "fd.csv",
        &series_table(fd).to_bytes()?,
        if fd.drives_muscles() {
            "time, coordinates (deg, m), speeds, muscle excitations, activations, tendon forces and fibre lengths, energies"
        } else {
            "time, coordinates (deg, m), speeds, energies"
        },
    )?;
    let title = format!("{}, {}", fd.model, fd.settings.integrator.name());
    let over_time = |label: &str, value: &dyn Fn(usize) -> f64| Series {
        label: label.to_string(),
        points: (0..n).map(|i| (r.times[i], value(i))).collect(),
    };
    let y_label = if fd.moving().all(|c| c.kind == CoordinateKind::Rotational) {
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
            series: fd
                .moving()
                .map(|c| {
                    let k = c.q_index.unwrap_or_default();
                    over_time(&c.name, &|i| to_user(c.kind, r.q[i][k]))
                })
                .collect(),
            equal_aspect: false,
        })?
        .as_bytes(),
        "coordinates vs time",
    )?;
    let mut energy_series = vec![
        over_time("kinetic", &|i| r.kinetic_energy[i]),
        over_time("potential", &|i| r.potential_energy[i]),
        over_time("total", &|i| r.total_energy[i]),
        over_time("work of applied forces", &|i| r.applied_work[i]),
        over_time("work of limit springs", &|i| r.limit_work[i]),
    ];
    if fd.drives_muscles() {
        energy_series.push(over_time("work of muscles", &|i| r.muscle_work[i]));
    }
    energy_series.push(over_time("total − work", &|i| fd.energy_balance[i]));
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
    if fd.drives_muscles() {
        write(
            "muscle_forces.svg",
            plot::render_svg(&LinePlot {
                title: format!("Tendon forces — {title}"),
                x_label: "time (s)".into(),
                y_label: "tendon force (N)".into(),
                series: r
                    .driven_muscles
                    .iter()
                    .zip(&fd.muscles)
                    .map(|(m, d)| over_time(&d.muscle, &|i| r.tensions[i][m.0]))
                    .collect(),
                equal_aspect: false,
            })?
            .as_bytes(),
            "tendon force of each driven muscle vs time",
        )?;
        let mut series = Vec::with_capacity(2 * fd.muscles.len());
        for (k, d) in fd.muscles.iter().enumerate() {
            series.push(over_time(&format!("{} excitation", d.muscle), &|i| {
                r.excitations[i][k]
            }));
            series.push(over_time(&format!("{} activation", d.muscle), &|i| {
                r.activations[i][k]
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
    let animation = animation::render_svg(&Animation {
        title: format!("{title}, {n} samples, {} s", num(fd.settings.duration, 2)),
        skeleton: &fd.stick_figure,
        time: r.times.clone(),
        frames: fd.figure_frames.clone(),
        planar: fd.planar,
    });
    write(
        "animation.svg",
        animation.as_bytes(),
        "stick-figure animation (animated SVG)",
    )?;
    Ok(files)
}
