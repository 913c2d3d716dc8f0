use super::model::{BodyId, Model};
use crate::spatial::{Force, Motion, SpatialInertia, Transform};

/// Every buffer the kinematics algorithms write, allocated once for one [`Model`] and reused:
/// hot paths allocate nothing per call. A worker thread gets its own `Data`.
#[derive(Debug, Clone)]
pub struct Data {
    /// `λ_T_i`: pose of body i in the frame of its parent's carrier (its parent in the moving tree:
    /// the body its parent is welded to, or the parent itself).
    pub(crate) pose_in_parent: Vec<Transform>,
    /// `0_T_i`: pose of body i in ground (carriers only; a welded body is placed from its
    /// carrier on request).
    pub(crate) body_pose: Vec<Transform>,
    /// Per body: the body it is welded to and moves with, and its constant pose there (copied
    /// from the model's moving tree so that the accessors can place welded bodies).
    carrier: Vec<usize>,
    pose_in_carrier: Vec<Transform>,
    /// Columns of the joints' motion subspaces `S`, one per velocity index, in the child body frame.
    pub(crate) motion_subspace: Vec<Motion>,
    /// Joint velocity-product terms `c_J = Ṡ q̇` per body, child body frame.
    pub(crate) joint_bias: Vec<Motion>,
    /// Body twists in their own frames.
    pub(crate) body_velocity: Vec<Motion>,
    /// Body spatial accelerations in their own frames.
    pub(crate) body_acceleration: Vec<Motion>,
    /// Generalized forces from inverse dynamics, len nv.
    pub(crate) tau: Vec<f64>,
    /// Spatial force each joint with degrees of freedom transmits to the subtree it carries, child
    /// body frame.
    pub(crate) joint_force: Vec<Force>,
    /// External loads as spatial forces, body frames: a welded body's own, a carrier's own plus
    /// those of the bodies welded to it. All zero when `has_external` is false.
    pub(crate) external_force: Vec<Force>,
    pub(crate) has_external: bool,
    /// Joint-space mass matrix, nv × nv.
    pub(crate) mass_matrix: nalgebra::DMatrix<f64>,
    /// The mass-matrix columns `I^c S` of the CRBA, per velocity index, in the frame they have
    /// been carried to.
    pub(crate) crba_forces: Vec<Force>,
    /// Composite rigid-body inertias, body frames.
    pub(crate) composite_inertia: Vec<SpatialInertia>,
    /// Articulated-body inertias `IA` and bias forces `pA` ([angular; linear] order), body frames.
    pub(crate) articulated_inertia: Vec<nalgebra::Matrix6<f64>>,
    pub(crate) articulated_bias: Vec<nalgebra::Vector6<f64>>,
    /// `U = IA S` per velocity index, `D⁻¹` per joint (top-left nv × nv block), `u = τ − Sᵀ pA`.
    pub(crate) aba_u: Vec<nalgebra::Vector6<f64>>,
    pub(crate) aba_d_inv: Vec<nalgebra::Matrix6<f64>>,
    pub(crate) aba_small_u: Vec<f64>,
    /// Accelerations from forward dynamics, len nv.
    pub(crate) ddq: Vec<f64>,
    /// Two 3 × nv point-Jacobian buffers for path (muscle) kinematics.
    pub(crate) path_jacobians: [nalgebra::DMatrix<f64>; 2],
    /// The configuration of the last pass that placed the bodies in ground (len nq): conditional
    /// and moving path points read their coordinates from it.
    pub(crate) q: Vec<f64>,
    /// sin and cos of every entry of the configuration of the last kinematics pass (len nq).
    pub(crate) q_sin: Vec<f64>,
    pub(crate) q_cos: Vec<f64>,
    /// Buffers for muscle paths: active points, wrapping, the path's vertices.
    pub(crate) path_workspace: crate::kinematics::PathWorkspace,
}

