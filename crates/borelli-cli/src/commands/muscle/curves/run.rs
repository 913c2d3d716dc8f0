//! `borelli muscle curves`: the flags turned into the library's curve study, its figures written
//! and its key numbers printed.

use anyhow::Result;
use borelli_io::tools::muscle_curves::{sample_muscle_curves, CurvesRequest};
use borelli_io::write_atomic;

use super::args::CurvesArgs;
use super::render::{figures, CurvesOutput};
use crate::model_arg::ModelArgs;
use crate::output::{note_replaced, print, GlobalArgs};
use crate::plot::render_svg_with_markers;

pub fn run(args: &CurvesArgs, global: &GlobalArgs) -> Result<()> {
    let model = ModelArgs::named(&args.model, args.subject).load()?;
    let request = CurvesRequest {
        curve_sets: args.muscle_model.curve_sets(),
        tendon: args.muscle_model.tendon_model(),
        muscle: args.muscle.clone(),
        coordinate: args.coordinate.clone(),
    };
    // The model is checked first: a misspelt muscle fails before any file is written.
    let curves = sample_muscle_curves(&model, &request)?;
    let mut files = Vec::new();
    for figure in figures(&curves) {
        let svg = render_svg_with_markers(&figure.plot, &figure.markers)?;
        files.push(write_atomic(
            &args.output.join(format!("{}.svg", figure.name)),
            svg.as_bytes(),
            format!("{} (plot)", figure.content),
        )?);
        files.push(write_atomic(
            &args.output.join(format!("{}.csv", figure.name)),
            &figure.samples.to_bytes()?,
            format!("{} (samples)", figure.content),
        )?);
    }
    note_replaced(&files, global);
    print(&CurvesOutput::new(&curves, files, &args.output), global)
}
