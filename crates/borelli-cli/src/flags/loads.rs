//! The loads on a model: forces at named points in ground or segment axes, couples, and whether
//! the segments' weights count.

use borelli_core::spatial::Vec3;
use borelli_io::tools::loads::{LoadAxes, PointLoad};
use clap::Args;

use crate::parse::parse_load;

/// `--load`, `--local-load`, `--couple`, `--no-gravity`.
#[derive(Debug, Clone, Default, Args)]
pub struct LoadArgs {
    /// An external force at a point of the model, ground axes: POINT=FX,FY[,FZ] in N; repeat for more.
    #[arg(long = "load", value_name = "POINT=FX,FY[,FZ]", value_parser = parse_load, allow_hyphen_values = true)]
    pub loads: Vec<(String, [f64; 3])>,
    /// A force at a point in the axes of the segment the point is on (it turns with the segment):
    /// POINT=FX,FY[,FZ] in N; repeat for more.
    #[arg(long = "local-load", value_name = "POINT=FX,FY[,FZ]", value_parser = parse_load, allow_hyphen_values = true)]
    pub local_loads: Vec<(String, [f64; 3])>,
    /// A couple on the segment a point is on, ground axes: POINT=MZ or POINT=MX,MY,MZ in N·m; repeat for more.
    #[arg(long = "couple", value_name = "POINT=MZ|MX,MY,MZ", value_parser = parse_couple, allow_hyphen_values = true)]
    pub couples: Vec<(String, [f64; 3])>,
    /// Leave out the weight of the segments.
    #[arg(long)]
    pub no_gravity: bool,
}

impl LoadArgs {
    /// The loads by point name, SI, in the order `--load`, `--local-load`, `--couple`.
    pub fn point_loads(&self) -> Vec<PointLoad> {
        let v = |[x, y, z]: [f64; 3]| Vec3::new(x, y, z);
        let forces = self
            .loads
            .iter()
            .map(|(point, f)| PointLoad::force(point, v(*f)));
        let local = self.local_loads.iter().map(|(point, f)| PointLoad {
            axes: LoadAxes::Segment,
            ..PointLoad::force(point, v(*f))
        });
        let couples = self.couples.iter().map(|(point, m)| PointLoad {
            couple: v(*m),
            ..PointLoad::force(point, Vec3::zeros())
        });
        forces.chain(local).chain(couples).collect()
    }
}

/// Parses `POINT=MZ` or `POINT=MX,MY,MZ` (clap value parser).
fn parse_couple(s: &str) -> Result<(String, [f64; 3]), String> {
    let usage = || format!("'{s}' is not POINT=MZ or POINT=MX,MY,MZ in N·m (e.g. hand_tip=-2.5)");
    let (point, value) = s.split_once('=').ok_or_else(usage)?;
    let numbers: Vec<f64> = value
        .split(',')
        .map(|p| p.trim().parse::<f64>().ok().filter(|x| x.is_finite()))
        .collect::<Option<Vec<_>>>()
        .ok_or_else(usage)?;
    let point = point.trim();
    match numbers.as_slice() {
        [mz] if !point.is_empty() => Ok((point.to_string(), [0.0, 0.0, *mz])),
        [mx, my, mz] if !point.is_empty() => Ok((point.to_string(), [*mx, *my, *mz])),
        _ => Err(usage()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loads_parse_two_or_three_components() {
        assert_eq!(
            parse_load("hand_tip=0,-22.24"),
            Ok(("hand_tip".into(), [0.0, -22.24, 0.0]))
        );
        assert_eq!(
            parse_load("hand_tip=1,2,3"),
            Ok(("hand_tip".into(), [1.0, 2.0, 3.0]))
        );
        assert!(parse_load("hand_tip=1").unwrap_err().contains("hand_tip=1"));
        assert!(parse_load("hand_tip=1,x").unwrap_err().contains("'x'"));
        assert!(parse_load("=1,2").is_err());
    }

    #[test]
    fn couples_take_one_or_three_components() {
        assert_eq!(
            parse_couple("hand_tip=-2.5"),
            Ok(("hand_tip".into(), [0.0, 0.0, -2.5]))
        );
        assert!(parse_couple("hand_tip=1,2").is_err());
    }
}
