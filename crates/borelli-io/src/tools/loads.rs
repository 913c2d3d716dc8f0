//! Loads given by the names of the model's points, in SI: a force (N) at a point, in ground axes
//! or in the axes of the segment the point is on, and a couple (N·m) on that segment.

use borelli_core::loads::{ExternalLoad, LoadFrame};
use borelli_core::model::Model;
use borelli_core::spatial::Vec3;
use serde::Serialize;

use super::ToolError;

/// The axes a load's components are given in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum LoadAxes {
    /// Ground axes: the load keeps its direction as the segment turns.
    Ground,
    /// The axes of the segment the point is on: the load turns with it.
    Segment,
}

/// A force and a couple at a named point of a model.
#[derive(Debug, Clone, PartialEq)]
pub struct PointLoad {
    /// The model's point the force acts at (its body carries the couple).
    pub point: String,
    /// Force, N, in `axes`.
    pub force: Vec3,
    /// Couple, N·m, in `axes`.
    pub couple: Vec3,
    /// The axes of `force` and `couple`.
    pub axes: LoadAxes,
}

impl PointLoad {
    /// A force `force` (N, ground axes) at `point`.
    pub fn force(point: impl Into<String>, force: Vec3) -> Self {
        PointLoad {
            point: point.into(),
            force,
            couple: Vec3::zeros(),
            axes: LoadAxes::Ground,
        }
    }

    /// The load on `model`, labelled as a user reads it (`load at hand_tip`, `segment-axes load at
    /// hand_tip`, `couple at hand_tip`); an unknown point or a non-finite value is an error naming
    /// it and the model's points.
    pub fn resolve(&self, model: &Model) -> Result<ExternalLoad, ToolError> {
        let mut load = ExternalLoad::at_point(model, &self.point, self.force)
            .and_then(|mut load| {
                load.torque = self.couple;
                load.check().map(|()| load)
            })
            .map_err(|e| ToolError::Invalid(format!("the load at {}: {e}", self.point)))?;
        if self.axes == LoadAxes::Segment {
            load.frame = LoadFrame::Body;
            load.label = format!("segment-axes load at {}", self.point);
        } else if self.force == Vec3::zeros() && self.couple != Vec3::zeros() {
            load.label = format!("couple at {}", self.point);
        }
        Ok(load)
    }
}

/// Every load of `loads` on `model`, in order ([`PointLoad::resolve`]).
pub fn resolve_loads(model: &Model, loads: &[PointLoad]) -> Result<Vec<ExternalLoad>, ToolError> {
    loads.iter().map(|l| l.resolve(model)).collect()
}

/// A load as a result reports it: its label, force and couple and their axes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoadSummary {
    /// `load at hand_tip`.
    pub label: String,
    /// Force, N.
    pub force_n: [f64; 3],
    /// Couple, N·m.
    pub couple_nm: [f64; 3],
    /// `ground` or `segment`.
    pub axes: LoadAxes,
}

impl LoadSummary {
    /// The summary of a load on a model.
    pub fn of(load: &ExternalLoad) -> Self {
        LoadSummary {
            label: load.label.clone(),
            force_n: load.force.into(),
            couple_nm: load.torque.into(),
            axes: match load.frame {
                LoadFrame::Body => LoadAxes::Segment,
                LoadFrame::World | LoadFrame::GroundPoint => LoadAxes::Ground,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use borelli_core::models::notesbook_arm::{notesbook_elbow, NotesbookSubject};

    #[test]
    fn loads_are_labelled_by_point_and_axes_and_unknown_points_are_named() {
        let model = notesbook_elbow(NotesbookSubject::AdultMale);
        let hand = PointLoad::force("hand_tip", Vec3::new(0.0, -22.24, 0.0));
        assert_eq!(hand.resolve(&model).unwrap().label, "load at hand_tip");
        let couple = PointLoad {
            force: Vec3::zeros(),
            couple: Vec3::new(0.0, 0.0, -2.5),
            ..hand.clone()
        };
        assert_eq!(couple.resolve(&model).unwrap().label, "couple at hand_tip");
        let local = PointLoad {
            axes: LoadAxes::Segment,
            ..hand.clone()
        };
        let resolved = local.resolve(&model).unwrap();
        assert_eq!(resolved.frame, LoadFrame::Body);
        let e = PointLoad::force("wrist_tip", Vec3::zeros())
            .resolve(&model)
            .unwrap_err();
        assert!(e.to_string().contains("hand_tip"), "{e}");
    }
}
