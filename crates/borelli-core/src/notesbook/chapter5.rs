//! NotesBook chapter 5, statics (§5.1 "Human Body Statics Examples"): composite centres of gravity,
//! muscle torques and joint reactions of the elbow, shoulder and L5–S1 joint, the forces on the sacral
//! plate, and the pulled sled's friction. Each is computed through the general library — models built
//! with [`ModelBuilder`], [`moment_arms`], [`joint_loads`], [`equilibrium`] and
//! [`solve_muscle_forces`], [`centre_of_gravity`], the lever and friction functions — and set beside
//! the value the book prints.

use std::fmt::Display;

use super::example::Header;
use super::{Example, Quantity};
use crate::kinematics::{forward_kinematics, moment_arms, muscle_angle, muscle_line_of_action};
use crate::loads::{ExternalLoad, LoadFrame};
use crate::model::{
    BodySpec, CoordinateSpec, Data, JointKind, JointSpec, Model, ModelBuilder, MuscleSpec,
    PointKind, PointSpec,
};
use crate::models::notesbook_arm::{
    arm_parameters, notesbook_arm, ArmParameters, NotesbookSubject,
};
use crate::spatial::{Mat3, Transform, Vec3};
use crate::statics::{
    centre_of_gravity, centre_of_gravity_from_weights, classify_lever, equilibrium, impending_pull,
    joint_loads, optimal_pull, solve_muscle_forces, surface_force, ContractionType,
    EquilibriumOptions, LoadPoint, MuscleForceMethod, MuscleForceSolution,
};

/// The §5.1 worked examples, in book order. An example whose computation fails (a library
/// regression) is still listed, with no quantities and a note saying why.
pub fn chapter5_examples() -> Vec<Example> {
    let builders: [(Header, ExampleFn); 8] = [
        (LEG_CG, leg_composite_cg),
        (BICEPS_TORQUE, biceps_torque),
        (DELTOID, deltoid),
        (L5_S1, l5_s1_shear_and_compression),
        (ARM_CG, arm_composite_cg),
        (ERECTOR_SPINAE, erector_spinae),
        (FOREARM_WEIGHT, biceps_forearm_weight),
        (SLED, sled),
    ];
    super::example::computed(builders)
}

/// Computes one example; an error string says what failed.
type ExampleFn = fn() -> Result<Example, String>;

const LEG_CG: Header = Header {
    id: "5.1-example-1-leg-composite-cg",
    section: "5.1",
    title: "Example 1: composite CG of the leg (thigh, lower leg and foot)",
};
const BICEPS_TORQUE: Header = Header {
    id: "5.1-example-2-biceps-torque-and-elbow-reaction",
    section: "5.1",
    title: "Example 2: biceps torque at the elbow, the load it holds, the elbow reaction",
};
const DELTOID: Header = Header {
    id: "5.1-example-3-deltoid-horizontal-arm",
    section: "5.1",
    title: "Example 3: deltoid force and shoulder reaction holding the arm horizontal",
};
const L5_S1: Header = Header {
    id: "5.1-example-4-l5-s1-shear-and-compression",
    section: "5.1",
    title: "Example 4: shear and compression at L5–S1 against the sacrum angle",
};
const ARM_CG: Header = Header {
    id: "5.1-example-5-arm-composite-cg",
    section: "5.1",
    title: "Example 5: composite CG of the male arm in a pose",
};
const ERECTOR_SPINAE: Header = Header {
    id: "5.1-example-6-erector-spinae-lifting",
    section: "5.1",
    title: "Example 6: erector spinae force and L5–S1 reaction lifting a box",
};
const FOREARM_WEIGHT: Header = Header {
    id: "5.1-example-7-biceps-holding-the-forearm",
    section: "5.1",
    title: "Example 7: biceps force and elbow reaction holding the forearm's weight",
};
const SLED: Header = Header {
    id: "5.1-sled-impending-motion",
    section: "5.1",
    title: "Pulled sled: static and kinetic friction, pulling angle",
};

