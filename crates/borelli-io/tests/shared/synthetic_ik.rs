//! Synthetic marker trials of OpenSim's Hamner full-body model (`hamner/`) in poses far from its
//! default pose: arms raised and turned, elbows at 60–120°, forearms pronated, trunk, hip and knee
//! motion, each coordinate swaying smoothly about its own centre. The markers are the model's own
//! markers carried through forward kinematics along that motion, optionally perturbed by seeded
//! Gaussian noise, so that the pose each frame was made from is known: its weighted marker error
//! bounds the best fit's from above (zero without noise).
//!
//! Shared by `tests/opensim_ik_bounds.rs` and `examples/ik_bounds_trials.rs` (which writes the
//! trials for `bench/opensim_ik_bounds.sh` to run through OpenSim).

use borelli_core::kinematics::forward_kinematics;
use borelli_core::model::{Data, Model, PointKind};
use borelli_core::spatial::Vec3;
use borelli_io::opensim::{IkMarkerTask, LengthUnit, MarkerTable, Table};
use borelli_io::LoadedModel;

/// One coordinate's motion: `centre + amplitude · sin(2π · cycles · t + phase)`, in degrees for
/// rotational coordinates and metres for translations (`drift` m/s or °/s added linearly).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sway {
    /// The coordinate's name in the model.
    pub coordinate: &'static str,
    /// Value at the centre of the sway, ° or m.
    pub centre: f64,
    /// Half the peak-to-peak sway, ° or m.
    pub amplitude: f64,
    /// Cycles per second, Hz.
    pub cycles: f64,
    /// Phase at t = 0, rad.
    pub phase: f64,
    /// A steady rate added to the sway, °/s or m/s (walking forward).
    pub drift: f64,
}

impl Sway {
    const fn new(coordinate: &'static str, centre: f64, amplitude: f64, cycles: f64) -> Sway {
        Sway {
            coordinate,
            centre,
            amplitude,
            cycles,
            phase: 0.0,
            drift: 0.0,
        }
    }

    const fn phase(mut self, phase: f64) -> Sway {
        self.phase = phase;
        self
    }

    const fn drift(mut self, drift: f64) -> Sway {
        self.drift = drift;
        self
    }

    fn at(&self, t: f64) -> f64 {
        self.centre
            + self.amplitude * (std::f64::consts::TAU * self.cycles * t + self.phase).sin()
            + self.drift * t
    }
}

/// A trial: its markers and the configuration each frame was made from.
#[derive(Debug, Clone)]
pub struct SyntheticTrial {
    /// A short name, used for file names.
    pub name: String,
    /// Every marker of the model, frame after frame, in metres (written in millimetres).
    pub markers: MarkerTable,
    /// The generating configuration of every frame (len `model.nq()`), rad or m.
    pub poses: Vec<Vec<f64>>,
}

impl SyntheticTrial {
    /// The generating motion as OpenSim's IK writes a motion: every coordinate, rotations in
    /// degrees.
    pub fn motion(&self, model: &LoadedModel) -> Table {
        let m = &model.model;
        let labels = m.coordinates().iter().map(|c| c.name.clone()).collect();
        let columns = m
            .coordinates()
            .iter()
            .map(|c| {
                let qi = c
                    .q_index
                    .expect("every Hamner coordinate is a configuration entry");
                self.poses.iter().map(|q| q[qi]).collect()
            })
            .collect();
        let mut table = Table::new(
            "Coordinates",
            labels,
            self.markers.times().to_vec(),
            columns,
            false,
        )
        .expect("the model's coordinate names are column labels");
        table.to_degrees(|label| model.is_rotational(label));
        table
    }
}

/// Marker noise of the noisy trials: the standard deviation of each axis, m.
pub const NOISE_M: f64 = 0.003;

/// Random designs whose first frame a bounded solve from the default pose used to leave on range
/// bounds (shoulder rotation at ±90°, elbow at 0°, forearm rotation at a limit, or hips and trunk
/// at their limits), with a total squared marker error up to 0.05 m² above the generating pose's.
pub const ONCE_STUCK: [usize; 5] = [10, 23, 30, 40, 45];

