//! Muscle path kinematics for line-segment paths (origin, via points, insertion; NotesBook §4.2.1):
//! length `L = Σ |p_{k+1} − p_k|` over the points active at the pose, the line of action at the
//! insertion, and moment arms `r_j = −∂L/∂q_j` (Sherman, Seth & Delp 2013, *Proc. ASME IDETC*,
//! "What is a moment arm?"), computed exactly from point Jacobians:
//! `∂L/∂q = −Σ_k f_kᵀ ∂p_k/∂q`, with `f_k = e_k − e_{k−1}` the sum of the unit vectors from point k
//! toward its neighbours. A point fixed on its body has `∂p_k/∂q = J_k`; a moving point (OpenSim's
//! `MovingPathPoint`) adds `R_body R_frame (∂x/∂q, ∂y/∂q, ∂z/∂q)` from its location functions. A
//! conditional point (`ConditionalPathPoint`) is left out while its coordinate is outside its
//! range; the length jumps there and has no derivative, so the moment arms are those of the side
//! the pose is on.
//!
//! A muscle with wrap surfaces runs through the tangent points [`wrap_path`] finds: straight
//! pieces between the vertices, arcs over the surfaces. Its moment arms are the generalized force
//! of a unit tension along the straight pieces, each tangent point taken as fixed on its
//! surface's body (OpenSim's `computeMomentArm`): this equals `−∂L/∂q` when the arcs are exact
//! geodesics, since the tangent points' own motion along the surface then changes the length only
//! to second order (the envelope theorem), and differs from it as far as the wrapping
//! approximates a geodesic.

use super::jacobian::point_jacobian;
use super::wrap::{wrap_path, PathVertex, PlacedWrap, WrappedPath};
use super::KinematicsError;
use crate::model::{
    BodyId, CoordinateId, Data, JointKind, LocationFunction, Model, MuscleId, PathPoint,
    PathPointKind, Quadrant, WrapShape, CONDITIONAL_RANGE_TOLERANCE, MAX_PATH_WRAPS,
};
use crate::spatial::{Transform, Vec3};

/// A point of a muscle's path at the pose of the last forward-kinematics call.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathPosition {
    /// Index in [`crate::model::Muscle::path`].
    pub index: usize,
    /// The body the point lies on.
    pub body: BodyId,
    /// Location in the body frame, m (for a moving point, where its functions put it now).
    pub local: Vec3,
    /// Position in ground, m.
    pub position: Vec3,
}

/// Point `index` of a muscle's path at the pose of the last forward-kinematics call, `None` while
/// it is a conditional point whose coordinate lies outside its range.
pub fn path_point_position(
    model: &Model,
    data: &Data,
    muscle: MuscleId,
    index: usize,
) -> Option<PathPosition> {
    let path_point = &model.muscle(muscle).path[index];
    let point = model.point(path_point.point);
    let local = match &path_point.kind {
        PathPointKind::Fixed => point.location,
        PathPointKind::Conditional { coordinate, range } => {
            let c = coordinate_value(model, data, *coordinate);
            if c < range[0] - CONDITIONAL_RANGE_TOLERANCE
                || c > range[1] + CONDITIONAL_RANGE_TOLERANCE
            {
                return None;
            }
            point.location
        }
        PathPointKind::Moving(moving) => {
            let mut gradient = [0.0];
            let mut xyz = Vec3::zeros();
            for (x, l) in xyz.iter_mut().zip(&moving.location) {
                *x = evaluate(model, data, l, &mut gradient);
            }
            moving.frame.transform_point(&xyz)
        }
    };
    Some(PathPosition {
        index,
        body: point.body,
        local,
        position: data.body_pose(point.body).transform_point(&local),
    })
}

/// The points of a muscle's path active at the pose of the last forward-kinematics call, origin
/// first, before any wrapping. Allocates nothing.
pub fn active_path_points<'a>(
    model: &'a Model,
    data: &'a Data,
    muscle: MuscleId,
) -> impl Iterator<Item = PathPosition> + 'a {
    (0..model.muscle(muscle).path.len())
        .filter_map(move |k| path_point_position(model, data, muscle, k))
}

/// Where a vertex of a muscle's path comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VertexSource {
    /// The path point with this index in [`crate::model::Muscle::path`].
    Point(usize),
    /// A tangent point of the wrap with this index in [`crate::model::Muscle::wraps`].
    Tangent(usize),
}

