//! Forward simulation (NotesBook §6.1, "forward dynamics: given the muscle actuation forces,
//! calculate the motion"): from an initial state, the equations of motion
//!
//! `M(q) q̈ + C(q, q̇) + G(q) = τ_applied + Σₘ tₘ rₘ(q) + τ_limits(q, q̇) + Jᵀ f_ext`
//!
//! integrated in time ([`super::integrate`]), with `τ_applied` joint torques (constant or a
//! function of time and state), `tₘ` muscle tensions acting along their paths through the moment
//! arms `rₘ = −∂L/∂q` ([`crate::kinematics::moment_arms`]; Sherman, Seth & Delp 2013), external
//! loads, and joint limits as stiff, damped springs acting beyond each coordinate's range.
//!
//! The tensions are given, or they are the tendon forces of muscles driven by their neural
//! excitations ([`MuscleDrive`], NotesBook ch. 3): each driven muscle adds its activation `a` to the
//! state, `ȧ = f(u(t), a)` ([`ActivationDynamics`]), and with a compliant tendon its fibre length
//! `l_M`, `l̇_M` from [`compliant_fibre_velocity`]; the muscle–tendon length `l_MT` is the path's
//! length and its rate `v_MT = Σ_k ∂L/∂q_k q̇_k = −Σ_k r_k q̇_k`, and the tendon force
//! `F_t(l_MT, v_MT, a[, l_M])` comes from the muscle–tendon equilibrium
//! ([`crate::muscle::HillTypeMuscle::equilibrium`]; Zajac 1989, Thelen 2003, Millard et al. 2013).
//! The muscles' work on the skeleton, `W_m = ∫ Σ F_t (−v_MT) dt`, is kept apart. Locked
//! coordinates are held at their value: the equations are solved for the free coordinates only,
//! `M_ff q̈_f = τ_f − b_f` (Featherstone 2008 §3.2 with the locked velocities and accelerations
//! zero).
//!
//! Along the way it reports the energies (kinetic `T`, potential `V`, their sum, the work of the
//! applied forces — torques, given tensions and loads —, the work of the limit springs and that of
//! the driven muscles, so that `T + V − W_applied − W_limits − W_m` is constant: the work–energy
//! theorem, NotesBook §6.1) and the
//! momentum (linear momentum of the model, angular momentum about its centre of mass).

use std::sync::Arc;

use nalgebra::DMatrix;
use serde::Deserialize;

use super::body_forces::external_power;
use super::integrate::{
    advance, EquationsOfMotion, IntegrationError, IntegrationStats, Integrator, IntegratorWorkspace,
};
use super::{aba, crba, kinetic_energy, potential_energy, rnea};
use crate::kinematics::{
    forward_kinematics, forward_kinematics_velocity, moment_arms, muscle_length, KinematicsError,
};
use crate::loads::ExternalLoad;
use crate::model::{CoordinateKind, Data, Model, MuscleId};
use crate::muscle::{
    compliant_fibre_velocity, compliant_tendon_equilibrium, ActivationDynamics, Excitation,
    HillTypeMuscle, MuscleTendonEquilibrium, TendonModel,
};
use crate::spatial::{Force, Vec3};

/// Joint limits as one-sided spring–dampers beyond each unlocked coordinate's range (OpenSim's
/// `CoordinateLimitForce` in its simplest form): below the minimum, with penetration `δ = q_min − q`,
/// the generalized force is `max(0, k δ − c q̇)`; above the maximum, `−max(0, k δ + c q̇)` with
/// `δ = q − q_max`. It only pushes back into the range (the damper never pulls a coordinate out).
/// Coordinates with an infinite range end have no spring at that end.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LimitSprings {
    /// Apply the springs (default true).
    pub enabled: bool,
    /// Stiffness for angles, N·m/rad (default 1000 N·m/rad ≈ 17.5 N·m/deg: a 5 N·m load moves the
    /// NotesBook elbow 0.3° past its limit).
    pub rotational_stiffness: f64,
    /// Damping for angles, N·m·s/rad (default 20: near critical, `2√(kI)`, for the NotesBook
    /// forearm and hand, I ≈ 0.1 kg·m²).
    pub rotational_damping: f64,
    /// Stiffness for lengths, N/m (default 10⁵ N/m).
    pub translational_stiffness: f64,
    /// Damping for lengths, N·s/m (default 10³ N·s/m).
    pub translational_damping: f64,
}

impl Default for LimitSprings {
    fn default() -> Self {
        LimitSprings {
            enabled: true,
            rotational_stiffness: 1000.0,
            rotational_damping: 20.0,
            translational_stiffness: 1e5,
            translational_damping: 1e3,
        }
    }
}

impl LimitSprings {
    /// No limit springs.
    pub fn disabled() -> Self {
        LimitSprings {
            enabled: false,
            ..Default::default()
        }
    }
}

/// What a simulation integrates and how often it reports.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimulationSettings {
    /// Simulated time, s (default 1 s).
    pub duration: f64,
    /// Time between reported samples, s (default 10 ms); the last sample is at `duration`.
    pub output_interval: f64,
    /// The integrator (default Dormand–Prince 5(4), rtol 10⁻⁸).
    pub integrator: Integrator,
    /// Joint-limit springs (default on).
    pub limits: LimitSprings,
}

