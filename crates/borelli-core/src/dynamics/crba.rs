//! Composite rigid-body algorithm for the joint-space mass matrix (Featherstone 2008 Table 6.2).
//!
//! `I^c_i = I_i + Σ_children λT_c I^c_c`; for each joint i, `F = I^c_i S_i`, `M_ii = S_iᵀ F`, then up
//! the path to ground `F ← λT_j F`, `M_ij = S_jᵀ F`, `M_ji = M_ijᵀ` — computed in one pass leaves
//! first, each joint carrying its composite inertia and the columns of its whole subtree to its
//! parent at once (Carpentier et al. 2019). Where a motion-subspace column is a unit vector of its
//! body frame (a revolute joint about a coordinate axis, a free or ball joint), `I S` is a column of
//! `I` and `Sᵀ F` an entry of `F`, as in Pinocchio's joint models. Where a joint's pose in its
//! parent is a rotation `R_a(θ)` about a coordinate axis followed by a translation (a URDF joint
//! with no `rpy`, most OpenSim pin joints), carrying to the parent rotates only the two components
//! across the axis: `(R v)_b = c v_b − s v_d`, `(R v)_d = s v_b + c v_d` with (a, b, d) cyclic, and
//! `R I Rᵀ` changes five of the six distinct entries of `I` in closed form.

use crate::kinematics::{carrier_kinematics, CarrierPass, KinematicsError};
use crate::model::{Data, Model};
use crate::spatial::{Force, Motion, SpatialInertia, Vec3};

/// Mass matrix M(q) (nv × nv, kg·m² / kg / kg·m), symmetric positive definite for a model whose
/// bodies all have mass; `q` len nq.
pub fn crba<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
) -> Result<&'d nalgebra::DMatrix<f64>, KinematicsError> {
    let pass = CarrierPass {
        ground_acceleration: Motion::zero(),
        world_poses: false,
    };
    carrier_kinematics(model, data, q, None, None, pass)?;
    let tree = &model.tree;
    for &j in &tree.joints {
        data.composite_inertia[j + 1] = tree.lumped_inertia[j + 1];
    }
    // Leaves to root (Pinocchio's order): when joint i is reached its subtree has been added into
    // I^c_i. Its columns F = I^c_i S_i join the columns of its subtree, all in body i's frame; row
    // block i of M is S_iᵀ F over the subtree, and both I^c_i and the block are carried to the
    // parent. Only this function writes the mass matrix and it writes the same entries on every
    // call; the others stay at the zeros of `Data::new`.
    let nv = model.nv();
    let slot = &tree.unit_slot;
    let Data {
        composite_inertia,
        crba_forces: forces,
        mass_matrix,
        motion_subspace: s,
        pose_in_parent,
        q_sin,
        q_cos,
        ..
    } = data;
    let m = mass_matrix.as_mut_slice();
    for &j in tree.joints.iter().rev() {
        let i = j + 1;
        let inertia = composite_inertia[i];
        for k in tree.dofs[i].clone() {
            forces[k] = match slot[k] {
                Some(e) => inertia_column(&inertia, e),
                None => inertia.apply(&s[k]),
            };
        }
        let subtree = tree.subtree_dofs[i].clone();
        for l in tree.dofs[i].clone() {
            let columns = forces[subtree.clone()].iter().zip(subtree.clone());
            match slot[l] {
                Some(e) => {
                    for (f, c) in columns {
                        let x = if e < 3 { f.angular[e] } else { f.linear[e - 3] };
                        m[l + c * nv] = x;
                        m[c + l * nv] = x;
                    }
                }
                None => {
                    for (f, c) in columns {
                        let x = s[l].dot(f);
                        m[l + c * nv] = x;
                        m[c + l * nv] = x;
                    }
                }
            }
        }
        let parent = tree.parent[i];
        if parent == 0 {
            continue;
        }
        let x = &pose_in_parent[i];
        match elementary_axis(model, j) {
            Some(axis) => {
                let qi = model.joints()[j].q_start;
                let (sin, cos) = (q_sin[qi], q_cos[qi]);
                composite_inertia[parent] +=
                    inertia_about_axis(&inertia, axis, sin, cos, &x.translation);
                for f in &mut forces[subtree] {
                    *f = force_about_axis(f, axis, sin, cos, &x.translation);
                }
            }
            None => {
                composite_inertia[parent] += inertia.transform(x);
                for f in &mut forces[subtree] {
                    *f = x.act_force(f);
                }
            }
        }
    }
    Ok(&data.mass_matrix)
}

/// `I e`: the momentum of the unit motion `e` (entry `e` of [angular; linear]):
/// `(I_o e_a, e_a × h)` for a unit rotation, `(h × e_a, m e_a)` for a unit translation.
#[inline]
fn inertia_column(inertia: &SpatialInertia, e: usize) -> Force {
    let h = &inertia.first_moment;
    if e < 3 {
        Force {
            angular: inertia.rotational.column(e).into_owned(),
            linear: Vec3::ith(e, 1.0).cross(h),
        }
    } else {
        Force {
            angular: h.cross(&Vec3::ith(e - 3, 1.0)),
            linear: Vec3::ith(e - 3, inertia.mass),
        }
    }
}

