//! Every muscle curve of NotesBook chapter 3, sampled: Hill's force–velocity curve with its power,
//! fibre force–length, tendon force–strain, tendon force against pennation and fibre force
//! against cross-sectional area, the activation step response, the twitch and its summation,
//! tetanus against stimulation frequency, motor-unit recruitment — for a generic muscle — and the
//! moment–angle curve of a model's muscle, with the physiology the model gives it.
//!
//! The generic muscle: F₀ = 900 N (the book's 10 cm² at 90 N/cm²), optimal fibre length 0.10 m,
//! tendon slack length 0.20 m, no pennation, v_max = 10 l_M0/s (so v₀ = 1 m/s), Hill curvature
//! a/F₀ = 0.25 (Thelen 2003) and eccentric plateau 1.8 F₀.

use std::f64::consts::E;

use borelli_core::kinematics::{forward_kinematics, moment_arms};
use borelli_core::model::{CoordinateId, Data, Model, MuscleId};
use borelli_core::muscle::pennation::tendon_force_from_fibre_force;
use borelli_core::muscle::{
    fibre_force_from_pcsa, sample_muscle_moment, simulate_activation, ActivationDynamics,
    ActivationSettings, CurveSet, Excitation, HillMuscle, HillTypeMuscle, MotorUnitPool,
    MotorUnitPoolSettings, MuscleTendonParameters, StimulusTrain, TendonModel, Thelen2003Curves,
    Twitch, FUSION_RIPPLE,
};
use borelli_core::notesbook::{NOTESBOOK_PCSA, NOTESBOOK_SUSTAINED_RATE};
use borelli_core::statics::ContractionType;
use serde::{Serialize, Serializer};

use super::coordinates::{find_coordinate, name_list, q_index};
use super::muscle_analysis::{curve_set_key, tendon_name, CoordinateSeries};
use super::ToolError;

/// The generic muscle's optimal fibre length, m: the longest fibre the book gives (10–100 mm).
const GENERIC_OPTIMAL_FIBRE_LENGTH: f64 = 0.10;
/// The generic muscle's tendon slack length, m: twice its fibre.
const GENERIC_TENDON_SLACK_LENGTH: f64 = 0.20;
/// Maximum contraction velocity, optimal fibre lengths per second (Thelen 2003, OpenSim).
const GENERIC_MAX_CONTRACTION_VELOCITY: f64 = 10.0;
/// The excitation pulse of the step response: on at 50 ms, off at 300 ms, over 0.5 s.
const PULSE_ON: f64 = 0.05;
const PULSE_OFF: f64 = 0.30;
const RESPONSE_DURATION: f64 = 0.5;
/// The unfused train of the twitch plot, Hz: below the slow unit's `1/T`.
const UNFUSED_RATE: f64 = 8.0;
const TWITCH_DURATION: f64 = 0.6;
/// Samples of the moment–angle curve.
const MOMENT_ANGLE_SAMPLES: usize = 291;

/// What to sample beside the generic muscle's curves.
#[derive(Debug, Clone, PartialEq)]
pub struct CurvesRequest {
    /// The published curve sets drawn, side by side.
    pub curve_sets: Vec<CurveSet>,
    /// The tendon of the moment–angle curve.
    pub tendon: TendonModel,
    /// The muscle of the moment–angle curve (it needs physiology).
    pub muscle: String,
    /// The coordinate it sweeps; `None`: the free coordinate about which the muscle has the
    /// largest moment arm at mid-range.
    pub coordinate: Option<String>,
}

fn keys<S: Serializer>(sets: &[CurveSet], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(sets.iter().map(curve_set_key))
}

fn key<S: Serializer>(set: &CurveSet, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(&curve_set_key(set))
}

/// One curve set's values along a curve's samples.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SetValues {
    /// The curve set.
    #[serde(serialize_with = "key")]
    pub curves: CurveSet,
    /// One value per sample.
    pub values: Vec<f64>,
}