impl Default for SimulationSettings {
    fn default() -> Self {
        SimulationSettings {
            duration: 1.0,
            output_interval: 0.01,
            integrator: Integrator::default(),
            limits: LimitSprings::default(),
        }
    }
}

/// `f(t, q, v, out)`: a signal as a function of time and state.
pub type DriveFunction<'a> = Box<dyn FnMut(f64, &[f64], &[f64], &mut [f64]) + 'a>;

/// A signal the simulation applies: constant, or a function of `(t, q, v)` writing into `out`.
pub enum Drive<'a> {
    /// The same values at all times.
    Constant(Vec<f64>),
    /// `f(t, q, v, out)`: t in s, `q` len nq, `v` len nv; `out` is zeroed before the call.
    Function(DriveFunction<'a>),
}

impl std::fmt::Debug for Drive<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Drive::Constant(v) => f.debug_tuple("Constant").field(v).finish(),
            Drive::Function(_) => f.write_str("Function(..)"),
        }
    }
}

impl Drive<'_> {
    fn write(&mut self, t: f64, q: &[f64], v: &[f64], out: &mut [f64]) {
        match self {
            Drive::Constant(c) => out.copy_from_slice(c),
            Drive::Function(f) => {
                out.fill(0.0);
                f(t, q, v, out)
            }
        }
    }
}

/// The activation below which a driven muscle's force is computed at this floor (OpenSim's
/// `Thelen2003Muscle` `minimum_activation`): an inactive fibre has no force–velocity relation to
/// invert, so a compliant tendon's fibre velocity needs `a > 0` (Millard et al. 2013 §2.2). The
/// activation state itself follows its dynamics down to 0.
pub const MINIMUM_ACTIVATION: f64 = 0.01;

/// A muscle of the model driven by its neural excitation (NotesBook ch. 3, "neural skeletal muscle
/// control"): `u(t)` raises the activation through first-order dynamics, and the Hill-type unit
/// turns activation and the path's length and lengthening speed into the tendon force it applies
/// along the path.
///
/// ```
/// use borelli_core::dynamics::{simulate, Inputs, MuscleDrive, SimulationSettings};
/// use borelli_core::models::notesbook_arm::{biceps_parameters, notesbook_elbow, NotesbookSubject};
/// use borelli_core::muscle::{CurveSet, Excitation, HillTypeMuscle, TendonModel};
/// let model = notesbook_elbow(NotesbookSubject::AdultMale);
/// let biceps = HillTypeMuscle { parameters: biceps_parameters(NotesbookSubject::AdultMale),
///     curves: CurveSet::thelen2003(), tendon: TendonModel::Rigid };
/// let drive = MuscleDrive::new(model.muscle_id("biceps").unwrap(), biceps, Excitation::step(0.0, 1.0).unwrap());
/// let inputs = Inputs { muscles: vec![drive], ..Inputs::default() };
/// let settings = SimulationSettings { duration: 0.1, ..SimulationSettings::default() };
/// let run = simulate(&model, &[0.0, 1.0, 0.0], &[0.0; 3], inputs, &settings).unwrap();
/// assert!(run.q.last().unwrap()[1] > 1.2); // the biceps flexes the elbow
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct MuscleDrive {
    /// The muscle of the model along whose path the tendon force acts.
    pub muscle: MuscleId,
    /// Its parameters, curves and tendon model.
    pub unit: HillTypeMuscle,
    /// Excitation to activation (default Thelen 2003 with OpenSim's time constants).
    pub activation_dynamics: ActivationDynamics,
    /// The neural excitation `u(t)`, in [0, 1].
    pub excitation: Excitation,
    /// Activation at `t = 0`, in [0, 1] (default 0).
    pub initial_activation: f64,
}

impl MuscleDrive {
    /// `muscle` driven by `excitation` through Thelen 2003 activation dynamics, from rest (a = 0).
    pub fn new(muscle: MuscleId, unit: HillTypeMuscle, excitation: Excitation) -> Self {
        MuscleDrive {
            muscle,
            unit,
            activation_dynamics: ActivationDynamics::thelen_2003_default(),
            excitation,
            initial_activation: 0.0,
        }
    }
}

/// The forces a simulation applies besides gravity and the limit springs.
#[derive(Debug, Default)]
pub struct Inputs<'a> {
    /// Generalized forces on the coordinates, len nv (N·m for angles, N for lengths).
    pub torques: Option<Drive<'a>>,
    /// Muscle tensions, len = muscles, N (≥ 0: a muscle pulls), each applied along its path.
    pub tensions: Option<Drive<'a>>,
    /// Muscles driven by their excitations, each at most once; not together with `tensions`.
    pub muscles: Vec<MuscleDrive>,
    /// External loads (their points and, in body axes, their directions move with their bodies).
    pub loads: Vec<ExternalLoad>,
}

/// Why a simulation could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimulationError {
    /// Inputs or settings that cannot be simulated.
    #[error("{0}")]
    BadInput(String),
    /// The integration stopped: a non-finite state (with the time and coordinate), a step-size
    /// underflow, too many steps.
    #[error(transparent)]
    Integration(#[from] IntegrationError),
    /// The model could not be evaluated (sizes, non-finite values).
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
}

