//! A model drawn as a stick figure: its segments as lines from joint centre to joint centre and to
//! their landmarks, its muscles through their active path points, its joint centres, and a traced
//! point; at each pose the ground positions of every drawn point. What a viewer or an animation
//! draws, without the drawing.

use borelli_core::kinematics::path_point_position;
use borelli_core::model::{
    BodyId, Data, JointKind, Model, MuscleId, PathPointKind, PointId, PointKind,
};
use borelli_core::spatial::Vec3;

/// Where a drawn point is: fixed on a body (in its body frame), or a conditional or moving point
/// of a muscle path, placed at each pose.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Anchor {
    Fixed { body: BodyId, local: Vec3 },
    Path { muscle: MuscleId, index: usize },
}

/// What is drawn, as indices into the anchors whose positions each frame records.
#[derive(Debug, Clone, Default)]
pub struct StickFigure {
    anchors: Vec<Anchor>,
    /// Segment lines, as pairs of anchor indices.
    pub bones: Vec<(usize, usize)>,
    /// Muscle paths, as anchor indices from origin to insertion.
    pub muscles: Vec<Vec<usize>>,
    /// Joint centres (drawn as dots).
    pub joints: Vec<usize>,
    /// Joint centres fixed to ground (drawn with a ground symbol).
    pub fixed: Vec<usize>,
    /// Whether a joint to ground floats (free or planar): a floor is drawn at y = 0 instead.
    pub floor: bool,
    /// The traced end point, if any.
    pub trace: Option<usize>,
}

impl StickFigure {
    /// The stick figure of `model`: each body drawn from its joint centre to its children's joint
    /// centres, its landmarks and its muscle attachments; muscles through their active path points
    /// (drawn straight past the surfaces they wrap over).
    pub fn of(model: &Model, trace: Option<PointId>) -> StickFigure {
        let mut s = StickFigure::default();
        let add = |s: &mut StickFigure, a: Anchor| -> usize {
            if let Some(i) = s.anchors.iter().position(|b| *b == a) {
                return i;
            }
            s.anchors.push(a);
            s.anchors.len() - 1
        };
        // The joint centre of each body (where its parent joint sits), by body index.
        let mut centre = vec![None; model.bodies().len()];
        for j in model.joints() {
            let c = add(
                &mut s,
                Anchor::Fixed {
                    body: j.child,
                    local: j.child_offset.translation,
                },
            );
            centre[j.child.0] = Some(c);
            s.joints.push(c);
            if j.parent.0 == 0 {
                match j.kind {
                    JointKind::Free | JointKind::Planar => s.floor = true,
                    _ => s.fixed.push(c),
                }
            } else if let Some(p) = centre[j.parent.0] {
                s.bones.push((p, c));
            }
        }
        for p in model.points() {
            let Some(from) = centre[p.body.0] else {
                continue;
            };
            if !matches!(p.kind, PointKind::Landmark | PointKind::MuscleAttachment) {
                continue;
            }
            let to = add(
                &mut s,
                Anchor::Fixed {
                    body: p.body,
                    local: p.location,
                },
            );
            if to != from && !s.bones.contains(&(from, to)) {
                s.bones.push((from, to));
            }
        }
        for (m, muscle) in model.muscles().iter().enumerate() {
            let path = muscle
                .path
                .iter()
                .enumerate()
                .map(|(index, pp)| {
                    let p = model.point(pp.point);
                    let anchor = match pp.kind {
                        PathPointKind::Fixed => Anchor::Fixed {
                            body: p.body,
                            local: p.location,
                        },
                        _ => Anchor::Path {
                            muscle: MuscleId(m),
                            index,
                        },
                    };
                    add(&mut s, anchor)
                })
                .collect();
            s.muscles.push(path);
        }
        s.trace = trace.map(|id| {
            let p = model.point(id);
            add(
                &mut s,
                Anchor::Fixed {
                    body: p.body,
                    local: p.location,
                },
            )
        });
        s
    }

    /// Positions in ground of every anchor, from the poses of the last forward-kinematics call. A
    /// conditional path point out of its range sits on the active point before it (after it, for
    /// the origin), so that its two segments draw as one.
    pub fn positions(&self, model: &Model, data: &Data) -> Vec<Vec3> {
        self.anchors
            .iter()
            .map(|a| match *a {
                Anchor::Fixed { body, local } => data.body_pose(body).transform_point(&local),
                Anchor::Path { muscle, index } => {
                    let at = |k| path_point_position(model, data, muscle, k);
                    let n = model.muscle(muscle).path.len();
                    at(index)
                        .or_else(|| (0..index).rev().find_map(at))
                        .or_else(|| (index + 1..n).find_map(at))
                        .map_or(Vec3::zeros(), |p| p.position)
                }
            })
            .collect()
    }
}
