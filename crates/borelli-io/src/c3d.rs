//! C3D motion-capture files, parsed by the `c3dio` crate and converted into the tables Borelli
//! reads from OpenSim's text files: marker trajectories as a [`MarkerTable`] (what a `.trc` gives)
//! and every force platform's ground reaction as a [`Table`] with the columns of an OpenSim GRF
//! `.mot` (what an ExternalLoads `datafile` gives).
//!
//! The C3D format is described in the C3D.ORG *C3D File Format User Guide* (Motion Lab Systems);
//! the force-platform parameters (`FORCE_PLATFORM:TYPE`, `CORNERS`, `ORIGIN`, `CHANNEL`) in its
//! chapter on force platforms.

use std::path::Path;
use std::str::FromStr;

use borelli_core::spatial::{Mat3, Vec3};
use c3dio::{C3d, ForcePlatform, ForcePlatformType};

use crate::model_file::Location;
use crate::opensim::{LengthUnit, MarkerTable, OpenSimFileError, Table};

/// How a C3D lab's axes map onto Borelli's (+X anterior, +Y up, +Z right): a rotation applied to
/// every position, force and torque read from the file, `p ↦ R p`.
///
/// Many labs record with +Z up; `x:-90` (a rotation of −90° about the lab's X axis, right-hand
/// rule) takes such a lab's (x, y, z) to (x, z, −y), so that its +Z becomes +Y. A sequence such
/// as `x:-90,y:90` applies the rotations left to right.
///
/// ```
/// use borelli_core::spatial::Vec3;
/// use borelli_io::c3d::LabAxes;
/// let z_up: LabAxes = "x:-90".parse().unwrap();
/// let up = z_up.rotation() * Vec3::new(0.0, 0.0, 1.0);
/// assert!((up - Vec3::new(0.0, 1.0, 0.0)).norm() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LabAxes {
    rotation: Mat3,
}

impl Default for LabAxes {
    /// The lab's axes are Borelli's: nothing is rotated.
    fn default() -> Self {
        LabAxes {
            rotation: Mat3::identity(),
        }
    }
}

impl LabAxes {
    /// The rotation `R` applied to every vector read (lab frame to Borelli's ground frame).
    pub fn rotation(&self) -> &Mat3 {
        &self.rotation
    }
}

impl FromStr for LabAxes {
    type Err = String;

    /// Comma-separated rotations `AXIS:DEGREES` (`x:-90`, `x:-90,y:90`), applied left to right.
    fn from_str(s: &str) -> Result<LabAxes, String> {
        let mut rotation = Mat3::identity();
        for part in s.split(',') {
            let part = part.trim();
            let (axis, degrees) = part
                .split_once(':')
                .ok_or_else(|| format!("'{part}' is not AXIS:DEGREES (e.g. x:-90)"))?;
            let axis = match axis.trim().to_ascii_lowercase().as_str() {
                "x" => Vec3::x_axis(),
                "y" => Vec3::y_axis(),
                "z" => Vec3::z_axis(),
                other => return Err(format!("'{other}' in '{part}' is not an axis: x, y or z")),
            };
            let degrees: f64 = degrees
                .trim()
                .parse()
                .ok()
                .filter(|d: &f64| d.is_finite())
                .ok_or_else(|| format!("'{part}': the angle must be a number of degrees"))?;
            let step = nalgebra::Rotation3::from_axis_angle(&axis, degrees.to_radians());
            rotation = step.matrix() * rotation;
        }
        Ok(LabAxes { rotation })
    }
}

/// How a C3D file is converted.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct C3dSettings {
    /// The lab's axes (default: as recorded).
    pub axes: LabAxes,
    /// Vertical force, N, at or below which a plate is taken as unloaded: its centre of pressure
    /// and free torque are written as 0 (they are undefined without load) [default: 0, only an
    /// exactly zero vertical force].
    pub force_threshold: f64,
}

