//! The MODEL argument: a built-in model by name, or the path of a Borelli model file (`.toml`), a
//! URDF file (`.urdf`) or an OpenSim model (`.osim`).

use std::path::Path;

use anyhow::{bail, Result};
use borelli_core::anatomy::Sex;
use borelli_core::model::{Model, PointId, PointKind};
use borelli_core::models::notesbook_arm::{notesbook_arm, notesbook_elbow, NotesbookSubject};
use borelli_core::models::two_link::{two_link, TwoLinkParameters};
use borelli_core::models::whole_body::whole_body;
use borelli_io::model_file::read_model_file;
use borelli_io::opensim::read_osim_file;
use borelli_io::urdf::{read_urdf_file, UrdfOptions};
use clap::{Args, ValueEnum};

/// Built-in models: name, whether it has male and female variants, description.
pub const BUILT_IN: &[(&str, bool, &str)] = &[
    (
        "notesbook-arm",
        true,
        "NotesBook §4.2 planar 3R arm: shoulder, elbow, wrist; biceps and triceps",
    ),
    (
        "notesbook-elbow",
        true,
        "NotesBook §5.2 1-dof elbow: the arm with shoulder and wrist locked at 0°",
    ),
    (
        "two-link-arm",
        false,
        "NotesBook §6.1 planar 2R arm: upper arm and forearm-with-hand (male)",
    ),
    (
        "two-link-leg",
        true,
        "NotesBook §6.1 planar 2R leg: thigh and shank-with-foot, scaled from de Leva (1996) to --height and --mass",
    ),
    (
        "whole-body",
        true,
        "3D whole body, 15 segments, 36 dof, scaled from de Leva (1996) to --height and --mass",
    ),
];

/// de Leva's (1996) sample means, the whole-body model's subject when none is given: stature
/// 1.741 m and mass 73.0 kg (male), 1.735 m and 61.9 kg (female).
const DE_LEVA_SUBJECT: [(f64, f64); 2] = [(1.741, 73.0), (1.735, 61.9)];

/// Which model a command works on.
#[derive(Debug, Clone, Args)]
pub struct ModelArgs {
    /// A built-in model (notesbook-arm, notesbook-elbow, two-link-arm, two-link-leg, whole-body), the path of a
    /// Borelli model file (.toml), the path of a URDF file (.urdf: fixed base unless --freeflyer, gravity
    /// −9.81 m/s² along Z as URDF and ROS take Z up), or the path of an OpenSim 4 model (.osim: what Borelli
    /// cannot represent, such as wrap surfaces and conditional path points, is listed on stderr).
    #[arg(value_name = "MODEL", default_value = "notesbook-arm")]
    pub model: String,
    /// Subject (sex) of a built-in model that has both [default: male].
    #[arg(long, visible_alias = "sex", value_enum)]
    pub subject: Option<Subject>,
    /// Height of the whole-body or two-link-leg model's subject, m [default: de Leva's mean, 1.741 m male, 1.735 m female].
    #[arg(long, value_name = "M")]
    pub height: Option<f64>,
    /// Mass of the whole-body or two-link-leg model's subject, kg [default: de Leva's mean, 73.0 kg male, 61.9 kg female].
    #[arg(long, value_name = "KG")]
    pub mass: Option<f64>,
    /// Join a URDF model's root link to ground by a free 6-dof joint named root_joint (Pinocchio's
    /// free-flyer: q = [x y z qx qy qz qw], nq 7, nv 6) instead of fixing it to ground [default: fixed base].
    #[arg(long)]
    pub freeflyer: bool,
}

/// A subject of the NotesBook's Appendix D.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Subject {
    Male,
    Female,
}

impl Subject {
    pub fn anatomy(self) -> Sex {
        match self {
            Subject::Male => Sex::Male,
            Subject::Female => Sex::Female,
        }
    }

    fn notesbook(self) -> NotesbookSubject {
        match self {
            Subject::Male => NotesbookSubject::AdultMale,
            Subject::Female => NotesbookSubject::AdultFemale,
        }
    }
}

