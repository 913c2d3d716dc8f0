//! `borelli simulate`: the flags turned into a motion, simulated by the library, its table, plots
//! and animation written into the output folder and the files listed.

use std::path::Path;

use anyhow::{bail, Context, Result};
use borelli_core::model::{CoordinateKind, Model};
use borelli_core::motion::{CartesianOffsets, PlanarPose};
use borelli_io::tools::simulate::{simulate_motion, MotionRequest, Simulation};
use borelli_io::{write_atomic, WrittenFile};

use super::args::{SimulateArgs, TrajectoryArg};
use super::render::{trajectory_table, SimulateOutput};
use crate::animation::{self, Animation};
use crate::coordinates::from_user;
use crate::output::{note_replaced, notes, num, print, GlobalArgs, ProgressDisplay};
use crate::plot::{self, LinePlot, Series};

/// The NotesBook's artificial time for the FPK sweep, s (§4.2.1, FPK.m: t from 0 to 3 s).
const DEFAULT_DURATION_S: f64 = 3.0;
/// The NotesBook's FPK samples (§4.2.1, N = 60).
const DEFAULT_SAMPLES: u32 = 60;

pub fn run(args: &SimulateArgs, global: &GlobalArgs) -> Result<()> {
    let model = args.model.load()?;
    let motion = motion_request(&model, args)?;
    let result = {
        let progress = ProgressDisplay::new(global, "simulate", "samples");
        let result = simulate_motion(
            &model,
            &motion,
            args.point.as_deref(),
            &mut progress.callback(),
        );
        result
    };
    let (simulation, run_notes) = match motion {
        MotionRequest::CartesianPath(_) => result.context("--trajectory ipk")?,
        _ => result?,
    };
    notes(global, &run_notes);
    let files = write_files(&args.output, &simulation, model.is_planar())?;
    note_replaced(&files, global);
    print(
        &SimulateOutput {
            simulation: &simulation,
            output: &args.output,
            files,
        },
        global,
    )
}

/// A user value (deg or m) of the named coordinate in the model's units; a name the model lacks
/// passes unchanged, for the library to refuse with the list of names.
fn model_value(model: &Model, name: &str, value: f64) -> f64 {
    model
        .coordinate_id(name)
        .map_or(value, |id| from_user(model.coordinate(id), value))
}

/// The motion the flags ask for, in SI.
fn motion_request(model: &Model, args: &SimulateArgs) -> Result<MotionRequest> {
    let is_ipk = matches!(args.trajectory, TrajectoryArg::Ipk);
    if !is_ipk && (args.ipk_start.is_some() || args.ipk_step.is_some()) {
        bail!("--ipk-start and --ipk-step apply to --trajectory ipk only");
    }
    let moves = |ranges: &[(String, f64, f64)]| {
        ranges
            .iter()
            .map(|(name, from, to)| {
                (
                    name.clone(),
                    model_value(model, name, *from),
                    model_value(model, name, *to),
                )
            })
            .collect()
    };
    let samples = args.samples.unwrap_or(DEFAULT_SAMPLES) as usize;
    Ok(match &args.trajectory {
        TrajectoryArg::Ipk => {
            if !args.moves.is_empty() {
                bail!("--trajectory ipk moves the end point; drop --move");
            }
            let book = CartesianOffsets::notesbook_ipk();
            let pose = |[x, y, phi]: [f64; 3]| PlanarPose::new(x, y, phi.to_radians());
            let offsets = CartesianOffsets::new(
                args.ipk_start.map_or(book.start(), pose),
                args.ipk_step.map_or(book.offset(), pose),
                args.samples.map_or(book.steps(), |n| n as usize),
                args.duration.unwrap_or(book.duration()),
            )?;
            MotionRequest::CartesianPath(offsets)
        }
        TrajectoryArg::Spec(spec) => {
            if !args.moves.is_empty() || args.duration.is_some() {
                bail!(
                    "--trajectory {spec} gives the coordinates and duration; drop --move and --duration"
                );
            }
            let ranges: Vec<(String, f64, f64)> = spec
                .coordinates
                .iter()
                .map(|c| (c.name.clone(), c.start, c.end))
                .collect();
            MotionRequest::Moves {
                profile: spec.kind,
                moves: moves(&ranges),
                duration: spec.duration,
                samples,
            }
        }
        TrajectoryArg::Profile(profile) => {
            let duration = args.duration.unwrap_or(DEFAULT_DURATION_S);
            if args.moves.is_empty() {
                MotionRequest::FullRangeSweep {
                    profile: *profile,
                    duration,
                    samples,
                }
            } else {
                MotionRequest::Moves {
                    profile: *profile,
                    moves: moves(&args.moves),
                    duration,
                    samples,
                }
            }
        }
    })
}

fn series_over_time(r: &Simulation, label: &str, value: impl Fn(usize) -> f64) -> Series {
    Series {
        label: label.to_string(),
        points: (0..r.time.len()).map(|i| (r.time[i], value(i))).collect(),
    }
}