/// What a C3D file holds, as Borelli's tables.
#[derive(Debug, Clone)]
pub struct C3dTrial {
    /// The markers (`POINT:LABELS`), in metres in Borelli's axes; a marker with a negative
    /// residual in a frame is missing there. Frame `i` is at `(first_frame − 1 + i) / rate`.
    pub markers: MarkerTable,
    /// Every force platform's ground reaction on the subject at the analog rate, named as
    /// OpenSim's GRF files name them (`ground_force_vx`, `ground_force_px`, `ground_torque_x`, then
    /// `1_ground_force_vx`… for the second plate): force in N, centre of pressure in m, free
    /// torque in N·m, all in Borelli's axes. No columns when the file has no platform.
    pub ground_reactions: Table,
}

/// Reads the C3D file at `path` (see [`read_c3d_bytes`]).
pub fn read_c3d_file(
    path: impl AsRef<Path>,
    settings: &C3dSettings,
) -> Result<C3dTrial, OpenSimFileError> {
    let file = path.as_ref().display().to_string();
    let bytes = std::fs::read(path.as_ref()).map_err(|reason| OpenSimFileError::Io {
        file: file.clone(),
        reason,
    })?;
    read_c3d_bytes(&bytes, &file, settings)
}

/// Reads a C3D file's contents; `origin` names it in errors.
///
/// Markers: `POINT:UNITS` (`mm`, `cm` or `m`) scales positions to metres; names are
/// `POINT:LABELS`; the header's frame rate and first frame give the times.
///
/// Force platforms of `FORCE_PLATFORM:TYPE` 2 (six channels Fx Fy Fz Mx My Mz, the load the
/// subject applies to the plate in the plate's frame at its measurement origin) and 3 (eight
/// channels of a four-sensor Kistler plate) are converted. The plate's frame comes from
/// `CORNERS` (corner 1 in its +x +y quadrant, 2 in −x +y, 3 in −x −y, 4 in +x −y):
/// x̂ ∥ c₁ + c₄ − c₂ − c₃, ŷ ∥ c₁ + c₂ − c₃ − c₄, ẑ = x̂ × ŷ. `ORIGIN` = (a, b, z₀) is, for type
/// 2, the vector from the measurement origin O to the centre C of the working surface in plate
/// axes (z₀ < 0 when O lies below the surface), so O = C − R·ORIGIN with C the corners' mean;
/// for type 3, a and b are the sensors' half spacings and O lies z₀ below C, where
/// Fx = f₁₂ + f₃₄, Fy = f₁₄ + f₂₃, Fz = Σ fzᵢ, Mx = b (fz₁ + fz₂ − fz₃ − fz₄),
/// My = a (−fz₁ + fz₂ + fz₃ − fz₄), Mz = b (−f₁₂ + f₃₄) + a (f₁₄ − f₂₃) (Kistler's manual). On
/// the surface (plate z = z₀) the centre of pressure and free torque are
/// px = (z₀ Fx − My) / Fz, py = (z₀ Fy + Mx) / Fz, Tz = Mz − px Fy + py Fx
/// (the C3D user guide; Kistler and AMTI manuals). The reaction on the subject is the opposite
/// of the measured load: −R F at O + R (px, py, z₀), torque −R (0, 0, Tz), each then rotated by
/// [`C3dSettings::axes`]. Moment channels in `N.mm` (`ANALOG:UNITS`) are scaled to N·m; without a
/// unit they are taken as N times `POINT:UNITS`. The channels are taken as zeroed: the baseline
/// frames of `FORCE_PLATFORM:ZERO` are not subtracted.
///
/// Errors name the file: one that is not C3D (a bad header, too short), a unit or parameter this
/// reader does not know, a platform of another type (type 4's calibration matrix is not
/// available from the parser).
pub fn read_c3d_bytes(
    bytes: &[u8],
    origin: &str,
    settings: &C3dSettings,
) -> Result<C3dTrial, OpenSimFileError> {
    let not_c3d = |reason: String| OpenSimFileError::Invalid {
        at: Location::file(origin),
        expected: "a C3D file".to_string(),
        found: reason,
    };
    check_header(bytes).map_err(not_c3d)?;
    // The parser indexes by offsets read from the file; a malformed file it does not check must
    // be an error here, not a crash.
    let parsed = std::panic::catch_unwind(|| {
        C3d::from_bytes(bytes).map_err(|e| format!("a file the parser rejects ({e:?})"))
    })
    .map_err(|_| not_c3d("a file whose blocks do not match its header".to_string()))?;
    let c3d = parsed.map_err(not_c3d)?;
    let unit = point_unit(&c3d, origin)?;
    let markers = markers(&c3d, unit, origin, settings)?;
    let ground_reactions = ground_reactions(&c3d, unit, origin, settings)?;
    Ok(C3dTrial {
        markers,
        ground_reactions,
    })
}