/// Linear momentum and angular momentum about the centre of mass of a whole model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Momentum {
    /// `p = Σ mᵢ ċᵢ`, kg·m/s, ground axes.
    pub linear: Vec3,
    /// `H_G = Σ (Iᵢ ωᵢ + mᵢ (cᵢ − c) × ċᵢ)`, kg·m²/s, ground axes, about the centre of mass.
    pub angular: Vec3,
    /// The centre of mass `c`, m, ground.
    pub centre_of_mass: Vec3,
}

/// The momentum of `model` from the poses and twists of the last velocity-level forward kinematics
/// (or dynamics) call in `data`: each body's spatial momentum `I_i v_i` carried to ground, summed, and its moment taken
/// about the centre of mass (Featherstone 2008 §2.13).
pub fn momentum(model: &Model, data: &Data) -> Momentum {
    let tree = &model.tree;
    let mut total = Force::zero();
    let mut first_moment = tree.lumped_inertia[0].first_moment;
    // A body welded to another moves with it: each carrier with its welded bodies lumped in.
    for &j in &tree.joints {
        let i = j + 1;
        let pose = &data.body_pose[i];
        let inertia = &tree.lumped_inertia[i];
        total += pose.act_force(&inertia.apply(&data.body_velocity[i]));
        first_moment += pose.rotation * inertia.first_moment + pose.translation * inertia.mass;
    }
    let mass = model.total_mass();
    let c = if mass > 0.0 {
        first_moment / mass
    } else {
        Vec3::zeros()
    };
    Momentum {
        linear: total.linear,
        angular: total.angular - c.cross(&total.linear),
        centre_of_mass: c,
    }
}

/// The equations of motion of a model under [`Inputs`] and [`LimitSprings`], ready for an
/// integrator: every buffer allocated once. Auxiliary states, in this order: the activation of each
/// driven muscle (in the order of [`Inputs::muscles`]), the fibre length of each driven muscle with
/// a compliant tendon (m, same order), then [`WORK_STATES`] work integrals (J): of the applied
/// forces, of the limit springs and of the driven muscles. The first
/// [`ForwardDynamics::state_count`] take part in the error control
/// ([`ForwardDynamics::workspace`]).
pub struct ForwardDynamics<'m, 'a> {
    model: &'m Model,
    data: Data,
    inputs: Inputs<'a>,
    limits: LimitSprings,
    free: Vec<usize>,
    locked: Vec<usize>,
    tau_input: Vec<f64>,
    tau_muscle: Vec<f64>,
    tau_limit: Vec<f64>,
    tau: Vec<f64>,
    tensions: Vec<f64>,
    arms: Vec<f64>,
    zero: Vec<f64>,
    reduced: DMatrix<f64>,
    rhs: Vec<f64>,
    /// For each muscle of the model, its index in `inputs.muscles` when driven.
    drive_of: Vec<Option<usize>>,
    /// For each driven muscle, the index of its fibre-length state (compliant tendon).
    fibre_state: Vec<Option<usize>>,
    /// Activation and fibre-length states.
    states: usize,
    /// Per driven muscle, its name for errors.
    names: Vec<Arc<str>>,
    /// Of the last evaluation, per driven muscle: excitation, fibre length (m; NaN when slack).
    excitations: Vec<f64>,
    fibre_lengths: Vec<f64>,
    /// Power of the driven muscles in the last evaluation, W.
    muscle_power: f64,
}

impl std::fmt::Debug for ForwardDynamics<'_, '_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ForwardDynamics")
            .field("model", &self.model.name())
            .field("inputs", &self.inputs)
            .field("limits", &self.limits)
            .finish_non_exhaustive()
    }
}

/// Work integrals of [`ForwardDynamics`], after its muscle states: the work of the applied forces,
/// of the limit springs and of the driven muscles.
pub const WORK_STATES: usize = 3;