/// The generic muscle the curves are drawn for.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GenericMuscle {
    /// F₀, N.
    #[serde(rename = "max_isometric_force_n")]
    pub max_isometric_force: f64,
    /// l_M0, m.
    #[serde(rename = "optimal_fibre_length_m")]
    pub optimal_fibre_length: f64,
    /// l_s, m.
    #[serde(rename = "tendon_slack_length_m")]
    pub tendon_slack_length: f64,
    /// α₀, rad (serialized in degrees).
    #[serde(
        rename = "pennation_at_optimum_deg",
        serialize_with = "super::units::degrees"
    )]
    pub pennation_at_optimum: f64,
    /// v_max, optimal fibre lengths per second.
    #[serde(rename = "max_contraction_velocity_per_s")]
    pub max_contraction_velocity: f64,
    /// v₀ = v_max l_M0, m/s.
    #[serde(rename = "max_shortening_velocity_m_per_s")]
    pub max_shortening_velocity: f64,
    /// Hill's a/F₀.
    pub hill_curvature: f64,
    /// Eccentric plateau, F/F₀.
    pub lengthening_plateau: f64,
}

/// Hill's force–velocity curve (Hill 1938; eccentric branch Thelen 2003), its power and the
/// curve sets' force–velocity multipliers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ForceVelocity {
    /// Shortening velocity, m/s (negative: lengthening), −v₀ to v₀.
    #[serde(rename = "shortening_velocity_m_per_s")]
    pub shortening_velocity: Vec<f64>,
    /// Hill's force, N.
    #[serde(rename = "force_n")]
    pub force: Vec<f64>,
    /// F v, W.
    #[serde(rename = "power_w")]
    pub power: Vec<f64>,
    /// Each set's f_V at −v/v₀ (its normalized lengthening velocity).
    pub multipliers: Vec<SetValues>,
    /// Shortening velocity of maximum power, m/s.
    #[serde(rename = "maximum_power_velocity_m_per_s")]
    pub maximum_power_velocity: f64,
    /// Force there, N.
    #[serde(rename = "maximum_power_force_n")]
    pub maximum_power_force: f64,
    /// The maximum power, W.
    #[serde(rename = "maximum_power_w")]
    pub maximum_power: f64,
}

/// Active and passive fibre force–length, normalized.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ForceLength {
    /// l_M/l_M0, 0.3 to 1.8.
    pub normalized_fibre_length: Vec<f64>,
    /// Active f_L per set.
    pub active: Vec<SetValues>,
    /// Passive f_PE per set.
    pub passive: Vec<SetValues>,
}

/// Tendon force–strain, normalized by F₀.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TendonForceStrain {
    /// ε = (l − l_s)/l_s, 0 to 8 %.
    pub strain: Vec<f64>,
    /// f_T per set.
    pub force: Vec<SetValues>,
    /// Per set, the strain at which the tendon carries F₀ (`None` beyond 50 %).
    pub strain_at_max_isometric_force: Vec<Option<f64>>,
}

/// A specific tension the NotesBook prints for a contraction type.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpecificTension {
    /// `maximal`, `eccentric`, `isometric`, `concentric`.
    pub contraction: &'static str,
    /// σ, N/m².
    #[serde(rename = "stress_n_per_m2")]
    pub stress: f64,
}

/// Tendon force F_t = σ A cos α of the book's 10 cm² against pennation, per specific tension.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TendonForcePennation {
    /// α, rad (serialized in degrees), 0° to 90°.
    #[serde(
        rename = "pennation_deg",
        serialize_with = "super::units::degrees_list"
    )]
    pub pennation: Vec<f64>,
    /// Per specific tension, N per sample.
    #[serde(rename = "tendon_force_n")]
    pub tendon_force: Vec<Vec<f64>>,
}

/// Fibre force F_f = σ A against cross-sectional area, per specific tension.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ForceCrossSection {
    /// A, m², 0 to 20 cm².
    #[serde(rename = "area_m2")]
    pub area: Vec<f64>,
    /// Per specific tension, N per sample.
    #[serde(rename = "fibre_force_n")]
    pub fibre_force: Vec<Vec<f64>>,
}

/// One set's activation dynamics' response to the excitation pulse.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ActivationRun {
    /// The curve set whose activation dynamics these are.
    #[serde(serialize_with = "key")]
    pub curves: CurveSet,
    /// a(t), per sample.
    pub activation: Vec<f64>,
    /// τ_act, s.
    #[serde(rename = "activation_time_constant_s")]
    pub activation_time_constant: f64,
    /// τ_deact, s.
    #[serde(rename = "deactivation_time_constant_s")]
    pub deactivation_time_constant: f64,
    /// From the pulse's start to 1 − 1/e of full activation, s.
    #[serde(rename = "rise_time_s")]
    pub rise_time: Option<f64>,
    /// From the pulse's end to 1/e of the activation then, s.
    #[serde(rename = "fall_time_s")]
    pub fall_time: Option<f64>,
}

