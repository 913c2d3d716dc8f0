//! The static equilibrium equations of a model in a pose (NotesBook §5.2, generalized): for every
//! analysed joint, the free body of the subtree it carries,
//!
//! `Σₘ tₘ wₘ + Σₖ ρₖ eₖ + w_ext = 0`,
//!
//! six rows (three — Fx, Fy, Mz — for a planar model) about the joint centre in ground axes. `wₘ` is
//! the wrench of a unit tension of muscle m on the subtree (each path segment pulls the point on the
//! subtree toward its neighbour), `eₖ` a basis of the reactions the joint's structure can carry (the
//! wrenches that do no work on its free coordinates: the null space of `Sᵀ`), `w_ext` gravity and
//! the external loads on the subtree. Unknowns `x = [t₁ … t_m, ρ…]` give `A x = b` with `b = −w_ext`.
//! Locked coordinates are held by the structure: their directions join the reactions.

use std::ops::Range;

use nalgebra::{DMatrix, DVector};

use super::StaticsError;
use crate::loads::{ExternalLoad, Wrench};
use crate::model::{BodyId, Data, JointId, Model, MuscleId};
use crate::spatial::Vec3;

/// Which joints to analyse and what loads to include.
#[derive(Debug, Clone, PartialEq)]
pub struct EquilibriumOptions {
    /// Include the weight of every segment (default true).
    pub gravity: bool,
    /// The joints whose free bodies are written; `None`: every joint with an unlocked coordinate.
    pub joints: Option<Vec<JointId>>,
}

impl Default for EquilibriumOptions {
    fn default() -> Self {
        EquilibriumOptions {
            gravity: true,
            joints: None,
        }
    }
}

/// One analysed joint: where its equations and reaction unknowns sit in the system.
#[derive(Debug, Clone, PartialEq)]
pub struct AnalysedJoint {
    /// The joint.
    pub joint: JointId,
    /// Joint centre in ground, m.
    pub centre: Vec3,
    /// Its rows in `A` and `b`.
    pub rows: Range<usize>,
    /// Its reaction unknowns' columns in `A`.
    pub reaction_columns: Range<usize>,
    /// Reaction basis wrenches `[Fx, Fy, Fz, Mx, My, Mz]` (unit length), one per reaction column.
    pub reaction_basis: Vec<[f64; 6]>,
}

/// The assembled equilibrium system of one pose.
#[derive(Debug, Clone)]
pub struct Equilibrium {
    /// Analysed joints in model order.
    pub joints: Vec<AnalysedJoint>,
    /// Coefficients, rows × (muscles + reactions).
    pub a: DMatrix<f64>,
    /// Right-hand side, `−w_ext`.
    pub b: DVector<f64>,
    /// Row names (`elbow Mz`).
    pub row_labels: Vec<String>,
    /// Unknown names: the muscles, then `elbow Fx`, ...
    pub unknown_labels: Vec<String>,
    /// Number of muscle unknowns (the first columns), the model's muscles in order.
    pub n_muscles: usize,
    /// Equations written in the XY plane only.
    pub planar: bool,
    /// Every joint's centre in ground, m.
    pub(crate) centres: Vec<Vec3>,
    /// Every joint's external wrench on its subtree (gravity and loads), about its centre.
    pub(crate) external: Vec<Wrench>,
    /// Every joint's unit-tension muscle wrenches on its subtree, `[joint][muscle]`.
    pub(crate) muscle_unit: Vec<Vec<Wrench>>,
}

const COMPONENTS: [&str; 6] = ["Fx", "Fy", "Fz", "Mx", "My", "Mz"];
/// The components a planar model's equations keep.
const PLANAR: [usize; 3] = [0, 1, 5];

