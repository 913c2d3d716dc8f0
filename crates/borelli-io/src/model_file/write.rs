//! Writing a [`Model`] as a Borelli model file, in the schema [`super::read_model_str`] reads.

use std::fmt::Write;

use borelli_core::model::{
    Coordinate, CoordinateFunction, CoordinateKind, JointKind, Model, Muscle, PathPointKind,
    PointKind, Quadrant, TransformAxis, WrapMethod, WrapShape,
};
use borelli_core::muscle::{ActivationLaw, CurveSet, MusclePhysiology, TendonModel};
use borelli_core::spatial::{Mat3, Transform, Vec3};

/// Writes `model` as a Borelli model file (TOML): bodies in tree order (ground left out, as every
/// model has it), joints with their coordinates, coordinate couplers, points, muscles (their
/// physiology, their conditional and moving path points and their wraps) and wrap surfaces. Rotational ranges, defaults and frame
/// orientations are written in degrees, everything else in SI, so the text reads back with
/// [`super::read_model_str`] into the same model (up to rounding of the degree values to 13
/// significant digits).
///
/// ```
/// use borelli_io::model_file::{read_model_str, write_model};
/// let text = "name = \"block\"\n[[bodies]]\nname = \"block\"\nmass = 2.0\ninertia = [0.1, 0.1, 0.1]\n\
///             [[joints]]\nname = \"slide\"\ntype = \"prismatic\"\nparent = \"ground\"\nchild = \"block\"\naxis = [1.0, 0.0, 0.0]\n";
/// let model = read_model_str(text, "block.toml").unwrap();
/// let again = read_model_str(&write_model(&model), "written").unwrap();
/// assert_eq!(again.bodies()[1].mass, 2.0);
/// ```
pub fn write_model(model: &Model) -> String {
    let mut out = String::new();
    // Writing to a String cannot fail.
    let _ = write_all(model, &mut out);
    out
}