/// The header's first word: the parameter section's block number (≥ 2, the header is block 1)
/// and the key 0x50 every C3D file carries.
fn check_header(bytes: &[u8]) -> Result<(), String> {
    if bytes.len() < 1024 {
        return Err(format!(
            "{} bytes (a C3D file has a 512-byte header and parameter blocks)",
            bytes.len()
        ));
    }
    if bytes[1] != 0x50 {
        return Err(format!(
            "0x{:02x} as the header's second byte (C3D files have 0x50)",
            bytes[1]
        ));
    }
    let parameter_block = bytes[0] as usize;
    if parameter_block < 2 || bytes.len() < 512 * parameter_block {
        return Err(format!(
            "parameters in block {parameter_block} of a file of {} blocks",
            bytes.len() / 512
        ));
    }
    Ok(())
}

fn point_unit(c3d: &C3d, origin: &str) -> Result<LengthUnit, OpenSimFileError> {
    let units: String = c3d.points.units.iter().collect();
    let units = units.trim_matches(|c: char| c.is_whitespace() || c == '\0');
    if units.is_empty() && c3d.points.cols() == 0 {
        return Ok(LengthUnit::Millimetres);
    }
    LengthUnit::from_name(units).ok_or_else(|| OpenSimFileError::Invalid {
        at: Location::file(origin),
        expected: "POINT:UNITS mm, cm or m".to_string(),
        found: format!("'{units}'"),
    })
}

fn markers(
    c3d: &C3d,
    unit: LengthUnit,
    origin: &str,
    settings: &C3dSettings,
) -> Result<MarkerTable, OpenSimFileError> {
    let points = &c3d.points;
    let rate = f64::from(points.frame_rate);
    let count = points.cols();
    if points.labels.len() < count {
        return Err(OpenSimFileError::Invalid {
            at: Location::file(origin),
            expected: format!("{count} names in POINT:LABELS, one per point"),
            found: format!("{}", points.labels.len()),
        });
    }
    let names: Vec<String> = points.labels[..count]
        .iter()
        .map(|l| {
            l.trim_matches(|c: char| c.is_whitespace() || c == '\0')
                .to_string()
        })
        .collect();
    let first = u64::from(points.first_frame.max(1));
    let frames = points.rows();
    let frame_numbers: Vec<u64> = (0..frames as u64).map(|i| first + i).collect();
    let times: Vec<f64> = frame_numbers
        .iter()
        .map(|&n| (n - 1) as f64 / rate)
        .collect();
    let scale = unit.in_metres();
    let rotation = settings.axes.rotation();
    let mut positions = Vec::with_capacity(frames * count);
    for frame in 0..frames {
        for marker in 0..count {
            positions.push(points.get(frame, marker).and_then(|p| {
                let v = Vec3::new(p[0].into(), p[1].into(), p[2].into());
                (p.residual >= 0.0 && v.iter().all(|x| x.is_finite()))
                    .then(|| rotation * (v * scale))
            }));
        }
    }
    MarkerTable::new(rate, unit, names, frame_numbers, times, positions).map_err(|e| {
        OpenSimFileError::Invalid {
            at: Location::file(origin),
            expected: "markers that make a marker table".to_string(),
            found: e.to_string(),
        }
    })
}