fn fail(e: impl Display) -> String {
    e.to_string()
}

/// cm per m.
const CM: f64 = 100.0;

/// A segment of the given mass (kg) with its centre of mass on its +X axis, m; a point mass.
fn segment(name: &str, mass: f64, centre_of_mass: f64) -> BodySpec {
    BodySpec {
        name: name.into(),
        mass,
        centre_of_mass: Vec3::new(centre_of_mass, 0.0, 0.0),
        inertia: Mat3::zeros(),
    }
}

fn point(name: &str, body: &str, location: Vec3, kind: PointKind) -> PointSpec {
    PointSpec {
        name: name.into(),
        body: body.into(),
        location,
        kind,
    }
}

/// One segment on a revolute joint about Z at the ground origin, along +X at q = 0, with a muscle
/// from a ground point to a point of the segment, and named points on the segment.
struct Hinge<'a> {
    model: &'a str,
    segment: BodySpec,
    joint: &'a str,
    muscle: &'a str,
    origin: Vec3,
    insertion: Vec3,
    points: &'a [(&'a str, Vec3)],
}

impl Hinge<'_> {
    fn build(&self) -> Result<Model, String> {
        let mut b = ModelBuilder::new(self.model);
        let body = self.segment.name.clone();
        b.add_body(self.segment.clone());
        b.add_joint(JointSpec::new(
            self.joint,
            JointKind::Revolute { axis: Vec3::z() },
            "ground",
            body.as_str(),
        ));
        let (origin, insertion) = (
            format!("{}_origin", self.muscle),
            format!("{}_insertion", self.muscle),
        );
        b.add_point(point(
            &origin,
            "ground",
            self.origin,
            PointKind::MuscleAttachment,
        ));
        b.add_point(point(
            &insertion,
            &body,
            self.insertion,
            PointKind::MuscleAttachment,
        ));
        for (name, at) in self.points {
            b.add_point(point(name, &body, *at, PointKind::Landmark));
        }
        b.add_muscle(MuscleSpec::new(self.muscle, vec![origin, insertion]));
        b.build().map_err(fail)
    }
}

/// The single-muscle solution of the model's equilibrium in pose `q` under `loads`.
fn single_muscle(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    muscle: &str,
    loads: &[ExternalLoad],
) -> Result<MuscleForceSolution, String> {
    forward_kinematics(model, data, q).map_err(fail)?;
    let id = model
        .muscle_id(muscle)
        .ok_or_else(|| format!("no muscle {muscle}"))?;
    let eq = equilibrium(model, data, loads, &EquilibriumOptions::default()).map_err(fail)?;
    let solution = solve_muscle_forces(
        model,
        &eq,
        &MuscleForceMethod::Single { muscle: id },
        ContractionType::Isometric,
    )
    .map_err(fail)?;
    if !solution.is_physical() {
        return Err(format!("{muscle}: {:?}", solution.issues));
    }
    Ok(solution)
}

/// The force on the joint's child from its parent, ground axes, N.
fn reaction_force(
    model: &Model,
    solution: &MuscleForceSolution,
    joint: &str,
) -> Result<Vec3, String> {
    let id = model
        .joint_id(joint)
        .ok_or_else(|| format!("no joint {joint}"))?;
    Ok(solution.reactions[id.0].reaction.force)
}

