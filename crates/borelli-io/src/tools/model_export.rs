//! A model written as a Borelli model file of its own: under a name a model file carries (a
//! built-in model's name and subject, `notesbook-arm-female`, rather than the label it is shown
//! under, `notesbook-arm (female)`), as the TOML text [`crate::model_file::write_model`] writes,
//! or as the same document in any serde format (JSON).
//!
//! Reading the file back and exporting it again gives the same text: the file's own name is kept.

use std::path::Path;

use borelli_core::anatomy::Sex;
use borelli_core::model::Model;
use borelli_core::models::registry::{built_in_model, de_leva_mean_subject, BuiltInSubject};

use crate::files::{write_atomic, WriteError, WrittenFile};
use crate::model_file::write_model;
use crate::model_source::{LoadedModel, ModelFormat};

/// A model as a model file.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportedModel {
    /// The name the file gives the model.
    pub name: String,
    /// The model file's text (TOML).
    pub text: String,
}

impl ExportedModel {
    /// The model file as a TOML document, key for key the schema of `models/README.md` (what
    /// `--format json` prints).
    pub fn document(&self) -> Result<toml::Table, toml::de::Error> {
        self.text.parse()
    }

    /// Writes the model file at `path` (its folder created if missing).
    pub fn write(&self, path: &Path) -> Result<WrittenFile, WriteError> {
        write_atomic(
            path,
            self.text.as_bytes(),
            format!("model file of {}", self.name),
        )
    }
}

/// `model` as a model file naming it `name`.
///
/// ```
/// use borelli_io::{load_model, ModelOptions};
/// use borelli_io::tools::model_export::export_model;
/// let arm = load_model("notesbook-arm", &ModelOptions::default())?.model;
/// let file = export_model(&arm, "my-arm");
/// assert!(file.text.contains("name = \"my-arm\""));
/// assert_eq!(file.document().unwrap()["name"].as_str(), Some("my-arm"));
/// # Ok::<(), borelli_io::LoadError>(())
/// ```
pub fn export_model(model: &Model, name: &str) -> ExportedModel {
    let text = if model.name() == name {
        write_model(model)
    } else {
        write_model(&model.clone().with_name(name))
    };
    ExportedModel {
        name: name.to_string(),
        text,
    }
}

/// The name a model file of `loaded` carries: for a built-in model, its name and, when it has
/// both, the subject's sex, and for a model scaled to the subject, the height and mass
/// (`notesbook-arm-male`, `two-link-arm`, `whole-body-female-1.65m-60kg`); for a model read from
/// a file, the name the file gives it.
///
/// ```
/// use borelli_core::anatomy::Sex;
/// use borelli_core::models::registry::BuiltInSubject;
/// use borelli_io::{load_model, ModelOptions};
/// use borelli_io::tools::model_export::model_file_name;
/// let subject = BuiltInSubject { sex: Some(Sex::Female), ..Default::default() };
/// let options = ModelOptions { subject, ..Default::default() };
/// let arm = load_model("notesbook-arm", &options)?;
/// assert_eq!(arm.model.name(), "notesbook-arm (female)");
/// assert_eq!(model_file_name(&arm, &subject), "notesbook-arm-female");
/// # Ok::<(), borelli_io::LoadError>(())
/// ```
pub fn model_file_name(loaded: &LoadedModel, subject: &BuiltInSubject) -> String {
    let built_in = match loaded.format {
        ModelFormat::BuiltIn => built_in_model(&loaded.source),
        _ => None,
    };
    let Some(built_in) = built_in else {
        return loaded.model.name().to_string();
    };
    // A built-in model's subject is male unless said otherwise.
    let sex = subject.sex.unwrap_or(Sex::Male);
    let mut name = built_in.name.to_string();
    if built_in.has_female {
        name.push('-');
        name.push_str(sex.id());
    }
    if built_in.scaled {
        let (height, mass) = de_leva_mean_subject(sex);
        let height = subject.height.unwrap_or(height);
        let mass = subject.mass.unwrap_or(mass);
        name.push_str(&format!("-{height}m-{mass}kg"));
    }
    name
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model_file::read_model_str;
    use crate::{load_model, ModelOptions};

    fn built_in(name: &str, subject: BuiltInSubject) -> (LoadedModel, BuiltInSubject) {
        let options = ModelOptions {
            subject,
            ..ModelOptions::default()
        };
        (load_model(name, &options).unwrap(), subject)
    }

    /// An exported built-in model carried its display label (`notesbook-arm (male)`) as the
    /// model file's name.
    #[test]
    fn an_exported_built_in_model_is_named_by_its_built_in_name_and_subject() {
        let (arm, subject) = built_in("notesbook-arm", BuiltInSubject::default());
        assert_eq!(model_file_name(&arm, &subject), "notesbook-arm-male");
        let (leg, subject) = built_in(
            "whole-body",
            BuiltInSubject {
                sex: Some(Sex::Female),
                height: Some(1.65),
                mass: Some(60.0),
            },
        );
        assert_eq!(
            model_file_name(&leg, &subject),
            "whole-body-female-1.65m-60kg"
        );
        let (two_link, subject) = built_in("two-link-arm", BuiltInSubject::default());
        assert_eq!(model_file_name(&two_link, &subject), "two-link-arm");
    }

    #[test]
    fn a_model_file_read_back_exports_to_the_same_text() {
        let (arm, subject) = built_in("notesbook-arm", BuiltInSubject::default());
        let first = export_model(&arm.model, &model_file_name(&arm, &subject));
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("arm.toml");
        first.write(&path).unwrap();
        let again = load_model(path.to_str().unwrap(), &ModelOptions::default()).unwrap();
        let second = export_model(
            &again.model,
            &model_file_name(&again, &BuiltInSubject::default()),
        );
        assert_eq!(second.name, "notesbook-arm-male");
        assert_eq!(first.text, second.text);
        let read = read_model_str(&second.text, "again").unwrap();
        assert_eq!(read.bodies()[2].mass, 1.696);
    }
}