fn ground_reactions(
    c3d: &C3d,
    unit: LengthUnit,
    origin: &str,
    settings: &C3dSettings,
) -> Result<Table, OpenSimFileError> {
    let invalid = |expected: String, found: String| OpenSimFileError::Invalid {
        at: Location::file(origin),
        expected,
        found,
    };
    let analog = &c3d.analog;
    let plates = c3d.forces.len();
    let samples = analog.rows();
    let mut labels = Vec::with_capacity(9 * plates);
    let mut columns = Vec::with_capacity(9 * plates);
    let start = f64::from(c3d.points.first_frame.max(1) - 1) / f64::from(c3d.points.frame_rate);
    let rate = f64::from(analog.rate);
    if plates > 0 && !(rate.is_finite() && rate > 0.0) {
        return Err(invalid(
            "a positive ANALOG:RATE".to_string(),
            format!("{rate}"),
        ));
    }
    let times: Vec<f64> = if plates > 0 {
        (0..samples).map(|i| start + i as f64 / rate).collect()
    } else {
        Vec::new()
    };
    let length = unit.in_metres();
    for (index, plate) in c3d.forces.iter().enumerate() {
        let place = |what: &str| format!("{what} of force platform {}", index + 1);
        let count = match plate.plate_type {
            ForcePlatformType::Type2 => 6,
            ForcePlatformType::Type3 => 8,
            ForcePlatformType::Type1 | ForcePlatformType::Type4 => {
                return Err(OpenSimFileError::Unsupported {
                    at: Location::file(origin),
                    what: format!(
                        "{} ({:?}; types 2 and 3 are read)",
                        place("FORCE_PLATFORM:TYPE"),
                        plate.plate_type
                    ),
                })
            }
        };
        let mut channels = [0usize; 8];
        for (slot, &channel) in channels.iter_mut().zip(&plate.channels[..count]) {
            let channel = usize::from(channel);
            if channel == 0 || channel > analog.cols() {
                return Err(invalid(
                    format!(
                        "{} between 1 and {} (ANALOG:USED)",
                        place("FORCE_PLATFORM:CHANNEL"),
                        analog.cols()
                    ),
                    format!("{channel}"),
                ));
            }
            *slot = channel - 1;
        }
        let moment_scale = if plate.plate_type == ForcePlatformType::Type2 {
            moment_unit(analog.units.get(channels[3]).map(String::as_str), length).ok_or_else(
                || {
                    invalid(
                        format!(
                            "{} in N.mm or N.m",
                            place("the moment channels (ANALOG:UNITS)")
                        ),
                        format!("'{}'", analog.units[channels[3]]),
                    )
                },
            )?
        } else {
            length
        };
        let frame = PlateFrame::new(plate, length).ok_or_else(|| {
            invalid(
                format!("{} spanning a rectangle", place("FORCE_PLATFORM:CORNERS")),
                format!("{:?}", *plate.corners),
            )
        })?;
        let mut out: [Vec<f64>; 9] = std::array::from_fn(|_| Vec::with_capacity(samples));
        for row in 0..samples {
            let mut signal = [0.0; 8];
            for (value, &channel) in signal.iter_mut().zip(&channels[..count]) {
                *value = analog.get(row, channel).copied().unwrap_or(f64::NAN);
            }
            let (force, moment) = match plate.plate_type {
                ForcePlatformType::Type3 => frame.kistler(&signal),
                _ => (
                    Vec3::new(signal[0], signal[1], signal[2]),
                    Vec3::new(signal[3], signal[4], signal[5]) * moment_scale,
                ),
            };
            let (force, point, torque) = frame.reaction(force, moment, settings);
            let values = [force, point, torque];
            for (k, v) in values.iter().flat_map(|v| v.iter()).enumerate() {
                out[k].push(*v);
            }
        }
        let prefix = if index == 0 {
            String::new()
        } else {
            format!("{index}_")
        };
        for (k, column) in out.into_iter().enumerate() {
            let axis = ["x", "y", "z"][k % 3];
            let label = match k / 3 {
                0 => format!("{prefix}ground_force_v{axis}"),
                1 => format!("{prefix}ground_force_p{axis}"),
                _ => format!("{prefix}ground_torque_{axis}"),
            };
            labels.push(label);
            columns.push(column);
        }
    }
    let name = Path::new(origin)
        .file_name()
        .map_or_else(|| origin.to_string(), |n| n.to_string_lossy().into_owned());
    Table::new(name, labels, times, columns, false).map_err(|e| {
        invalid(
            "force-platform data that make a table".to_string(),
            e.to_string(),
        )
    })
}