/// Makes each muscle's angle history continuous for plotting (no jumps of 360° where atan2 wraps at
/// ±180°); the CSV keeps the library's (−180°, 180°].
fn unwrap_angles(rows: &mut [Vec<f64>]) {
    let tau = std::f64::consts::TAU;
    for k in 0..rows.first().map_or(0, Vec::len) {
        let mut previous: Option<f64> = None;
        for row in rows.iter_mut() {
            let v = row[k];
            if !v.is_finite() {
                continue;
            }
            if let Some(p) = previous {
                row[k] = v + tau * ((p - v) / tau).round();
            }
            previous = Some(row[k]);
        }
    }
}

/// Writes the trajectory table, the plots and the animation into `dir`, in that order.
fn write_files(dir: &Path, r: &Simulation, planar: bool) -> Result<Vec<WrittenFile>> {
    let mut files = Vec::new();
    let mut write = |name: &str, bytes: &[u8], content: String| -> Result<()> {
        files.push(write_atomic(&dir.join(name), bytes, content)?);
        Ok(())
    };
    let study = format!("{}, {}", r.model, r.motion);

    write(
        "trajectory.csv",
        &trajectory_table(r).to_bytes()?,
        "time, coordinates, point positions, muscle lengths and angles".into(),
    )?;

    let moving: Vec<usize> = (0..r.coordinates.len())
        .filter(|&c| r.moving.contains(&r.coordinates[c].0))
        .collect();
    let coordinate_series: Vec<Series> = moving
        .iter()
        .map(|&c| {
            let (name, kind, _) = &r.coordinates[c];
            series_over_time(r, name, |i| {
                borelli_io::tools::units::to_user(*kind, r.coordinate_value(i, c))
            })
        })
        .collect();
    let kinds: Vec<CoordinateKind> = moving.iter().map(|&c| r.coordinates[c].1).collect();
    let y_unit = if kinds.iter().all(|k| *k == CoordinateKind::Rotational) {
        "angle (deg)"
    } else if kinds.iter().all(|k| *k == CoordinateKind::Translational) {
        "position (m)"
    } else {
        "value (deg or m)"
    };
    write(
        "coordinates.svg",
        plot::render_svg(&LinePlot {
            title: format!("Coordinates — {study}"),
            x_label: "time (s)".into(),
            y_label: y_unit.into(),
            series: coordinate_series,
            equal_aspect: false,
        })?
        .as_bytes(),
        "coordinates vs time".into(),
    )?;

    if let Some(name) = &r.point {
        let p = r
            .points
            .iter()
            .position(|n| n == name)
            .context("the traced point is one of the model's points")?;
        let file = if name == "hand_tip" {
            "hand_path.svg".to_string()
        } else {
            format!("{name}_path.svg")
        };
        write(
            &file,
            plot::render_svg(&LinePlot {
                title: format!("Path of {name} — {study}"),
                x_label: "x (m)".into(),
                y_label: "y (m)".into(),
                series: vec![Series {
                    label: name.clone(),
                    points: r
                        .point_positions
                        .iter()
                        .map(|pts| (pts[p].x, pts[p].y))
                        .collect(),
                }],
                equal_aspect: true,
            })?
            .as_bytes(),
            format!("path of {name}, x–y"),
        )?;
    }

    if !r.muscles.is_empty() {
        let lengths = r
            .muscles
            .iter()
            .enumerate()
            .map(|(m, muscle)| series_over_time(r, muscle, |i| r.muscle_lengths[i][m]))
            .collect();
        write(
            "muscle_lengths.svg",
            plot::render_svg(&LinePlot {
                title: format!("Muscle lengths — {study}"),
                x_label: "time (s)".into(),
                y_label: "length (m)".into(),
                series: lengths,
                equal_aspect: false,
            })?
            .as_bytes(),
            "muscle lengths vs time".into(),
        )?;
        let mut unwrapped = r.muscle_angles.clone();
        unwrap_angles(&mut unwrapped);
        let angles = r
            .muscles
            .iter()
            .enumerate()
            .map(|(m, muscle)| series_over_time(r, muscle, |i| unwrapped[i][m].to_degrees()))
            .collect();
        write(
            "muscle_angles.svg",
            plot::render_svg(&LinePlot {
                title: format!("Muscle angles — {study}"),
                x_label: "time (s)".into(),
                y_label: "angle in the x–y plane (deg)".into(),
                series: angles,
                equal_aspect: false,
            })?
            .as_bytes(),
            "muscle line-of-action angles vs time".into(),
        )?;
    }

    let animation = animation::render_svg(&Animation {
        title: format!(
            "{study}, {} samples, {} s",
            r.time.len(),
            num(r.duration, 2)
        ),
        skeleton: &r.stick_figure,
        time: r.time.clone(),
        frames: r.figure_frames.clone(),
        planar,
    });
    write(
        "animation.svg",
        animation.as_bytes(),
        "stick-figure animation (animated SVG)".into(),
    )?;
    Ok(files)
}