fn write_all(model: &Model, out: &mut String) -> std::fmt::Result {
    writeln!(
        out,
        "# Borelli model file. Units: m, kg, kg·m², s; fields ending in _deg are degrees.\n\
         # Every field is described in models/README.md.\n"
    )?;
    writeln!(out, "name = {}", string(model.name()))?;
    writeln!(
        out,
        "gravity = {}   # m/s², ground frame",
        vec3(&model.gravity())
    )?;
    for body in model.bodies().iter().skip(1) {
        writeln!(out, "\n[[bodies]]")?;
        writeln!(out, "name = {}", string(&body.name))?;
        writeln!(out, "mass = {}   # kg", number(body.mass))?;
        writeln!(
            out,
            "centre_of_mass = {}   # m, body frame",
            vec3(&body.centre_of_mass)
        )?;
        writeln!(
            out,
            "inertia = {}   # kg·m², about the centre of mass",
            inertia(&body.inertia)
        )?;
    }
    for joint in model.joints() {
        writeln!(out, "\n[[joints]]")?;
        writeln!(out, "name = {}", string(&joint.name))?;
        writeln!(out, "type = {}", string(joint.kind.type_name()))?;
        writeln!(out, "parent = {}", string(&model.body(joint.parent).name))?;
        writeln!(out, "child = {}", string(&model.body(joint.child).name))?;
        match &joint.kind {
            JointKind::Revolute { axis } | JointKind::Prismatic { axis } => {
                writeln!(out, "axis = {}", vec3(axis))?;
            }
            JointKind::Universal { axes } => {
                writeln!(out, "axes = {}", list(axes.iter().map(vec3)))?
            }
            JointKind::Gimbal { axes } => writeln!(out, "axes = {}", list(axes.iter().map(vec3)))?,
            _ => {}
        }
        write_placement(out, "parent", &joint.parent_offset, true)?;
        write_placement(out, "child", &joint.child_offset, false)?;
        let coordinates = &model.coordinates()[joint.v_range()];
        if let JointKind::Custom(custom) = &joint.kind {
            write_axes(out, "rotations", &custom.rotations, coordinates)?;
            write_axes(out, "translations", &custom.translations, coordinates)?;
        }
        for c in coordinates {
            write_coordinate(out, c)?;
        }
    }
    for c in model.couplers() {
        writeln!(out, "\n[[couplers]]")?;
        writeln!(out, "name = {}", string(&c.name))?;
        writeln!(
            out,
            "dependent = {}",
            string(&model.coordinate(c.dependent).name)
        )?;
        writeln!(
            out,
            "independent = {}",
            string(&model.coordinate(c.independent).name)
        )?;
        writeln!(out, "function = {}", function(&c.function))?;
    }
    for point in model.points() {
        writeln!(out, "\n[[points]]")?;
        writeln!(out, "name = {}", string(&point.name))?;
        writeln!(out, "body = {}", string(&model.body(point.body).name))?;
        writeln!(
            out,
            "location = {}   # m, body frame",
            vec3(&point.location)
        )?;
        let kind = match point.kind {
            PointKind::Landmark => "landmark",
            PointKind::Marker => "marker",
            PointKind::MuscleAttachment => "muscle_attachment",
        };
        writeln!(out, "kind = {}", string(kind))?;
    }
    for muscle in model.muscles() {
        writeln!(out, "\n[[muscles]]")?;
        writeln!(out, "name = {}", string(&muscle.name))?;
        let path = muscle
            .path
            .iter()
            .map(|p| string(&model.point(p.point).name));
        writeln!(out, "path = {}", list(path))?;
        if !muscle.wraps.is_empty() {
            let wraps = muscle.wraps.iter().map(|w| {
                let mut fields = vec![format!(
                    "surface = {}",
                    string(&model.wrap_object(w.wrap_object).name)
                )];
                if let Some([a, b]) = w.range {
                    fields.push(format!("points = [{}, {}]", a + 1, b + 1));
                }
                let method = match w.method {
                    WrapMethod::Hybrid => None,
                    WrapMethod::Midpoint => Some("midpoint"),
                    WrapMethod::Axial => Some("axial"),
                };
                if let Some(m) = method {
                    fields.push(format!("method = {}", string(m)));
                }
                format!("{{ {} }}", fields.join(", "))
            });
            writeln!(out, "wraps = {}", list(wraps))?;
        }
        let c = &muscle.capacity;
        if let Some(a) = c.pcsa {
            writeln!(out, "pcsa_cm2 = {}", number(a * 1e4))?;
        }
        if let Some(f) = c.max_isometric_force {
            writeln!(out, "max_isometric_force = {}   # N", number(f))?;
        }
        if c.pennation_angle != 0.0 {
            writeln!(
                out,
                "pennation_deg = {}",
                number(c.pennation_angle.to_degrees())
            )?;
        }
        if let Some(physiology) = &muscle.physiology {
            write_physiology(physiology, out)?;
        }
        write_path_points(model, muscle, out)?;
    }
    for w in model.wrap_objects() {
        writeln!(out, "\n[[wrap_surfaces]]")?;
        writeln!(out, "name = {}", string(&w.name))?;
        writeln!(out, "body = {}", string(&model.body(w.body).name))?;
        let shape = match w.shape {
            WrapShape::Sphere { radius } => {
                format!("{{ type = \"sphere\", radius = {} }}", number(radius))
            }
            WrapShape::Cylinder { radius, length } => format!(
                "{{ type = \"cylinder\", radius = {}, length = {} }}",
                number(radius),
                number(length)
            ),
            WrapShape::Ellipsoid { semi_axes } => format!(
                "{{ type = \"ellipsoid\", semi_axes = {} }}",
                vec3(&semi_axes)
            ),
            WrapShape::Torus {
                inner_radius,
                outer_radius,
            } => format!(
                "{{ type = \"torus\", inner_radius = {}, outer_radius = {} }}",
                number(inner_radius),
                number(outer_radius)
            ),
        };
        writeln!(out, "shape = {shape}   # m")?;
        writeln!(out, "location = {}   # m", vec3(&w.pose.translation))?;
        writeln!(
            out,
            "orientation_deg = {}",
            list(xyz_angles_deg(&w.pose.rotation).map(number))
        )?;
        let axis = |a: usize| ["x", "y", "z"][a.min(2)];
        let quadrant = match w.quadrant {
            Quadrant::All => "all".to_string(),
            Quadrant::Positive(a) => axis(a).to_string(),
            Quadrant::Negative(a) => format!("-{}", axis(a)),
        };
        writeln!(out, "quadrant = {}", string(&quadrant))?;
    }
    Ok(())
}