impl<'m, 'a> ForwardDynamics<'m, 'a> {
    /// Checks the inputs against the model (sizes, finite values, tensions ≥ 0, loads on bodies of
    /// the model, driven muscles of the model with valid units, each driven once, not together
    /// with given tensions) and allocates the buffers.
    pub fn new(
        model: &'m Model,
        inputs: Inputs<'a>,
        limits: LimitSprings,
    ) -> Result<Self, SimulationError> {
        let (nv, nm) = (model.nv(), model.muscles().len());
        if let Some(Drive::Constant(t)) = &inputs.torques {
            check_vector("joint torques", t, nv)?;
        }
        if let Some(Drive::Constant(t)) = &inputs.tensions {
            check_vector("muscle tensions", t, nm)?;
            if let Some((m, x)) = t.iter().enumerate().find(|(_, x)| **x < 0.0) {
                return Err(SimulationError::BadInput(format!(
                    "the tension of {} is {x} N: a muscle can only pull (tension ≥ 0)",
                    model.muscle(MuscleId(m)).name
                )));
            }
        }
        if inputs.tensions.is_some() && !inputs.muscles.is_empty() {
            return Err(SimulationError::BadInput(
                "muscle tensions and muscle excitations both set the muscles' forces: give one of them".into(),
            ));
        }
        let mut drive_of = vec![None; nm];
        let mut fibre_state = Vec::with_capacity(inputs.muscles.len());
        let mut states = inputs.muscles.len();
        for (k, d) in inputs.muscles.iter().enumerate() {
            let Some(slot) = drive_of.get_mut(d.muscle.0) else {
                return Err(SimulationError::BadInput(format!(
                    "muscle #{} is not in the model (it has {nm})",
                    d.muscle.0
                )));
            };
            let name = &model.muscle(d.muscle).name;
            if slot.is_some() {
                return Err(SimulationError::BadInput(format!(
                    "{name} is driven more than once"
                )));
            }
            *slot = Some(k);
            d.unit
                .parameters
                .validate()
                .and_then(|()| d.unit.curves.validate())
                .map_err(|e| SimulationError::BadInput(format!("{name}: {e}")))?;
            if !(0.0..=1.0).contains(&d.initial_activation) {
                return Err(SimulationError::BadInput(format!(
                    "{name}: the initial activation {} is outside [0, 1]",
                    d.initial_activation
                )));
            }
            fibre_state.push(match d.unit.tendon {
                TendonModel::Rigid => None,
                TendonModel::Compliant => {
                    states += 1;
                    Some(states - 1)
                }
            });
        }
        for l in &inputs.loads {
            l.check()
                .map_err(|e| SimulationError::BadInput(e.to_string()))?;
            if l.body.0 >= model.bodies().len() {
                return Err(SimulationError::BadInput(format!(
                    "{}: body #{} is not in the model",
                    l.label, l.body.0
                )));
            }
        }
        let values = [
            limits.rotational_stiffness,
            limits.rotational_damping,
            limits.translational_stiffness,
            limits.translational_damping,
        ];
        if values.iter().any(|x| !(x.is_finite() && *x >= 0.0)) {
            return Err(SimulationError::BadInput(format!(
                "limit-spring stiffness and damping must be finite and ≥ 0: {limits:?}"
            )));
        }
        let (locked, free): (Vec<usize>, Vec<usize>) =
            (0..nv).partition(|&k| model.coordinates()[k].locked);
        let nf = free.len();
        let driven = inputs.muscles.len();
        let names = inputs
            .muscles
            .iter()
            .map(|d| Arc::from(model.muscle(d.muscle).name.as_str()))
            .collect();
        Ok(ForwardDynamics {
            model,
            data: Data::new(model),
            inputs,
            names,
            drive_of,
            fibre_state,
            states,
            excitations: vec![0.0; driven],
            fibre_lengths: vec![f64::NAN; driven],
            muscle_power: 0.0,
            limits,
            tau_input: vec![0.0; nv],
            tau_muscle: vec![0.0; nv],
            tau_limit: vec![0.0; nv],
            tau: vec![0.0; nv],
            tensions: vec![0.0; nm],
            arms: vec![0.0; nv],
            zero: vec![0.0; nv],
            reduced: DMatrix::zeros(nf, nf),
            rhs: vec![0.0; nf],
            free,
            locked,
        })
    }

    /// The workspace of the last evaluation. The dynamics algorithms work in body frames: call
    /// [`ForwardDynamics::place_bodies`] for poses in ground.
    pub fn data(&self) -> &Data {
        &self.data
    }

    /// Places every body for `(q, v)`: poses in ground and twists, for outputs (energies,
    /// momentum, points).
    pub fn place_bodies(&mut self, q: &[f64], v: &[f64]) -> Result<&Data, KinematicsError> {
        forward_kinematics_velocity(self.model, &mut self.data, q, v)?;
        Ok(&self.data)
    }

