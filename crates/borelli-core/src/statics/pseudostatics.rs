//! Pseudostatics over a motion (NotesBook §5.2): static equilibrium at every sample of a trajectory
//! whose velocities and accelerations are small enough to ignore, under fixed loads and loads that
//! vary over the motion ([`VaryingLoads`]), with the events a user must see —
//! where a muscle would have to push, where the pre-tension method swaps agonist and antagonist, and
//! where the pose is singular — each located between samples by bisection in time.

use super::{
    equilibrium, solve_muscle_forces, ContractionType, EquilibriumOptions, MuscleForceMethod,
    MuscleForceSolution, StaticsError, StaticsIssue,
};
use crate::kinematics::{forward_kinematics, forward_kinematics_acceleration};
use crate::loads::ExternalLoad;
use crate::model::{Data, Model, MuscleId};
use crate::motion::JointTrajectory;

/// The solution at one sample.
#[derive(Debug, Clone, PartialEq)]
pub struct PseudostaticsSample {
    /// Time, s.
    pub time: f64,
    /// Configuration, len nq (rad, m).
    pub q: Vec<f64>,
    /// Tensions and reactions.
    pub solution: MuscleForceSolution,
}

/// Something that happens during the motion.
#[derive(Debug, Clone, PartialEq)]
pub enum PseudostaticsEvent {
    /// A muscle's tension is negative (it would have to push) from `start_time` to `end_time`
    /// (`None`: to the end of the motion).
    NegativeTension {
        muscle: MuscleId,
        start_time: f64,
        start_q: Vec<f64>,
        end_time: Option<f64>,
        end_q: Option<Vec<f64>>,
    },
    /// The pre-tension method swaps roles: the agonists change at `time`.
    RoleSwitch {
        time: f64,
        q: Vec<f64>,
        before: Vec<MuscleId>,
        after: Vec<MuscleId>,
    },
    /// A sample whose equations are rank deficient (a vanishing moment arm).
    Singular { time: f64, q: Vec<f64> },
}

/// Every sample's solution and the events between them.
#[derive(Debug, Clone, PartialEq)]
pub struct Pseudostatics {
    /// The samples, in time order.
    pub samples: Vec<PseudostaticsSample>,
    /// The events, in time order.
    pub events: Vec<PseudostaticsEvent>,
}

/// Bisection steps that place an event between two samples (2⁻⁴⁰ of the sample interval).
const BISECTIONS: usize = 40;

/// Loads that join the fixed ones at each instant of a motion: a force plate's reaction read at
/// that time, a push that grows, or the d'Alembert inertial loads of the motion
/// ([`crate::loads::inertial_loads`]), which turn pseudostatics into inverse dynamics.
pub trait VaryingLoads {
    /// Whether the loads read the bodies' twists and accelerations
    /// ([`Data::body_velocity`], [`Data::body_acceleration`]): each instant's forward kinematics then
    /// includes the trajectory's velocities and accelerations; otherwise only poses are computed.
    fn needs_accelerations(&self) -> bool;

    /// Appends the loads acting at `time` (s) to `loads`, which already holds the fixed loads;
    /// `data` holds the poses of that instant (and its twists and accelerations when
    /// [`VaryingLoads::needs_accelerations`]). Their points move with their bodies, as the fixed
    /// loads' do.
    fn add_loads(
        &mut self,
        time: f64,
        model: &Model,
        data: &Data,
        loads: &mut Vec<ExternalLoad>,
    ) -> Result<(), StaticsError>;
}

