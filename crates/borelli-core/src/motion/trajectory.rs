//! Joint-space trajectories: named coordinates of a model, each driven by a scalar profile, giving
//! `(q, q̇, q̈)` for the whole model at any time; and the textual form the command line reads,
//! `cycloidal:r_elbow_flex=10..145:10s`.

use std::fmt;
use std::str::FromStr;

use super::cycloidal::Cycloidal;
use super::error::MotionError;
use super::linear::LinearRamp;
use super::profile::{rate_times, sample_times, MotionProfile};
use super::quintic::Quintic;
use crate::model::coupler::enforce_motion;
use crate::model::{CoordinateCoupler, CoordinateId, CoordinateKind, Model};

/// The shape of a scalar motion between two values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ProfileKind {
    /// Rest-to-rest cycloid ([`Cycloidal`], NotesBook §5.2, §6.2).
    Cycloidal,
    /// Constant-velocity ramp ([`LinearRamp`], NotesBook §4.2.1).
    Linear,
    /// Rest-to-rest quintic polynomial ([`Quintic::rest_to_rest`]).
    Quintic,
}

impl ProfileKind {
    /// Every kind, in the order `--help` lists them.
    pub const ALL: [ProfileKind; 3] = [
        ProfileKind::Cycloidal,
        ProfileKind::Linear,
        ProfileKind::Quintic,
    ];

    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            ProfileKind::Cycloidal => "cycloidal",
            ProfileKind::Linear => "linear",
            ProfileKind::Quintic => "quintic",
        }
    }

    /// This kind of profile from `start` to `end` (rad or m) over `duration` s.
    pub fn build(self, start: f64, end: f64, duration: f64) -> Result<Profile, MotionError> {
        Ok(match self {
            ProfileKind::Cycloidal => Profile::Cycloidal(Cycloidal::new(start, end, duration)?),
            ProfileKind::Linear => Profile::Linear(LinearRamp::new(start, end, duration)?),
            ProfileKind::Quintic => Profile::Quintic(Quintic::rest_to_rest(start, end, duration)?),
        })
    }
}

impl fmt::Display for ProfileKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for ProfileKind {
    type Err = MotionError;
    fn from_str(s: &str) -> Result<Self, MotionError> {
        ProfileKind::ALL
            .into_iter()
            .find(|k| k.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| MotionError::BadSpec {
                spec: s.to_string(),
                reason: format!(
                    "unknown profile; expected one of {}",
                    ProfileKind::ALL.map(ProfileKind::name).join(", ")
                ),
            })
    }
}

/// Any scalar motion input, as one closed type the command line and the simulations can hold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Profile {
    /// Rest-to-rest cycloid.
    Cycloidal(Cycloidal),
    /// Constant-velocity ramp.
    Linear(LinearRamp),
    /// Quintic polynomial.
    Quintic(Quintic),
}

impl MotionProfile for Profile {
    fn duration(&self) -> f64 {
        match self {
            Profile::Cycloidal(p) => p.duration(),
            Profile::Linear(p) => p.duration(),
            Profile::Quintic(p) => p.duration(),
        }
    }
    fn position(&self, t: f64) -> f64 {
        match self {
            Profile::Cycloidal(p) => p.position(t),
            Profile::Linear(p) => p.position(t),
            Profile::Quintic(p) => p.position(t),
        }
    }
    fn velocity(&self, t: f64) -> f64 {
        match self {
            Profile::Cycloidal(p) => p.velocity(t),
            Profile::Linear(p) => p.velocity(t),
            Profile::Quintic(p) => p.velocity(t),
        }
    }
    fn acceleration(&self, t: f64) -> f64 {
        match self {
            Profile::Cycloidal(p) => p.acceleration(t),
            Profile::Linear(p) => p.acceleration(t),
            Profile::Quintic(p) => p.acceleration(t),
        }
    }
}

/// One coordinate of a model and the profile that drives it.
#[derive(Debug, Clone, PartialEq)]
pub struct CoordinateMotion {
    /// The driven coordinate.
    pub coordinate: CoordinateId,
    /// Its name.
    pub name: String,
    /// Its motion, rad or m.
    pub profile: Profile,
    q_index: usize,
    v_index: usize,
}

/// Whole-model configurations, velocities and accelerations at a list of times.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct JointSamples {
    /// Times, s.
    pub times: Vec<f64>,
    /// `q` at each time, len `model.nq()` (rad and m).
    pub q: Vec<Vec<f64>>,
    /// `q̇` at each time, len `model.nv()` (rad/s and m/s).
    pub v: Vec<Vec<f64>>,
    /// `q̈` at each time, len `model.nv()` (rad/s² and m/s²).
    pub a: Vec<Vec<f64>>,
}