    /// Generalized forces of the last evaluation from the torques and the muscles, len nv.
    pub fn applied_forces(&self) -> impl Iterator<Item = f64> + '_ {
        self.tau_input
            .iter()
            .zip(&self.tau_muscle)
            .map(|(a, b)| a + b)
    }

    /// Generalized forces of the last evaluation from the limit springs, len nv.
    pub fn limit_forces(&self) -> &[f64] {
        &self.tau_limit
    }

    /// Muscle tensions of the last evaluation, N: given, or the tendon forces of driven muscles.
    pub fn tensions(&self) -> &[f64] {
        &self.tensions
    }

    /// The driven muscles' activation and fibre-length states leading the auxiliary states.
    pub fn state_count(&self) -> usize {
        self.states
    }

    /// All auxiliary states: [`ForwardDynamics::state_count`] + [`WORK_STATES`].
    pub fn auxiliary_count(&self) -> usize {
        self.states + WORK_STATES
    }

    /// An integrator workspace for these equations: the muscle states under error control, the
    /// work integrals outside it.
    pub fn workspace(&self) -> IntegratorWorkspace {
        IntegratorWorkspace::with_states(self.model, self.states, WORK_STATES)
    }

    /// The auxiliary states at the start of a simulation from `(q, v)` (len nq, nv): the initial
    /// activations; for a compliant tendon the fibre length of the muscle–tendon equilibrium at
    /// the path's length and lengthening speed (OpenSim's `computeInitialFiberEquilibrium`; an
    /// error when the unit is slack, where the fibre length is undetermined); the work integrals 0.
    pub fn initial_states(&mut self, q: &[f64], v: &[f64]) -> Result<Vec<f64>, SimulationError> {
        check_vector("initial configuration", q, self.model.nq())?;
        check_vector("initial velocities", v, self.model.nv())?;
        let mut aux = vec![0.0; self.auxiliary_count()];
        forward_kinematics(self.model, &mut self.data, q)?;
        for (k, d) in self.inputs.muscles.iter().enumerate() {
            aux[k] = d.initial_activation;
            let Some(i) = self.fibre_state[k] else {
                continue;
            };
            moment_arms(self.model, &mut self.data, d.muscle, &mut self.arms)?;
            let length = muscle_length(self.model, &mut self.data, d.muscle);
            let velocity = -dot(&self.arms, v);
            let name = &self.model.muscle(d.muscle).name;
            let activation = d.initial_activation.max(MINIMUM_ACTIVATION);
            let equilibrium = compliant_tendon_equilibrium(
                &d.unit.curves,
                &d.unit.parameters,
                length,
                velocity,
                activation,
            )
            .map_err(|e| SimulationError::BadInput(format!("{name} at the start: {e}")))?;
            let MuscleTendonEquilibrium::Taut(fibre) = equilibrium else {
                return Err(SimulationError::BadInput(format!(
                    "{name} is slack at the start (muscle–tendon length {length:.4} m, tendon \
                     slack length {:.4} m): a compliant tendon's fibre length is then \
                     undetermined; start elsewhere or use a rigid tendon",
                    d.unit.parameters.tendon_slack_length
                )));
            };
            aux[i] = fibre.fibre_length;
        }
        Ok(aux)
    }

    /// The driven muscles' excitations at the last evaluation, in the order of [`Inputs::muscles`].
    pub fn excitations(&self) -> &[f64] {
        &self.excitations
    }

    /// The driven muscles' fibre lengths at the last evaluation, m (NaN for a slack rigid-tendon
    /// unit), in the order of [`Inputs::muscles`].
    pub fn fibre_lengths(&self) -> &[f64] {
        &self.fibre_lengths
    }

    /// The tendon force of driven muscle `k` at time `t` (s) with the path's length (m) and
    /// lengthening speed (m/s) and the muscle states; writes the states' rates.
    fn tendon_force(
        &mut self,
        k: usize,
        t: f64,
        length: f64,
        velocity: f64,
        states: &[f64],
        rates: &mut [f64],
    ) -> Result<f64, KinematicsError> {
        let d = &self.inputs.muscles[k];
        let u = d.excitation.value_at(t);
        rates[k] = d.activation_dynamics.activation_rate(u, states[k]);
        self.excitations[k] = u;
        // An integrator's stage may overshoot [0, 1] a little; the force sees the physical range.
        let activation = states[k].clamp(MINIMUM_ACTIVATION, 1.0);
        let unit = &d.unit;
        let result = match self.fibre_state[k] {
            None => unit
                .equilibrium(length, velocity, activation)
                .map(|e| match e {
                    MuscleTendonEquilibrium::Taut(s) => (s.tendon_force, s.fibre_length),
                    MuscleTendonEquilibrium::Slack => (0.0, f64::NAN),
                }),
            Some(i) => compliant_fibre_velocity(
                &unit.curves,
                &unit.parameters,
                length,
                states[i],
                activation,
            )
            .map(|s| {
                rates[i] = s.fibre_velocity;
                (s.tendon_force, s.fibre_length)
            }),
        };
        let (force, fibre_length) = result.map_err(|source| KinematicsError::Muscle {
            muscle: Arc::clone(&self.names[k]),
            source,
        })?;
        self.fibre_lengths[k] = fibre_length;
        Ok(force)
    }

    /// Indices in `v` of the locked coordinates, held at their value.
    pub fn locked(&self) -> &[usize] {
        &self.locked
    }

    fn limit_force(&self, k: usize, q: &[f64], v: &[f64]) -> f64 {
        let c = &self.model.coordinates()[k];
        let Some(i) = c.q_index else { return 0.0 };
        if !self.limits.enabled || c.locked {
            return 0.0;
        }
        let (stiffness, damping) = match c.kind {
            CoordinateKind::Rotational => (
                self.limits.rotational_stiffness,
                self.limits.rotational_damping,
            ),
            CoordinateKind::Translational => (
                self.limits.translational_stiffness,
                self.limits.translational_damping,
            ),
        };
        let [lo, hi] = c.range;
        if q[i] < lo {
            (stiffness * (lo - q[i]) - damping * v[k]).max(0.0)
        } else if q[i] > hi {
            -(stiffness * (q[i] - hi) + damping * v[k]).max(0.0)
        } else {
            0.0
        }
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn check_vector(what: &str, x: &[f64], n: usize) -> Result<(), SimulationError> {
    if x.len() != n {
        return Err(SimulationError::BadInput(format!(
            "{what}: {} values given, the model needs {n}",
            x.len()
        )));
    }
    if let Some((k, v)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(SimulationError::BadInput(format!(
            "{what}[{k}] is not finite ({v})"
        )));
    }
    Ok(())
}

impl EquationsOfMotion for ForwardDynamics<'_, '_> {
    fn evaluate(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        aux: &[f64],
        a: &mut [f64],
        aux_rate: &mut [f64],
    ) -> Result<(), KinematicsError> {
        let model = self.model;
        let ns = self.states;
        if aux.len() < ns || aux_rate.len() < ns {
            return Err(KinematicsError::WrongLength {
                what: "auxiliary states (muscle activations and fibre lengths)",
                expected: ns,
                found: aux.len().min(aux_rate.len()),
            });
        }
        let (states, rates) = (&aux[..ns], &mut aux_rate[..ns]);
        match &mut self.inputs.torques {
            Some(d) => d.write(t, q, v, &mut self.tau_input),
            None => self.tau_input.fill(0.0),
        }
        self.tau_muscle.fill(0.0);
        self.muscle_power = 0.0;
        let driven = !self.inputs.muscles.is_empty();
        if driven || self.inputs.tensions.is_some() {
            if let Some(d) = &mut self.inputs.tensions {
                d.write(t, q, v, &mut self.tensions);
            }
            forward_kinematics(model, &mut self.data, q)?;
            for m in 0..self.tensions.len() {
                let drive = self.drive_of[m];
                if drive.is_none() && self.tensions[m] == 0.0 {
                    continue;
                }
                moment_arms(model, &mut self.data, MuscleId(m), &mut self.arms)?;
                if let Some(k) = drive {
                    let length = muscle_length(model, &mut self.data, MuscleId(m));
                    // v_MT = Σ ∂L/∂q_k q̇_k = −Σ r_k q̇_k.
                    let velocity = -dot(&self.arms, v);
                    let force = self.tendon_force(k, t, length, velocity, states, rates)?;
                    self.tensions[m] = force;
                    self.muscle_power += force * -velocity;
                }
                let tension = self.tensions[m];
                for (tau, r) in self.tau_muscle.iter_mut().zip(&self.arms) {
                    *tau += tension * r;
                }
            }
        }
        for k in 0..model.nv() {
            self.tau_limit[k] = self.limit_force(k, q, v);
            self.tau[k] = self.tau_input[k] + self.tau_muscle[k] + self.tau_limit[k];
        }
        let loads = &self.inputs.loads;
        if self.locked.is_empty() {
            let qdd = aba(model, &mut self.data, q, v, &self.tau, loads)?;
            a.copy_from_slice(qdd);
        } else {
            // M_ff q̈_f = τ_f − b_f, b = RNEA(q, v, 0): the locked coordinates neither move nor
            // accelerate, their joints carry what they must.
            let m = crba(model, &mut self.data, q)?;
            for (r, &i) in self.free.iter().enumerate() {
                for (c, &j) in self.free.iter().enumerate() {
                    self.reduced[(r, c)] = m[(i, j)];
                }
            }
            let bias = rnea(model, &mut self.data, q, v, &self.zero, loads)?;
            for (r, &i) in self.free.iter().enumerate() {
                self.rhs[r] = self.tau[i] - bias[i];
            }
            a.fill(0.0);
            if !cholesky_solve(&mut self.reduced, &mut self.rhs) {
                return Err(KinematicsError::Unsupported(
                    "forward dynamics: the mass matrix of the free coordinates is not positive definite (a massless subtree)".into(),
                ));
            }
            for (r, &i) in self.free.iter().enumerate() {
                a[i] = self.rhs[r];
            }
        }
        if aux_rate.len() >= ns + WORK_STATES {
            // Power of the applied torques, given tensions and loads, of the limit springs and of
            // the driven muscles (Σ F_t (−v_MT), which is their τ·q̇).
            let mut power = 0.0;
            let mut limit_power = 0.0;
            for (k, vk) in v.iter().enumerate() {
                let tension_torque = if driven { 0.0 } else { self.tau_muscle[k] };
                power += (self.tau_input[k] + tension_torque) * vk;
                limit_power += self.tau_limit[k] * vk;
            }
            power += external_power(model, &self.data);
            aux_rate[ns] = power;
            aux_rate[ns + 1] = limit_power;
            aux_rate[ns + 2] = self.muscle_power;
        }
        Ok(())
    }
}

/// Solves `A x = b` in place for a symmetric positive definite `A` (Cholesky, `A = L Lᵀ`, L written
/// over the lower triangle); `b` becomes `x`. False when `A` is not positive definite.
fn cholesky_solve(a: &mut DMatrix<f64>, b: &mut [f64]) -> bool {
    let n = b.len();
    for j in 0..n {
        let mut d = a[(j, j)];
        for k in 0..j {
            d -= a[(j, k)] * a[(j, k)];
        }
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let d = d.sqrt();
        a[(j, j)] = d;
        for i in j + 1..n {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= a[(i, k)] * a[(j, k)];
            }
            a[(i, j)] = s / d;
        }
    }
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= a[(i, k)] * b[k];
        }
        b[i] = s / a[(i, i)];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= a[(k, i)] * b[k];
        }
        b[i] = s / a[(i, i)];
    }
    true
}