fn leg_composite_cg() -> Result<Example, String> {
    let (thigh, lower_leg_foot) = (77.0, 48.0);
    let (thigh_cg_to_knee, knee_to_lower_cg) = (21.6, 20.3);
    // X from the thigh CG, distal positive, cm.
    let weights = [
        (thigh, Vec3::zeros()),
        (
            lower_leg_foot,
            Vec3::new(thigh_cg_to_knee + knee_to_lower_cg, 0.0, 0.0),
        ),
    ];
    let cg = centre_of_gravity_from_weights(&weights).ok_or("the weights sum to zero")?;
    // Alternate solution: the resultant R at X̄ has the moment of W₂ about the thigh CG.
    let resultant = thigh + lower_leg_foot;
    let alternate = lower_leg_foot * (thigh_cg_to_knee + knee_to_lower_cg) / resultant;
    let quantities = vec![
        Quantity::new("X̄ distal to the thigh CG", "cm", cg.x, 16.1, 1),
        Quantity::new(
            "X̄ proximal to the knee",
            "cm",
            thigh_cg_to_knee - cg.x,
            5.5,
            1,
        ),
        Quantity::new("resultant weight R", "N", resultant, 125.0, 0),
        Quantity::new("X̄ by R X̄ = W₂ (21.6 + 20.3)", "cm", alternate, 16.1, 1),
    ];
    let notes = vec![
        "centre_of_gravity_from_weights with the weights directly (the g of m g cancels): thigh \
         77 N at 0, lower leg and foot 48 N at 21.6 + 20.3 cm."
            .into(),
    ];
    Ok(LEG_CG.example(quantities, notes))
}

fn biceps_torque() -> Result<Example, String> {
    let (d, theta, muscle_force, load_distance) = (0.04, 60f64.to_radians(), 500.0, 0.30);
    // The origin on ground up and back along the line that makes 60° with the forearm.
    let pull = Vec3::new(-theta.cos(), theta.sin(), 0.0);
    let insertion = Vec3::new(d, 0.0, 0.0);
    let model = Hinge {
        model: "forearm and biceps (§5.1 example 2)",
        segment: segment("forearm", 0.0, 0.0),
        joint: "elbow",
        muscle: "biceps",
        origin: insertion + pull * 0.20,
        insertion,
        points: &[("load", Vec3::new(load_distance, 0.0, 0.0))],
    }
    .build()?;
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &[0.0]).map_err(fail)?;
    let biceps = model.muscle_id("biceps").ok_or("no biceps")?;
    let mut r = vec![0.0; model.nv()];
    moment_arms(&model, &mut data, biceps, &mut r).map_err(fail)?;
    let torque = muscle_force * r[0];
    let line =
        muscle_line_of_action(&model, &mut data, biceps).ok_or("the biceps has no length")?;
    let angle_with_forearm = 180.0
        - muscle_angle(&model, &mut data, biceps)
            .ok_or("the biceps has no length")?
            .to_degrees();
    let torque_vector = insertion.cross(&(line * muscle_force));

    // W from the equilibrium: the elbow torque each newton of load needs, no muscle.
    let unit = ExternalLoad::at_point(&model, "load", Vec3::new(0.0, -1.0, 0.0)).map_err(fail)?;
    let per_newton = joint_loads(&model, &data, &[unit], false)
        .map_err(fail)?
        .first()
        .and_then(|j| j.torques.first())
        .map(|t| t.1)
        .ok_or("the elbow has no torque")?;
    let load_weight = torque / per_newton;

    let load =
        ExternalLoad::at_point(&model, "load", Vec3::new(0.0, -load_weight, 0.0)).map_err(fail)?;
    let solution = single_muscle(&model, &mut data, &[0.0], "biceps", &[load])?;
    let reaction = reaction_force(&model, &solution, "elbow")?;
    let lever = classify_lever(
        &model,
        &data,
        model.coordinate_id("elbow").ok_or("no elbow coordinate")?,
        biceps,
        LoadPoint::Point(model.point_id("load").ok_or("no load point")?),
        Vec3::new(0.0, -1.0, 0.0),
    )
    .map_err(fail)?;

    let quantities = vec![
        Quantity::computed_only(
            "biceps angle with the forearm",
            "deg",
            angle_with_forearm,
            1,
        ),
        Quantity::computed_only(
            "biceps moment arm d sin θ (moment_arms)",
            "cm",
            r[0] * CM,
            2,
        ),
        Quantity::new("τ = F_m × moment arm", "N·m", torque, 17.3, 1),
        Quantity::new("T_m,z = (r_m × F_m)_z", "N·m", torque_vector.z, 17.3, 1),
        Quantity::new("load weight W at L = 30 cm", "N", load_weight, 57.7, 1),
        Quantity::new(
            "F_m from the solver with W",
            "N",
            solution.tensions[biceps.0],
            500.0,
            0,
        ),
        Quantity::new(
            "F_RX (on the forearm at the elbow)",
            "N",
            reaction.x,
            250.0,
            0,
        ),
        Quantity::new(
            "F_RY (on the forearm at the elbow)",
            "N",
            reaction.y,
            -375.3,
            1,
        ),
        Quantity::computed_only(
            format!("mechanical advantage ({} lever)", lever.class.name()),
            "",
            lever.mechanical_advantage,
            3,
        ),
    ];
    let notes = vec![
        "A massless forearm on a revolute elbow about Z at the origin, along +X; the biceps runs \
         from a ground point to its insertion 4 cm from the elbow, its line 60° from the forearm. \
         τ = 500 N × the biceps moment arm from moment_arms (−∂L/∂θ)."
            .into(),
        format!(
            "W = τ / (elbow torque per newton of load) = {torque:.3} / {per_newton:.3}, the torque \
             per newton from joint_loads with a unit downward load 30 cm along the forearm."
        ),
        "The elbow reaction is the solver's force on the forearm (the child) from its parent \
         (ground, standing for the upper arm), the book's F_R; the single-muscle method finds \
         the biceps tension, 500 N, from the equilibrium with the load W in the hand."
            .into(),
        format!(
            "A {} lever (§1.4): the biceps pulls with {:.1} times the load's weight.",
            lever.class.name(),
            1.0 / lever.mechanical_advantage
        ),
    ];
    Ok(BICEPS_TORQUE.example(quantities, notes))
}

