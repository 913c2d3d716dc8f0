//! Inverse kinematics of a sequence of frames (a marker trial): each frame solved by
//! [`inverse_kinematics`] from the previous frame's solution, the first from a start pose, with
//! restarts whenever a solution rests on a range bound, so that the solve does not stop on a bound
//! that the best fit does not lie on.
//!
//! Each frame minimizes `f(q) = Σᵢ wᵢ |eᵢ(q)|²` over the box `l ≤ q ≤ u` of the bounded
//! coordinates. `f` is not convex, and a projected Levenberg–Marquardt path from a pose far from
//! the frame's (the model's default pose, for the first frame) can end at a local minimum on the
//! box's faces: coordinates held at a bound whose gradient pushes outward, although a fit that
//! does not touch that bound is far better (a full-body model's shoulder rotation at −90°, its
//! elbow at 0° and its forearm at a rotation limit, with the arm fitted straight). The
//! Karush–Kuhn–Tucker conditions hold there (Nocedal & Wright 2006, *Numerical Optimization*
//! §12.3), so no local test can tell it from a true optimum on the bound; only other starts can.
//! A solution with no coordinate on a bound is kept as it is.
//!
//! When a solution has a coordinate on a bound, the frame is solved again, bounded, from:
//!
//! - the first frame only: the start pose *staged outward from the root*: first the root joint's
//!   coordinates alone (every other coordinate held at the start pose) against the targets on the
//!   root's body, then also the joints one level further from ground against the targets on their
//!   bodies, and so on outward; a limb is then fitted once the body it hangs from is in place,
//!   instead of swinging against every bound while the pelvis travels to the markers;
//! - the first frame only: the unbounded solution from the staged pose, projected into the box:
//!   the basin the free optimum lies in;
//! - the solution with its coordinates on bounds moved to the middle of their ranges and held
//!   there while the others fit, then released: the way out of a shoulder pressed against a
//!   bound in gimbal lock (arm abducted 90°, where its flexion and rotation turn about one axis
//!   and only their difference is fixed by the markers).
//!
//! and the lowest objective is kept (replacing the first solution only when lower by more than a
//! relative 1e-8, so that a restart that finds the same minimum changes nothing). A frame whose
//! coordinates on bounds differ from the last frame's restarts at once. While the same
//! coordinates stay on the same bounds and restarts find nothing better (a true optimum on a
//! bound: the data asks for a forearm rotation past its limit), later frames restart at growing
//! intervals (2, 4, 8, … up to [`MAX_RESTART_INTERVAL`] frames), so the cost stays near one solve
//! per frame. OpenSim's IK solves the same bounded problem by L-BFGS-B (Byrd, Lu, Nocedal & Zhu
//! 1995, *SIAM J. Sci. Comput.* 16:1190) from the default pose.

use super::numerical::{inverse_kinematics, IkSettings, IkStatus, IkTarget, IkWorkspace};
use crate::kinematics::KinematicsError;
use crate::model::{BodyId, Model};

/// The most frames between restarts while the same coordinates stay on the same bounds and
/// restarts find nothing better.
pub const MAX_RESTART_INTERVAL: usize = 16;

/// A coordinate this close to a bound (rad or m) rests on it: a solve may stop short of a bound
/// it converges to.
const ON_BOUND: f64 = 1e-6;

/// A restart's objective replaces the solution's only when lower by this fraction of it.
const RESTART_IMPROVEMENT: f64 = 1e-8;

/// One frame's outcome; slices borrow the tracker.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackedFrame<'a> {
    /// The configuration kept (len nq), rad and m.
    pub q: &'a [f64],
    /// Unweighted error per target at `q`, in target order (as [`super::IkReport::target_errors`]).
    pub target_errors: &'a [f64],
    /// The weighted objective `Σᵢ wᵢ |eᵢ|²` at `q`.
    pub objective: f64,
    /// Why the solve that found `q` stopped.
    pub status: IkStatus,
    /// Iterations of every solve of the frame, restarts included.
    pub iterations: usize,
    /// Restarts run, each from one of the starts above (0 when the first solution rested on no
    /// bound, or no restart was due).
    pub restarts: usize,
    /// Whether a restart found a lower objective than the solve from the previous frame.
    pub improved: bool,
}

