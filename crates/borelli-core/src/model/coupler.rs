//! Coordinate couplers: a dependent coordinate that follows a function of an independent one,
//! `q_dep = f(q_ind)` (OpenSim's `CoordinateCouplerConstraint`, Seth et al. 2011; the knee's
//! translations and the patella of Rajagopal et al. 2015 follow the knee angle this way).
//!
//! A coupler removes one degree of freedom: kinematics that set coordinates apply
//! [`Model::enforce_couplers`], a joint trajectory moves each dependent coordinate with its
//! velocity and acceleration by the chain rule ([`Model::enforce_coupler_motion`]), and inverse kinematics eliminates the dependent coordinate, its
//! Jacobian column carried to the independent one's by the chain rule
//! `∂e/∂q_ind += f'(q_ind) ∂e/∂q_dep` ([`Model::coupler_slopes`]). Inverse dynamics ignores
//! couplers, as OpenSim's does, so a dependent coordinate keeps its own generalized force.

use std::collections::HashMap;

use super::error::ModelError;
use super::function::{CoordinateFunction, PreparedFunction};
use super::joint::JointKind;
use super::model::{Coordinate, CoordinateId, Joint, Model};

/// A coupler to add, by coordinate names: `dependent = function(independent)`.
#[derive(Debug, Clone, PartialEq)]
pub struct CouplerSpec {
    /// Unique name among couplers.
    pub name: String,
    /// The coordinate that follows.
    pub dependent: String,
    /// The coordinate it follows.
    pub independent: String,
    /// `f`, of one variable (rad or m in, rad or m out).
    pub function: CoordinateFunction,
}

/// `q[dependent] = function(q[independent])`, in SI units (rad or m on both sides).
#[derive(Debug, Clone, PartialEq)]
pub struct CoordinateCoupler {
    /// Name, unique among couplers.
    pub name: String,
    /// The coordinate that follows.
    pub dependent: CoordinateId,
    /// The coordinate it follows (possibly itself the dependent of an earlier coupler).
    pub independent: CoordinateId,
    /// `f`, of one variable.
    pub function: CoordinateFunction,
    /// The coordinate at the end of the chain of couplers through `independent`: the free
    /// variable `dependent` finally follows.
    pub root: CoordinateId,
    /// `(q index of dependent, q index of independent)`.
    pub(crate) q_indices: (usize, usize),
    /// `(v index of dependent, v index of independent)`.
    pub(crate) v_indices: (usize, usize),
    /// Index in [`Model::couplers`] of the coupler whose dependent is `independent`.
    pub(crate) through: Option<usize>,
    /// `function`, its splines solved once.
    pub(crate) prepared: PreparedFunction,
}

impl Model {
    /// The couplers, ordered so that a coupler whose independent coordinate is another's
    /// dependent comes after that other.
    pub fn couplers(&self) -> &[CoordinateCoupler] {
        &self.couplers
    }

    /// The index in [`Model::couplers`] of the coupler that makes `coordinate` dependent.
    pub fn coupler_of(&self, coordinate: CoordinateId) -> Option<usize> {
        self.coupled.get(coordinate.0).copied().flatten()
    }

    /// Sets every dependent coordinate of `q` (len `nq`, rad and m) from its independent one,
    /// `q_dep = f(q_ind)`, chains in order. Allocates nothing.
    pub fn enforce_couplers(&self, q: &mut [f64]) {
        let mut gradient = [0.0];
        for c in &self.couplers {
            let (dep, ind) = c.q_indices;
            q[dep] = c.prepared.evaluate(&[q[ind]], &mut gradient);
        }
    }

    /// Sets every dependent coordinate's position, velocity and acceleration from its independent
    /// one's: `q_dep = f(q_ind)`, `q̇_dep = f'(q_ind) q̇_ind` and
    /// `q̈_dep = f''(q_ind) q̇_ind² + f'(q_ind) q̈_ind` (the chain rule), chains in order; `q` len
    /// `nq`, `v` and `a` len `nv`. Allocates nothing.
    pub fn enforce_coupler_motion(&self, q: &mut [f64], v: &mut [f64], a: &mut [f64]) {
        enforce_motion(&self.couplers, q, v, a);
    }

    /// The total derivative `d q_dep / d q_root` of each coupler at `q` (len `nq`), in
    /// [`Model::couplers`] order, into `slopes` (len `couplers().len()`): `f'(q_ind)` times the
    /// slope of the coupler `q_ind` follows, if any (the chain rule). Allocates nothing.
    pub fn coupler_slopes(&self, q: &[f64], slopes: &mut [f64]) {
        let mut gradient = [0.0];
        for (i, c) in self.couplers.iter().enumerate() {
            let (_, ind) = c.q_indices;
            gradient[0] = 0.0;
            c.prepared.evaluate(&[q[ind]], &mut gradient);
            slopes[i] = gradient[0] * c.through.map_or(1.0, |p| slopes[p]);
        }
    }
}

