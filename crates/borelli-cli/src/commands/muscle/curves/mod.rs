//! `borelli muscle curves`: every curve of NotesBook chapter 3 as an SVG plot and a CSV of the same
//! samples — Hill's force–velocity curve with its power, fibre force–length, tendon force–strain,
//! tendon force against pennation and force against cross-sectional area, the activation step
//! response, the twitch and its summation, tetanus against stimulation frequency, motor-unit
//! recruitment, and a model muscle's moment–angle curve — with the key numbers on stdout. The
//! samples come from the library's study (`borelli_io::tools::muscle_curves`).

mod args;
mod render;
mod run;

pub use args::CurvesArgs;
pub use run::run;
