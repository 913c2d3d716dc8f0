//! A motion through forward kinematics, sample by sample: coordinates driven by time profiles
//! (every free coordinate over its whole range, NotesBook §4.2.1's FPK sweep, or named ones), or
//! a point led along a Cartesian path by the closed form of its planar 2R or 3R chain (§4.2.2's
//! IPK trajectory, [`follow_planar_path`]); at every sample the coordinates, every point's
//! position, every muscle's length and line-of-action angle, and the stick figure's points.

use borelli_core::kinematics::inverse::follow_planar_path;
use borelli_core::kinematics::{forward_kinematics, muscle_angle, muscle_length, point_position};
use borelli_core::model::{CoordinateKind, Data, Model, MuscleId};
use borelli_core::motion::{CartesianOffsets, JointSamples, JointTrajectory, ProfileKind};
use borelli_core::spatial::Vec3;
use serde::ser::{SerializeMap, SerializeSeq, SerializeStruct};
use serde::{Serialize, Serializer};

use super::coordinates::{find_coordinate, q_index, range_note};
use super::forward_kinematics::end_point;
use super::stick_figure::StickFigure;
use super::units::{to_user, unit};
use super::{Note, Progress, ToolError};

/// What moves.
#[derive(Debug, Clone, PartialEq)]
pub enum MotionRequest {
    /// Every unlocked coordinate with a finite range from its minimum to its maximum at once
    /// (NotesBook §4.2.1's FPK sweep); the others stay at their defaults.
    FullRangeSweep {
        /// The time profile.
        profile: ProfileKind,
        /// s.
        duration: f64,
        /// Samples, first and last included (≥ 2).
        samples: usize,
    },
    /// The named coordinates from one value to another (rad or m); the others stay at their
    /// defaults.
    Moves {
        /// The time profile.
        profile: ProfileKind,
        /// Coordinate, start and end values, rad or m.
        moves: Vec<(String, f64, f64)>,
        /// s.
        duration: f64,
        /// Samples, first and last included (≥ 2).
        samples: usize,
    },
    /// The point led along Cartesian offsets, each step solved in closed form (planar 2R or 3R
    /// chains; a 2R chain follows the position only). Stops at the first step out of reach.
    CartesianPath(CartesianOffsets),
}

/// A motion sampled through forward kinematics.
#[derive(Debug, Clone)]
pub struct Simulation {
    /// The model's name.
    pub model: String,
    /// The motion: the profile's name (`linear`, `cycloidal`, `quintic`) or `ipk`.
    pub motion: String,
    /// The point traced (and led, for a Cartesian path).
    pub point: Option<String>,
    /// The motion's duration, s.
    pub duration: f64,
    /// The coordinates that move.
    pub moving: Vec<String>,
    /// The coordinates with a configuration entry, in the model's order: name, kind, index in q.
    pub coordinates: Vec<(String, CoordinateKind, usize)>,
    /// Every point's name, in the model's order.
    pub points: Vec<String>,
    /// Every muscle's name, in the model's order.
    pub muscles: Vec<String>,
    /// Sample times, s.
    pub time: Vec<f64>,
    /// The configuration at each sample (len nq; rad and m).
    pub q: Vec<Vec<f64>>,
    /// Every point's position in ground at each sample, m.
    pub point_positions: Vec<Vec<Vec3>>,
    /// Every muscle's path length at each sample, m.
    pub muscle_lengths: Vec<Vec<f64>>,
    /// Every muscle's line-of-action angle in the XY plane at each sample, rad in (−π, π]
    /// (NaN where the path has no length).
    pub muscle_angles: Vec<Vec<f64>>,
    /// What a drawing of the model shows.
    pub stick_figure: StickFigure,
    /// The stick figure's points in ground at each sample, m.
    pub figure_frames: Vec<Vec<Vec3>>,
}

impl Simulation {
    /// The value (rad or m) of coordinate column `c` at sample `i`.
    pub fn coordinate_value(&self, i: usize, c: usize) -> f64 {
        self.q[i][self.coordinates[c].2]
    }
}

/// One object: the motion's description, then `samples`, each with `time_s`, the coordinates
/// (`NAME_deg` or `NAME_m`), `points_m` (x, y, z by point) and `muscles` (`length_m`,
/// `angle_deg`).
impl Serialize for Simulation {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut st = s.serialize_struct("Simulation", 7)?;
        st.serialize_field("model", &self.model)?;
        st.serialize_field("motion", &self.motion)?;
        st.serialize_field("point", &self.point)?;
        st.serialize_field("duration_s", &self.duration)?;
        st.serialize_field("moving", &self.moving)?;
        st.serialize_field("sample_count", &self.time.len())?;
        st.serialize_field("samples", &Samples(self))?;
        st.end()
    }
}

