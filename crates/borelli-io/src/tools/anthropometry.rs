//! Body segment parameters scaled to a subject ([`subject_segments`]): each segment's length,
//! mass, weight, centre of mass and principal moments of inertia from de Leva (1996) or Winter
//! (2009), for a subject of a given sex, height and mass (de Leva's sample mean when not given,
//! as the scaled built-in models take it).

use borelli_core::anatomy::acceleration_tolerance::STANDARD_GRAVITY;
use borelli_core::anatomy::{
    scale_segments, segment_properties, AnthropometryError, SegmentTable, Sex,
};
use borelli_core::models::registry::de_leva_mean_subject;
use serde::Serialize;

/// Whom the segments are scaled to.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Subject {
    /// Sex [default: male].
    pub sex: Option<Sex>,
    /// Stature, m [default: de Leva's sample mean, 1.741 m male, 1.735 m female].
    pub height: Option<f64>,
    /// Body mass, kg [default: de Leva's sample mean, 73.0 kg male, 61.9 kg female].
    pub mass: Option<f64>,
}

/// One segment scaled to the subject, SI.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SegmentParameters {
    /// Segment identifier in its table (`forearm`).
    pub segment: &'static str,
    /// Proximal endpoint.
    pub proximal: &'static str,
    /// Distal endpoint.
    pub distal: &'static str,
    /// How many times it appears in the whole-body partition.
    pub count_in_body: u8,
    /// Length, m.
    pub length_m: f64,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Weight with g = 9.80665 m/s², N.
    pub weight_n: f64,
    /// Centre of mass from the proximal endpoint along the segment, m.
    pub centre_of_mass_from_proximal_m: f64,
    /// Principal moment about the centre of mass, sagittal axis, kg·m² (when the table gives it).
    pub inertia_sagittal_kg_m2: Option<f64>,
    /// Principal moment about the centre of mass, transverse axis, kg·m².
    pub inertia_transverse_kg_m2: Option<f64>,
    /// Principal moment about the centre of mass, longitudinal axis, kg·m².
    pub inertia_longitudinal_kg_m2: Option<f64>,
}

/// The segments of a subject.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SubjectSegments {
    /// The table, as cited: `de Leva (1996)` or `Winter (2009)`.
    pub table: &'static str,
    /// `male` or `female`.
    pub sex: &'static str,
    /// Stature, m.
    pub height_m: f64,
    /// Body mass, kg.
    pub mass_kg: f64,
    /// The segments, in the table's order (or the one asked for).
    pub segments: Vec<SegmentParameters>,
    /// Whether one segment was asked for.
    #[serde(skip)]
    pub one_segment: bool,
}

/// The table as cited: `de Leva (1996)` or `Winter (2009)`.
pub fn table_name(table: SegmentTable) -> &'static str {
    match table {
        SegmentTable::DeLeva => "de Leva (1996)",
        SegmentTable::Winter => "Winter (2009)",
    }
}

/// The segments of `table` scaled to `subject` (every segment, or only `segment`), with each
/// segment's weight. Winter's table ignores the sex.
///
/// ```
/// use borelli_core::anatomy::{SegmentTable, Sex};
/// use borelli_io::tools::anthropometry::{subject_segments, Subject};
/// let subject = Subject { sex: Some(Sex::Male), height: Some(1.78), mass: Some(75.0) };
/// let s = subject_segments(SegmentTable::DeLeva, &subject, Some("forearm"))?;
/// assert!((s.segments[0].mass_kg - 1.215).abs() < 1e-9);
/// # Ok::<(), borelli_core::anatomy::AnthropometryError>(())
/// ```
pub fn subject_segments(
    table: SegmentTable,
    subject: &Subject,
    segment: Option<&str>,
) -> Result<SubjectSegments, AnthropometryError> {
    let sex = subject.sex.unwrap_or(Sex::Male);
    let (mean_height, mean_mass) = de_leva_mean_subject(sex);
    let height = subject.height.unwrap_or(mean_height);
    let mass = subject.mass.unwrap_or(mean_mass);
    let scaled = match segment {
        Some(name) => vec![segment_properties(table, sex, height, mass, name)?],
        None => scale_segments(table, sex, height, mass)?,
    };
    Ok(SubjectSegments {
        table: table_name(table),
        sex: sex.id(),
        height_m: height,
        mass_kg: mass,
        segments: scaled
            .into_iter()
            .map(|s| SegmentParameters {
                segment: s.segment,
                proximal: s.proximal,
                distal: s.distal,
                count_in_body: s.count_in_body,
                length_m: s.length,
                mass_kg: s.mass,
                weight_n: s.mass * STANDARD_GRAVITY,
                centre_of_mass_from_proximal_m: s.com_from_proximal,
                inertia_sagittal_kg_m2: s.inertia_sagittal,
                inertia_transverse_kg_m2: s.inertia_transverse,
                inertia_longitudinal_kg_m2: s.inertia_longitudinal,
            })
            .collect(),
        one_segment: segment.is_some(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_subject_without_height_or_mass_is_de_levas_mean_subject() {
        let female = Subject {
            sex: Some(Sex::Female),
            ..Subject::default()
        };
        let s = subject_segments(SegmentTable::DeLeva, &female, None).unwrap();
        assert_eq!((s.sex, s.height_m, s.mass_kg), ("female", 1.735, 61.9));
        let total: f64 = s
            .segments
            .iter()
            .filter(|x| x.count_in_body > 0)
            .map(|x| f64::from(x.count_in_body) * x.mass_kg)
            .sum();
        assert!((total - 61.9).abs() < 0.01, "{total}");
    }

    #[test]
    fn a_75_kg_male_forearm_weighs_11_9_newtons() {
        let subject = Subject {
            sex: Some(Sex::Male),
            height: Some(1.78),
            mass: Some(75.0),
        };
        let s = subject_segments(SegmentTable::DeLeva, &subject, Some("forearm")).unwrap();
        let forearm = &s.segments[0];
        assert!((forearm.weight_n - 1.215 * 9.80665).abs() < 1e-9);
        assert!(subject_segments(SegmentTable::DeLeva, &subject, Some("tail")).is_err());
    }
}