/// The state of a simulation over time, one entry per reported sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    /// Times, s.
    pub times: Vec<f64>,
    /// Configurations, len nq each (rad, m, quaternions).
    pub q: Vec<Vec<f64>>,
    /// Velocities, len nv each (rad/s, m/s).
    pub v: Vec<Vec<f64>>,
    /// Accelerations, len nv each (rad/s², m/s²).
    pub a: Vec<Vec<f64>>,
    /// Generalized forces applied by the torques and the muscles, len nv each (N·m, N).
    pub tau: Vec<Vec<f64>>,
    /// Generalized forces of the limit springs, len nv each (N·m, N).
    pub limit_tau: Vec<Vec<f64>>,
    /// Muscle tensions, N, len = muscles each: given, or the driven muscles' tendon forces (zero
    /// for a muscle neither given a tension nor driven).
    pub tensions: Vec<Vec<f64>>,
    /// The driven muscles, in the order of `excitations`, `activations` and `fibre_lengths`.
    pub driven_muscles: Vec<MuscleId>,
    /// Excitations `u` of the driven muscles, each in [0, 1].
    pub excitations: Vec<Vec<f64>>,
    /// Activations `a` of the driven muscles (the states; the force sees at least
    /// [`MINIMUM_ACTIVATION`]).
    pub activations: Vec<Vec<f64>>,
    /// Fibre lengths of the driven muscles, m (NaN for a slack rigid-tendon unit).
    pub fibre_lengths: Vec<Vec<f64>>,
    /// Kinetic energy `T`, J.
    pub kinetic_energy: Vec<f64>,
    /// Gravitational potential energy `V`, J (zero at the ground origin).
    pub potential_energy: Vec<f64>,
    /// `T + V`, J.
    pub total_energy: Vec<f64>,
    /// Work done on the model by the applied torques, tensions and loads since the start, J.
    pub applied_work: Vec<f64>,
    /// Work done by the limit springs since the start, J (negative: they dissipate).
    pub limit_work: Vec<f64>,
    /// Work done on the skeleton by the driven muscles since the start, `∫ Σ F_t (−v_MT) dt`, J.
    pub muscle_work: Vec<f64>,
    /// Linear momentum and angular momentum about the centre of mass.
    pub momentum: Vec<Momentum>,
    /// The integrator used.
    pub integrator: Integrator,
    /// Steps and evaluations.
    pub stats: IntegrationStats,
}

