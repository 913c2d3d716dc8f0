//! Muscle force capacity (NotesBook §3.2, "Muscle Tension vs. Cross-Sectional Area" and "Effect of
//! Pennation Angle on Tendon Force"): `F_f = PCSA × σ` with the specific tension σ of the contraction
//! type, and the tendon force `F_t = F_f cos α`.

use crate::model::Muscle;

/// The contraction types the NotesBook tabulates specific tensions for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ContractionType {
    /// All fibres firing at once: 90 N/cm².
    Maximal,
    /// Lengthening under tension: 40–48 N/cm².
    Eccentric,
    /// No change in length: 30 N/cm².
    #[default]
    Isometric,
    /// Shortening under tension: 20–24 N/cm².
    Concentric,
}

/// Specific tension ranges `[low, high]`, N/cm², in the order maximal, eccentric, isometric,
/// concentric (NotesBook §3.2, after E. Snively 2010).
pub const SPECIFIC_TENSION_N_PER_CM2: [(ContractionType, [f64; 2]); 4] = [
    (ContractionType::Maximal, [90.0, 90.0]),
    (ContractionType::Eccentric, [40.0, 48.0]),
    (ContractionType::Isometric, [30.0, 30.0]),
    (ContractionType::Concentric, [20.0, 24.0]),
];

impl ContractionType {
    /// The book's specific tension range `[low, high]` for this contraction, N/m².
    pub fn specific_tension(self) -> [f64; 2] {
        let [lo, hi] = SPECIFIC_TENSION_N_PER_CM2
            .iter()
            .find(|(c, _)| *c == self)
            .map(|(_, r)| *r)
            .unwrap_or([30.0, 30.0]);
        [lo * 1e4, hi * 1e4]
    }

    /// Lower-case name (`isometric`).
    pub fn name(self) -> &'static str {
        match self {
            ContractionType::Maximal => "maximal",
            ContractionType::Eccentric => "eccentric",
            ContractionType::Isometric => "isometric",
            ContractionType::Concentric => "concentric",
        }
    }
}

/// The tension a muscle can put on its tendon in a contraction, N, as `[low, high]` over the book's
/// range of specific tensions: `PCSA × σ × cos α`. A muscle given by its maximum isometric force F₀
/// instead is taken to have `PCSA = F₀ / 30 N/cm²` (the book's isometric value). `None` when the
/// model gives neither.
///
/// ```
/// use borelli_core::model::{Muscle, MuscleCapacity};
/// use borelli_core::statics::{muscle_capacity, ContractionType};
/// // NotesBook §3.2: 90 N/cm² at 10 cm² gives 900 N.
/// let m = Muscle { name: "m".into(), path: vec![], wraps: vec![], physiology: None,
///     capacity: MuscleCapacity { pcsa: Some(10e-4), max_isometric_force: None, pennation_angle: 0.0 } };
/// let [lo, _] = muscle_capacity(&m, ContractionType::Maximal).unwrap();
/// assert!((lo - 900.0).abs() < 1e-9);
/// ```
pub fn muscle_capacity(muscle: &Muscle, contraction: ContractionType) -> Option<[f64; 2]> {
    let c = &muscle.capacity;
    let isometric = ContractionType::Isometric.specific_tension()[0];
    let pcsa = c.pcsa.or(c.max_isometric_force.map(|f| f / isometric))?;
    let cos = c.pennation_angle.cos();
    let [lo, hi] = contraction.specific_tension();
    Some([pcsa * lo * cos, pcsa * hi * cos])
}