/// A muscle's `[muscles.physiology]` table: every parameter written out, so that the file reads
/// back to the same physiology whatever the published defaults.
fn write_physiology(physiology: &MusclePhysiology, out: &mut String) -> std::fmt::Result {
    let p = &physiology.parameters;
    writeln!(out, "[muscles.physiology]")?;
    writeln!(
        out,
        "max_isometric_force = {}   # N",
        number(p.max_isometric_force)
    )?;
    writeln!(
        out,
        "optimal_fibre_length = {}   # m",
        number(p.optimal_fibre_length)
    )?;
    writeln!(
        out,
        "tendon_slack_length = {}   # m",
        number(p.tendon_slack_length)
    )?;
    writeln!(
        out,
        "pennation_at_optimum_deg = {}",
        number(p.pennation_at_optimum.to_degrees())
    )?;
    writeln!(
        out,
        "max_contraction_velocity = {}   # optimal fibre lengths per second",
        number(p.max_contraction_velocity)
    )?;
    let tendon = match physiology.tendon {
        TendonModel::Rigid => "rigid",
        TendonModel::Compliant => "compliant",
    };
    writeln!(out, "tendon = {}", string(tendon))?;
    match &physiology.curves {
        Some(CurveSet::Thelen2003(c)) => writeln!(
            out,
            "curves = {{ type = \"thelen2003\", active_shape = {}, passive_shape = {}, \
             passive_strain_at_one_norm_force = {}, tendon_strain_at_one_norm_force = {}, \
             force_velocity_curvature = {}, lengthening_plateau = {} }}",
            number(c.active_shape),
            number(c.passive_shape),
            number(c.passive_strain_at_one_norm_force),
            number(c.tendon_strain_at_one_norm_force),
            number(c.force_velocity_curvature),
            number(c.lengthening_plateau)
        )?,
        Some(CurveSet::DeGroote2016(c)) => writeln!(
            out,
            "curves = {{ type = \"degroote2016\", passive_strain_at_one_norm_force = {}, \
             tendon_strain_at_one_norm_force = {} }}",
            number(c.passive_strain_at_one_norm_force),
            number(c.tendon_strain_at_one_norm_force)
        )?,
        None => writeln!(
            out,
            "# curves: the source's are not one of Borelli's sets; a simulation chooses one"
        )?,
    }
    match &physiology.activation {
        Some(a) => {
            let fields = match a.law() {
                ActivationLaw::Linear => {
                    format!(
                        "law = \"linear\", time_constant = {}",
                        number(a.activation_time_constant())
                    )
                }
                ActivationLaw::Thelen2003 => format!(
                    "law = \"thelen2003\", activation_time_constant = {}, \
                     deactivation_time_constant = {}",
                    number(a.activation_time_constant()),
                    number(a.deactivation_time_constant())
                ),
                ActivationLaw::DeGroote2016 => format!(
                    "law = \"degroote2016\", activation_time_constant = {}, \
                     deactivation_time_constant = {}, tanh_steepness = {}",
                    number(a.activation_time_constant()),
                    number(a.deactivation_time_constant()),
                    number(a.tanh_steepness())
                ),
            };
            writeln!(out, "activation = {{ {fields} }}   # s")?;
        }
        None => writeln!(
            out,
            "# activation: the source's law is not one of Borelli's; a simulation chooses one"
        )?,
    }
    Ok(())
}