/// How far the energy balance `T + V − W_applied − W_limits − W_m` wandered, which the exact solution
/// keeps constant: a measure of the integration error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyDrift {
    /// `(B(t_end) − B(0)) / t_end`, J/s.
    pub per_second: f64,
    /// `per_second` divided by the energy scale, 1/s.
    pub relative_per_second: f64,
    /// `max_t |B(t) − B(0)|`, J.
    pub max_deviation: f64,
    /// The energy scale: the largest of the kinetic energy, `|T + V|` at the start and the work
    /// magnitudes over the run, J.
    pub scale: f64,
}

impl Simulation {
    /// The energy balance `T + V − W_applied − W_limits − W_m` at each sample, J.
    pub fn energy_balance(&self) -> Vec<f64> {
        (0..self.times.len())
            .map(|i| {
                self.total_energy[i]
                    - self.applied_work[i]
                    - self.limit_work[i]
                    - self.muscle_work[i]
            })
            .collect()
    }

    /// The drift of the energy balance over the run.
    pub fn energy_drift(&self) -> EnergyDrift {
        let b = self.energy_balance();
        let n = b.len();
        let duration =
            self.times.last().copied().unwrap_or(0.0) - self.times.first().copied().unwrap_or(0.0);
        let max_deviation = b.iter().map(|x| (x - b[0]).abs()).fold(0.0, f64::max);
        let mut scale = self.total_energy.first().map_or(0.0, |e| e.abs());
        for i in 0..n {
            scale = scale
                .max(self.kinetic_energy[i].abs())
                .max(self.applied_work[i].abs())
                .max(self.limit_work[i].abs())
                .max(self.muscle_work[i].abs());
        }
        let per_second = if duration > 0.0 {
            (b[n - 1] - b[0]) / duration
        } else {
            0.0
        };
        EnergyDrift {
            per_second,
            relative_per_second: if scale > 0.0 { per_second / scale } else { 0.0 },
            max_deviation,
            scale,
        }
    }
}

/// Simulates `model` from `(q0, v0)` (len nq and nv; rad, m, rad/s, m/s) under `inputs` for
/// `settings.duration` seconds, reporting every `settings.output_interval`. Locked coordinates are
/// held at their value in `q0` (their speed in `v0` is ignored).
///
/// ```
/// use borelli_core::dynamics::{simulate, Inputs, SimulationSettings};
/// use borelli_core::models::notesbook_arm::{notesbook_elbow, NotesbookSubject};
/// let model = notesbook_elbow(NotesbookSubject::AdultMale);
/// let q0 = [0.0, 60f64.to_radians(), 0.0];
/// let run = simulate(&model, &q0, &[0.0; 3], Inputs::default(), &SimulationSettings::default()).unwrap();
/// assert!(run.q.last().unwrap()[1] < 0.1); // the forearm falls onto its 0° limit
/// ```
pub fn simulate(
    model: &Model,
    q0: &[f64],
    v0: &[f64],
    inputs: Inputs<'_>,
    settings: &SimulationSettings,
) -> Result<Simulation, SimulationError> {
    simulate_with_progress(model, q0, v0, inputs, settings, &mut |_, _| {})
}