/// The trials `frames` frames long at 60 Hz (60: one second), with markers perturbed by
/// [`NOISE_M`] when `noisy`: three chosen poses (arms raised to the front and side, a shoulder
/// turned close to its −90° limit, forearms pronated near their limit, elbows bent 60–120°, a
/// crouch) and the `random` designs of those numbers, whose centres are drawn from wide bands of
/// each coordinate's range (`random_<k>`, the same trial for the same k).
pub fn hamner_trials(
    model: &LoadedModel,
    frames: usize,
    random: impl IntoIterator<Item = usize>,
    noisy: bool,
) -> Vec<SyntheticTrial> {
    // (name, motion, noise seed)
    let mut designs: Vec<(String, Vec<Sway>, u64)> = vec![
        ("arms_raised".into(), arms_raised(), 17),
        ("shoulder_turned".into(), shoulder_turned(), 18),
        ("reach_and_crouch".into(), reach_and_crouch(), 19),
    ];
    for k in random {
        let k = k as u64;
        designs.push((
            format!("random_{k}"),
            random_design(0x9e37_79b9 + k),
            20 + k,
        ));
    }
    designs
        .into_iter()
        .map(|(name, sways, seed)| {
            let (name, noise) = if noisy {
                (format!("{name}_noisy"), NOISE_M)
            } else {
                (name, 0.0)
            };
            synthetic_trial(model, &name, &sways, frames, 60.0, noise, seed)
        })
        .collect()
}

/// The trial [`hamner_trials`] names `name` (`arms_raised`, `random_4_noisy`, …), `frames` frames
/// long; `None` for a name it does not make.
pub fn hamner_trial(model: &LoadedModel, name: &str, frames: usize) -> Option<SyntheticTrial> {
    let (base, noisy) = match name.strip_suffix("_noisy") {
        Some(base) => (base, true),
        None => (name, false),
    };
    let random: Vec<usize> = base
        .strip_prefix("random_")
        .and_then(|k| k.parse().ok())
        .into_iter()
        .collect();
    hamner_trials(model, frames, random, noisy)
        .into_iter()
        .find(|t| t.name == name)
}

/// Pelvis standing about 0.95 m up, walking forward slowly, turned to the left.
fn pelvis(turn: f64) -> Vec<Sway> {
    vec![
        Sway::new("pelvis_tilt", -8.0, 4.0, 1.0),
        Sway::new("pelvis_list", 3.0, 3.0, 1.0).phase(1.0),
        Sway::new("pelvis_rotation", turn, 8.0, 0.5),
        Sway::new("pelvis_tx", 0.2, 0.02, 1.0).drift(0.8),
        Sway::new("pelvis_ty", 0.94, 0.015, 2.0),
        Sway::new("pelvis_tz", -0.1, 0.03, 0.5),
    ]
}

fn arms_raised() -> Vec<Sway> {
    let mut s = pelvis(25.0);
    s.extend([
        Sway::new("hip_flexion_r", 30.0, 20.0, 1.0),
        Sway::new("hip_adduction_r", -5.0, 4.0, 1.0),
        Sway::new("hip_rotation_r", 10.0, 5.0, 1.0),
        Sway::new("knee_angle_r", -45.0, 20.0, 1.0).phase(0.5),
        Sway::new("ankle_angle_r", 10.0, 10.0, 1.0),
        Sway::new("hip_flexion_l", -5.0, 15.0, 1.0).phase(3.0),
        Sway::new("hip_adduction_l", -3.0, 3.0, 1.0),
        Sway::new("hip_rotation_l", -8.0, 4.0, 1.0),
        Sway::new("knee_angle_l", -25.0, 15.0, 1.0).phase(3.5),
        Sway::new("ankle_angle_l", -5.0, 8.0, 1.0).phase(3.0),
        Sway::new("lumbar_extension", -15.0, 8.0, 1.0),
        Sway::new("lumbar_bending", 8.0, 5.0, 0.7),
        Sway::new("lumbar_rotation", -15.0, 8.0, 0.7),
        // Right arm raised to the front, turned in, elbow at a right angle, forearm pronated.
        Sway::new("arm_flex_r", 75.0, 10.0, 0.8),
        Sway::new("arm_add_r", -30.0, 10.0, 0.8),
        Sway::new("arm_rot_r", 55.0, 15.0, 0.6),
        Sway::new("elbow_flex_r", 90.0, 25.0, 1.0),
        Sway::new("pro_sup_r", 60.0, 20.0, 1.0),
        // Left arm raised to the side, turned out, elbow bent.
        Sway::new("arm_flex_l", 20.0, 15.0, 0.8).phase(2.0),
        Sway::new("arm_add_l", -80.0, 10.0, 0.8),
        Sway::new("arm_rot_l", -45.0, 20.0, 0.6),
        Sway::new("elbow_flex_l", 110.0, 10.0, 1.0),
        Sway::new("pro_sup_l", 40.0, 25.0, 1.0),
    ]);
    s
}