/// The activation step response to an excitation pulse.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ActivationResponse {
    /// s.
    #[serde(rename = "time_s")]
    pub time: Vec<f64>,
    /// u(t).
    pub excitation: Vec<f64>,
    /// Pulse on and off, s.
    #[serde(rename = "pulse_s")]
    pub pulse: [f64; 2],
    /// One per curve set.
    pub runs: Vec<ActivationRun>,
}

/// A slow and a fast twitch, and the slow unit's summation in two stimulus trains
/// (Fuglevand et al. 1993), force normalized by the twitch peak P.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Twitches {
    /// s after the first stimulus.
    #[serde(rename = "time_s")]
    pub time: Vec<f64>,
    /// Slow twitch, F/P.
    pub slow: Vec<f64>,
    /// Fast twitch, F/P.
    pub fast: Vec<f64>,
    /// The slow unit in the unfused train, F/P.
    pub slow_unfused_train: Vec<f64>,
    /// The slow unit in the sustained train, F/P.
    pub slow_sustained_train: Vec<f64>,
    /// The trains' rates, Hz: unfused, sustained.
    #[serde(rename = "train_rates_hz")]
    pub train_rates: [f64; 2],
    /// Contraction times T of the slow and fast units, s.
    #[serde(rename = "contraction_times_s")]
    pub contraction_times: [f64; 2],
    /// Peak forces of the slow and fast twitches, F/P.
    pub peaks: [f64; 2],
}

/// One motor unit's steady force against stimulation rate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TetanusUnit {
    /// `slow` or `fast`.
    pub name: &'static str,
    /// T, s.
    #[serde(rename = "contraction_time_s")]
    pub contraction_time: f64,
    /// Mean, peak and trough force, F/P, and ripple, per rate.
    pub mean: Vec<f64>,
    /// Largest force per rate.
    pub peak: Vec<f64>,
    /// Smallest force per rate.
    pub trough: Vec<f64>,
    /// (peak − trough)/mean per rate.
    pub ripple: Vec<f64>,
    /// The rate at which the ripple falls to [`FUSION_RIPPLE`], Hz.
    #[serde(rename = "fusion_frequency_hz")]
    pub fusion_frequency: f64,
    /// The mean force there, F/P.
    pub mean_at_fusion: f64,
}

/// Tetanus: steady force against stimulation frequency.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Tetanus {
    /// Hz, 1 to 100.
    #[serde(rename = "rate_hz")]
    pub rate: Vec<f64>,
    /// The ripple that counts as fused.
    pub fusion_ripple: f64,
    /// Slow and fast units.
    pub units: Vec<TetanusUnit>,
}

/// A Fuglevand motor-unit pool recruited smallest first.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Recruitment {
    /// u, 0 to 1.
    pub excitation: Vec<f64>,
    /// Units recruited per excitation.
    pub recruited_units: Vec<usize>,
    /// Pool force per excitation, in the pool's units.
    pub force: Vec<f64>,
    /// Units in the pool.
    pub unit_count: usize,
    /// The pool's force at u = 1.
    pub force_at_full_excitation: f64,
    /// The excitation that recruits the last unit.
    pub full_recruitment_excitation: f64,
}

/// One curve set's isometric moment–angle curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MomentAngleRun {
    /// The curve set.
    #[serde(serialize_with = "key")]
    pub curves: CurveSet,
    /// Tendon force at full activation, N.
    #[serde(rename = "tendon_force_n")]
    pub tendon_force: Vec<f64>,
    /// r F, N·m (N about a translational coordinate).
    pub moment: Vec<f64>,
}

/// A model muscle's isometric moment–angle curve at full activation, its coordinate swept over
/// its range, the others at their defaults.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MomentAngle {
    /// The model's name.
    pub model: String,
    /// The muscle.
    pub muscle: String,
    /// The coordinate swept and its values, rad or m (serialized in degrees or metres).
    pub coordinate: CoordinateSeries,
    /// `rigid` or `compliant`.
    pub tendon: &'static str,
    /// Muscle–tendon length, m.
    #[serde(rename = "muscle_tendon_length_m")]
    pub muscle_tendon_length: Vec<f64>,
    /// −∂L/∂q, m.
    #[serde(rename = "moment_arm_m")]
    pub moment_arm: Vec<f64>,
    /// One per curve set.
    pub runs: Vec<MomentAngleRun>,
}

