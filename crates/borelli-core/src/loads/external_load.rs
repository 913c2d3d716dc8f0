use super::LoadError;
use crate::model::{BodyId, Data, Model};
use crate::spatial::Vec3;

/// The axes a load's force and torque are given in, and the frame of its point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LoadFrame {
    /// Ground axes (a weight, a push in a fixed direction); the point in the body frame.
    #[default]
    World,
    /// The axes of the body the load acts on (a force that turns with the segment); the point in
    /// the body frame.
    Body,
    /// Ground axes, and the point given in ground too: a force plate's reaction at its centre of
    /// pressure, which does not move with the body it acts on (OpenSim's `ExternalForce` with
    /// `point_expressed_in_body` and `force_expressed_in_body` both ground).
    GroundPoint,
}

/// An external force (and couple) acting at a point of a body: a load in the hand, a box, a push.
#[derive(Debug, Clone, PartialEq)]
pub struct ExternalLoad {
    /// What it is, for reports (`load at hand_tip`).
    pub label: String,
    /// The body it acts on.
    pub body: BodyId,
    /// Where it acts, m: in the body frame, or in ground for [`LoadFrame::GroundPoint`].
    pub point: Vec3,
    /// Force, N, in `frame` axes.
    pub force: Vec3,
    /// Couple, N·m, in `frame` axes.
    pub torque: Vec3,
    /// Axes of `force` and `torque`.
    pub frame: LoadFrame,
}

impl ExternalLoad {
    /// A force in ground axes at a named point of the model (`hand_tip`).
    pub fn at_point(model: &Model, point: &str, force: Vec3) -> Result<Self, LoadError> {
        let id = model
            .point_id(point)
            .ok_or_else(|| LoadError::UnknownPoint {
                name: point.into(),
                known: model
                    .points()
                    .iter()
                    .map(|p| p.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            })?;
        let p = model.point(id);
        let load = ExternalLoad {
            label: format!("load at {point}"),
            body: p.body,
            point: p.location,
            force,
            torque: Vec3::zeros(),
            frame: LoadFrame::World,
        };
        load.check()?;
        Ok(load)
    }

    /// Rejects non-finite values.
    pub fn check(&self) -> Result<(), LoadError> {
        if self
            .point
            .iter()
            .chain(self.force.iter())
            .chain(self.torque.iter())
            .any(|v| !v.is_finite())
        {
            return Err(LoadError::NotFinite {
                label: self.label.clone(),
            });
        }
        Ok(())
    }

    /// Point of application, force and couple in ground axes, from the poses in `data`.
    pub fn in_ground(&self, data: &Data) -> (Vec3, Vec3, Vec3) {
        let pose = data.body_pose(self.body);
        let point = pose.transform_point(&self.point);
        match self.frame {
            LoadFrame::World => (point, self.force, self.torque),
            LoadFrame::GroundPoint => (self.point, self.force, self.torque),
            LoadFrame::Body => (
                point,
                pose.rotation * self.force,
                pose.rotation * self.torque,
            ),
        }
    }
}