fn shoulder_turned() -> Vec<Sway> {
    let mut s = pelvis(-30.0);
    s.extend([
        Sway::new("hip_flexion_r", 10.0, 15.0, 1.0),
        Sway::new("knee_angle_r", -20.0, 15.0, 1.0),
        Sway::new("ankle_angle_r", 5.0, 8.0, 1.0),
        Sway::new("hip_flexion_l", 15.0, 15.0, 1.0).phase(3.0),
        Sway::new("knee_angle_l", -30.0, 15.0, 1.0).phase(3.0),
        Sway::new("ankle_angle_l", 0.0, 8.0, 1.0).phase(3.0),
        Sway::new("lumbar_extension", 5.0, 5.0, 1.0),
        Sway::new("lumbar_rotation", 20.0, 10.0, 0.5),
        // Both shoulders turned out close to their −90° limit, elbows at 60° and 120°.
        Sway::new("arm_flex_r", 40.0, 20.0, 0.7),
        Sway::new("arm_add_r", -60.0, 15.0, 0.7),
        Sway::new("arm_rot_r", -75.0, 10.0, 0.5),
        Sway::new("elbow_flex_r", 60.0, 15.0, 1.0),
        Sway::new("pro_sup_r", 80.0, 5.0, 1.0),
        Sway::new("arm_flex_l", -20.0, 15.0, 0.7),
        Sway::new("arm_add_l", -40.0, 15.0, 0.7),
        Sway::new("arm_rot_l", -70.0, 15.0, 0.5).phase(1.0),
        Sway::new("elbow_flex_l", 120.0, 15.0, 1.0),
        Sway::new("pro_sup_l", 20.0, 10.0, 1.0),
    ]);
    s
}

fn reach_and_crouch() -> Vec<Sway> {
    let mut s = pelvis(60.0);
    s[4] = Sway::new("pelvis_ty", 0.78, 0.03, 1.0);
    s.extend([
        Sway::new("hip_flexion_r", 70.0, 15.0, 1.0),
        Sway::new("hip_adduction_r", 8.0, 5.0, 1.0),
        Sway::new("hip_rotation_r", -20.0, 8.0, 1.0),
        Sway::new("knee_angle_r", -90.0, 15.0, 1.0),
        Sway::new("ankle_angle_r", 20.0, 8.0, 1.0),
        Sway::new("hip_flexion_l", 60.0, 15.0, 1.0).phase(2.0),
        Sway::new("hip_adduction_l", -10.0, 5.0, 1.0),
        Sway::new("hip_rotation_l", 15.0, 8.0, 1.0),
        Sway::new("knee_angle_l", -80.0, 15.0, 1.0).phase(2.0),
        Sway::new("ankle_angle_l", 15.0, 8.0, 1.0).phase(2.0),
        Sway::new("lumbar_extension", -30.0, 8.0, 1.0),
        Sway::new("lumbar_bending", -10.0, 5.0, 1.0),
        Sway::new("lumbar_rotation", 25.0, 8.0, 1.0),
        // Reaching up and across with both arms, forearms fully pronated.
        Sway::new("arm_flex_r", 85.0, 3.0, 1.0),
        Sway::new("arm_add_r", 20.0, 15.0, 1.0),
        Sway::new("arm_rot_r", 30.0, 30.0, 1.0),
        Sway::new("elbow_flex_r", 100.0, 20.0, 1.0),
        Sway::new("pro_sup_r", 85.0, 3.0, 1.0),
        Sway::new("arm_flex_l", 80.0, 8.0, 1.0).phase(1.5),
        Sway::new("arm_add_l", -100.0, 10.0, 1.0),
        Sway::new("arm_rot_l", 70.0, 15.0, 1.0),
        Sway::new("elbow_flex_l", 75.0, 15.0, 1.0),
        Sway::new("pro_sup_l", 75.0, 10.0, 1.0),
    ]);
    s
}