/// Every curve, sampled.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MuscleCurves {
    /// The curve sets drawn.
    #[serde(serialize_with = "keys")]
    pub curve_sets: Vec<CurveSet>,
    /// The generic muscle.
    pub generic_muscle: GenericMuscle,
    /// Hill's curve and power.
    pub force_velocity: ForceVelocity,
    /// Fibre force–length.
    pub force_length: ForceLength,
    /// Tendon force–strain.
    pub tendon: TendonForceStrain,
    /// The specific tensions of the pennation and cross-section curves, in the book's order.
    pub specific_tensions: Vec<SpecificTension>,
    /// Tendon force against pennation.
    pub pennation: TendonForcePennation,
    /// Fibre force against cross-sectional area.
    pub cross_section: ForceCrossSection,
    /// Activation step response.
    pub activation: ActivationResponse,
    /// Twitches and summation.
    pub twitch: Twitches,
    /// Steady force against rate.
    pub tetanus: Tetanus,
    /// Motor-unit recruitment.
    pub recruitment: Recruitment,
    /// The model muscle's moment–angle curve.
    pub moment_angle: MomentAngle,
}

/// `n` evenly spaced values from `lo` to `hi`, both included (n ≥ 2).
fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}

fn invalid(e: impl std::fmt::Display) -> ToolError {
    ToolError::Invalid(e.to_string())
}

/// The activation dynamics published with a curve set, with OpenSim's time constants: Thelen 2003
/// (τ_act 15 ms, τ_deact 50 ms) or De Groote 2016 (15 ms, 60 ms, tanh steepness 10).
pub fn activation_dynamics(set: &CurveSet) -> ActivationDynamics {
    match set {
        CurveSet::Thelen2003(_) => ActivationDynamics::thelen_2003_default(),
        CurveSet::DeGroote2016(_) => ActivationDynamics::de_groote_2016_default(),
    }
}

/// Samples every curve for `request`, the moment–angle curve on `model` (checked first, so that
/// a misspelt muscle or coordinate fails before anything is sampled).
pub fn sample_muscle_curves(
    model: &Model,
    request: &CurvesRequest,
) -> Result<MuscleCurves, ToolError> {
    if request.curve_sets.is_empty() {
        return Err(ToolError::Invalid("no curve set to draw".into()));
    }
    let moment_angle = moment_angle(model, request)?;
    let sets = &request.curve_sets;
    let [f0, _] =
        fibre_force_from_pcsa(NOTESBOOK_PCSA, ContractionType::Maximal).map_err(invalid)?;
    let p = MuscleTendonParameters {
        max_isometric_force: f0,
        optimal_fibre_length: GENERIC_OPTIMAL_FIBRE_LENGTH,
        tendon_slack_length: GENERIC_TENDON_SLACK_LENGTH,
        pennation_at_optimum: 0.0,
        max_contraction_velocity: GENERIC_MAX_CONTRACTION_VELOCITY,
    };
    p.validate().map_err(invalid)?;
    let hill = HillMuscle::from_normalized(
        p.max_isometric_force,
        p.max_fibre_velocity(),
        Thelen2003Curves::default().force_velocity_curvature,
    )
    .map_err(invalid)?;
    let specific_tensions = specific_tensions();
    Ok(MuscleCurves {
        curve_sets: sets.clone(),
        generic_muscle: GenericMuscle {
            max_isometric_force: p.max_isometric_force,
            optimal_fibre_length: p.optimal_fibre_length,
            tendon_slack_length: p.tendon_slack_length,
            pennation_at_optimum: p.pennation_at_optimum,
            max_contraction_velocity: p.max_contraction_velocity,
            max_shortening_velocity: hill.max_shortening_velocity(),
            hill_curvature: hill.curvature(),
            lengthening_plateau: hill.lengthening_plateau(),
        },
        force_velocity: force_velocity(&hill, sets),
        force_length: force_length(sets),
        tendon: tendon(sets),
        pennation: pennation(&specific_tensions),
        cross_section: cross_section(&specific_tensions),
        specific_tensions,
        activation: activation(sets)?,
        twitch: twitch()?,
        tetanus: tetanus()?,
        recruitment: recruitment()?,
        moment_angle,
    })
}