/// The NotesBook arm (the data of [`notesbook_arm`]) with shoulder free, elbow and wrist locked at 0,
/// and a deltoid whose line of action is horizontal, `d_m` above the shoulder.
fn arm_with_deltoid(p: &ArmParameters, d_m: f64) -> Result<Model, String> {
    let mut b = ModelBuilder::new("notesbook-arm with a deltoid (§5.1 example 3)");
    let segments = ["upper_arm", "forearm", "hand"];
    let parents = ["ground", "upper_arm", "forearm"];
    let joints = ["shoulder", "elbow", "wrist"];
    let coordinates = ["shoulder_flexion", "elbow_flexion", "wrist_flexion"];
    for i in 0..3 {
        b.add_body(segment(segments[i], p.mass[i], p.centre_of_mass[i]));
        let offset = if i == 0 { 0.0 } else { p.length[i - 1] };
        let mut c = CoordinateSpec::unbounded(coordinates[i]);
        if i > 0 {
            c = c.locked();
        }
        b.add_joint(
            JointSpec::new(
                joints[i],
                JointKind::Revolute { axis: Vec3::z() },
                parents[i],
                segments[i],
            )
            .at(Transform::from_translation(Vec3::new(offset, 0.0, 0.0)))
            .with_coordinates(vec![c]),
        );
    }
    b.add_point(point(
        "deltoid_origin",
        "ground",
        Vec3::new(-0.05, d_m, 0.0),
        PointKind::MuscleAttachment,
    ));
    b.add_point(point(
        "deltoid_insertion",
        "upper_arm",
        Vec3::new(0.10, d_m, 0.0),
        PointKind::MuscleAttachment,
    ));
    b.add_muscle(MuscleSpec::new(
        "deltoid",
        vec!["deltoid_origin".into(), "deltoid_insertion".into()],
    ));
    b.build().map_err(fail)
}