/// The coordinates a random design moves, with the band its centre is drawn from (°, m for
/// translations) and its largest amplitude.
const BANDS: [(&str, f64, f64, f64); 26] = [
    ("pelvis_tilt", -20.0, 15.0, 5.0),
    ("pelvis_list", -10.0, 10.0, 5.0),
    ("pelvis_rotation", -70.0, 70.0, 10.0),
    ("pelvis_tx", -1.0, 1.0, 0.05),
    ("pelvis_ty", 0.85, 0.98, 0.02),
    ("pelvis_tz", -0.5, 0.5, 0.05),
    ("hip_flexion_r", -15.0, 70.0, 20.0),
    ("hip_adduction_r", -20.0, 12.0, 6.0),
    ("hip_rotation_r", -30.0, 30.0, 8.0),
    ("knee_angle_r", -95.0, -10.0, 20.0),
    ("ankle_angle_r", -25.0, 25.0, 10.0),
    ("hip_flexion_l", -15.0, 70.0, 20.0),
    ("hip_adduction_l", -20.0, 12.0, 6.0),
    ("hip_rotation_l", -30.0, 30.0, 8.0),
    ("knee_angle_l", -95.0, -10.0, 20.0),
    ("ankle_angle_l", -25.0, 25.0, 10.0),
    ("lumbar_extension", -35.0, 15.0, 8.0),
    ("lumbar_bending", -20.0, 20.0, 6.0),
    ("lumbar_rotation", -30.0, 30.0, 8.0),
    ("arm_flex_r", -30.0, 85.0, 15.0),
    ("arm_add_r", -110.0, 30.0, 15.0),
    ("arm_rot_r", -85.0, 85.0, 20.0),
    ("elbow_flex_r", 60.0, 120.0, 20.0),
    ("pro_sup_r", 15.0, 85.0, 15.0),
    ("arm_flex_l", -30.0, 85.0, 15.0),
    ("arm_add_l", -110.0, 30.0, 15.0),
];

/// The left arm's turn, elbow and forearm (the bands above run out of room in one table).
const LEFT_ARM_BANDS: [(&str, f64, f64, f64); 3] = [
    ("arm_rot_l", -85.0, 85.0, 20.0),
    ("elbow_flex_l", 60.0, 120.0, 20.0),
    ("pro_sup_l", 15.0, 85.0, 15.0),
];

fn random_design(seed: u64) -> Vec<Sway> {
    let mut rng = Rng::new(seed);
    BANDS
        .iter()
        .chain(&LEFT_ARM_BANDS)
        .map(|&(coordinate, low, high, largest)| Sway {
            coordinate,
            centre: low + (high - low) * rng.uniform(),
            amplitude: largest * (0.3 + 0.7 * rng.uniform()),
            cycles: 0.4 + 0.8 * rng.uniform(),
            phase: std::f64::consts::TAU * rng.uniform(),
            drift: if coordinate == "pelvis_tx" { 0.8 } else { 0.0 },
        })
        .collect()
}