/// A muscle's conditional and moving path points as `[[muscles.conditional]]` and
/// `[[muscles.moving]]` tables; a moving point given in a frame other than its body's is kept
/// fixed, with a comment.
fn write_path_points(model: &Model, muscle: &Muscle, out: &mut String) -> std::fmt::Result {
    for p in &muscle.path {
        let name = string(&model.point(p.point).name);
        match &p.kind {
            PathPointKind::Fixed => {}
            PathPointKind::Conditional { coordinate, range } => {
                let c = model.coordinate(*coordinate);
                writeln!(out, "[[muscles.conditional]]")?;
                writeln!(out, "point = {name}")?;
                writeln!(out, "coordinate = {}", string(&c.name))?;
                if c.kind == CoordinateKind::Rotational {
                    let deg = range.map(|x| number(x.to_degrees()));
                    writeln!(out, "range_deg = {}", list(deg))?;
                } else {
                    writeln!(out, "range = {}   # m", list(range.map(number)))?;
                }
            }
            PathPointKind::Moving(moving) if moving.frame == Transform::identity() => {
                writeln!(out, "[[muscles.moving]]")?;
                writeln!(out, "point = {name}")?;
                for (axis, l) in ["x", "y", "z"].iter().zip(&moving.location) {
                    let coordinate = l.coordinate.map_or(String::new(), |c| {
                        format!("coordinate = {}, ", string(&model.coordinate(c).name))
                    });
                    writeln!(
                        out,
                        "{axis} = {{ {coordinate}function = {} }}",
                        function(&l.function)
                    )?;
                }
            }
            PathPointKind::Moving(_) => writeln!(
                out,
                "# path point {name} moves in a frame other than its body's in the source \
                 model; a model file keeps it fixed"
            )?,
        }
    }
    Ok(())
}

fn write_placement(out: &mut String, side: &str, t: &Transform, always: bool) -> std::fmt::Result {
    let angles = xyz_angles_deg(&t.rotation);
    if always || t.translation != Vec3::zeros() {
        writeln!(out, "location_in_{side} = {}   # m", vec3(&t.translation))?;
    }
    if always || angles != [0.0; 3] {
        writeln!(
            out,
            "orientation_in_{side}_deg = {}   # body-fixed X-Y-Z",
            list(angles.iter().map(|&a| number(a)))
        )?;
    }
    Ok(())
}

fn write_axes(
    out: &mut String,
    field: &str,
    axes: &[TransformAxis; 3],
    coordinates: &[Coordinate],
) -> std::fmt::Result {
    writeln!(out, "{field} = [")?;
    for a in axes {
        let names = a
            .coordinates
            .iter()
            .map(|&k| coordinates.get(k).map_or("?", |c| c.name.as_str()))
            .map(string);
        let function = match a.function {
            CoordinateFunction::Linear { slope, intercept }
                if slope == 1.0 && intercept == 0.0 && a.coordinates.len() == 1 =>
            {
                String::new()
            }
            CoordinateFunction::Constant { value } if value == 0.0 && a.coordinates.is_empty() => {
                String::new()
            }
            ref f => format!(", function = {}", function(f)),
        };
        writeln!(
            out,
            "  {{ axis = {}, coordinates = {}{function} }},",
            vec3(&a.axis),
            list(names)
        )?;
    }
    writeln!(out, "]")
}

fn write_coordinate(out: &mut String, c: &Coordinate) -> std::fmt::Result {
    writeln!(out, "[[joints.coordinates]]")?;
    writeln!(out, "name = {}", string(&c.name))?;
    // Degrees say their unit in the key; metres get a comment.
    let (suffix, scale, unit): (&str, fn(f64) -> f64, &str) = match c.kind {
        CoordinateKind::Rotational => ("_deg", |x| tidy(x.to_degrees()), ""),
        CoordinateKind::Translational => ("", |x| x, "   # m"),
    };
    if c.range != [f64::NEG_INFINITY, f64::INFINITY] {
        writeln!(
            out,
            "range{suffix} = {}{unit}",
            list(c.range.iter().map(|&x| number(scale(x))))
        )?;
    }
    // Quaternion rotations have no configuration entry of their own, so no default to state.
    if c.q_index.is_some() || c.default_value != 0.0 {
        writeln!(
            out,
            "default{suffix} = {}{unit}",
            number(scale(c.default_value))
        )?;
    }
    if c.locked {
        writeln!(out, "locked = true")?;
    }
    Ok(())
}