/// Named coordinates of one model driven by profiles; every other coordinate rests at its default
/// value. The trajectory lasts as long as its longest profile; shorter ones hold their end.
///
/// ```
/// use borelli_core::model::{BodySpec, JointKind, JointSpec, ModelBuilder};
/// use borelli_core::motion::{JointTrajectory, ProfileKind};
/// use borelli_core::spatial::{Mat3, Vec3};
/// let mut b = ModelBuilder::new("forearm");
/// b.add_body(BodySpec { name: "forearm".into(), mass: 1.0, centre_of_mass: Vec3::new(0.1, 0.0, 0.0), inertia: Mat3::identity() * 0.01 });
/// b.add_joint(JointSpec::new("elbow", JointKind::Revolute { axis: Vec3::z() }, "ground", "forearm"));
/// let model = b.build().unwrap();
/// let flex = ProfileKind::Cycloidal.build(10f64.to_radians(), 145f64.to_radians(), 10.0).unwrap();
/// let traj = JointTrajectory::new(&model, vec![("elbow".into(), flex)]).unwrap();
/// let s = traj.sample(101).unwrap();
/// assert!((s.q[100][0].to_degrees() - 145.0).abs() < 1e-9 && s.v[100][0] == 0.0);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct JointTrajectory {
    motions: Vec<CoordinateMotion>,
    /// The model's couplers: each dependent coordinate follows its independent one.
    couplers: Vec<CoordinateCoupler>,
    default_q: Vec<f64>,
    nv: usize,
    duration: f64,
}

impl JointTrajectory {
    /// Drives each named coordinate of `model` with its profile. Errors name a coordinate the model
    /// lacks, one driven twice, or one inside a quaternion (a [`crate::model::JointKind::Spherical`]
    /// or free joint's rotation), which has no single entry of `q`.
    pub fn new(model: &Model, motions: Vec<(String, Profile)>) -> Result<Self, MotionError> {
        let mut out: Vec<CoordinateMotion> = Vec::with_capacity(motions.len());
        for (name, profile) in motions {
            let id = model
                .coordinate_id(&name)
                .ok_or_else(|| MotionError::UnknownCoordinate { name: name.clone() })?;
            if out.iter().any(|m| m.coordinate == id) {
                return Err(MotionError::DuplicateCoordinate { name });
            }
            let c = model.coordinate(id);
            let q_index = c
                .q_index
                .ok_or_else(|| MotionError::NotDrivable { name: name.clone() })?;
            if let Some(k) = model.coupler_of(id) {
                let coupler = &model.couplers()[k];
                return Err(MotionError::Coupled {
                    name,
                    coupler: coupler.name.clone(),
                    independent: model.coordinate(coupler.independent).name.clone(),
                });
            }
            out.push(CoordinateMotion {
                coordinate: id,
                v_index: c.v_index,
                q_index,
                name,
                profile,
            });
        }
        let duration = out.iter().map(|m| m.profile.duration()).fold(0.0, f64::max);
        Ok(JointTrajectory {
            motions: out,
            couplers: model.couplers().to_vec(),
            default_q: model.default_configuration(),
            nv: model.nv(),
            duration,
        })
    }

    /// The driven coordinates.
    pub fn motions(&self) -> &[CoordinateMotion] {
        &self.motions
    }
    /// Length of the longest profile, s (0 when nothing is driven).
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Writes the trajectory at `t` s into `q` (len nq), `v` and `a` (len nv): driven coordinates
    /// take their profile's values, every other entry the model's default pose at rest, and each
    /// coordinate that follows another through a coupler its position, velocity and acceleration
    /// by the chain rule ([`Model::enforce_coupler_motion`]).
    pub fn evaluate(
        &self,
        t: f64,
        q: &mut [f64],
        v: &mut [f64],
        a: &mut [f64],
    ) -> Result<(), MotionError> {
        let check = |what, found, expected| {
            if found == expected {
                Ok(())
            } else {
                Err(MotionError::WrongLength {
                    what,
                    expected,
                    found,
                })
            }
        };
        check("q", q.len(), self.default_q.len())?;
        check("v", v.len(), self.nv)?;
        check("a", a.len(), self.nv)?;
        self.fill(t, q, v, a);
        Ok(())
    }

    /// [`JointTrajectory::evaluate`] on buffers already known to have the model's sizes.
    fn fill(&self, t: f64, q: &mut [f64], v: &mut [f64], a: &mut [f64]) {
        q.copy_from_slice(&self.default_q);
        v.fill(0.0);
        a.fill(0.0);
        for m in &self.motions {
            let s = m.profile.state(t);
            q[m.q_index] = s.position;
            v[m.v_index] = s.velocity;
            a[m.v_index] = s.acceleration;
        }
        enforce_motion(&self.couplers, q, v, a);
    }

    /// `n ≥ 2` samples evenly spaced over `[0, duration]`.
    pub fn sample(&self, n: usize) -> Result<JointSamples, MotionError> {
        Ok(self.sample_at(&sample_times(self.duration, n)?))
    }
    /// Samples every `1/rate` s (rate in Hz) from 0 to the duration.
    pub fn sample_rate(&self, rate: f64) -> Result<JointSamples, MotionError> {
        Ok(self.sample_at(&rate_times(self.duration, rate)?))
    }
    /// Samples at the given times, s.
    pub fn sample_at(&self, times: &[f64]) -> JointSamples {
        let mut out = JointSamples {
            times: times.to_vec(),
            ..JointSamples::default()
        };
        for &t in times {
            let (mut q, mut v, mut a) = (
                self.default_q.clone(),
                vec![0.0; self.nv],
                vec![0.0; self.nv],
            );
            self.fill(t, &mut q, &mut v, &mut a);
            out.q.push(q);
            out.v.push(v);
            out.a.push(a);
        }
        out
    }
}