/// A solution and its errors.
#[derive(Debug, Clone)]
struct Candidate {
    q: Vec<f64>,
    errors: Vec<f64>,
    objective: f64,
    status: IkStatus,
}

/// The solver and what its solves share.
#[derive(Debug, Clone)]
struct Solves {
    workspace: IkWorkspace,
    bounded: Vec<bool>,
    unbounded: Vec<bool>,
    held: Vec<bool>,
    /// The last solve's result.
    trial: Candidate,
}

impl Solves {
    /// One solve from `from` into `trial`, bounded or not, with the coordinates of `held` held.
    fn solve(
        &mut self,
        model: &Model,
        targets: &[IkTarget],
        from: &[f64],
        bounded: bool,
        settings: &IkSettings,
        iterations: &mut usize,
    ) -> Result<(), KinematicsError> {
        let bounds = if bounded {
            &self.bounded
        } else {
            &self.unbounded
        };
        self.workspace.set_bounded(bounds)?;
        self.workspace.set_held(&self.held)?;
        let report = inverse_kinematics(model, &mut self.workspace, targets, from, settings)?;
        *iterations += report.iterations;
        self.trial.q.copy_from_slice(report.q);
        self.trial.errors.clear();
        self.trial.errors.extend_from_slice(report.target_errors);
        self.trial.status = report.status;
        self.trial.objective = targets
            .iter()
            .zip(report.target_errors)
            .map(|(t, e)| t.weight() * e * e)
            .sum();
        Ok(())
    }
}

/// Solves the frames of a trial one after the other (see the module documentation); every buffer
/// is allocated once, by [`IkTracker::new`].
#[derive(Debug, Clone)]
pub struct IkTracker {
    solves: Solves,
    /// Per body: the joints with a free coordinate between it and ground.
    body_depth: Vec<usize>,
    /// Per coordinate: its joint's child's depth.
    coordinate_depth: Vec<usize>,
    /// The deepest body's depth: the number of stages of a staged start.
    depth: usize,
    /// The next frame's start (the last frame's solution, or the pose given to `restart_from`).
    q: Vec<f64>,
    /// Whether the next frame starts cold from `q`.
    cold: bool,
    /// Starts of the restarts.
    from: Vec<f64>,
    staged_targets: Vec<IkTarget>,
    best: Candidate,
    /// Per coordinate: −1 at its lower bound, +1 at its upper bound, 0 inside (or unbounded).
    active: Vec<i8>,
    last_active: Vec<i8>,
    interval: usize,
    waited: usize,
}

impl IkTracker {
    /// A tracker for `model` and up to `n_targets` targets per frame, every coordinate bounded
    /// (see [`IkTracker::set_bounded`]), whose first frame starts from the default configuration.
    pub fn new(model: &Model, n_targets: usize) -> Self {
        let n = model.coordinates().len();
        let bodies = model.bodies().len();
        let mut moves = vec![false; bodies];
        for c in model.coordinates().iter().filter(|c| !c.locked) {
            moves[model.joints()[c.joint.0].child.0] = true;
        }
        // Bodies are in depth-first order, each after its parent.
        let mut body_depth = vec![0; bodies];
        for b in 1..bodies {
            if let Some(joint) = model.parent_joint(BodyId(b)) {
                body_depth[b] = body_depth[joint.parent.0] + usize::from(moves[b]);
            }
        }
        let coordinate_depth = model
            .coordinates()
            .iter()
            .map(|c| body_depth[model.joints()[c.joint.0].child.0])
            .collect();
        let depth = body_depth.iter().copied().max().unwrap_or(0);
        let candidate = || Candidate {
            q: vec![0.0; model.nq()],
            errors: Vec::with_capacity(n_targets),
            objective: f64::INFINITY,
            status: IkStatus::Stationary,
        };
        IkTracker {
            solves: Solves {
                workspace: IkWorkspace::new(model, n_targets),
                bounded: vec![true; n],
                unbounded: vec![false; n],
                held: vec![false; n],
                trial: candidate(),
            },
            body_depth,
            coordinate_depth,
            depth,
            q: model.default_configuration(),
            cold: true,
            from: vec![0.0; model.nq()],
            staged_targets: Vec::with_capacity(n_targets),
            best: candidate(),
            active: vec![0; n],
            last_active: vec![0; n],
            interval: 1,
            waited: 0,
        }
    }

