//! Borelli file formats: readers and writers between files and the core's types. This crate
//! defines only its errors; it produces and consumes `borelli_core` types.

pub mod c3d;
mod fixed_decimal;
pub mod model_file;
pub mod opensim;
pub mod urdf;
mod xml_tree;