struct Samples<'a>(&'a Simulation);
struct Sample<'a>(&'a Simulation, usize);
struct SampleCoordinates<'a>(&'a Simulation, usize);
struct SamplePoints<'a>(&'a Simulation, usize);
struct SampleMuscles<'a>(&'a Simulation, usize);

#[derive(Serialize)]
struct MuscleSample {
    length_m: f64,
    angle_deg: f64,
}

impl Serialize for Samples<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut seq = s.serialize_seq(Some(self.0.time.len()))?;
        for i in 0..self.0.time.len() {
            seq.serialize_element(&Sample(self.0, i))?;
        }
        seq.end()
    }
}

impl Serialize for Sample<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let Sample(r, i) = *self;
        let mut st = s.serialize_struct("Sample", 4)?;
        st.serialize_field("time_s", &r.time[i])?;
        st.serialize_field("coordinates", &SampleCoordinates(r, i))?;
        st.serialize_field("points_m", &SamplePoints(r, i))?;
        st.serialize_field("muscles", &SampleMuscles(r, i))?;
        st.end()
    }
}

impl Serialize for SampleCoordinates<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let SampleCoordinates(r, i) = *self;
        let mut map = s.serialize_map(Some(r.coordinates.len()))?;
        for (c, (name, kind, _)) in r.coordinates.iter().enumerate() {
            map.serialize_entry(
                &format!("{name}_{}", unit(*kind)),
                &to_user(*kind, r.coordinate_value(i, c)),
            )?;
        }
        map.end()
    }
}

impl Serialize for SamplePoints<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let SamplePoints(r, i) = *self;
        let mut map = s.serialize_map(Some(r.points.len()))?;
        for (name, p) in r.points.iter().zip(&r.point_positions[i]) {
            map.serialize_entry(name, &[p.x, p.y, p.z])?;
        }
        map.end()
    }
}

impl Serialize for SampleMuscles<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let SampleMuscles(r, i) = *self;
        let mut map = s.serialize_map(Some(r.muscles.len()))?;
        for (m, name) in r.muscles.iter().enumerate() {
            let sample = MuscleSample {
                length_m: r.muscle_lengths[i][m],
                angle_deg: r.muscle_angles[i][m].to_degrees(),
            };
            map.serialize_entry(name, &sample)?;
        }
        map.end()
    }
}

/// The motion before forward kinematics: its label, the coordinates that move, the samples.
struct Motion {
    label: String,
    moving: Vec<String>,
    samples: JointSamples,
    duration: f64,
}

fn invalid(e: impl std::fmt::Display) -> ToolError {
    ToolError::Invalid(e.to_string())
}

/// Simulates `motion` on `model`, tracing `point` (default: `hand_tip`, `tip`, or the model's
/// last landmark; a Cartesian path needs one). `progress` is told after each sample. Notes say
/// which values lie outside their ranges, which coordinates are locked or stay put, and where a
/// Cartesian path stopped.
///
/// Errors on unknown names, a model with nothing to sweep, a Cartesian path whose chain is not a
/// planar 2R or 3R chain or whose first steps are out of reach.
pub fn simulate_motion(
    model: &Model,
    motion: &MotionRequest,
    point: Option<&str>,
    progress: &mut dyn FnMut(Progress),
) -> Result<(Simulation, Vec<Note>), ToolError> {
    let end = end_point(model, point)?;
    let mut notes = Vec::new();
    let motion = match motion {
        MotionRequest::CartesianPath(offsets) => {
            let Some(end) = end else {
                return Err(ToolError::Invalid(format!(
                    "model '{}' has no point to lead along a Cartesian path; name one",
                    model.name()
                )));
            };
            cartesian_path(model, end, offsets, &mut notes)?
        }
        MotionRequest::FullRangeSweep {
            profile,
            duration,
            samples,
        } => {
            let moves = full_range_sweep(model, &mut notes)?;
            profiled(model, *profile, &moves, *duration, *samples, &mut notes)?
        }
        MotionRequest::Moves {
            profile,
            moves,
            duration,
            samples,
        } => profiled(model, *profile, moves, *duration, *samples, &mut notes)?,
    };
    let figure = StickFigure::of(model, end);
    let n = motion.samples.times.len();
    let mut r = Simulation {
        model: model.name().to_string(),
        motion: motion.label,
        point: end.map(|p| model.point(p).name.clone()),
        duration: motion.duration,
        moving: motion.moving,
        coordinates: model
            .coordinates()
            .iter()
            .filter_map(|c| c.q_index.map(|k| (c.name.clone(), c.kind, k)))
            .collect(),
        points: model.points().iter().map(|p| p.name.clone()).collect(),
        muscles: model.muscles().iter().map(|m| m.name.clone()).collect(),
        time: motion.samples.times,
        q: Vec::with_capacity(n),
        point_positions: Vec::with_capacity(n),
        muscle_lengths: Vec::with_capacity(n),
        muscle_angles: Vec::with_capacity(n),
        stick_figure: StickFigure::default(),
        figure_frames: Vec::with_capacity(n),
    };
    let mut data = Data::new(model);
    for (k, q) in motion.samples.q.into_iter().enumerate() {
        forward_kinematics(model, &mut data, &q).map_err(invalid)?;
        r.point_positions.push(
            model
                .points()
                .iter()
                .map(|p| point_position(&data, p.body, &p.location))
                .collect(),
        );
        let ids = (0..model.muscles().len()).map(MuscleId);
        r.muscle_lengths.push(
            ids.clone()
                .map(|m| muscle_length(model, &mut data, m))
                .collect(),
        );
        r.muscle_angles.push(
            ids.map(|m| muscle_angle(model, &mut data, m).unwrap_or(f64::NAN))
                .collect(),
        );
        r.figure_frames.push(figure.positions(model, &data));
        r.q.push(q);
        progress(Progress {
            done: k + 1,
            total: n,
        });
    }
    r.stick_figure = figure;
    Ok((r, notes))
}