fn per_set(sets: &[CurveSet], x: &[f64], f: impl Fn(&CurveSet, f64) -> f64) -> Vec<SetValues> {
    sets.iter()
        .map(|set| SetValues {
            curves: *set,
            values: x.iter().map(|&x| f(set, x)).collect(),
        })
        .collect()
}

fn force_velocity(hill: &HillMuscle, sets: &[CurveSet]) -> ForceVelocity {
    let v0 = hill.max_shortening_velocity();
    let velocities = linspace(-v0, v0, 201);
    let best = hill.maximum_power();
    ForceVelocity {
        force: velocities
            .iter()
            .map(|&v| hill.force_at_velocity(v))
            .collect(),
        power: velocities
            .iter()
            .map(|&v| hill.power_at_velocity(v))
            .collect(),
        multipliers: per_set(sets, &velocities, |s, v| s.force_velocity(-v / v0)),
        shortening_velocity: velocities,
        maximum_power_velocity: best.shortening_velocity,
        maximum_power_force: best.force,
        maximum_power: best.power,
    }
}

fn force_length(sets: &[CurveSet]) -> ForceLength {
    let lengths = linspace(0.3, 1.8, 151);
    ForceLength {
        active: per_set(sets, &lengths, |s, l| s.active_force_length(l)),
        passive: per_set(sets, &lengths, |s, l| s.passive_force_length(l)),
        normalized_fibre_length: lengths,
    }
}

