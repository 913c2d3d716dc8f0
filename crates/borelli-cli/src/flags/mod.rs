//! Flag groups shared by several commands, each defined once with its help.

pub mod muscle_model;