fn deltoid() -> Result<Example, String> {
    let subject = NotesbookSubject::AdultMale;
    let arm = notesbook_arm(subject);
    let mut data = Data::new(&arm);
    forward_kinematics(&arm, &mut data, &[0.0; 3]).map_err(fail)?;
    let (cg, _) = centre_of_gravity(&arm, &data, &[], None).ok_or("the arm has no mass")?;
    let weight = arm.total_mass() * arm.gravity().norm();

    let d_m = 0.03;
    let model = arm_with_deltoid(&arm_parameters(subject), d_m)?;
    let mut data = Data::new(&model);
    let solution = single_muscle(&model, &mut data, &[0.0; 3], "deltoid", &[])?;
    let deltoid = model.muscle_id("deltoid").ok_or("no deltoid")?;
    let mut r = vec![0.0; model.nv()];
    moment_arms(&model, &mut data, deltoid, &mut r).map_err(fail)?;
    let f_m = solution.tensions[deltoid.0];
    let reaction = reaction_force(&model, &solution, "shoulder")?;
    let book_rounding = |what: &str| {
        format!(
            "the book multiplies its rounded 51.3 N and 29.2 cm (51.3 × 29.2 / 3 = 499.3); with the \
             unrounded {weight:.2} N and {:.2} cm, {what} = {f_m:.1} N",
            cg.x * CM
        )
    };
    let quantities = vec![
        Quantity::new("d_wt (arm CG from the shoulder)", "cm", cg.x * CM, 29.2, 1),
        Quantity::new("arm weight wt", "N", weight, 51.3, 1),
        Quantity::new(
            "d_m (deltoid moment arm, moment_arms)",
            "cm",
            r[0] * CM,
            3.0,
            0,
        ),
        Quantity::new("deltoid force F_m", "N", f_m, 499.3, 1)
            .book_error(book_rounding("F_m = wt d_wt / d_m")),
        Quantity::new("R_h", "N", reaction.x, 499.3, 1).book_error(book_rounding("R_h = F_m")),
        Quantity::new("R_v", "N", reaction.y, 51.3, 1),
    ];
    let notes = vec![
        "d_wt and wt from the built-in notesbook-arm (male; the book's Appendix D data) at θ = 0, \
         all joints: the model's composite centre of mass and total weight."
            .into(),
        "Statics on a copy of that arm with the elbow and wrist locked and a deltoid from a ground \
         point to the upper arm along a horizontal line 3 cm above the shoulder; the single-muscle \
         method on the shoulder's equilibrium gives F_m and the shoulder reaction on the arm."
            .into(),
        "The book says \"as in Examples 1 and 2\"; the CG calculation is that of example 1 \
         (example 2 is the biceps torque)."
            .into(),
    ];
    Ok(DELTOID.example(quantities, notes))
}

/// Shear `F_S` and compression `F_C` of the weight `weight` (N) above L5 on a sacral plate inclined
/// `angle` (rad) from the horizontal: the weight resolved along and normal to the plate.
fn sacral_plate(weight: f64, angle: f64) -> Result<(f64, f64), String> {
    let normal = Vec3::new(-angle.sin(), angle.cos(), 0.0);
    let split = surface_force(Vec3::new(0.0, -weight, 0.0), normal).map_err(fail)?;
    Ok((split.shear, split.compression))
}

fn l5_s1_shear_and_compression() -> Result<Example, String> {
    let weight = 400.0;
    let (shear, compression) = sacral_plate(weight, 45f64.to_radians())?;
    let quantities = vec![
        Quantity::new("F_S at θ = 45°", "N", shear, 282.8, 1),
        Quantity::new("F_C at θ = 45°", "N", compression, 282.8, 1),
    ];
    let mut table = Vec::new();
    for deg in [0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0] {
        let (s, c) = sacral_plate(weight, f64::to_radians(deg))?;
        table.push(format!("{deg:.0}°: F_S {s:.1} N, F_C {c:.1} N"));
    }
    let notes = vec![
        "W = 400 N straight down, resolved by surface_force along and normal to the sacral plate \
         inclined θ from the horizontal: F_S = W sin θ, F_C = W cos θ; equal at 45°."
            .into(),
        format!("Against the sacrum angle: {}.", table.join("; ")),
        "The shear grows toward W as θ approaches 90°, the injury risk the book points out.".into(),
    ];
    Ok(L5_S1.example(quantities, notes))
}