impl ModelArgs {
    /// Builds the model the arguments name.
    pub fn load(&self) -> Result<Model> {
        let name = self.model.as_str();
        let subject = self.subject.unwrap_or(Subject::Male).notesbook();
        let has_subjects = BUILT_IN
            .iter()
            .find(|(n, _, _)| *n == name)
            .map(|&(_, s, _)| s);
        if has_subjects == Some(false) && self.subject == Some(Subject::Female) {
            bail!("model '{name}' has only a male subject; --subject does not apply");
        }
        let scaled = matches!(name, "whole-body" | "two-link-leg");
        if !scaled && (self.height.is_some() || self.mass.is_some()) {
            bail!(
                "--height and --mass scale the whole-body and two-link-leg models only; model '{name}' has fixed segments"
            );
        }
        let urdf = is_urdf(name);
        if self.freeflyer && !urdf {
            bail!("--freeflyer applies to URDF files (.urdf) only, not to model '{name}'");
        }
        let sex = self.subject.unwrap_or(Subject::Male);
        let (height, mass) = DE_LEVA_SUBJECT[sex as usize];
        let (height, mass) = (self.height.unwrap_or(height), self.mass.unwrap_or(mass));
        Ok(match name {
            "notesbook-arm" => notesbook_arm(subject),
            "notesbook-elbow" => notesbook_elbow(subject),
            "two-link-arm" => two_link(&TwoLinkParameters::notesbook_male_arm())?,
            "two-link-leg" => two_link(&TwoLinkParameters::leg(sex.anatomy(), height, mass)?)?,
            "whole-body" => whole_body(sex.anatomy(), height, mass)?,
            _ if urdf => {
                if self.subject.is_some() {
                    bail!("--subject applies to built-in models only, not to the file {name}");
                }
                let options = UrdfOptions {
                    floating_base: self.freeflyer,
                };
                let read = read_urdf_file(name, &options)?;
                for warning in &read.warnings {
                    eprintln!("warning: {warning}");
                }
                read.model
            }
            _ if has_extension(name, "osim") => {
                if self.subject.is_some() {
                    bail!("--subject applies to built-in models only, not to the file {name}");
                }
                let read = read_osim_file(name)?;
                for warning in &read.warnings {
                    eprintln!("warning: {warning}");
                }
                read.model
            }
            _ if Path::new(name).exists() || name.ends_with(".toml") => {
                if self.subject.is_some() {
                    bail!("--subject applies to built-in models only, not to the file {name}");
                }
                read_model_file(name)?
            }
            _ => bail!("unknown model '{name}'\n{}", built_in_list()),
        })
    }
}

impl ModelArgs {
    /// A model by name or path, with the subject of a built-in model and no other option.
    pub fn named(model: &str, subject: Option<Subject>) -> Self {
        ModelArgs {
            model: model.to_string(),
            subject,
            height: None,
            mass: None,
            freeflyer: false,
        }
    }
}

/// Whether MODEL names a URDF file (by its extension, in any case).
fn is_urdf(name: &str) -> bool {
    has_extension(name, "urdf")
}

/// Whether the path `name` ends in `.extension`, in any case.
fn has_extension(name: &str, extension: &str) -> bool {
    Path::new(name)
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case(extension))
}

/// The built-in models, one a line, for error messages and help.
pub fn built_in_list() -> String {
    let mut s = String::from("built-in models:");
    for (name, subjects, about) in BUILT_IN {
        let subjects = match (*name, *subjects) {
            ("whole-body" | "two-link-leg", _) => " (--sex male|female)",
            (_, true) => " (--subject male|female)",
            _ => "",
        };
        s.push_str(&format!("\n  {name:<16} {about}{subjects}"));
    }
    s.push_str("\nor give the path of a model file (.toml), of a URDF file (.urdf, with --freeflyer for a floating base) or of an OpenSim model (.osim)");
    s
}

/// The point that stands for the end of the chain: `--point` if given, else `hand_tip`, `tip`, or the
/// last landmark of the model.
pub fn end_point(model: &Model, requested: Option<&str>) -> Result<Option<PointId>> {
    if let Some(name) = requested {
        return match model.point_id(name) {
            Some(id) => Ok(Some(id)),
            None => bail!(
                "model '{}' has no point named '{name}'; its points are: {}",
                model.name(),
                names(model.points().iter().map(|p| p.name.as_str()))
            ),
        };
    }
    Ok(["hand_tip", "tip"]
        .iter()
        .find_map(|n| model.point_id(n))
        .or_else(|| {
            model
                .points()
                .iter()
                .rposition(|p| p.kind == PointKind::Landmark)
                .map(PointId)
        }))
}

/// `a, b, c`, or `(none)`.
pub fn names<'a>(items: impl Iterator<Item = &'a str>) -> String {
    let v: Vec<&str> = items.collect();
    if v.is_empty() {
        "(none)".into()
    } else {
        v.join(", ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PENDULUM: &str = r#"<robot name="pendulum"><link name="base"/>
      <link name="rod"><inertial><origin xyz="0 0 -0.5"/><mass value="1"/>
        <inertia ixx="0.08" ixy="0" ixz="0" iyy="0.08" iyz="0" izz="0.001"/></inertial></link>
      <joint name="pivot" type="continuous"><parent link="base"/><child link="rod"/>
        <axis xyz="0 1 0"/></joint></robot>"#;

    fn args(model: &str, freeflyer: bool) -> ModelArgs {
        ModelArgs {
            freeflyer,
            ..ModelArgs::named(model, None)
        }
    }

    #[test]
    fn a_urdf_path_is_read_with_a_fixed_or_a_free_flyer_base() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("pendulum.URDF");
        std::fs::write(&path, PENDULUM).unwrap();
        let path = path.to_str().unwrap();
        let fixed = args(path, false).load().unwrap();
        assert_eq!((fixed.nq(), fixed.nv()), (1, 1));
        let floating = args(path, true).load().unwrap();
        assert_eq!((floating.nq(), floating.nv()), (8, 7));
    }

    #[test]
    fn freeflyer_is_refused_for_a_model_that_is_not_urdf() {
        let error = args("notesbook-arm", true).load().unwrap_err();
        assert!(error.to_string().contains("--freeflyer"), "{error}");
    }
}
