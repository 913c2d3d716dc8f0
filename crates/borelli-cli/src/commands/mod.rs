//! One module per subcommand; each has an `Args` struct for clap and a `run` function.

pub mod analyze;
pub mod anatomy;
pub mod anthropometry;
pub mod cg;
pub mod convert;
pub mod dynamics_check;
pub mod examples;
pub mod fd;
pub mod fk;
pub mod id;
pub mod ik;
pub mod model;
pub mod muscle;
pub mod scale;
pub mod shared;
pub mod simulate;
pub mod statics;