fn arm_composite_cg() -> Result<Example, String> {
    let male = arm_parameters(NotesbookSubject::AdultMale);
    // Segment CGs in the pose of the book's figure, in.
    let positions = [(3.0, 7.0), (5.0, 4.0), (7.0, 5.0)];
    let weights: Vec<(f64, Vec3)> = male
        .mass
        .iter()
        .zip(positions)
        .map(|(&m, (x, y))| (m, Vec3::new(x, y, 0.0)))
        .collect();
    let cg = centre_of_gravity_from_weights(&weights).ok_or("the arm has no mass")?;
    let total: f64 = male.mass.iter().sum();
    let ratio: Vec<f64> = male.mass.iter().map(|m| m / total).collect();
    let names = ["upper arm", "forearm", "hand"];
    let mut quantities = vec![
        Quantity::new("X̄", "in", cg.x, 4.099, 3),
        Quantity::new("Ȳ", "in", cg.y, 5.802, 3),
    ];
    for (i, (share, book)) in ratio.iter().zip([56.3, 32.4, 11.3]).enumerate() {
        quantities.push(Quantity::new(
            format!("{} mass ratio", names[i]),
            "%",
            share * CM,
            book,
            1,
        ));
    }
    let book_x = [1.690, 1.621, 0.788];
    let book_y = [3.943, 1.297, 0.563];
    for i in 0..3 {
        quantities.push(Quantity::new(
            format!("{} mass ratio × X", names[i]),
            "in",
            ratio[i] * positions[i].0,
            book_x[i],
            3,
        ));
        quantities.push(Quantity::new(
            format!("{} mass ratio × Y", names[i]),
            "in",
            ratio[i] * positions[i].1,
            book_y[i],
            3,
        ));
    }
    let female = arm_parameters(NotesbookSubject::AdultFemale);
    let female_total: f64 = female.mass.iter().sum();
    let female_shares: Vec<String> = female
        .mass
        .iter()
        .map(|m| format!("{:.1} %", m / female_total * CM))
        .collect();
    let notes = vec![
        "centre_of_gravity_from_weights with the segment masses of the built-in male arm (2.947, \
         1.696, 0.589 kg) at the figure's CG coordinates; kg cancel, leaving inches."
            .into(),
        format!(
            "Female arm (built-in female data): {} for upper arm, forearm and hand, the book's \
             58.3 / 31.6 / 10.1 % (the female upper-arm mass is set from this split and the §6.2 \
             forearm and hand masses).",
            female_shares.join(", ")
        ),
    ];
    Ok(ARM_CG.example(quantities, notes))
}

