//! Built-in models: the NotesBook's arm and elbow, a two-link planar limb, and the 3D whole-body
//! model scaled from de Leva (1996), all built with [`crate::model::ModelBuilder`], and the registry
//! that finds them by name ([`registry`]).

pub mod notesbook_arm;
pub mod registry;
pub mod two_link;
pub mod whole_body;