/// N·m per unit of a moment channel: `N.mm` 0.001, `N.m` 1, and no unit N × the point unit.
fn moment_unit(unit: Option<&str>, length: f64) -> Option<f64> {
    let unit: String = unit
        .unwrap_or("")
        .chars()
        .filter(|c| !matches!(c, ' ' | '.' | '*' | '·' | '\0'))
        .collect();
    match unit.to_ascii_lowercase().as_str() {
        "" => Some(length),
        "nmm" => Some(0.001),
        "nm" => Some(1.0),
        _ => None,
    }
}

/// A plate's frame in the lab: its axes `r` (plate to lab), the measurement origin `o` (m), the
/// surface's offset `z0` below or above it (m, plate z), and type 3's sensor half spacings.
struct PlateFrame {
    r: Mat3,
    o: Vec3,
    z0: f64,
    half_spacing: (f64, f64),
}

impl PlateFrame {
    fn new(plate: &ForcePlatform, length: f64) -> Option<PlateFrame> {
        let corner = |i: usize| {
            let c = plate.corners[i];
            Vec3::new(c[0].into(), c[1].into(), c[2].into()) * length
        };
        let (c1, c2, c3, c4) = (corner(0), corner(1), corner(2), corner(3));
        let x = (c1 + c4 - c2 - c3).try_normalize(1e-12)?;
        let z = x.cross(&(c1 + c2 - c3 - c4)).try_normalize(1e-12)?;
        let y = z.cross(&x);
        let r = Mat3::from_columns(&[x, y, z]);
        let centre = (c1 + c2 + c3 + c4) / 4.0;
        let offset = Vec3::new(
            plate.origin[0].into(),
            plate.origin[1].into(),
            plate.origin[2].into(),
        ) * length;
        let (to_centre, half_spacing) = match plate.plate_type {
            ForcePlatformType::Type3 => (Vec3::new(0.0, 0.0, offset.z), (offset.x, offset.y)),
            _ => (offset, (0.0, 0.0)),
        };
        Some(PlateFrame {
            r,
            o: centre - r * to_centre,
            z0: offset.z,
            half_spacing,
        })
    }

    /// Force (N) and moment about the measurement origin (N·m) of a four-sensor plate's eight
    /// channels f₁₂ f₃₄ f₁₄ f₂₃ fz₁ fz₂ fz₃ fz₄ (N).
    fn kistler(&self, s: &[f64; 8]) -> (Vec3, Vec3) {
        let (a, b) = self.half_spacing;
        let force = Vec3::new(s[0] + s[1], s[2] + s[3], s[4] + s[5] + s[6] + s[7]);
        let moment = Vec3::new(
            b * (s[4] + s[5] - s[6] - s[7]),
            a * (-s[4] + s[5] + s[6] - s[7]),
            b * (-s[0] + s[1]) + a * (s[2] - s[3]),
        );
        (force, moment)
    }

    /// The reaction on the subject of the load `f`, `m` (plate axes, at the origin): force (N),
    /// centre of pressure (m) and free torque (N·m), in Borelli's axes.
    fn reaction(&self, f: Vec3, m: Vec3, settings: &C3dSettings) -> (Vec3, Vec3, Vec3) {
        let axes = settings.axes.rotation();
        let (cop, torque) = if f.z.abs() > settings.force_threshold.max(0.0) {
            let px = (self.z0 * f.x - m.y) / f.z;
            let py = (self.z0 * f.y + m.x) / f.z;
            let tz = m.z - px * f.y + py * f.x;
            (
                self.o + self.r * Vec3::new(px, py, self.z0),
                self.r * Vec3::new(0.0, 0.0, -tz),
            )
        } else {
            (Vec3::zeros(), Vec3::zeros())
        };
        (axes * (self.r * -f), axes * cop, axes * torque)
    }
}