/// Coordinates driven by `profile` from start to end (rad or m) over `duration`, sampled
/// `samples` times.
fn profiled(
    model: &Model,
    profile: ProfileKind,
    moves: &[(String, f64, f64)],
    duration: f64,
    samples: usize,
    notes: &mut Vec<Note>,
) -> Result<Motion, ToolError> {
    let mut motions = Vec::with_capacity(moves.len());
    for (name, from, to) in moves {
        let id = find_coordinate(model, name)?;
        q_index(model, id)?;
        let c = model.coordinate(id);
        notes.extend([*from, *to].iter().filter_map(|v| range_note(c, *v)));
        if c.locked {
            notes.push(Note(format!(
                "{name} is locked in model '{}'; moved anyway",
                model.name()
            )));
        }
        motions.push((
            name.clone(),
            profile.build(*from, *to, duration).map_err(invalid)?,
        ));
    }
    let trajectory = JointTrajectory::new(model, motions).map_err(invalid)?;
    Ok(Motion {
        label: profile.name().into(),
        moving: trajectory
            .motions()
            .iter()
            .map(|m| model.coordinate(m.coordinate).name.clone())
            .collect(),
        samples: trajectory.sample(samples).map_err(invalid)?,
        duration: trajectory.duration(),
    })
}

/// Every unlocked coordinate from its minimum to its maximum (rad or m), as NotesBook §4.2.1.
fn full_range_sweep(
    model: &Model,
    notes: &mut Vec<Note>,
) -> Result<Vec<(String, f64, f64)>, ToolError> {
    let mut out = Vec::new();
    let mut unbounded = Vec::new();
    for c in model.coordinates().iter().filter(|c| !c.locked) {
        if c.q_index.is_none() || !(c.range[0].is_finite() && c.range[1].is_finite()) {
            unbounded.push(c.name.as_str());
            continue;
        }
        out.push((c.name.clone(), c.range[0], c.range[1]));
    }
    if !unbounded.is_empty() {
        notes.push(Note(format!(
            "coordinates without a finite range stay at their defaults: {}",
            unbounded.join(", ")
        )));
    }
    if out.is_empty() {
        return Err(ToolError::Invalid(format!(
            "model '{}' has no unlocked coordinate with a finite range to sweep; name the coordinates to move",
            model.name()
        )));
    }
    Ok(out)
}