    /// Which coordinates stay inside their ranges (len: the model's coordinates), as
    /// [`IkWorkspace::set_bounded`]. Errors when the length is not the number of coordinates.
    pub fn set_bounded(&mut self, bounded: &[bool]) -> Result<(), KinematicsError> {
        self.solves.workspace.set_bounded(bounded)?;
        self.solves.bounded.copy_from_slice(bounded);
        Ok(())
    }

    /// The next frame starts cold from `q` (len nq), as the first frame does from the default
    /// configuration. Errors when the length is not the model's nq.
    pub fn restart_from(&mut self, q: &[f64]) -> Result<(), KinematicsError> {
        if q.len() != self.q.len() {
            return Err(KinematicsError::WrongLength {
                what: "IK tracker start",
                expected: self.q.len(),
                found: q.len(),
            });
        }
        self.q.copy_from_slice(q);
        self.cold = true;
        Ok(())
    }

    /// The largest number of targets a frame may have.
    pub fn max_targets(&self) -> usize {
        self.solves.workspace.max_targets()
    }

    /// Solves the next frame: `targets` reached from the last frame's solution (the first frame,
    /// or the first after [`IkTracker::restart_from`], from its start pose), with restarts when
    /// the solution rests on a range bound. `settings` as for [`inverse_kinematics`]. Errors as
    /// [`inverse_kinematics`] does.
    pub fn solve_frame(
        &mut self,
        model: &Model,
        targets: &[IkTarget],
        settings: &IkSettings,
    ) -> Result<TrackedFrame<'_>, KinematicsError> {
        let cold = std::mem::replace(&mut self.cold, false);
        let mut iterations = 0;
        self.solves.held.fill(false);
        self.solves
            .solve(model, targets, &self.q, true, settings, &mut iterations)?;
        std::mem::swap(&mut self.best, &mut self.solves.trial);