/// The other two axes (b, d) of coordinate axis a, (a, b, d) cyclic.
#[inline(always)]
const fn others(axis: usize) -> (usize, usize) {
    match axis {
        0 => (1, 2),
        1 => (2, 0),
        _ => (0, 1),
    }
}

/// `R v` for the rotation R_a(θ) about coordinate axis a.
#[inline(always)]
fn rotate(v: &Vec3, b: usize, d: usize, s: f64, c: f64) -> Vec3 {
    let mut out = *v;
    out[b] = c * v[b] - s * v[d];
    out[d] = s * v[b] + c * v[d];
    out
}

/// `λX* f` for λT = (R_a(θ), p).
#[inline(always)]
fn force_about_axis(f: &Force, axis: usize, s: f64, c: f64, p: &Vec3) -> Force {
    match axis {
        0 => force_about::<0>(f, s, c, p),
        1 => force_about::<1>(f, s, c, p),
        _ => force_about::<2>(f, s, c, p),
    }
}

#[inline(always)]
fn force_about<const A: usize>(f: &Force, s: f64, c: f64, p: &Vec3) -> Force {
    let (b, d) = others(A);
    let lin = rotate(&f.linear, b, d, s, c);
    Force {
        angular: rotate(&f.angular, b, d, s, c) + p.cross(&lin),
        linear: lin,
    }
}

/// The inertia expressed in the parent for λT = (R_a(θ), p): `R I Rᵀ` mixes only rows and
/// columns b and d — `I'_bb = c² I_bb − 2cs I_bd + s² I_dd`, `I'_dd = s² I_bb + 2cs I_bd + c² I_dd`,
/// `I'_bd = cs (I_bb − I_dd) + (c² − s²) I_bd`, `I'_ba = c I_ba − s I_da`, `I'_da = s I_ba + c I_da`,
/// `I'_aa = I_aa` — then the shift to the parent's origin of [`SpatialInertia::transform`].
#[inline(always)]
fn inertia_about_axis(
    inertia: &SpatialInertia,
    axis: usize,
    s: f64,
    c: f64,
    p: &Vec3,
) -> SpatialInertia {
    match axis {
        0 => inertia_about::<0>(inertia, s, c, p),
        1 => inertia_about::<1>(inertia, s, c, p),
        _ => inertia_about::<2>(inertia, s, c, p),
    }
}

#[inline(always)]
fn inertia_about<const A: usize>(
    inertia: &SpatialInertia,
    s: f64,
    c: f64,
    p: &Vec3,
) -> SpatialInertia {
    let axis = A;
    let (b, d) = others(A);
    let i = &inertia.rotational;
    let (ibb, idd, ibd, iba, ida, iaa) = (
        i[(b, b)],
        i[(d, d)],
        i[(b, d)],
        i[(b, axis)],
        i[(d, axis)],
        i[(axis, axis)],
    );
    let (cc, ss, cs) = (c * c, s * s, c * s);
    let rbb = cc * ibb - 2.0 * cs * ibd + ss * idd;
    let rdd = ss * ibb + 2.0 * cs * ibd + cc * idd;
    let rbd = cs * (ibb - idd) + (cc - ss) * ibd;
    let rba = c * iba - s * ida;
    let rda = s * iba + c * ida;
    let u = rotate(&inertia.first_moment, b, d, s, c);
    let m = inertia.mass;
    // Shift: −(p uᵀ + u pᵀ) − m p pᵀ + (2 u·p + m |p|²) 1, entry by entry.
    let diagonal = 2.0 * u.dot(p) + m * p.norm_squared();
    let shift = |x: usize, y: usize| -(p[x] * u[y] + u[x] * p[y]) - m * p[x] * p[y];
    let mut rotational = crate::spatial::Mat3::zeros();
    rotational[(b, b)] = rbb + shift(b, b) + diagonal;
    rotational[(d, d)] = rdd + shift(d, d) + diagonal;
    rotational[(axis, axis)] = iaa + shift(axis, axis) + diagonal;
    let xbd = rbd + shift(b, d);
    let xba = rba + shift(b, axis);
    let xda = rda + shift(d, axis);
    rotational[(b, d)] = xbd;
    rotational[(d, b)] = xbd;
    rotational[(b, axis)] = xba;
    rotational[(axis, b)] = xba;
    rotational[(d, axis)] = xda;
    rotational[(axis, d)] = xda;
    SpatialInertia {
        mass: m,
        first_moment: u + m * p,
        rotational,
    }
}

/// The axis of joint j when its pose in the parent is a pure rotation about a coordinate axis
/// followed by a translation.
#[inline(always)]
fn elementary_axis(model: &Model, j: usize) -> Option<usize> {
    let tree = &model.tree;
    tree.coordinate_axis[j].filter(|_| tree.carrier_offset_is_translation[j])
}