/// One coordinate's range in a [`TrajectorySpec`], in the units a user types: degrees for an angle,
/// metres for a length.
#[derive(Debug, Clone, PartialEq)]
pub struct CoordinateRange {
    /// Coordinate name.
    pub name: String,
    /// Start value, deg or m.
    pub start: f64,
    /// End value, deg or m.
    pub end: f64,
}

/// A joint-space trajectory as typed on the command line:
/// `KIND:COORD=START..END[,COORD=START..END…]:DURATION` with `KIND` one of `cycloidal`, `linear`,
/// `quintic`, angles in degrees, lengths in metres and the duration in s (suffix `s` or `ms`).
///
/// ```
/// use borelli_core::motion::{ProfileKind, TrajectorySpec};
/// let spec: TrajectorySpec = "cycloidal:r_elbow_flex=10..145:10s".parse().unwrap();
/// assert_eq!((spec.kind, spec.duration), (ProfileKind::Cycloidal, 10.0));
/// assert_eq!((spec.coordinates[0].start, spec.coordinates[0].end), (10.0, 145.0));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectorySpec {
    /// The profile every listed coordinate follows.
    pub kind: ProfileKind,
    /// The driven coordinates and their ranges.
    pub coordinates: Vec<CoordinateRange>,
    /// Duration, s.
    pub duration: f64,
}

impl TrajectorySpec {
    /// The trajectory on `model`: angles of rotational coordinates converted from degrees to rad.
    pub fn resolve(&self, model: &Model) -> Result<JointTrajectory, MotionError> {
        let mut motions = Vec::with_capacity(self.coordinates.len());
        for c in &self.coordinates {
            let id =
                model
                    .coordinate_id(&c.name)
                    .ok_or_else(|| MotionError::UnknownCoordinate {
                        name: c.name.clone(),
                    })?;
            let scale = match model.coordinate(id).kind {
                CoordinateKind::Rotational => 1f64.to_radians(),
                CoordinateKind::Translational => 1.0,
            };
            let profile = self
                .kind
                .build(c.start * scale, c.end * scale, self.duration)?;
            motions.push((c.name.clone(), profile));
        }
        JointTrajectory::new(model, motions)
    }
}

impl FromStr for TrajectorySpec {
    type Err = MotionError;
    fn from_str(spec: &str) -> Result<Self, MotionError> {
        let bad = |reason: String| MotionError::BadSpec {
            spec: spec.to_string(),
            reason,
        };
        let parts: Vec<&str> = spec.trim().split(':').collect();
        let [kind, ranges, duration] = parts.as_slice() else {
            return Err(bad(
                "expected KIND:COORD=START..END[,COORD=START..END]:DURATION, \
                 e.g. cycloidal:r_elbow_flex=10..145:10s"
                    .into(),
            ));
        };
        let kind: ProfileKind = kind.parse().map_err(|e| match e {
            MotionError::BadSpec { reason, .. } => bad(reason),
            other => other,
        })?;
        let number = |text: &str, what: &str| -> Result<f64, MotionError> {
            let x: f64 = text
                .trim()
                .parse()
                .map_err(|_| bad(format!("{what} '{}' is not a number", text.trim())))?;
            if x.is_finite() {
                Ok(x)
            } else {
                Err(bad(format!("{what} '{}' is not finite", text.trim())))
            }
        };
        let mut coordinates = Vec::new();
        for item in ranges.split(',') {
            let Some((name, range)) = item.split_once('=') else {
                return Err(bad(format!("'{item}' is not COORD=START..END")));
            };
            let Some((start, end)) = range.split_once("..") else {
                return Err(bad(format!("range '{range}' is not START..END")));
            };
            let name = name.trim();
            if name.is_empty() {
                return Err(bad("a coordinate name is empty".into()));
            }
            coordinates.push(CoordinateRange {
                name: name.to_string(),
                start: number(start, "start")?,
                end: number(end, "end")?,
            });
        }
        let duration = duration.trim();
        let (value, scale) = if let Some(ms) = duration.strip_suffix("ms") {
            (ms, 1e-3)
        } else {
            (duration.strip_suffix('s').unwrap_or(duration), 1.0)
        };
        let duration = number(value, "duration")? * scale;
        if duration <= 0.0 {
            return Err(bad(format!("duration {duration} s must be positive")));
        }
        Ok(TrajectorySpec {
            kind,
            coordinates,
            duration,
        })
    }
}

impl fmt::Display for TrajectorySpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:", self.kind)?;
        for (i, c) in self.coordinates.iter().enumerate() {
            let sep = if i == 0 { "" } else { "," };
            write!(f, "{sep}{}={}..{}", c.name, c.start, c.end)?;
        }
        write!(f, ":{}s", self.duration)
    }
}