/// A vertex of a muscle's path: an active path point, or a tangent point on a wrap surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathVertexPosition {
    /// What it is.
    pub source: VertexSource,
    /// The body it moves with (a wrap surface's body for a tangent point).
    pub body: BodyId,
    /// Location in the body frame, m.
    pub local: Vec3,
    /// Position in ground, m.
    pub position: Vec3,
}

/// A muscle's path at a pose: vertices from origin to insertion and the length, m. The piece
/// from vertex `i` to `i + 1` is an arc over a wrap surface when both are tangent points of the
/// same wrap, otherwise straight.
#[derive(Debug, Clone, Default)]
pub struct MusclePath {
    vertices: Vec<PathVertexPosition>,
    length: f64,
}

impl MusclePath {
    /// The vertices, origin first.
    pub fn vertices(&self) -> &[PathVertexPosition] {
        &self.vertices
    }
    /// Length: straight pieces plus arcs, m.
    pub fn length(&self) -> f64 {
        self.length
    }
    /// Whether the piece from vertex `piece` to `piece + 1` is an arc over a wrap surface.
    pub fn is_arc(&self, piece: usize) -> bool {
        matches!(
            (self.vertices[piece].source, self.vertices.get(piece + 1).map(|v| v.source)),
            (VertexSource::Tangent(a), Some(VertexSource::Tangent(b))) if a == b
        )
    }
}

/// The buffers a muscle path is computed in, sized once for a model: [`Data`] holds one; a
/// caller that has only `&Data` makes its own with [`PathWorkspace::new`].
#[derive(Debug, Clone, Default)]
pub struct PathWorkspace {
    points: Vec<Vec3>,
    active: Vec<usize>,
    wrapped: WrappedPath,
    path: MusclePath,
}

impl PathWorkspace {
    /// Buffers for the longest path and the most wraps of `model`'s muscles.
    pub fn new(model: &Model) -> Self {
        let points = model
            .muscles()
            .iter()
            .map(|m| m.path.len())
            .max()
            .unwrap_or(0);
        let wraps = model
            .muscles()
            .iter()
            .map(|m| m.wraps.len())
            .max()
            .unwrap_or(0);
        PathWorkspace {
            points: Vec::with_capacity(points),
            active: Vec::with_capacity(points),
            wrapped: WrappedPath::with_capacity(points, wraps),
            // The active points, then the wrapped path after them while it is rebuilt.
            path: MusclePath {
                vertices: Vec::with_capacity(2 * points + 2 * wraps),
                length: 0.0,
            },
        }
    }
}

/// A placeholder for the unused slots of the stack array of placed wraps.
const UNPLACED: WrapShape = WrapShape::Sphere { radius: 0.0 };

/// The path of a muscle at the pose of the last forward-kinematics call, computed in `workspace`:
/// the active points, wrapped over the muscle's surfaces in order ([`wrap_path`], as OpenSim's
/// `GeometryPath::applyWrapObjects`). Allocates nothing once `workspace` is sized for the model.
pub fn compute_muscle_path<'w>(
    model: &Model,
    data: &Data,
    muscle: MuscleId,
    workspace: &'w mut PathWorkspace,
) -> &'w MusclePath {
    let m = model.muscle(muscle);
    let w = workspace;
    w.points.clear();
    w.active.clear();
    w.path.vertices.clear();
    for p in active_path_points(model, data, muscle) {
        w.points.push(p.position);
        w.active.push(p.index);
        w.path.vertices.push(PathVertexPosition {
            source: VertexSource::Point(p.index),
            body: p.body,
            local: p.local,
            position: p.position,
        });
    }
    if m.wraps.is_empty() {
        w.path.length = w.points.windows(2).map(|s| (s[1] - s[0]).norm()).sum();
        return &w.path;
    }
    let mut placed = [PlacedWrap {
        shape: &UNPLACED,
        quadrant: Quadrant::All,
        pose: Transform::identity(),
        range: None,
    }; MAX_PATH_WRAPS];
    for (slot, wrap) in placed.iter_mut().zip(&m.wraps) {
        let object = model.wrap_object(wrap.wrap_object);
        *slot = PlacedWrap {
            shape: &object.shape,
            quadrant: object.quadrant,
            pose: data.body_pose(object.body).compose(&object.pose),
            range: wrap.range.map(|r| active_range(&w.active, r)),
        };
    }
    wrap_path(&w.points, &placed[..m.wraps.len()], &mut w.wrapped);
    // The active points' vertices are at the front of `path.vertices`; rebuild in path order.
    let n = w.points.len();
    for v in &w.wrapped.vertices {
        let vertex = match *v {
            PathVertex::Point(i) => w.path.vertices[i],
            PathVertex::Tangent { wrap, position } => {
                let body = model.wrap_object(m.wraps[wrap].wrap_object).body;
                PathVertexPosition {
                    source: VertexSource::Tangent(wrap),
                    body,
                    local: data.body_pose(body).inverse_transform_point(&position),
                    position,
                }
            }
        };
        w.path.vertices.push(vertex);
    }
    w.path.vertices.drain(..n);
    w.path.length = w.wrapped.length;
    &w.path
}