/// Body-fixed X-Y-Z angles (degrees) of `R = Rx(a)·Ry(b)·Rz(c)`; at gimbal lock (`|b| = 90°`) `c = 0`.
fn xyz_angles_deg(r: &Mat3) -> [f64; 3] {
    let sb = r[(0, 2)].clamp(-1.0, 1.0);
    let b = sb.asin();
    let (a, c) = if sb.abs() < 1.0 - 1e-12 {
        ((-r[(1, 2)]).atan2(r[(2, 2)]), (-r[(0, 1)]).atan2(r[(0, 0)]))
    } else {
        (r[(2, 1)].atan2(r[(1, 1)]), 0.0)
    };
    [a, b, c].map(|x| tidy(x.to_degrees()))
}

/// `x` rounded to 13 significant digits, so that angles converted to degrees read as typed
/// (`120.0`, not `119.99999999999999`); adds −0 → 0.
fn tidy(x: f64) -> f64 {
    if !x.is_finite() {
        return x;
    }
    let rounded: f64 = format!("{x:.12e}").parse().unwrap_or(x);
    rounded + 0.0
}

fn inertia(i: &Mat3) -> String {
    let (xy, xz, yz) = (i[(0, 1)], i[(0, 2)], i[(1, 2)]);
    if xy == 0.0 && xz == 0.0 && yz == 0.0 {
        return list([i[(0, 0)], i[(1, 1)], i[(2, 2)]].into_iter().map(number));
    }
    format!(
        "{{ xx = {}, yy = {}, zz = {}, xy = {}, xz = {}, yz = {} }}",
        number(i[(0, 0)]),
        number(i[(1, 1)]),
        number(i[(2, 2)]),
        number(xy),
        number(xz),
        number(yz)
    )
}

/// A function in its serde form as a TOML inline table.
fn function(f: &CoordinateFunction) -> String {
    match toml::Value::try_from(f) {
        Ok(value) => inline(&value),
        Err(_) => "{ type = \"constant\", value = 0.0 }".into(),
    }
}

/// A TOML value on one line (inline tables, floats as [`number`] writes them).
fn inline(value: &toml::Value) -> String {
    match value {
        toml::Value::String(s) => string(s),
        toml::Value::Float(x) => number(*x),
        toml::Value::Array(items) => list(items.iter().map(inline)),
        toml::Value::Table(table) => {
            // `type` first: it says what the other keys mean.
            let mut keys: Vec<&String> = table.keys().collect();
            keys.sort_by_key(|k| *k != "type");
            let fields: Vec<String> = keys
                .into_iter()
                .map(|k| format!("{} = {}", key(k), inline(&table[k])))
                .collect();
            format!("{{ {} }}", fields.join(", "))
        }
        other => other.to_string(),
    }
}

fn key(k: &str) -> String {
    if !k.is_empty()
        && k.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
    {
        k.to_string()
    } else {
        string(k)
    }
}

/// A TOML basic string with the escapes TOML needs.
fn string(s: &str) -> String {
    toml::Value::String(s.to_string()).to_string()
}

/// A float as TOML reads it back exactly: shortest round-trip digits, always with a decimal point or
/// exponent, `inf` and `nan` spelled as TOML spells them.
fn number(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{x:?}")
    }
}

fn vec3(v: &Vec3) -> String {
    list(v.iter().map(|&x| number(x)))
}

fn list(items: impl IntoIterator<Item = String>) -> String {
    format!("[{}]", items.into_iter().collect::<Vec<_>>().join(", "))
}