/// Solves `method` at `samples` (≥ 2) evenly spaced instants of `trajectory`, with `loads` (their
/// points move with their bodies) and, when given, the `varying` loads of each instant after them,
/// and locates the events. Each event is located by re-solving between samples, so `varying` is
/// asked for the loads of those instants too.
#[allow(clippy::too_many_arguments)]
pub fn pseudostatics(
    model: &Model,
    trajectory: &JointTrajectory,
    samples: usize,
    loads: &[ExternalLoad],
    mut varying: Option<&mut dyn VaryingLoads>,
    method: &MuscleForceMethod,
    options: &EquilibriumOptions,
    contraction: ContractionType,
) -> Result<Pseudostatics, StaticsError> {
    if samples < 2 {
        return Err(StaticsError::BadInput {
            what: format!("a motion needs at least 2 samples, not {samples}"),
        });
    }
    let mut data = Data::new(model);
    let (mut v, mut a) = (vec![0.0; model.nv()], vec![0.0; model.nv()]);
    let mut all = Vec::new();
    let mut solve_at = |t: f64| -> Result<(Vec<f64>, MuscleForceSolution), StaticsError> {
        let mut q = vec![0.0; model.nq()];
        trajectory
            .evaluate(t, &mut q, &mut v, &mut a)
            .map_err(|e| StaticsError::BadInput {
                what: e.to_string(),
            })?;
        let eq = match varying.as_deref_mut() {
            None => {
                forward_kinematics(model, &mut data, &q)?;
                equilibrium(model, &data, loads, options)?
            }
            Some(varying) => {
                if varying.needs_accelerations() {
                    forward_kinematics_acceleration(model, &mut data, &q, &v, &a)?;
                } else {
                    forward_kinematics(model, &mut data, &q)?;
                }
                all.clear();
                all.extend_from_slice(loads);
                varying.add_loads(t, model, &data, &mut all)?;
                equilibrium(model, &data, &all, options)?
            }
        };
        Ok((q, solve_muscle_forces(model, &eq, method, contraction)?))
    };
    let duration = trajectory.duration();
    let mut out = Vec::with_capacity(samples);
    for i in 0..samples {
        let t = duration * i as f64 / (samples - 1) as f64;
        let (q, solution) = solve_at(t)?;
        out.push(PseudostaticsSample {
            time: t,
            q,
            solution,
        });
    }
    let mut events = Vec::new();
    let singular = |s: &MuscleForceSolution| {
        s.issues
            .iter()
            .any(|i| matches!(i, StaticsIssue::Singular { .. }))
    };
    for s in out.iter().filter(|s| singular(&s.solution)) {
        events.push(PseudostaticsEvent::Singular {
            time: s.time,
            q: s.q.clone(),
        });
    }
    // A crossing between two samples, refined by bisection on `changed(solution)`.
    let mut refine = |t0: f64,
                      t1: f64,
                      changed: &dyn Fn(&MuscleForceSolution) -> bool|
     -> Result<(f64, Vec<f64>), StaticsError> {
        let (mut lo, mut hi) = (t0, t1);
        for _ in 0..BISECTIONS {
            let mid = 0.5 * (lo + hi);
            if changed(&solve_at(mid)?.1) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let t = 0.5 * (lo + hi);
        Ok((t, solve_at(t)?.0))
    };
    for m in 0..model.muscles().len() {
        let mut open: Option<usize> = None;
        for w in 0..out.len() {
            let negative = out[w].solution.tensions[m] < -1e-9;
            match (negative, open) {
                (true, None) => {
                    let (t, q) = if w == 0 {
                        (out[0].time, out[0].q.clone())
                    } else {
                        refine(out[w - 1].time, out[w].time, &|s| s.tensions[m] < 0.0)?
                    };
                    events.push(PseudostaticsEvent::NegativeTension {
                        muscle: MuscleId(m),
                        start_time: t,
                        start_q: q,
                        end_time: None,
                        end_q: None,
                    });
                    open = Some(events.len() - 1);
                }
                (false, Some(e)) => {
                    let (t, q) = refine(out[w - 1].time, out[w].time, &|s| s.tensions[m] >= 0.0)?;
                    if let PseudostaticsEvent::NegativeTension {
                        end_time, end_q, ..
                    } = &mut events[e]
                    {
                        *end_time = Some(t);
                        *end_q = Some(q);
                    }
                    open = None;
                }
                _ => {}
            }
        }
    }
    if matches!(method, MuscleForceMethod::Pretension { .. }) {
        for w in 1..out.len() {
            let (before, after) = (&out[w - 1].solution.agonists, &out[w].solution.agonists);
            if before != after {
                let before_set = before.clone();
                let (t, q) = refine(out[w - 1].time, out[w].time, &|s| s.agonists != before_set)?;
                events.push(PseudostaticsEvent::RoleSwitch {
                    time: t,
                    q,
                    before: before.clone(),
                    after: after.clone(),
                });
            }
        }
    }
    events.sort_by(|a, b| event_time(a).total_cmp(&event_time(b)));
    Ok(Pseudostatics {
        samples: out,
        events,
    })
}

fn event_time(e: &PseudostaticsEvent) -> f64 {
    match e {
        PseudostaticsEvent::NegativeTension { start_time, .. } => *start_time,
        PseudostaticsEvent::RoleSwitch { time, .. } | PseudostaticsEvent::Singular { time, .. } => {
            *time
        }
    }
}
