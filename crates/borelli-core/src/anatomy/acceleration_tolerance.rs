//! Acceleration tolerance by humans (NotesBook §4.1.5): the "Typical Accelerations in Human
//! Activities" table of Norton (2008, *Design of Machinery*, 4th ed.), the 5.5 g legal limit some
//! states set for roller coasters, and where a given acceleration falls against them.
//!
//! Accelerations in g are multiples of standard gravity, 9.80665 m/s² (ISO 80000-3); the NotesBook's
//! examples use 9.81 m/s², which differs by 0.04 %.

use std::fmt;

/// Standard acceleration of gravity, m/s²: the unit "g" of the table.
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// The roller-coaster acceleration limit set by some state laws, g (NotesBook §4.1.5).
pub const ROLLER_COASTER_LIMIT_G: f64 = 5.5;

/// One row of the typical-accelerations table: an activity and the accelerations it involves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TypicalAcceleration {
    /// The activity, as the table names it.
    pub activity: &'static str,
    /// The acceleration as printed (`+2.0, -4.0`, `±3.5 to ±6.5`), g.
    pub printed: &'static str,
    /// Range `[low, high]` of magnitudes in the + direction (speeding up, pressed into the seat), g,
    /// when the table lists one.
    pub positive_g: Option<[f64; 2]>,
    /// Range `[low, high]` of magnitudes in the − direction (braking), g, when the table lists one.
    pub negative_g: Option<[f64; 2]>,
}

impl TypicalAcceleration {
    /// The largest magnitude the activity reaches, g.
    pub fn peak_g(&self) -> f64 {
        self.ranges().map(|r| r[1]).fold(0.0, f64::max)
    }
    /// The smallest magnitude the table lists for it, g.
    pub fn lowest_g(&self) -> f64 {
        self.ranges().map(|r| r[0]).fold(f64::INFINITY, f64::min)
    }
    fn ranges(&self) -> impl Iterator<Item = [f64; 2]> {
        self.positive_g.into_iter().chain(self.negative_g)
    }
}

const fn one(g: f64) -> Option<[f64; 2]> {
    Some([g, g])
}

/// Typical Accelerations in Human Activities (Norton 2008, as NotesBook §4.1.5 prints it), in the
/// table's order, from gentle car acceleration to the military jet fighter.
pub const TYPICAL_ACCELERATIONS: [TypicalAcceleration; 10] = [
    TypicalAcceleration {
        activity: "gentle car acceleration",
        printed: "+0.1",
        positive_g: one(0.1),
        negative_g: None,
    },
    TypicalAcceleration {
        activity: "commercial jet takeoff",
        printed: "+0.3",
        positive_g: one(0.3),
        negative_g: None,
    },
    TypicalAcceleration {
        activity: "hard car acceleration",
        printed: "+0.5",
        positive_g: one(0.5),
        negative_g: None,
    },
    TypicalAcceleration {
        activity: "panic car stop",
        printed: "-0.7",
        positive_g: None,
        negative_g: one(0.7),
    },
    TypicalAcceleration {
        activity: "sports car cornering",
        printed: "+0.9",
        positive_g: one(0.9),
        negative_g: None,
    },
    TypicalAcceleration {
        activity: "formula 1 race car",
        printed: "+2.0, -4.0",
        positive_g: one(2.0),
        negative_g: one(4.0),
    },
    TypicalAcceleration {
        activity: "roller coasters",
        printed: "±3.5 to ±6.5",
        positive_g: Some([3.5, 6.5]),
        negative_g: Some([3.5, 6.5]),
    },
    TypicalAcceleration {
        activity: "space shuttle launch",
        printed: "+4.0",
        positive_g: one(4.0),
        negative_g: None,
    },
    TypicalAcceleration {
        activity: "dragster with drogue chute",
        printed: "±4.5",
        positive_g: one(4.5),
        negative_g: one(4.5),
    },
    TypicalAcceleration {
        activity: "military jet fighter",
        printed: "±9.0",
        positive_g: one(9.0),
        negative_g: one(9.0),
    },
];

/// How an acceleration compares with one activity.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Comparison {
    /// Larger than the most the activity reaches.
    Exceeds,
    /// Within the activity's listed magnitudes.
    Within,
    /// Smaller than the least the activity lists.
    Below,
}

/// An acceleration set against the table and the roller-coaster limit.
#[derive(Debug, Clone, PartialEq)]
pub struct AccelerationPlacement {
    /// The magnitude, g.
    pub g: f64,
    /// The magnitude, m/s².
    pub metres_per_second_squared: f64,
    /// Each activity of [`TYPICAL_ACCELERATIONS`] with how the magnitude compares, in table order.
    pub activities: Vec<(TypicalAcceleration, Comparison)>,
    /// Whether the magnitude is above [`ROLLER_COASTER_LIMIT_G`].
    pub exceeds_roller_coaster_limit: bool,
}

impl AccelerationPlacement {
    /// The activities whose largest acceleration this one exceeds.
    pub fn exceeded(&self) -> Vec<&'static str> {
        self.with(Comparison::Exceeds)
    }
    /// The activities whose range of accelerations contains this one.
    pub fn within(&self) -> Vec<&'static str> {
        self.with(Comparison::Within)
    }
    /// Whether it exceeds every activity in the table, the military jet fighter's 9 g included.
    pub fn exceeds_all(&self) -> bool {
        self.activities
            .iter()
            .all(|(_, c)| *c == Comparison::Exceeds)
    }
    fn with(&self, which: Comparison) -> Vec<&'static str> {
        self.activities
            .iter()
            .filter(|(_, c)| *c == which)
            .map(|(a, _)| a.activity)
            .collect()
    }
}