fn erector_spinae() -> Result<Example, String> {
    let (l_es, back) = (0.06, 30f64.to_radians());
    // Posterior is −X: the weights act in front of L5–S1 and the muscle pulls down and back, 30°
    // from vertical, its line 6 cm behind the joint centre.
    let pull = Vec3::new(-back.sin(), -back.cos(), 0.0);
    let insertion = Vec3::new(-back.cos(), back.sin(), 0.0) * l_es;
    let model = Hinge {
        model: "trunk on L5–S1 (§5.1 example 6)",
        segment: segment("trunk", 0.0, 0.0),
        joint: "l5_s1",
        muscle: "erector_spinae",
        origin: insertion + pull * 0.15,
        insertion,
        points: &[],
    }
    .build()?;
    let trunk = model.body_id("trunk").ok_or("no trunk")?;
    let weights = [
        ("trunk W_T", 280.0, 0.12),
        ("arms W_A", 65.0, 0.25),
        ("head/neck W_H", 50.0, 0.22),
        ("box W_B", 100.0, 0.42),
    ];
    let loads: Vec<ExternalLoad> = weights
        .iter()
        .map(|&(label, w, arm)| ExternalLoad {
            label: label.into(),
            body: trunk,
            point: Vec3::new(arm, 0.0, 0.0),
            force: Vec3::new(0.0, -w, 0.0),
            torque: Vec3::zeros(),
            frame: LoadFrame::World,
        })
        .collect();
    let mut data = Data::new(&model);
    let solution = single_muscle(&model, &mut data, &[0.0], "erector_spinae", &loads)?;
    let es = model
        .muscle_id("erector_spinae")
        .ok_or("no erector spinae")?;
    let f_es = solution.tensions[es.0];
    let reaction = reaction_force(&model, &solution, "l5_s1")?;
    let mut r = vec![0.0; model.nv()];
    moment_arms(&model, &mut data, es, &mut r).map_err(fail)?;
    let lever = classify_lever(
        &model,
        &data,
        model.coordinate_id("l5_s1").ok_or("no L5–S1 coordinate")?,
        es,
        LoadPoint::OnBody {
            body: trunk,
            location: Vec3::new(0.42, 0.0, 0.0),
        },
        Vec3::new(0.0, -1.0, 0.0),
    )
    .map_err(fail)?;
    let quantities = vec![
        Quantity::new("L_ES (moment_arms)", "cm", r[0] * CM, 6.0, 0),
        Quantity::new("F_ES", "N", f_es, 1714.0, 0),
        Quantity::new("F_RX (on the trunk at L5–S1)", "N", reaction.x, 857.0, 0),
        Quantity::new("F_RY (on the trunk at L5–S1)", "N", reaction.y, 1980.0, 0),
        Quantity::computed_only(
            format!(
                "mechanical advantage for the box ({} lever)",
                lever.class.name()
            ),
            "",
            lever.mechanical_advantage,
            3,
        ),
    ];
    let notes = vec![
        "A massless trunk on a revolute L5–S1 joint, the four weights as downward loads at their \
         horizontal moment arms in front of the joint, and an erector spinae whose line, 30° from \
         vertical, passes 6 cm behind it; the single-muscle method gives F_ES and the reaction on \
         the trunk."
            .into(),
        format!(
            "F_RY = {:.1} N unrounded; the book's 1714(0.866) + 495 = 1979.3, printed 1980 (three \
             significant figures).",
            reaction.y
        ),
        "The book labels the X result \"F_RY = 857 N\"; it is F_RX (its own equation above it)."
            .into(),
    ];
    Ok(ERECTOR_SPINAE.example(quantities, notes))
}

fn biceps_forearm_weight() -> Result<Example, String> {
    let (weight, d_wt, d_m) = (15.0, 0.15, 0.05);
    let g = 9.81;
    let insertion = Vec3::new(d_m, 0.0, 0.0);
    let model = Hinge {
        model: "forearm and biceps (§5.1 example 7)",
        segment: segment("forearm", weight / g, d_wt),
        joint: "elbow",
        muscle: "biceps",
        origin: insertion + Vec3::new(0.0, 0.25, 0.0),
        insertion,
        points: &[],
    }
    .build()?;
    let mut data = Data::new(&model);
    let solution = single_muscle(&model, &mut data, &[0.0], "biceps", &[])?;
    let biceps = model.muscle_id("biceps").ok_or("no biceps")?;
    let reaction = reaction_force(&model, &solution, "elbow")?;
    let forearm = model.body_id("forearm").ok_or("no forearm")?;
    let lever = classify_lever(
        &model,
        &data,
        model.coordinate_id("elbow").ok_or("no elbow coordinate")?,
        biceps,
        LoadPoint::CentreOfMass(forearm),
        model.gravity(),
    )
    .map_err(fail)?;
    let forearm_hand = |s: NotesbookSubject| {
        let p = arm_parameters(s);
        (p.mass[1] + p.mass[2]) * g
    };
    let quantities = vec![
        Quantity::new(
            "biceps force F_m",
            "N",
            solution.tensions[biceps.0],
            45.0,
            0,
        ),
        Quantity::new("F_RX", "N", reaction.x, 0.0, 0),
        Quantity::new(
            "R (magnitude, acting downward)",
            "N",
            reaction.norm(),
            30.0,
            0,
        ),
        Quantity::computed_only("F_RY (on the forearm, Y up)", "N", reaction.y, 1),
        Quantity::computed_only(
            format!("mechanical advantage ({} lever)", lever.class.name()),
            "",
            lever.mechanical_advantage,
            3,
        ),
        Quantity::new(
            "male forearm + hand weight (Appendix D)",
            "N",
            forearm_hand(NotesbookSubject::AdultMale),
            22.4,
            1,
        ),
        Quantity::new(
            "female forearm + hand weight (Appendix D)",
            "N",
            forearm_hand(NotesbookSubject::AdultFemale),
            9.2,
            1,
        ),
    ];
    let notes = vec![
        "A horizontal forearm of weight 15 N (its mass under the model's gravity) with its CG 15 cm \
         from the elbow, and a vertical biceps 5 cm from it; the single-muscle method on the elbow's \
         equilibrium."
            .into(),
        format!(
            "The solver's force on the forearm at the elbow is F_y = {:.1} N: the reaction points \
             down. The book's F_RY = R = 30 N is its magnitude, R drawn downward in the FBD.",
            reaction.y
        ),
    ];
    Ok(FOREARM_WEIGHT.example(quantities, notes))
}