/// The trial made by `sways` on `model` (the others at their defaults), `frames` frames at
/// `rate` Hz, each coordinate kept 2° (2 mm) inside its range, every marker of the model placed
/// by forward kinematics and moved by Gaussian noise of standard deviation `noise` m per axis
/// (seeded by `seed`).
pub fn synthetic_trial(
    model: &LoadedModel,
    name: &str,
    sways: &[Sway],
    frames: usize,
    rate: f64,
    noise: f64,
    seed: u64,
) -> SyntheticTrial {
    let m = &model.model;
    let markers: Vec<_> = m
        .points()
        .iter()
        .filter(|p| p.kind == PointKind::Marker)
        .collect();
    let mut data = Data::new(m);
    let mut rng = Rng::new(seed);
    let mut poses = Vec::with_capacity(frames);
    let mut positions = Vec::with_capacity(frames * markers.len());
    let times: Vec<f64> = (0..frames).map(|f| f as f64 / rate).collect();
    for &t in &times {
        let mut q = m.default_configuration();
        for sway in sways {
            let id = m
                .coordinate_id(sway.coordinate)
                .unwrap_or_else(|| panic!("model '{}' has no {}", m.name(), sway.coordinate));
            let c = m.coordinate(id);
            let rotational = model.is_rotational(&c.name);
            let (value, margin) = if rotational {
                (sway.at(t).to_radians(), 2f64.to_radians())
            } else {
                (sway.at(t), 0.002)
            };
            let qi = c
                .q_index
                .expect("a Hamner coordinate is a configuration entry");
            q[qi] = value.clamp(c.range[0] + margin, c.range[1] - margin);
        }
        m.enforce_couplers(&mut q);
        forward_kinematics(m, &mut data, &q).expect("a finite configuration");
        for p in &markers {
            let exact = data.body_pose(p.body).transform_point(&p.location);
            let offset = if noise > 0.0 {
                Vec3::new(rng.normal(), rng.normal(), rng.normal()) * noise
            } else {
                Vec3::zeros()
            };
            positions.push(Some(exact + offset));
        }
        poses.push(q);
    }
    let markers = MarkerTable::new(
        rate,
        LengthUnit::Millimetres,
        markers.iter().map(|p| p.name.clone()).collect(),
        (1..=frames as u64).collect(),
        times,
        positions,
    )
    .expect("distinct marker names and increasing times");
    SyntheticTrial {
        name: name.to_string(),
        markers,
        poses,
    }
}

/// OpenSim's IK objective's marker part at `q` for frame `frame` of `markers`:
/// `Σᵢ wᵢ‖xᵢᵉˣᵖ − xᵢ(q)‖² / Σᵢ wᵢ` over the markers of `tasks` that apply, are in the model and
/// are present in that frame (m²).
pub fn weighted_squared_error(
    model: &Model,
    data: &mut Data,
    markers: &MarkerTable,
    tasks: &[IkMarkerTask],
    frame: usize,
    q: &[f64],
) -> f64 {
    forward_kinematics(model, data, q).expect("a finite configuration");
    let (mut sum, mut weights) = (0.0, 0.0);
    for task in tasks.iter().filter(|t| t.apply) {
        let (Some(column), Some(point)) =
            (markers.marker_index(&task.name), model.point_id(&task.name))
        else {
            continue;
        };
        let Some(measured) = markers.position(frame, column) else {
            continue;
        };
        let p = model.point(point);
        let reached = data.body_pose(p.body).transform_point(&p.location);
        sum += task.weight * (measured - reached).norm_squared();
        weights += task.weight;
    }
    if weights > 0.0 {
        sum / weights
    } else {
        0.0
    }
}

/// The configuration (len `model.nq()`) of `coordinates` given in the model's coordinate order, as
/// [`borelli_io::opensim::IkTrial::coordinates`] gives a frame.
pub fn configuration(model: &Model, coordinates: &[f64]) -> Vec<f64> {
    let mut q = model.default_configuration();
    for (c, &value) in model.coordinates().iter().zip(coordinates) {
        if let Some(qi) = c.q_index {
            q[qi] = value;
        }
    }
    q
}

/// xorshift64* with Box–Muller normals: reproducible without a dependency.
struct Rng(u64);

impl Rng {
    fn new(seed: u64) -> Rng {
        Rng(seed.wrapping_mul(0x2545_f491_4f6c_dd1d) | 1)
    }

    /// Uniform in [0, 1).
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }

    fn normal(&mut self) -> f64 {
        let u = 1.0 - self.uniform();
        let v = self.uniform();
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}
