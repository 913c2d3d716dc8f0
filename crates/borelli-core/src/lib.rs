//! Borelli: engineering biomechanics of human motion.
//!
//! The mechanics library: spatial algebra, models, anatomy data, kinematics, loads, statics,
//! dynamics and muscle physiology. No file I/O and no printing; every algorithm is a free function
//! over an immutable [`model::Model`] and a reusable [`model::Data`] workspace. SI units throughout
//! (rad, m, kg, s); axes as in the NotesBook and OpenSim: +X anterior, +Y superior, +Z to the right.

pub mod anatomy;
pub mod dynamics;
pub mod kinematics;
pub mod loads;
pub mod mechanics;
pub mod model;
pub mod models;
pub mod motion;
pub mod muscle;
pub mod notesbook;
pub mod spatial;
pub mod statics;