/// The point led along `offsets` by its chain's closed form.
fn cartesian_path(
    model: &Model,
    end: borelli_core::model::PointId,
    offsets: &CartesianOffsets,
    notes: &mut Vec<Note>,
) -> Result<Motion, ToolError> {
    let point = model.point(end);
    let mut data = Data::new(model);
    let path = offsets.step_poses();
    let r = follow_planar_path(
        model,
        &mut data,
        point.body,
        &point.location,
        &model.default_configuration(),
        &path,
    )
    .map_err(|e| {
        ToolError::Invalid(format!(
            "a Cartesian path needs a planar 2R or 3R chain to {}: {e}",
            point.name
        ))
    })?;
    if let Some(stop) = &r.stop {
        notes.push(Note(format!(
            "step {} of {} (t = {:.3} s) is out of reach and the motion stops there: {}",
            stop.step,
            path.len(),
            stop.time,
            stop.reason
        )));
    }
    if let Some(first) = r.inadmissible_steps.first() {
        notes.push(Note(format!(
            "{} step(s) outside a joint range (first: step {first})",
            r.inadmissible_steps.len()
        )));
    }
    if r.times.len() < 2 {
        return Err(ToolError::Invalid(
            "the Cartesian path's first steps are out of reach; nothing to simulate".into(),
        ));
    }
    Ok(Motion {
        label: "ipk".into(),
        moving: r
            .coordinates
            .iter()
            .map(|&c| model.coordinate(c).name.clone())
            .collect(),
        duration: r.times.last().copied().unwrap_or(offsets.duration()),
        samples: JointSamples {
            times: r.times,
            q: r.q,
            ..JointSamples::default()
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use borelli_core::models::notesbook_arm::{notesbook_arm, NotesbookSubject};
    use borelli_core::models::two_link::{two_link, TwoLinkParameters};
    use borelli_core::motion::PlanarPose;

    fn column(r: &Simulation, name: &str) -> usize {
        r.coordinates.iter().position(|c| c.0 == name).unwrap()
    }

    /// NotesBook §4.2.1: the FPK sweep takes every joint from its minimum to its maximum over an
    /// artificial 0–3 s in 60 samples.
    #[test]
    fn the_fpk_sweep_takes_every_joint_of_the_arm_over_its_whole_range() {
        let arm = notesbook_arm(NotesbookSubject::AdultMale);
        let motion = MotionRequest::FullRangeSweep {
            profile: ProfileKind::Linear,
            duration: 3.0,
            samples: 60,
        };
        let mut calls = 0;
        let (r, notes) =
            simulate_motion(&arm, &motion, None, &mut |p| calls = calls.max(p.done)).unwrap();
        assert!(notes.is_empty(), "{notes:?}");
        assert_eq!((r.time.len(), calls), (60, 60));
        assert_eq!(r.point.as_deref(), Some("hand_tip"));
        let shoulder = column(&r, "shoulder_flexion");
        assert!((r.coordinate_value(0, shoulder).to_degrees() + 140.0).abs() < 1e-9);
        assert!((r.coordinate_value(59, shoulder).to_degrees() - 90.0).abs() < 1e-9);
        assert!((r.time[59] - 3.0).abs() < 1e-12);
        assert_eq!(r.figure_frames.len(), 60);
        let json = serde_json::to_value(&r).unwrap();
        assert_eq!(json["samples"].as_array().unwrap().len(), 60);
        assert_eq!(
            json["samples"][59]["coordinates"]["elbow_flexion_deg"],
            145.0
        );
    }

    /// NotesBook §4.2.2: the female arm's hand tip led along the IPK offsets ends 47 steps of
    /// 10 mm from 0.085 m, her elbow nearly straight.
    #[test]
    fn the_female_arm_follows_the_notesbook_ipk_trajectory_to_its_end() {
        let arm = notesbook_arm(NotesbookSubject::AdultFemale);
        let motion = MotionRequest::CartesianPath(CartesianOffsets::notesbook_ipk());
        let (r, _) = simulate_motion(&arm, &motion, None, &mut |_| {}).unwrap();
        assert_eq!(r.time.len(), 48);
        let tip = r.points.iter().position(|p| p == "hand_tip").unwrap();
        assert!((r.point_positions[47][tip].x - (0.085 + 47.0 * 0.010)).abs() < 1e-9);
        let elbow = r
            .coordinate_value(47, column(&r, "elbow_flexion"))
            .to_degrees();
        assert!(elbow > 0.0 && elbow < 10.0, "{elbow}");
    }

    #[test]
    fn a_two_link_arm_follows_a_cartesian_path_of_its_tip() {
        let model = two_link(&TwoLinkParameters::notesbook_male_arm()).unwrap();
        let offsets = CartesianOffsets::new(
            PlanarPose::new(0.3, -0.3, 0.0),
            PlanarPose::new(0.01, 0.0, 0.0),
            11,
            1.0,
        )
        .unwrap();
        let motion = MotionRequest::CartesianPath(offsets);
        let (r, _) = simulate_motion(&model, &motion, None, &mut |_| {}).unwrap();
        assert_eq!((r.time.len(), r.moving.len()), (11, 2));
        let tip = r.points.iter().position(|p| p == "tip").unwrap();
        for (k, p) in r.point_positions.iter().enumerate() {
            assert!((p[tip].x - (0.3 + 0.01 * k as f64)).abs() < 1e-9);
            assert!((p[tip].y + 0.3).abs() < 1e-9);
        }
    }

    #[test]
    fn an_unknown_coordinate_is_named_with_the_valid_ones() {
        let arm = notesbook_arm(NotesbookSubject::AdultMale);
        let motion = MotionRequest::Moves {
            profile: ProfileKind::Cycloidal,
            moves: vec![("knee".into(), 0.0, 1.0)],
            duration: 1.0,
            samples: 5,
        };
        let e = simulate_motion(&arm, &motion, None, &mut |_| {}).unwrap_err();
        assert!(e.to_string().contains("knee") && e.to_string().contains("elbow_flexion"));
    }
}