/// OpenSim's mapping of a wrap's range over all path points to the active ones: from the first
/// active point at or after its start to the last at or before its end (one point, so no
/// segment, when none is active there).
fn active_range(active: &[usize], [a, b]: [usize; 2]) -> [usize; 2] {
    let first = active.iter().position(|&k| k >= a).unwrap_or(active.len());
    let last = active.iter().rposition(|&k| k <= b);
    match last {
        Some(last) if last >= first => [first, last],
        _ => [first.min(active.len().saturating_sub(1)); 2],
    }
}

/// The path of a muscle at the pose of the last forward-kinematics call, in `data`'s workspace
/// (see [`compute_muscle_path`]).
pub fn muscle_path<'d>(model: &Model, data: &'d mut Data, muscle: MuscleId) -> &'d MusclePath {
    let mut workspace = std::mem::take(&mut data.path_workspace);
    compute_muscle_path(model, data, muscle, &mut workspace);
    data.path_workspace = workspace;
    &data.path_workspace.path
}

/// Length of a muscle path in the last computed pose, m: straight pieces through its active
/// points and tangent points, plus the arcs over its wrap surfaces.
pub fn muscle_length(model: &Model, data: &mut Data, muscle: MuscleId) -> f64 {
    muscle_path(model, data, muscle).length()
}

/// Unit direction of the muscle's pull on its insertion: from the insertion toward the previous
/// vertex of its path (an active point or a tangent point), in ground. `None` when those two
/// points coincide.
pub fn muscle_line_of_action(model: &Model, data: &mut Data, muscle: MuscleId) -> Option<Vec3> {
    let v = muscle_path(model, data, muscle).vertices();
    let n = v.len();
    let d = v.get(n.checked_sub(2)?)?.position - v[n - 1].position;
    let len = d.norm();
    (len > 1e-12).then(|| d / len)
}

/// Angle in the ground XY plane of [`muscle_line_of_action`], rad in (−π, π]: the NotesBook's
/// `φ_B = atan2(−y_b, −x_b)` for a muscle from the shoulder at the origin (§4.2.1).
pub fn muscle_angle(model: &Model, data: &mut Data, muscle: MuscleId) -> Option<f64> {
    muscle_line_of_action(model, data, muscle).map(|u| u.y.atan2(u.x))
}

/// Moment arms about every degree of freedom (len nv; m for rotational coordinates, the
/// dimensionless `−∂L/∂x` for translational ones), from the poses of the last forward-kinematics
/// call: `r = Σ_v (J_vᵀ f_v + m_v)` over the path's vertices, `f_v` the unit pulls along the
/// straight pieces at vertex v and `m_v` a moving point's own term (module doc). Without wraps this
/// is `−∂L/∂q` exactly. A piece of zero length contributes nothing. Allocates nothing (the
/// buffers live in `data`).
pub fn moment_arms(
    model: &Model,
    data: &mut Data,
    muscle: MuscleId,
    out: &mut [f64],
) -> Result<(), KinematicsError> {
    if out.len() != model.nv() {
        return Err(KinematicsError::WrongLength {
            what: "moment-arm buffer",
            expected: model.nv(),
            found: out.len(),
        });
    }
    out.fill(0.0);
    muscle_path(model, data, muscle);
    let workspace = std::mem::take(&mut data.path_workspace);
    let [mut jacobian, other] = std::mem::take(&mut data.path_jacobians);
    let path = &model.muscle(muscle).path;
    let mut result = Ok(());
    for (v, f) in pulls(&workspace.path) {
        result = point_jacobian(model, data, v.body, &v.local, &mut jacobian);
        if result.is_err() {
            break;
        }
        for (k, o) in out.iter_mut().enumerate() {
            *o += f.x * jacobian[(0, k)] + f.y * jacobian[(1, k)] + f.z * jacobian[(2, k)];
        }
        if let VertexSource::Point(k) = v.source {
            moving_term(model, data, &path[k], v.body, &f, |c, value| {
                out[model.coordinate(c).v_index] += value;
            });
        }
    }
    data.path_jacobians = [jacobian, other];
    data.path_workspace = workspace;
    result
}