/// [`Model::enforce_coupler_motion`] for `couplers` (in [`Model::couplers`] order).
pub(crate) fn enforce_motion(
    couplers: &[CoordinateCoupler],
    q: &mut [f64],
    v: &mut [f64],
    a: &mut [f64],
) {
    let mut slope = [0.0];
    for c in couplers {
        let ((q_dep, q_ind), (v_dep, v_ind)) = (c.q_indices, c.v_indices);
        let (x, rate) = (q[q_ind], v[v_ind]);
        slope[0] = 0.0;
        q[q_dep] = c.prepared.evaluate(&[x], &mut slope);
        let curvature = c.prepared.second_directional_derivative(&[x], &[rate]);
        v[v_dep] = slope[0] * rate;
        a[v_dep] = curvature + slope[0] * a[v_ind];
    }
}

/// Resolves the couplers' names, checks them, and orders chains; returns the couplers and, per
/// coordinate, the index of the coupler that makes it dependent.
pub(crate) fn resolve_couplers(
    specs: &[CouplerSpec],
    index: &HashMap<String, CoordinateId>,
    coordinates: &[Coordinate],
    joints: &[Joint],
) -> Result<(Vec<CoordinateCoupler>, Vec<Option<usize>>), ModelError> {
    let mut names = HashMap::new();
    let mut by_dependent: HashMap<CoordinateId, usize> = HashMap::new();
    let mut resolved = Vec::with_capacity(specs.len());
    for (i, s) in specs.iter().enumerate() {
        let bad = |what: String| ModelError::BadCoupler {
            coupler: s.name.clone(),
            what,
        };
        if names.insert(s.name.as_str(), i).is_some() {
            return Err(ModelError::DuplicateName {
                kind: "coordinate coupler",
                name: s.name.clone(),
            });
        }
        let coordinate = |role: &str, name: &str| -> Result<(CoordinateId, usize), ModelError> {
            let id = *index
                .get(name)
                .ok_or_else(|| bad(format!("{role} coordinate '{name}' does not exist")))?;
            let c = &coordinates[id.0];
            let joint = &joints[c.joint.0];
            match (c.q_index, &joint.kind) {
                (Some(qi), kind) if !matches!(kind, JointKind::Spherical | JointKind::Free) => {
                    Ok((id, qi))
                }
                _ => Err(bad(format!(
                    "{role} coordinate '{name}' belongs to joint '{}', a ball or free joint \
                     whose configuration is not its coordinates",
                    joint.name
                ))),
            }
        };
        let (dependent, dep_q) = coordinate("dependent", &s.dependent)?;
        let (independent, ind_q) = coordinate("independent", &s.independent)?;
        if dependent == independent {
            return Err(bad(format!(
                "coordinate '{}' cannot follow itself",
                s.dependent
            )));
        }
        s.function.validate().map_err(bad)?;
        if s.function.arity() > 1 {
            return Err(bad(format!(
                "its function reads {} coordinates; a coupler follows one independent coordinate",
                s.function.arity()
            )));
        }
        if let Some(&first) = by_dependent.get(&dependent) {
            return Err(bad(format!(
                "coordinate '{}' is already the dependent of coupler '{}'",
                s.dependent, specs[first].name
            )));
        }
        by_dependent.insert(dependent, i);
        resolved.push((dependent, dep_q, independent, ind_q));
    }
    // Order chains: a coupler comes after the coupler its independent coordinate follows.
    let mut order: Vec<usize> = Vec::with_capacity(specs.len());
    let mut placed = vec![false; specs.len()];
    while order.len() < specs.len() {
        let before = order.len();
        for i in 0..specs.len() {
            let ready = match by_dependent.get(&resolved[i].2) {
                Some(&p) => placed[p],
                None => true,
            };
            if !placed[i] && ready {
                placed[i] = true;
                order.push(i);
            }
        }
        if order.len() == before {
            let i = (0..specs.len()).find(|&i| !placed[i]).unwrap_or(0);
            return Err(ModelError::BadCoupler {
                coupler: specs[i].name.clone(),
                what: "its coordinates follow each other in a cycle".into(),
            });
        }
    }
    let mut position = vec![0; specs.len()];
    for (k, &i) in order.iter().enumerate() {
        position[i] = k;
    }
    let mut couplers: Vec<CoordinateCoupler> = Vec::with_capacity(specs.len());
    let mut coupled = vec![None; coordinates.len()];
    for &i in &order {
        let (dependent, dep_q, independent, ind_q) = resolved[i];
        let through = by_dependent.get(&independent).map(|&p| position[p]);
        let root = through.map_or(independent, |p| couplers[p].root);
        coupled[dependent.0] = Some(couplers.len());
        couplers.push(CoordinateCoupler {
            name: specs[i].name.clone(),
            dependent,
            independent,
            function: specs[i].function.clone(),
            root,
            q_indices: (dep_q, ind_q),
            v_indices: (
                coordinates[dependent.0].v_index,
                coordinates[independent.0].v_index,
            ),
            through,
            prepared: PreparedFunction::new(&specs[i].function),
        });
    }
    Ok((couplers, coupled))
}