/// The strain at which a set's tendon carries F₀, by bisection (the curve rises monotonically);
/// `None` if it does not reach F₀ by 50 % strain.
fn strain_at_max_isometric_force(set: &CurveSet) -> Option<f64> {
    let (mut lo, mut hi) = (0.0, 0.5);
    if set.tendon_force_strain(hi) < 1.0 {
        return None;
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if set.tendon_force_strain(mid) < 1.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

fn tendon(sets: &[CurveSet]) -> TendonForceStrain {
    let strains = linspace(0.0, 0.08, 161);
    TendonForceStrain {
        force: per_set(sets, &strains, |s, e| s.tendon_force_strain(e)),
        strain_at_max_isometric_force: sets.iter().map(strain_at_max_isometric_force).collect(),
        strain: strains,
    }
}

/// The NotesBook's contraction types, in its order, each with its specific tension range.
const CONTRACTIONS: [ContractionType; 4] = [
    ContractionType::Maximal,
    ContractionType::Eccentric,
    ContractionType::Isometric,
    ContractionType::Concentric,
];

/// Every printed specific tension: both ends of a range, one value where it is one.
fn specific_tensions() -> Vec<SpecificTension> {
    let mut out = Vec::new();
    for c in CONTRACTIONS {
        let [lo, hi] = c.specific_tension();
        out.push(SpecificTension {
            contraction: c.name(),
            stress: lo,
        });
        if hi != lo {
            out.push(SpecificTension {
                contraction: c.name(),
                stress: hi,
            });
        }
    }
    out
}

fn pennation(tensions: &[SpecificTension]) -> TendonForcePennation {
    let angles: Vec<f64> = linspace(0.0, 90.0, 91)
        .into_iter()
        .map(f64::to_radians)
        .collect();
    TendonForcePennation {
        tendon_force: tensions
            .iter()
            .map(|t| {
                angles
                    .iter()
                    .map(|&a| tendon_force_from_fibre_force(t.stress * NOTESBOOK_PCSA, a))
                    .collect()
            })
            .collect(),
        pennation: angles,
    }
}

fn cross_section(tensions: &[SpecificTension]) -> ForceCrossSection {
    let areas: Vec<f64> = linspace(0.0, 20.0, 41)
        .into_iter()
        .map(|a| a * 1e-4)
        .collect();
    ForceCrossSection {
        fibre_force: tensions
            .iter()
            .map(|t| areas.iter().map(|&a| t.stress * a).collect())
            .collect(),
        area: areas,
    }
}

/// When `samples` (time, value) first cross `target` at or after `from` (rising or falling), by
/// linear interpolation between samples.
fn crossing(time: &[f64], values: &[f64], from: f64, target: f64, rising: bool) -> Option<f64> {
    let beyond = |v: f64| if rising { v >= target } else { v <= target };
    (1..time.len()).find_map(|i| {
        let (t0, v0, t1, v1) = (time[i - 1], values[i - 1], time[i], values[i]);
        (t1 >= from && !beyond(v0) && beyond(v1))
            .then(|| t0 + (t1 - t0) * (target - v0) / (v1 - v0))
    })
}

fn activation(sets: &[CurveSet]) -> Result<ActivationResponse, ToolError> {
    let pulse = Excitation::pulse(PULSE_ON, PULSE_OFF, 1.0).map_err(invalid)?;
    let settings = ActivationSettings {
        step: 5e-4,
        duration: RESPONSE_DURATION,
        ..ActivationSettings::default()
    };
    let mut time = Vec::new();
    let mut excitation = Vec::new();
    let mut runs = Vec::new();
    for set in sets {
        let dynamics = activation_dynamics(set);
        let samples =
            simulate_activation(&dynamics, |t| pulse.value_at(t), &settings).map_err(invalid)?;
        if time.is_empty() {
            time = samples.iter().map(|s| s.time).collect();
            excitation = samples.iter().map(|s| s.excitation).collect();
        }
        let activation: Vec<f64> = samples.iter().map(|s| s.activation).collect();
        let rise = crossing(&time, &activation, PULSE_ON, 1.0 - 1.0 / E, true);
        let at_offset = time
            .iter()
            .position(|&t| t >= PULSE_OFF)
            .map_or(f64::NAN, |i| activation[i]);
        let fall = crossing(&time, &activation, PULSE_OFF, at_offset / E, false);
        runs.push(ActivationRun {
            curves: *set,
            activation_time_constant: dynamics.activation_time_constant(),
            deactivation_time_constant: dynamics.deactivation_time_constant(),
            rise_time: rise.map(|t| t - PULSE_ON),
            fall_time: fall.map(|t| t - PULSE_OFF),
            activation,
        });
    }
    Ok(ActivationResponse {
        time,
        excitation,
        pulse: [PULSE_ON, PULSE_OFF],
        runs,
    })
}

fn twitch() -> Result<Twitches, ToolError> {
    let slow = Twitch::slow(1.0).map_err(invalid)?;
    let fast = Twitch::fast(1.0).map_err(invalid)?;
    let single = StimulusTrain::from_times(vec![0.0]).map_err(invalid)?;
    let step = 1e-3;
    let sample = |unit: &Twitch, train: &StimulusTrain| {
        unit.sample_train(train, step, TWITCH_DURATION)
            .map_err(invalid)
    };
    let slow_single = sample(&slow, &single)?;
    let forces = |s: &[borelli_core::muscle::ForceSample]| s.iter().map(|s| s.force).collect();
    let unfused = StimulusTrain::regular(UNFUSED_RATE, TWITCH_DURATION).map_err(invalid)?;
    let sustained =
        StimulusTrain::regular(NOTESBOOK_SUSTAINED_RATE, TWITCH_DURATION).map_err(invalid)?;
    Ok(Twitches {
        time: slow_single.iter().map(|s| s.time).collect(),
        slow: forces(&slow_single),
        fast: forces(&sample(&fast, &single)?),
        slow_unfused_train: forces(&sample(&slow, &unfused)?),
        slow_sustained_train: forces(&sample(&slow, &sustained)?),
        train_rates: [UNFUSED_RATE, NOTESBOOK_SUSTAINED_RATE],
        contraction_times: [slow.contraction_time(), fast.contraction_time()],
        peaks: [slow.peak_force(), fast.peak_force()],
    })
}

fn tetanus() -> Result<Tetanus, ToolError> {
    let rates = linspace(1.0, 100.0, 199);
    let mut units = Vec::new();
    for (name, unit) in [
        ("slow", Twitch::slow(1.0).map_err(invalid)?),
        ("fast", Twitch::fast(1.0).map_err(invalid)?),
    ] {
        let steady = unit.force_frequency(&rates).map_err(invalid)?;
        let fusion = unit.fusion_frequency(FUSION_RIPPLE).map_err(invalid)?;
        units.push(TetanusUnit {
            name,
            contraction_time: unit.contraction_time(),
            mean: steady.iter().map(|s| s.mean).collect(),
            peak: steady.iter().map(|s| s.peak).collect(),
            trough: steady.iter().map(|s| s.trough).collect(),
            ripple: steady.iter().map(|s| s.ripple).collect(),
            fusion_frequency: fusion,
            mean_at_fusion: unit.steady_state(fusion).map_err(invalid)?.mean,
        });
    }
    Ok(Tetanus {
        rate: rates,
        fusion_ripple: FUSION_RIPPLE,
        units,
    })
}

fn recruitment() -> Result<Recruitment, ToolError> {
    let pool = MotorUnitPool::new(&MotorUnitPoolSettings::default()).map_err(invalid)?;
    let excitations = linspace(0.0, 1.0, 201);
    Ok(Recruitment {
        recruited_units: excitations
            .iter()
            .map(|&u| pool.recruited_units(u))
            .collect(),
        force: excitations.iter().map(|&u| pool.force(u)).collect(),
        excitation: excitations,
        unit_count: pool.units().len(),
        force_at_full_excitation: pool.force(1.0),
        full_recruitment_excitation: pool
            .units()
            .iter()
            .map(|u| u.recruitment_threshold)
            .fold(0.0, f64::max),
    })
}

/// The free coordinate (unlocked, a configuration entry, finite range) about which `muscle` has the
/// largest moment arm with that coordinate at mid-range and the others at their defaults.
fn default_coordinate(model: &Model, muscle: MuscleId) -> Result<CoordinateId, ToolError> {
    let mut data = Data::new(model);
    let mut arms = vec![0.0; model.nv()];
    let mut best: Option<(f64, CoordinateId)> = None;
    for (i, c) in model.coordinates().iter().enumerate() {
        let Some(k) = c.q_index else { continue };
        if c.locked || !(c.range[0].is_finite() && c.range[1].is_finite()) {
            continue;
        }
        let mut q = model.default_configuration();
        q[k] = 0.5 * (c.range[0] + c.range[1]);
        forward_kinematics(model, &mut data, &q).map_err(invalid)?;
        moment_arms(model, &mut data, muscle, &mut arms).map_err(invalid)?;
        let r = arms[c.v_index].abs();
        let larger = match best {
            Some((b, _)) => r > b,
            None => r > 1e-9,
        };
        if larger {
            best = Some((r, CoordinateId(i)));
        }
    }
    best.map(|(_, id)| id).ok_or_else(|| {
        ToolError::Invalid(format!(
            "muscle '{}' has no moment arm about any free coordinate of model '{}'; name one with --coordinate",
            model.muscle(muscle).name,
            model.name()
        ))
    })
}

fn moment_angle(model: &Model, request: &CurvesRequest) -> Result<MomentAngle, ToolError> {
    let name = &request.muscle;
    let muscle = model.muscle_id(name).ok_or_else(|| {
        ToolError::Invalid(format!(
            "model '{}' has no muscle named '{name}'; its muscles are: {}",
            model.name(),
            name_list(model.muscles().iter().map(|m| m.name.as_str()))
        ))
    })?;
    let Some(physiology) = model.muscle(muscle).physiology else {
        return Err(ToolError::Invalid(format!(
            "muscle '{name}' of model '{}' carries no physiology (Hill-type parameters F₀, l_M0, \
             l_s, α₀, v_max), which the moment–angle curve needs; the NotesBook arm's and elbow's \
             biceps and triceps, OpenSim models' muscles and model-file muscles with a \
             [muscles.physiology] table carry it",
            model.name()
        )));
    };
    let coordinate = match &request.coordinate {
        Some(c) => find_coordinate(model, c)?,
        None => default_coordinate(model, muscle)?,
    };
    q_index(model, coordinate)?;
    let c = model.coordinate(coordinate);
    if !(c.range[0].is_finite() && c.range[1].is_finite()) {
        return Err(ToolError::Invalid(format!(
            "coordinate '{}' has no finite range to sweep for the moment–angle curve",
            c.name
        )));
    }
    let mut geometry = None;
    let mut runs = Vec::new();
    for set in &request.curve_sets {
        let unit = HillTypeMuscle {
            parameters: physiology.parameters,
            curves: *set,
            tendon: request.tendon,
        };
        let samples =
            sample_muscle_moment(model, muscle, coordinate, &unit, 1.0, MOMENT_ANGLE_SAMPLES)
                .map_err(invalid)?;
        runs.push(MomentAngleRun {
            curves: *set,
            tendon_force: samples.iter().map(|s| s.tendon_force).collect(),
            moment: samples.iter().map(|s| s.moment).collect(),
        });
        geometry.get_or_insert(samples);
    }
    let geometry = geometry.unwrap_or_default();
    Ok(MomentAngle {
        model: model.name().to_string(),
        muscle: name.clone(),
        coordinate: CoordinateSeries {
            name: c.name.clone(),
            kind: c.kind,
            values: geometry.iter().map(|s| s.coordinate_value).collect(),
        },
        tendon: tendon_name(request.tendon),
        muscle_tendon_length: geometry.iter().map(|s| s.muscle_tendon_length).collect(),
        moment_arm: geometry.iter().map(|s| s.moment_arm).collect(),
        runs,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use borelli_core::models::registry::{built_in_model, BuiltInSubject};

    fn curves() -> MuscleCurves {
        let model = built_in_model("notesbook-elbow")
            .unwrap()
            .build(&BuiltInSubject::default())
            .unwrap();
        let request = CurvesRequest {
            curve_sets: vec![CurveSet::thelen2003(), CurveSet::de_groote2016()],
            tendon: TendonModel::Compliant,
            muscle: "biceps".into(),
            coordinate: None,
        };
        sample_muscle_curves(&model, &request).unwrap()
    }

    #[test]
    fn hills_maximum_power_lies_at_the_books_velocity() {
        let c = curves();
        // F₀ = 900 N, v₀ = 1 m/s, a/F₀ = 0.25: v_opt = (√5 − 1)/4 m/s.
        let v = c.force_velocity.maximum_power_velocity;
        assert!((v - (5f64.sqrt() - 1.0) / 4.0).abs() < 1e-9, "{v}");
        assert!((c.generic_muscle.max_isometric_force - 900.0).abs() < 1e-9);
        assert!((c.generic_muscle.max_shortening_velocity - 1.0).abs() < 1e-12);
        // The isometric point of Hill's curve carries F₀.
        assert!((c.force_velocity.force[100] - 900.0).abs() < 1e-9);
    }

    #[test]
    fn the_biceps_moment_angle_curve_sweeps_the_elbow_with_its_largest_arm_near_100_degrees() {
        let m = curves().moment_angle;
        assert_eq!(m.coordinate.name, "elbow_flexion");
        assert_eq!(m.runs.len(), 2);
        let (k, _) = m
            .moment_arm
            .iter()
            .enumerate()
            .fold(
                (0, 0.0f64),
                |(k, b), (i, r)| if r.abs() > b { (i, r.abs()) } else { (k, b) },
            );
        // A straight muscle from the shoulder (a = L₁ from the elbow) to r_B = b on the forearm
        // has the moment arm r = a b sin γ / √(a² + b² − 2ab cos γ) at the elbow's inner angle
        // γ = 180° − flexion, largest (r = b) where cos γ = b/a.
        let p = borelli_core::models::notesbook_arm::arm_parameters(
            borelli_core::models::notesbook_arm::NotesbookSubject::AdultMale,
        );
        let (a, b) = (p.length[0], p.biceps_insertion);
        let peak_deg = 180.0 - (b / a).acos().to_degrees();
        assert!((m.coordinate.values[k].to_degrees() - peak_deg).abs() < 1.0);
        assert!((m.moment_arm[k].abs() - b).abs() < 1e-4 * b);
        for run in &m.runs {
            for i in 0..m.moment_arm.len() {
                assert!((run.moment[i] - m.moment_arm[i] * run.tendon_force[i]).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn a_muscle_the_model_lacks_is_named_with_the_ones_it_has() {
        let model = built_in_model("notesbook-elbow")
            .unwrap()
            .build(&BuiltInSubject::default())
            .unwrap();
        let request = CurvesRequest {
            curve_sets: vec![CurveSet::thelen2003()],
            tendon: TendonModel::Rigid,
            muscle: "deltoid".into(),
            coordinate: None,
        };
        let e = sample_muscle_curves(&model, &request)
            .unwrap_err()
            .to_string();
        assert!(e.contains("'deltoid'") && e.contains("biceps"), "{e}");
    }
}