/// The forces a unit tension of `muscle` applies to the bodies along its path at the pose of the
/// last forward-kinematics call, as OpenSim's `GeometryPath` applies a muscle's tension: at each
/// vertex, `f_v` (ground axes, N per N of tension) toward its neighbours along the straight
/// pieces, on the body the vertex moves with at its body-frame location; and, for a path point
/// that moves with coordinates, the generalized force `f_v · ∂p_v/∂q` it adds along them. Calls
/// `on_body(body, local point (m), force)` and `on_coordinate(coordinate, generalized force)`;
/// allocates nothing. Their generalized force is [`moment_arms`].
pub fn visit_muscle_pulls(
    model: &Model,
    data: &mut Data,
    muscle: MuscleId,
    mut on_body: impl FnMut(BodyId, &Vec3, &Vec3),
    mut on_coordinate: impl FnMut(CoordinateId, f64),
) {
    muscle_path(model, data, muscle);
    let workspace = std::mem::take(&mut data.path_workspace);
    let path = &model.muscle(muscle).path;
    for (v, f) in pulls(&workspace.path) {
        on_body(v.body, &v.local, &f);
        if let VertexSource::Point(k) = v.source {
            moving_term(model, data, &path[k], v.body, &f, &mut on_coordinate);
        }
    }
    data.path_workspace = workspace;
}

/// Each vertex of `path` with `f_v`, the sum of the unit vectors from it along its straight
/// pieces toward its neighbours (arcs and zero-length pieces left out); vertices with no pull are
/// skipped.
fn pulls(path: &MusclePath) -> impl Iterator<Item = (&PathVertexPosition, Vec3)> + '_ {
    let v = path.vertices();
    (0..v.len()).filter_map(move |i| {
        let mut f = Vec3::zeros();
        let mut toward = |j: usize| {
            let d = v[j].position - v[i].position;
            let len = d.norm();
            if len > 1e-12 {
                f += d / len;
            }
        };
        if i > 0 && !path.is_arc(i - 1) {
            toward(i - 1);
        }
        if i + 1 < v.len() && !path.is_arc(i) {
            toward(i + 1);
        }
        (f != Vec3::zeros()).then_some((&v[i], f))
    })
}

/// The geometric moment arm about a revolute or prismatic coordinate: the moment about the joint axis
/// (or force along it) of a unit tension acting on the bodies the joint moves, `Σ ((p_v − o) × f_v)·a`
/// with `f_v` the unit pulls at the path's vertices on those bodies (NotesBook §5.2's
/// `r_x sin φ − r_y cos φ`), plus `f_v · ∂p_v/∂q` for a moving point driven by this coordinate, so
/// that it equals [`moment_arms`]. `None` for other joint kinds.
pub fn moment_arm_geometric(
    model: &Model,
    data: &mut Data,
    muscle: MuscleId,
    coordinate: CoordinateId,
) -> Option<f64> {
    let c = model.coordinate(coordinate);
    let joint = &model.joints()[c.joint.0];
    let (revolute, axis_local) = match joint.kind {
        JointKind::Revolute { axis } => (true, axis),
        JointKind::Prismatic { axis } => (false, axis),
        _ => return None,
    };
    muscle_path(model, data, muscle);
    let data = &*data;
    let frame = data.body_pose(joint.parent).compose(&joint.parent_offset);
    // The axis is fixed in the joint frame; for a revolute joint also the point it passes through.
    let axis = frame.rotation * axis_local;
    let origin = data
        .body_pose(joint.child)
        .transform_point(&joint.child_offset.translation);
    let path = &model.muscle(muscle).path;
    let mut total = 0.0;
    for (v, f) in pulls(&data.path_workspace.path) {
        if let VertexSource::Point(k) = v.source {
            moving_term(model, data, &path[k], v.body, &f, |id, value| {
                if id == coordinate {
                    total += value;
                }
            });
        }
        if model.is_ancestor(joint.child, v.body) {
            total += if revolute {
                (v.position - origin).cross(&f).dot(&axis)
            } else {
                f.dot(&axis)
            };
        }
    }
    Some(total)
}