/// Assembles the equilibrium equations at the pose of the last forward-kinematics call in `data`.
pub fn equilibrium(
    model: &Model,
    data: &Data,
    loads: &[ExternalLoad],
    options: &EquilibriumOptions,
) -> Result<Equilibrium, StaticsError> {
    for l in loads {
        l.check()?;
        if l.body.0 >= model.bodies().len() {
            return Err(StaticsError::BadInput {
                what: format!("{}: body #{} is not in the model", l.label, l.body.0),
            });
        }
    }
    let nj = model.joints().len();
    let nm = model.muscles().len();
    let centres: Vec<Vec3> = model
        .joints()
        .iter()
        .map(|j| {
            data.body_pose(j.child)
                .transform_point(&j.child_offset.translation)
        })
        .collect();
    // Joints on the path from a body to ground: the joints whose subtree holds the body.
    let path = |mut b: BodyId, f: &mut dyn FnMut(usize)| {
        while let Some(j) = model.parent_joint(b) {
            f(b.0 - 1);
            b = j.parent;
        }
    };
    let mut external = vec![Wrench::default(); nj];
    if options.gravity {
        let g = model.gravity();
        for (i, body) in model.bodies().iter().enumerate().skip(1) {
            if body.mass > 0.0 {
                let p = data
                    .body_pose(BodyId(i))
                    .transform_point(&body.centre_of_mass);
                path(BodyId(i), &mut |j| {
                    external[j] += Wrench::of_force(g * body.mass, &p, Vec3::zeros(), &centres[j])
                });
            }
        }
    }
    for l in loads {
        let (p, f, t) = l.in_ground(data);
        path(l.body, &mut |j| {
            external[j] += Wrench::of_force(f, &p, t, &centres[j])
        });
    }
    let mut muscle_unit = vec![vec![Wrench::default(); nm]; nj];
    // Each straight piece of a path pulls the bodies at its ends toward each other; an arc is
    // internal to its wrap surface's body.
    let mut workspace = crate::kinematics::PathWorkspace::new(model);
    for muscle in (0..nm).map(MuscleId) {
        let m = muscle.0;
        let route = crate::kinematics::compute_muscle_path(model, data, muscle, &mut workspace);
        for (i, w) in route.vertices().windows(2).enumerate() {
            let (a, b) = (&w[0], &w[1]);
            let (pa, pb) = (a.position, b.position);
            let d = pb - pa;
            if route.is_arc(i) || a.body == b.body || d.norm() < 1e-12 {
                continue;
            }
            let u = d.normalize();
            path(a.body, &mut |j| {
                muscle_unit[j][m] += Wrench::of_force(u, &pa, Vec3::zeros(), &centres[j])
            });
            path(b.body, &mut |j| {
                muscle_unit[j][m] += Wrench::of_force(-u, &pb, Vec3::zeros(), &centres[j])
            });
        }
    }

    let planar = model.is_planar();
    let comps: &[usize] = if planar { &PLANAR } else { &[0, 1, 2, 3, 4, 5] };
    let analysed: Vec<JointId> = match &options.joints {
        Some(list) => {
            if let Some(bad) = list.iter().find(|j| j.0 >= nj) {
                return Err(StaticsError::BadInput {
                    what: format!("joint #{} is not in the model", bad.0),
                });
            }
            list.clone()
        }
        None => (0..nj)
            .filter(|&j| {
                model.joints()[j]
                    .v_range()
                    .any(|k| !model.coordinates()[k].locked)
            })
            .map(JointId)
            .collect(),
    };
    let mut joints = Vec::with_capacity(analysed.len());
    let (mut rows, mut cols) = (0, nm);
    let mut row_labels = Vec::new();
    let mut unknown_labels: Vec<String> = model.muscles().iter().map(|m| m.name.clone()).collect();
    for &jid in &analysed {
        let joint = &model.joints()[jid.0];
        let c = centres[jid.0];
        // Free directions: the joint's unlocked motion-subspace columns as twists at the centre,
        // paired with wrenches [F; M] as [v; ω].
        let pose = data.body_pose(joint.child);
        let free: Vec<[f64; 6]> = joint
            .v_range()
            .filter(|&k| !model.coordinates()[k].locked)
            .map(|k| {
                let t = pose.act(data.motion_subspace_column(k));
                let v = t.linear + t.angular.cross(&c);
                [v.x, v.y, v.z, t.angular.x, t.angular.y, t.angular.z]
            })
            .collect();
        let basis = reaction_basis(&free, comps);
        for &k in comps {
            row_labels.push(format!("{} {}", joint.name, COMPONENTS[k]));
        }
        for (i, e) in basis.iter().enumerate() {
            let name = match e.iter().position(|&v| (v - 1.0).abs() < 1e-12) {
                Some(k) if e.iter().filter(|v| v.abs() > 1e-12).count() == 1 => {
                    COMPONENTS[k].to_string()
                }
                _ => format!("reaction {}", i + 1),
            };
            unknown_labels.push(format!("{} {name}", joint.name));
        }
        joints.push(AnalysedJoint {
            joint: jid,
            centre: c,
            rows: rows..rows + comps.len(),
            reaction_columns: cols..cols + basis.len(),
            reaction_basis: basis,
        });
        rows += comps.len();
        cols = nm
            + joints
                .iter()
                .map(|j: &AnalysedJoint| j.reaction_basis.len())
                .sum::<usize>();
    }
    let mut a = DMatrix::zeros(rows, cols);
    let mut b = DVector::zeros(rows);
    for aj in &joints {
        let j = aj.joint.0;
        let ext = external[j].components();
        for (r, &k) in comps.iter().enumerate() {
            let row = aj.rows.start + r;
            b[row] = -ext[k];
            for m in 0..nm {
                a[(row, m)] = muscle_unit[j][m].components()[k];
            }
            for (e, col) in aj.reaction_basis.iter().zip(aj.reaction_columns.clone()) {
                a[(row, col)] = e[k];
            }
        }
    }
    Ok(Equilibrium {
        joints,
        a,
        b,
        row_labels,
        unknown_labels,
        n_muscles: nm,
        planar,
        centres,
        external,
        muscle_unit,
    })
}

