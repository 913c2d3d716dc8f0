//! The MODEL argument: a built-in model by name, or the path of a Borelli model file (`.toml`), a
//! URDF file (`.urdf`) or an OpenSim model (`.osim`).

use anyhow::Result;
use borelli_core::anatomy::Sex;
use borelli_core::model::Model;
use borelli_core::models::registry::{BuiltInError, BuiltInSubject, BUILT_IN_MODELS};
use borelli_io::opensim::OsimParts;
use borelli_io::{load_model, LoadError, LoadedModel, ModelOption, ModelOptions};
use clap::{Args, ValueEnum};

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
}

impl ModelArgs {
    /// How the library loads the model: the subject of a built-in model, a free-flyer root.
    pub fn options(&self) -> ModelOptions {
        ModelOptions {
            subject: BuiltInSubject {
                sex: self.subject.map(Subject::anatomy),
                height: self.height,
                mass: self.mass,
            },
            freeflyer: self.freeflyer,
            ..ModelOptions::default()
        }
    }

    /// Loads the model the arguments name, its warnings on stderr.
    pub fn load(&self) -> Result<Model> {
        let loaded = load_model(&self.model, &self.options()).map_err(|e| flag_error(e, self))?;
        for warning in &loaded.warnings {
            eprintln!("warning: {warning}");
        }
        Ok(loaded.model)
    }
}

impl ModelArgs {
    /// Loads the model with only `parts` of an `.osim` file, its warnings returned, not printed.
    pub fn load_parts(&self, parts: OsimParts) -> Result<LoadedModel> {
        let options = ModelOptions {
            osim_parts: parts,
            ..self.options()
        };
        load_model(&self.model, &options).map_err(|e| flag_error(e, self))
    }
}

/// A library error about an option, told with the flag that gave it.
fn flag_error(e: LoadError, args: &ModelArgs) -> anyhow::Error {
    match &e {
        LoadError::NotApplicable {
            option: ModelOption::FreeFlyer,
            ..
        } => anyhow::anyhow!("--freeflyer: {e}"),
        LoadError::NotApplicable {
            option: ModelOption::Subject,
            ..
        } => anyhow::anyhow!("--subject, --height and --mass: {e}"),
        LoadError::BuiltIn(BuiltInError::NoFemaleSubject { .. }) => {
            anyhow::anyhow!("--subject female: {e}")
        }
        LoadError::BuiltIn(BuiltInError::NotScaled { .. }) => {
            anyhow::anyhow!("--height and --mass: {e}")
        }
        LoadError::Unknown { .. } => anyhow::anyhow!("{e}\n{}", built_in_list()),
        _ => anyhow::Error::new(e).context(format!("model {}", args.model)),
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

/// The built-in models, one a line, for error messages and help.
pub fn built_in_list() -> String {
    let mut s = String::from("built-in models:");
    for m in &BUILT_IN_MODELS {
        let subjects = match (m.scaled, m.has_female) {
            (true, _) => " (--subject male|female, --height, --mass)",
            (false, true) => " (--subject male|female)",
            _ => "",
        };
        s.push_str(&format!("\n  {:<16} {}{subjects}", m.name, m.description));
    }
    s.push_str("\nor give the path of a model file (.toml), of a URDF file (.urdf, with --freeflyer for a floating base) or of an OpenSim model (.osim)");
    s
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