/// [`simulate`], calling `progress(samples_done, samples_in_all)` after each output sample is
/// recorded (the first call at 1, the last at the count of samples; no allocation).
pub fn simulate_with_progress(
    model: &Model,
    q0: &[f64],
    v0: &[f64],
    inputs: Inputs<'_>,
    settings: &SimulationSettings,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Simulation, SimulationError> {
    check_vector("initial configuration", q0, model.nq())?;
    check_vector("initial velocities", v0, model.nv())?;
    let positive = |x: f64| x.is_finite() && x > 0.0;
    if !positive(settings.duration) {
        return Err(SimulationError::BadInput(format!(
            "the duration must be a positive number of seconds, not {}",
            settings.duration
        )));
    }
    if !positive(settings.output_interval) {
        return Err(SimulationError::BadInput(format!(
            "the output interval must be a positive number of seconds, not {}",
            settings.output_interval
        )));
    }
    let intervals = (settings.duration / settings.output_interval - 1e-9)
        .ceil()
        .max(1.0);
    if intervals > 1e7 {
        return Err(SimulationError::BadInput(format!(
            "{intervals} output samples are too many; lengthen the output interval"
        )));
    }
    let intervals = intervals as usize;
    let driven_muscles: Vec<MuscleId> = inputs.muscles.iter().map(|d| d.muscle).collect();
    let mut system = ForwardDynamics::new(model, inputs, settings.limits)?;
    let mut ws = system.workspace();
    let mut q = q0.to_vec();
    let mut v = v0.to_vec();
    for &k in system.locked() {
        v[k] = 0.0;
    }
    let mut aux = system.initial_states(&q, &v)?;
    let (nd, ns) = (driven_muscles.len(), system.state_count());
    let mut t = 0.0;
    let mut out = Simulation {
        times: Vec::with_capacity(intervals + 1),
        q: Vec::with_capacity(intervals + 1),
        v: Vec::with_capacity(intervals + 1),
        a: Vec::with_capacity(intervals + 1),
        tau: Vec::with_capacity(intervals + 1),
        limit_tau: Vec::with_capacity(intervals + 1),
        tensions: Vec::with_capacity(intervals + 1),
        driven_muscles,
        excitations: Vec::with_capacity(intervals + 1),
        activations: Vec::with_capacity(intervals + 1),
        fibre_lengths: Vec::with_capacity(intervals + 1),
        kinetic_energy: Vec::with_capacity(intervals + 1),
        potential_energy: Vec::with_capacity(intervals + 1),
        total_energy: Vec::with_capacity(intervals + 1),
        applied_work: Vec::with_capacity(intervals + 1),
        limit_work: Vec::with_capacity(intervals + 1),
        muscle_work: Vec::with_capacity(intervals + 1),
        momentum: Vec::with_capacity(intervals + 1),
        integrator: settings.integrator,
        stats: IntegrationStats::default(),
    };
    let mut a = vec![0.0; model.nv()];
    let mut rates = vec![0.0; aux.len()];
    for i in 0..=intervals {
        system
            .evaluate(t, &q, &v, &aux, &mut a, &mut rates)
            .map_err(|source| IntegrationError::Dynamics { time: t, source })?;
        if let Some((k, &value)) = a.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(IntegrationError::NotFinite {
                time: t,
                coordinate: model.coordinates()[k].name.clone(),
                quantity: "acceleration",
                value,
            }
            .into());
        }
        let data = system
            .place_bodies(&q, &v)
            .map_err(|source| IntegrationError::Dynamics { time: t, source })?;
        let (kinetic, potential) = (kinetic_energy(model, data), potential_energy(model, data));
        let body_momentum = momentum(model, data);
        out.times.push(t);
        out.q.push(q.clone());
        out.v.push(v.clone());
        out.a.push(a.clone());
        out.tau.push(system.applied_forces().collect());
        out.limit_tau.push(system.limit_forces().to_vec());
        out.tensions.push(system.tensions().to_vec());
        out.excitations.push(system.excitations().to_vec());
        out.activations.push(aux[..nd].to_vec());
        out.fibre_lengths.push(system.fibre_lengths().to_vec());
        out.kinetic_energy.push(kinetic);
        out.potential_energy.push(potential);
        out.total_energy.push(kinetic + potential);
        out.applied_work.push(aux[ns]);
        out.limit_work.push(aux[ns + 1]);
        out.muscle_work.push(aux[ns + 2]);
        out.momentum.push(body_momentum);
        progress(i + 1, intervals + 1);
        if i == intervals {
            break;
        }
        let target = if i + 1 == intervals {
            settings.duration
        } else {
            (i + 1) as f64 * settings.output_interval
        };
        advance(
            model,
            &mut ws,
            &mut system,
            &settings.integrator,
            &mut t,
            target,
            &mut q,
            &mut v,
            &mut aux,
        )?;
    }
    // The sample evaluations are not the integrator's.
    out.stats = ws.stats;
    Ok(out)
}