/// An orthonormal basis of the wrenches (restricted to `comps`) that do no work on the `free` twists,
/// built by Gram–Schmidt from the unit components in the order Fx, Fy, Fz, Mx, My, Mz so that a
/// revolute joint's reactions are plain components (Fx, Fy, Fz, Mx, My for a hinge about Z).
fn reaction_basis(free: &[[f64; 6]], comps: &[usize]) -> Vec<[f64; 6]> {
    let restrict = |v: &[f64; 6]| -> [f64; 6] {
        let mut out = [0.0; 6];
        for &k in comps {
            out[k] = v[k];
        }
        out
    };
    let dot = |a: &[f64; 6], b: &[f64; 6]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let mut span: Vec<[f64; 6]> = Vec::new();
    let push = |v: [f64; 6], span: &mut Vec<[f64; 6]>| -> bool {
        let mut w = v;
        for _ in 0..2 {
            for s in span.iter() {
                let d = dot(&w, s);
                for i in 0..6 {
                    w[i] -= d * s[i];
                }
            }
        }
        let n = dot(&w, &w).sqrt();
        if n > 1e-9 {
            span.push(w.map(|x| x / n));
            true
        } else {
            false
        }
    };
    for f in free {
        push(restrict(f), &mut span);
    }
    let mut basis = Vec::new();
    for &k in comps {
        let mut e = [0.0; 6];
        e[k] = 1.0;
        let before = span.len();
        if push(e, &mut span) {
            let mut v = span[before];
            for x in v.iter_mut() {
                if x.abs() < 1e-14 {
                    *x = 0.0;
                }
            }
            basis.push(v);
        }
    }
    basis
}

impl Equilibrium {
    /// The wrench joint `joint` applies to the subtree it carries (on the child from the parent), about
    /// its centre in ground, for muscle tensions `tensions` (N, len = muscles): `−(w_ext + Σ tₘ wₘ)`.
    pub fn joint_wrench(&self, joint: JointId, tensions: &[f64]) -> Wrench {
        let j = joint.0;
        let mut w = self.external[j];
        for (m, t) in tensions.iter().enumerate() {
            w += self.muscle_unit[j][m] * *t;
        }
        -w
    }

    /// Centre of a joint in ground, m.
    pub fn centre(&self, joint: JointId) -> Vec3 {
        self.centres[joint.0]
    }

    /// Unit-tension wrench of a muscle on the subtree of `joint`, about its centre.
    pub fn muscle_wrench(&self, joint: JointId, muscle: usize) -> Wrench {
        self.muscle_unit[joint.0][muscle]
    }

    /// Gravity and external loads on the subtree of `joint`, about its centre.
    pub fn external_wrench(&self, joint: JointId) -> Wrench {
        self.external[joint.0]
    }
}