/// For a moving point, calls `sink(c, f · R_body R_frame ∂x/∂c)` for each location function and
/// its coordinate `c`; nothing for other points.
fn moving_term(
    model: &Model,
    data: &Data,
    path_point: &PathPoint,
    body: BodyId,
    f: &Vec3,
    mut sink: impl FnMut(CoordinateId, f64),
) {
    let PathPointKind::Moving(moving) = &path_point.kind else {
        return;
    };
    let rotation = data.body_pose(body).rotation * moving.frame.rotation;
    let mut gradient = [0.0];
    for (axis, l) in moving.location.iter().enumerate() {
        let Some(c) = l.coordinate else {
            continue;
        };
        evaluate(model, data, l, &mut gradient);
        sink(c, f.dot(&rotation.column(axis)) * gradient[0]);
    }
}

/// A location function at the coordinate values of the last pose; its derivative in `gradient`.
fn evaluate(model: &Model, data: &Data, l: &LocationFunction, gradient: &mut [f64; 1]) -> f64 {
    match l.coordinate {
        Some(c) => l
            .function
            .evaluate(&[coordinate_value(model, data, c)], gradient),
        None => {
            gradient[0] = 0.0;
            l.function.evaluate(&[], &mut [])
        }
    }
}

/// A coordinate's value in the last pose; the builder admits only coordinates that are entries of
/// `q` on path points.
fn coordinate_value(model: &Model, data: &Data, c: CoordinateId) -> f64 {
    model.coordinate(c).q_index.map_or(f64::NAN, |i| data.q[i])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::forward_kinematics;
    use crate::model::{
        BodySpec, CoordinateFunction, CoordinateSpec, JointSpec, ModelBuilder, MovingLocation,
        MuscleSpec, PathPointSpec, PathWrapSpec, PointKind, PointSpec, WrapMethod, WrapObjectSpec,
    };
    use crate::spatial::{Mat3, Transform};

    /// A link turning by θ about ground's Z: an origin O = (0, 1, 0) on ground, a via point
    /// V = (0.5, 0.5, 0) on ground that takes part while θ ∈ [0, 1], and an insertion on the link
    /// at x(θ) = 0.5 + 0.1 θ along it.
    fn model() -> Model {
        let mut b = ModelBuilder::new("moving");
        b.add_body(BodySpec {
            name: "link".into(),
            mass: 1.0,
            centre_of_mass: Vec3::zeros(),
            inertia: Mat3::identity() * 0.01,
        });
        b.add_joint(
            JointSpec::new(
                "hinge",
                JointKind::Revolute { axis: Vec3::z() },
                "ground",
                "link",
            )
            .with_coordinates(vec![CoordinateSpec::new("theta", [-3.0, 3.0])]),
        );
        for (name, body, location) in [
            ("O", "ground", Vec3::new(0.0, 1.0, 0.0)),
            ("V", "ground", Vec3::new(0.5, 0.5, 0.0)),
            ("I", "link", Vec3::new(0.5, 0.0, 0.0)),
        ] {
            b.add_point(PointSpec {
                name: name.into(),
                body: body.into(),
                location,
                kind: PointKind::MuscleAttachment,
            });
        }
        let constant = |value| LocationFunction {
            coordinate: None,
            function: CoordinateFunction::Constant { value },
        };
        b.add_muscle(MuscleSpec::through(
            "m",
            vec![
                PathPointSpec::fixed("O"),
                PathPointSpec {
                    point: "V".into(),
                    kind: PathPointKind::Conditional {
                        coordinate: "theta".into(),
                        range: [0.0, 1.0],
                    },
                },
                PathPointSpec {
                    point: "I".into(),
                    kind: PathPointKind::Moving(Box::new(MovingLocation {
                        frame: Transform::identity(),
                        location: [
                            LocationFunction {
                                coordinate: Some("theta".into()),
                                function: CoordinateFunction::Linear {
                                    slope: 0.1,
                                    intercept: 0.5,
                                },
                            },
                            constant(0.0),
                            constant(0.0),
                        ],
                    })),
                },
            ],
        ));
        b.build().unwrap()
    }

    fn length_and_arm(model: &Model, data: &mut Data, theta: f64) -> (f64, f64) {
        forward_kinematics(model, data, &[theta]).unwrap();
        let mut arm = [0.0];
        moment_arms(model, data, MuscleId(0), &mut arm).unwrap();
        (muscle_length(model, data, MuscleId(0)), arm[0])
    }

    #[test]
    fn moving_insertion_and_conditional_via_point_give_the_analytic_length_and_minus_dl_dq() {
        let model = model();
        let mut data = Data::new(&model);
        let o = Vec3::new(0.0, 1.0, 0.0);
        let v = Vec3::new(0.5, 0.5, 0.0);
        let insertion = |t: f64| Vec3::new(t.cos(), t.sin(), 0.0) * (0.5 + 0.1 * t);
        for theta in [-1.2, -0.4, 0.3, 0.8, 1.5, 2.4] {
            let (length, arm) = length_and_arm(&model, &mut data, theta);
            let via = (0.0..=1.0).contains(&theta);
            let expected = if via {
                (v - o).norm() + (insertion(theta) - v).norm()
            } else {
                (insertion(theta) - o).norm()
            };
            assert!((length - expected).abs() < 1e-14, "θ = {theta}");
            assert_eq!(
                active_path_points(&model, &data, MuscleId(0)).count(),
                2 + usize::from(via)
            );
            let h = 1e-6;
            let fd = -(length_and_arm(&model, &mut data, theta + h).0
                - length_and_arm(&model, &mut data, theta - h).0)
                / (2.0 * h);
            assert!((arm - fd).abs() < 1e-8, "θ = {theta}: {arm} vs {fd}");
            // The geometric moment arm carries the moving point's own term too.
            forward_kinematics(&model, &mut data, &[theta]).unwrap();
            let geometric =
                moment_arm_geometric(&model, &mut data, MuscleId(0), CoordinateId(0)).unwrap();
            assert!((geometric - arm).abs() < 1e-12, "θ = {theta}");
        }
    }

    #[test]
    fn a_conditional_point_switches_at_its_range_edges_with_opensims_tolerance() {
        let model = model();
        let mut data = Data::new(&model);
        let count = |data: &mut Data, theta: f64| {
            forward_kinematics(&model, data, &[theta]).unwrap();
            active_path_points(&model, data, MuscleId(0)).count()
        };
        assert_eq!(count(&mut data, 1.0 + 0.9e-5), 3);
        assert_eq!(count(&mut data, 1.0 + 1.1e-5), 2);
        assert_eq!(count(&mut data, -0.9e-5), 3);
        assert_eq!(count(&mut data, -1.1e-5), 2);
    }

    #[test]
    fn a_path_point_on_an_unknown_coordinate_is_a_build_error_naming_it() {
        let mut b = ModelBuilder::new("bad");
        b.add_point(PointSpec {
            name: "a".into(),
            body: "ground".into(),
            location: Vec3::zeros(),
            kind: PointKind::MuscleAttachment,
        });
        b.add_point(PointSpec {
            name: "b".into(),
            body: "ground".into(),
            location: Vec3::x(),
            kind: PointKind::MuscleAttachment,
        });
        b.add_muscle(MuscleSpec::through(
            "m",
            vec![
                PathPointSpec::fixed("a"),
                PathPointSpec {
                    point: "a".into(),
                    kind: PathPointKind::Conditional {
                        coordinate: "knee".into(),
                        range: [0.0, 1.0],
                    },
                },
                PathPointSpec::fixed("b"),
            ],
        ));
        let err = b.build().unwrap_err().to_string();
        assert!(
            err.contains("muscle 'm'") && err.contains("'knee'"),
            "{err}"
        );
    }

    /// A pulley: a cable from O = (−2, 0, 0) on ground under a cylinder of radius 0.5 on ground
    /// around the hinge axis, to I = 2 (cos θ, sin θ, 0) on the link. Length
    /// `2 √(4 − R²) + R (π + θ − 2 acos(R/2))`, and the moment arm is −R at every θ.
    #[test]
    fn a_cable_over_a_pulley_on_the_hinge_axis_has_moment_arm_minus_its_radius() {
        let radius = 0.5;
        let mut b = ModelBuilder::new("pulley");
        b.add_body(BodySpec {
            name: "link".into(),
            mass: 1.0,
            centre_of_mass: Vec3::zeros(),
            inertia: Mat3::identity() * 0.01,
        });
        b.add_joint(JointSpec::new(
            "hinge",
            JointKind::Revolute { axis: Vec3::z() },
            "ground",
            "link",
        ));
        for (name, body, location) in [
            ("O", "ground", Vec3::new(-2.0, 0.0, 0.0)),
            ("I", "link", Vec3::new(2.0, 0.0, 0.0)),
        ] {
            b.add_point(PointSpec {
                name: name.into(),
                body: body.into(),
                location,
                kind: PointKind::MuscleAttachment,
            });
        }
        b.add_wrap_object(WrapObjectSpec {
            name: "pulley".into(),
            body: "ground".into(),
            pose: Transform::identity(),
            shape: WrapShape::Cylinder {
                radius,
                length: 1.0,
            },
            quadrant: Quadrant::Negative(1),
        });
        b.add_muscle(
            MuscleSpec::new("cable", vec!["O".into(), "I".into()]).with_wraps(vec![PathWrapSpec {
                wrap_object: "pulley".into(),
                range: None,
                method: WrapMethod::Hybrid,
            }]),
        );
        let model = b.build().unwrap();
        let mut data = Data::new(&model);
        for theta in [0.1, 0.2, 0.3] {
            let (length, arm) = length_and_arm(&model, &mut data, theta);
            let expected = 2.0 * (4.0 - radius * radius).sqrt()
                + radius * (std::f64::consts::PI + theta - 2.0 * (radius / 2.0).acos());
            assert!(
                (length - expected).abs() < 1e-9,
                "θ = {theta}: {length} vs {expected}"
            );
            assert!((arm + radius).abs() < 1e-9, "θ = {theta}: {arm}");
            let path = muscle_path(&model, &mut data, MuscleId(0));
            assert_eq!(path.vertices().len(), 4);
            assert!(path.is_arc(1) && !path.is_arc(0) && !path.is_arc(2));
        }
    }

    #[test]
    fn a_wrap_over_an_unknown_surface_or_past_the_path_is_a_build_error_naming_it() {
        let build = |wrap: &str, range: Option<[usize; 2]>, radius: f64| {
            let mut b = ModelBuilder::new("bad");
            for (name, x) in [("a", 0.0), ("b", 1.0)] {
                b.add_point(PointSpec {
                    name: name.into(),
                    body: "ground".into(),
                    location: Vec3::new(x, 0.0, 0.0),
                    kind: PointKind::MuscleAttachment,
                });
            }
            b.add_wrap_object(WrapObjectSpec {
                name: "ball".into(),
                body: "ground".into(),
                pose: Transform::identity(),
                shape: WrapShape::Sphere { radius },
                quadrant: Quadrant::All,
            });
            b.add_muscle(
                MuscleSpec::new("m", vec!["a".into(), "b".into()]).with_wraps(vec![PathWrapSpec {
                    wrap_object: wrap.into(),
                    range,
                    method: WrapMethod::Hybrid,
                }]),
            );
            b.build().map(|_| ()).map_err(|e| e.to_string())
        };
        assert_eq!(build("ball", Some([0, 1]), 0.1), Ok(()));
        let unknown = build("cup", None, 0.1).unwrap_err();
        assert!(
            unknown.contains("muscle 'm'") && unknown.contains("'cup'"),
            "{unknown}"
        );
        let past = build("ball", Some([0, 2]), 0.1).unwrap_err();
        assert!(
            past.contains("muscle 'm'") && past.contains("0 and 2"),
            "{past}"
        );
        let flat = build("ball", None, f64::NAN).unwrap_err();
        assert!(
            flat.contains("wrap surface 'ball'") && flat.contains("radius"),
            "{flat}"
        );
    }
}