        let bounds = &self.solves.bounded;
        let on_bound = active_bounds(model, bounds, &self.best.q, &mut self.active);
        let (mut restarts, mut improved) = (0, false);
        if !on_bound || self.best.status == IkStatus::Reached {
            self.interval = 1;
            self.waited = 0;
            self.last_active.fill(0);
        } else {
            self.waited += 1;
            if cold || self.active != self.last_active || self.waited >= self.interval {
                (restarts, improved) =
                    self.restarts(model, targets, settings, cold, &mut iterations)?;
                self.waited = 0;
                self.interval = if improved {
                    1
                } else {
                    (2 * self.interval).min(MAX_RESTART_INTERVAL)
                };
            }
            active_bounds(
                model,
                &self.solves.bounded,
                &self.best.q,
                &mut self.last_active,
            );
        }
        self.q.copy_from_slice(&self.best.q);
        Ok(TrackedFrame {
            q: &self.best.q,
            target_errors: &self.best.errors,
            objective: self.best.objective,
            status: self.best.status,
            iterations,
            restarts,
            improved,
        })
    }

    /// The restarts of a frame whose solution `best` (from `q`) rests on a bound; returns how
    /// many solves from other starts ran and whether one replaced `best`.
    fn restarts(
        &mut self,
        model: &Model,
        targets: &[IkTarget],
        settings: &IkSettings,
        cold: bool,
        iterations: &mut usize,
    ) -> Result<(usize, bool), KinematicsError> {
        let (mut restarts, mut improved) = (0, false);
        self.from.copy_from_slice(&self.q);
        if cold && self.depth > 1 {
            // Outward from the root, each stage from the last; the full problem last.
            for stage in 1..self.depth {
                for (held, &depth) in self.solves.held.iter_mut().zip(&self.coordinate_depth) {
                    *held = depth > stage;
                }
                self.staged_targets.clear();
                let body_depth = &self.body_depth;
                self.staged_targets.extend(
                    targets
                        .iter()
                        .filter(|t| t.body().is_none_or(|b| body_depth[b.0] <= stage))
                        .cloned(),
                );
                if self.staged_targets.iter().all(|t| t.body().is_none()) {
                    continue;
                }
                let staged = &self.staged_targets;
                self.solves
                    .solve(model, staged, &self.from, true, settings, iterations)?;
                self.from.copy_from_slice(&self.solves.trial.q);
            }
            self.solves.held.fill(false);
            restarts += 1;
            self.solves
                .solve(model, targets, &self.from, true, settings, iterations)?;
            improved |= self.keep_if_better();
        }
        if cold {
            // The free optimum's basin, projected into the box (each solve projects its start).
            restarts += 1;
            self.solves
                .solve(model, targets, &self.from, false, settings, iterations)?;
            self.from.copy_from_slice(&self.solves.trial.q);
            self.solves
                .solve(model, targets, &self.from, true, settings, iterations)?;
            improved |= self.keep_if_better();
        }
        // The coordinates still on bounds from the middle of their ranges.
        active_bounds(model, &self.solves.bounded, &self.best.q, &mut self.active);
        self.from.copy_from_slice(&self.best.q);
        let mut moved = false;
        for ((c, &side), held) in model
            .coordinates()
            .iter()
            .zip(&self.active)
            .zip(self.solves.held.iter_mut())
        {
            let mid = 0.5 * (c.range[0] + c.range[1]);
            *held = false;
            if let (Some(i), true) = (c.q_index, side != 0 && mid.is_finite()) {
                self.from[i] = mid;
                *held = true;
                moved = true;
            }
        }
        if moved {
            restarts += 1;
            // The rest fitted with those held there first, then everything.
            self.solves
                .solve(model, targets, &self.from, true, settings, iterations)?;
            self.from.copy_from_slice(&self.solves.trial.q);
            self.solves.held.fill(false);
            self.solves
                .solve(model, targets, &self.from, true, settings, iterations)?;
            improved |= self.keep_if_better();
        }
        Ok((restarts, improved))
    }

    /// Keeps the last solve when its objective is clearly lower than `best`'s.
    fn keep_if_better(&mut self) -> bool {
        let trial = &self.solves.trial;
        let better = trial.objective < self.best.objective * (1.0 - RESTART_IMPROVEMENT);
        if better {
            std::mem::swap(&mut self.best, &mut self.solves.trial);
        }
        better
    }
}

/// Marks in `active` every bounded, unlocked coordinate of `q` on a bound (within [`ON_BOUND`]:
/// −1 lower, +1 upper); true when there is one.
fn active_bounds(model: &Model, bounded: &[bool], q: &[f64], active: &mut [i8]) -> bool {
    let mut any = false;
    for ((c, &b), side) in model
        .coordinates()
        .iter()
        .zip(bounded)
        .zip(active.iter_mut())
    {
        *side = match (b && !c.locked, c.q_index) {
            (true, Some(i)) if q[i] <= c.range[0] + ON_BOUND => -1,
            (true, Some(i)) if q[i] >= c.range[1] - ON_BOUND => 1,
            _ => 0,
        };
        any |= *side != 0;
    }
    any
}
