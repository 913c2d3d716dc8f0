//! Muscle–tendon lengths and moment arms of an `.osim` model at given poses, as JSON on stdout,
//! for comparing with OpenSim (`bench/opensim_muscle_paths.py`).
//!
//! ```text
//! cargo run --release -p borelli-io --example muscle_paths -- MODEL.osim POSES.json
//! ```
//!
//! `POSES.json`: `{"coordinates": [names the moment arms are taken about], "poses": [{name: value,
//! rad or m}, …]}`; coordinates a pose leaves out stay at their defaults. Prints
//! `{"muscles": {name: {"length": [m per pose], "moment_arms": {coordinate: [m per pose]}}}}`.

use std::process::ExitCode;

use borelli_core::kinematics::{forward_kinematics, moment_arms, muscle_length};
use borelli_core::model::{Data, MuscleId};
use borelli_io::opensim::read_osim_file;
use serde_json::{json, Map, Value};

fn main() -> ExitCode {
    match run() {
        Ok(out) => {
            println!("{out}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("muscle_paths: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<Value, Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [model_path, poses_path] = &args[..] else {
        return Err("usage: muscle_paths MODEL.osim POSES.json".into());
    };
    let model = read_osim_file(model_path)?.model;
    let request: Value = serde_json::from_str(&std::fs::read_to_string(poses_path)?)?;
    let coordinate_id = |name: &str| {
        model
            .coordinate_id(name)
            .ok_or_else(|| format!("{poses_path}: the model has no coordinate '{name}'"))
    };
    let about = request["coordinates"]
        .as_array()
        .ok_or_else(|| format!("{poses_path}: no \"coordinates\" list"))?
        .iter()
        .map(|c| coordinate_id(c.as_str().unwrap_or_default()))
        .collect::<Result<Vec<_>, _>>()?;
    let poses = request["poses"]
        .as_array()
        .ok_or_else(|| format!("{poses_path}: no \"poses\" list"))?;

    let mut data = Data::new(&model);
    let mut arms = vec![0.0; model.nv()];
    let n = model.muscles().len();
    let mut lengths = vec![Vec::with_capacity(poses.len()); n];
    let mut moment = vec![vec![Vec::with_capacity(poses.len()); about.len()]; n];
    for (k, pose) in poses.iter().enumerate() {
        let mut q = model.default_configuration();
        for (name, value) in pose.as_object().ok_or("a pose is not an object")? {
            let c = model.coordinate(coordinate_id(name)?);
            let i = c
                .q_index
                .ok_or_else(|| format!("coordinate '{name}' is not a configuration entry"))?;
            q[i] = value
                .as_f64()
                .ok_or_else(|| format!("pose {k}: '{name}' is not a number"))?;
        }
        forward_kinematics(&model, &mut data, &q)?;
        for m in 0..n {
            lengths[m].push(muscle_length(&model, &mut data, MuscleId(m)));
            moment_arms(&model, &mut data, MuscleId(m), &mut arms)?;
            for (series, c) in moment[m].iter_mut().zip(&about) {
                series.push(arms[model.coordinate(*c).v_index]);
            }
        }
    }
    let mut muscles = Map::new();
    for (m, muscle) in model.muscles().iter().enumerate() {
        let arms: Map<String, Value> = about
            .iter()
            .zip(&moment[m])
            .map(|(c, series)| (model.coordinate(*c).name.clone(), json!(series)))
            .collect();
        muscles.insert(
            muscle.name.clone(),
            json!({"length": lengths[m], "moment_arms": arms}),
        );
    }
    Ok(json!({ "muscles": muscles }))
}