impl fmt::Display for AccelerationPlacement {
    /// One sentence: `58.3 g: above every activity in Norton's table (military jet fighter ±9.0 g)
    /// and above the 5.5 g roller-coaster limit`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:.1} g: ", self.g)?;
        let exceeded = self.exceeded();
        let within = self.within();
        if self.exceeds_all() {
            f.write_str("above every activity in Norton's table (military jet fighter ±9.0 g)")?;
        } else if exceeded.is_empty() && within.is_empty() {
            f.write_str("below every activity in Norton's table")?;
        } else {
            let highest = self
                .activities
                .iter()
                .filter(|(_, c)| *c == Comparison::Exceeds)
                .max_by(|a, b| a.0.peak_g().total_cmp(&b.0.peak_g()));
            if let Some((top, _)) = highest {
                write!(
                    f,
                    "above {} activities, up to {} ({} g)",
                    exceeded.len(),
                    top.activity,
                    top.printed
                )?;
            } else {
                f.write_str("above none of the activities")?;
            }
            if !within.is_empty() {
                write!(f, "; typical of {}", within.join(", "))?;
            }
        }
        let limit = if self.exceeds_roller_coaster_limit {
            "above"
        } else {
            "within"
        };
        write!(
            f,
            ", and {limit} the {ROLLER_COASTER_LIMIT_G} g roller-coaster limit"
        )
    }
}

/// Why an acceleration could not be placed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ToleranceError {
    /// The acceleration is NaN or infinite.
    #[error("acceleration {value} {unit} is not finite")]
    NotFinite {
        /// The value given.
        value: f64,
        /// `m/s²` or `g`.
        unit: &'static str,
    },
}

/// Places an acceleration of `value` m/s² (its magnitude; the sign is ignored) against Norton's
/// table and the roller-coaster limit.
///
/// ```
/// use borelli_core::anatomy::acceleration_tolerance::place_acceleration;
/// let pitch = place_acceleration(572.2).unwrap(); // the NotesBook §4.1.3 softball pitch
/// assert!(pitch.g > 58.0 && pitch.exceeds_all() && pitch.exceeds_roller_coaster_limit);
/// ```
pub fn place_acceleration(value: f64) -> Result<AccelerationPlacement, ToleranceError> {
    if !value.is_finite() {
        return Err(ToleranceError::NotFinite {
            value,
            unit: "m/s²",
        });
    }
    Ok(place(value.abs() / STANDARD_GRAVITY))
}

/// Places an acceleration of `g` multiples of standard gravity (its magnitude) against Norton's
/// table and the roller-coaster limit.
pub fn place_acceleration_g(g: f64) -> Result<AccelerationPlacement, ToleranceError> {
    if !g.is_finite() {
        return Err(ToleranceError::NotFinite {
            value: g,
            unit: "g",
        });
    }
    Ok(place(g.abs()))
}

fn place(g: f64) -> AccelerationPlacement {
    let activities = TYPICAL_ACCELERATIONS
        .iter()
        .map(|a| {
            let c = if g > a.peak_g() {
                Comparison::Exceeds
            } else if g >= a.lowest_g() {
                Comparison::Within
            } else {
                Comparison::Below
            };
            (*a, c)
        })
        .collect();
    AccelerationPlacement {
        g,
        metres_per_second_squared: g * STANDARD_GRAVITY,
        activities,
        exceeds_roller_coaster_limit: g > ROLLER_COASTER_LIMIT_G,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_holds_norton_values_in_order() {
        let peaks: Vec<f64> = TYPICAL_ACCELERATIONS.iter().map(|a| a.peak_g()).collect();
        assert_eq!(peaks, [0.1, 0.3, 0.5, 0.7, 0.9, 4.0, 6.5, 4.0, 4.5, 9.0]);
        let f1 = &TYPICAL_ACCELERATIONS[5];
        assert_eq!((f1.positive_g, f1.negative_g), (one(2.0), one(4.0)));
        assert_eq!(TYPICAL_ACCELERATIONS[6].lowest_g(), 3.5);
    }

    #[test]
    fn five_g_is_typical_of_roller_coasters_and_within_the_legal_limit() {
        let p = place_acceleration_g(5.0).unwrap();
        assert_eq!(p.within(), ["roller coasters"]);
        assert_eq!(p.exceeded().len(), 8);
        assert!(!p.exceeds_roller_coaster_limit && !p.exceeds_all());
        assert_eq!(
            p.to_string(),
            "5.0 g: above 8 activities, up to dragster with drogue chute (±4.5 g); typical of \
             roller coasters, and within the 5.5 g roller-coaster limit"
        );
    }

    #[test]
    fn braking_is_placed_by_magnitude() {
        let p = place_acceleration(-0.7 * STANDARD_GRAVITY).unwrap();
        assert!((p.g - 0.7).abs() < 1e-12);
        assert_eq!(p.within(), ["panic car stop"]);
        assert_eq!(
            p.exceeded(),
            [
                "gentle car acceleration",
                "commercial jet takeoff",
                "hard car acceleration"
            ]
        );
    }

    #[test]
    fn tiny_and_non_finite_accelerations() {
        let p = place_acceleration_g(0.01).unwrap();
        assert!(p.exceeded().is_empty() && p.within().is_empty());
        assert!(p.to_string().starts_with("0.0 g: below every activity"));
        assert!(place_acceleration(f64::NAN).is_err());
        assert!(place_acceleration_g(f64::INFINITY).is_err());
    }
}