fn sled() -> Result<Example, String> {
    let (mu_s, mu_k) = (0.55, 0.45);
    let (child, sled, g) = (27.0, 2.0, 9.81);
    let weight = (child + sled) * g;
    let start = impending_pull(mu_s, weight, 0.0).map_err(fail)?;
    let keep = impending_pull(mu_k, weight, 0.0).map_err(fail)?;
    let best_start = optimal_pull(mu_s, weight).map_err(fail)?;
    let best_keep = optimal_pull(mu_k, weight).map_err(fail)?;
    let quantities = vec![
        Quantity::new("horizontal pull to start F_s", "N", start.force, 156.5, 1),
        Quantity::new(
            "horizontal pull to keep moving F_k",
            "N",
            keep.force,
            128.0,
            1,
        ),
        Quantity::computed_only(
            "optimal angle to start (μ_s)",
            "deg",
            best_start.angle.to_degrees(),
            2,
        ),
        Quantity::computed_only("atan μ_s", "deg", mu_s.atan().to_degrees(), 2),
        Quantity::computed_only("pull to start at that angle", "N", best_start.force, 1),
        Quantity::computed_only(
            "optimal angle to keep moving (μ_k)",
            "deg",
            best_keep.angle.to_degrees(),
            2,
        ),
        Quantity::computed_only("atan μ_k", "deg", mu_k.atan().to_degrees(), 2),
        Quantity::computed_only("pull to keep moving at that angle", "N", best_keep.force, 1),
    ];
    let notes = vec![
        format!(
            "W = (27 + 2) kg × 9.81 m/s² = {weight:.2} N. The force balance at impending motion, \
             F cos θ = μN and F sin θ + N = W, gives F = μW / (cos θ + μ sin θ); at θ = 0, F = μW."
        ),
        format!(
            "The book asks for the optimal pulling angle and prints none: minimizing F(θ) by \
             golden-section search gives θ = atan μ, where F = μW/√(1 + μ²) — {:.1} N to start \
             ({:.0} % less than pulling horizontally) and {:.1} N to keep moving; the ground then \
             carries N = {:.1} N and {:.1} N.",
            best_start.force,
            (1.0 - best_start.force / start.force) * CM,
            best_keep.force,
            best_start.normal,
            best_keep.normal
        ),
    ];
    Ok(SLED.example(quantities, notes))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_example_computes() {
        for ex in chapter5_examples() {
            assert!(!ex.quantities.is_empty(), "{}: {:?}", ex.id, ex.notes);
        }
    }

    #[test]
    fn sacral_plate_resolves_the_weight() {
        let (s, c) = sacral_plate(400.0, 30f64.to_radians()).unwrap();
        assert!((s - 200.0).abs() < 1e-9 && (c - 400.0 * 30f64.to_radians().cos()).abs() < 1e-9);
    }
}