impl Data {
    /// Buffers sized for `model`.
    pub fn new(model: &Model) -> Self {
        let nb = model.bodies().len();
        // Joints about a coordinate axis have a constant motion subspace (the kinematics pass
        // leaves it alone); the others are written on every pass.
        let mut motion_subspace = vec![Motion::zero(); model.nv()];
        for (joint, axis) in model.joints().iter().zip(&model.tree.coordinate_axis) {
            if let Some(a) = axis {
                motion_subspace[joint.v_start] = Motion {
                    angular: crate::spatial::Vec3::ith(*a, 1.0),
                    linear: crate::spatial::Vec3::zeros(),
                };
            }
        }
        Data {
            pose_in_parent: vec![Transform::identity(); nb],
            body_pose: vec![Transform::identity(); nb],
            carrier: model.tree.carrier.clone(),
            pose_in_carrier: model.tree.pose_in_carrier.clone(),
            motion_subspace,
            joint_bias: vec![Motion::zero(); nb],
            body_velocity: vec![Motion::zero(); nb],
            body_acceleration: vec![Motion::zero(); nb],
            tau: vec![0.0; model.nv()],
            joint_force: vec![Force::zero(); nb],
            external_force: vec![Force::zero(); nb],
            has_external: false,
            mass_matrix: nalgebra::DMatrix::zeros(model.nv(), model.nv()),
            crba_forces: vec![Force::zero(); model.nv()],
            composite_inertia: vec![SpatialInertia::default(); nb],
            articulated_inertia: vec![nalgebra::Matrix6::zeros(); nb],
            articulated_bias: vec![nalgebra::Vector6::zeros(); nb],
            aba_u: vec![nalgebra::Vector6::zeros(); model.nv()],
            aba_d_inv: vec![nalgebra::Matrix6::zeros(); nb],
            aba_small_u: vec![0.0; model.nv()],
            ddq: vec![0.0; model.nv()],
            path_jacobians: [
                nalgebra::DMatrix::zeros(3, model.nv()),
                nalgebra::DMatrix::zeros(3, model.nv()),
            ],
            q: model.default_configuration(),
            q_sin: vec![0.0; model.nq()],
            q_cos: vec![1.0; model.nq()],
            path_workspace: crate::kinematics::PathWorkspace::new(model),
        }
    }

    /// Pose of a body in ground from the last forward-kinematics call (a body welded to another is
    /// placed from the body that carries it). The dynamics algorithms (RNEA, CRBA, ABA) work in
    /// body frames and leave poses in ground alone.
    pub fn body_pose(&self, body: BodyId) -> Transform {
        let c = self.carrier[body.0];
        if c == body.0 {
            self.body_pose[c]
        } else {
            self.body_pose[c].compose(&self.pose_in_carrier[body.0])
        }
    }

    /// The configuration (len nq, rad and m) of the last forward-kinematics call, the default
    /// configuration before the first.
    pub fn configuration(&self) -> &[f64] {
        &self.q
    }

    /// Twist of a body in its own frame (angular rad/s, linear m/s of the body origin), from the
    /// last velocity-level forward kinematics (or dynamics) call.
    pub fn body_velocity(&self, body: BodyId) -> Motion {
        let c = self.carrier[body.0];
        if c == body.0 {
            self.body_velocity[c]
        } else {
            self.pose_in_carrier[body.0].act_inv(&self.body_velocity[c])
        }
    }

    /// Spatial acceleration of a body in its own frame (Featherstone 2008 §2.11), from the last
    /// [`crate::kinematics::forward_kinematics_acceleration`] call. After [`crate::dynamics::rnea`]
    /// or [`crate::dynamics::aba`] it is relative to a frame falling with gravity (ground at `−g`).
    pub fn body_acceleration(&self, body: BodyId) -> Motion {
        let c = self.carrier[body.0];
        if c == body.0 {
            self.body_acceleration[c]
        } else {
            self.pose_in_carrier[body.0].act_inv(&self.body_acceleration[c])
        }
    }

    /// The mass matrix from the last [`crate::dynamics::crba`] call.
    pub fn mass_matrix(&self) -> &nalgebra::DMatrix<f64> {
        &self.mass_matrix
    }

    /// Column `k` of the motion subspace (velocity index `k`), in the frame of the body its joint moves.
    pub fn motion_subspace_column(&self, k: usize) -> &Motion {
        &self.motion_subspace[k]
    }
}
