//! The gait2354 walk as a C3D file, made with `c3dio`'s writer from the fixture's `.trc` markers
//! and `_grf.mot` ground reactions, in a Z-up lab as most motion-capture systems record: OpenSim's
//! (x, y, z) is the lab's (x, −z, y), in millimetres. The right foot's plate is a type 2 (six
//! channels Fx Fy Fz Mx My Mz at its measurement origin), the left foot's a type 3 (a four-sensor
//! Kistler plate's eight channels); both reconstruct the `.mot`'s force, centre of pressure and
//! torque exactly, as a plate measuring that load would record it.

use std::path::Path;

use borelli_core::spatial::Vec3;
use borelli_io::opensim::{read_storage_file, read_trc_file};
use c3dio::{AnalogOffset, C3d, DataFormat, ForcePlatform, ForcePlatformType, MarkerPoint};

/// The surface of both plates, mm in the lab (OpenSim's ground at y = −0.0075 m).
const SURFACE_MM: f64 = -7.5;
/// The right plate's surface centre and ORIGIN (measurement origin to centre, plate axes), mm.
const TYPE2: Geometry = ([500.0, -120.0, SURFACE_MM], [1.5, -2.0, -40.0]);
/// The left plate's surface centre and ORIGIN (sensor half spacings a, b and depth z₀), mm.
const TYPE3: Geometry = ([900.0, 60.0, SURFACE_MM], [210.0, 130.0, -45.0]);
/// A plate's surface centre and ORIGIN, mm.
type Geometry = ([f64; 3], [f32; 3]);
/// The plates, right foot's first: kind, surface centre and ORIGIN.
const PLATES: [(ForcePlatformType, Geometry); 2] = [
    (ForcePlatformType::Type2, TYPE2),
    (ForcePlatformType::Type3, TYPE3),
];
/// Half the plates' sides along lab x and y, mm.
const HALF_SIZE: (f64, f64) = (300.0, 200.0);

/// OpenSim's ground to the Z-up lab.
pub fn to_lab(v: Vec3) -> Vec3 {
    Vec3::new(v.x, -v.z, v.y)
}

/// How the samples are stored.
#[derive(Clone, Copy, PartialEq)]
pub enum Storage {
    /// 32-bit floats.
    Float,
    /// 16-bit integers: markers in counts of 0.1 mm, forces of 0.05 N, moments of 10 N·mm.
    Integer,
}

/// Writes the walk to `out` (a `.c3d` path), with the markers `missing` ((frame, marker), 0-based)
/// given a negative residual, as a camera system marks a lost marker.
pub fn write_gait_c3d(
    trc: &Path,
    grf: &Path,
    out: &Path,
    missing: &[(usize, usize)],
    storage: Storage,
) {
    let markers = read_trc_file(trc).unwrap();
    let loads = read_storage_file(grf).unwrap();
    let mut c3d = C3d::new();
    for group in [
        "POINT",
        "ANALOG",
        "FORCE_PLATFORM",
        "EVENT",
        "EVENT_CONTEXT",
        "MANUFACTURER",
        "SEG",
    ] {
        c3d.parameters.insert_group(group, String::new());
    }
    let frames = markers.frame_count();
    let points = &mut c3d.points;
    points.labels = markers.names().to_vec();
    points.descriptions = markers.names().to_vec();
    points.units = ['m', 'm', ' ', ' '];
    points.frame_rate = markers.rate() as f32;
    points.scale_factor = 0.1;
    if storage == Storage::Integer {
        points.format = DataFormat::Integer;
    }
    points.first_frame = 1;
    points.last_frame = frames as u16;
    for frame in 0..frames {
        let row = (0..markers.names().len())
            .map(|marker| {
                let p = to_lab(markers.position(frame, marker).unwrap()) * 1e3;
                let mut point = MarkerPoint::new(p.x as f32, p.y as f32, p.z as f32);
                if missing.contains(&(frame, marker)) {
                    point.residual = -1.0;
                }
                point
            })
            .collect();
        points.push_row(row);
    }

    let per_frame = 10;
    let samples = frames * per_frame;
    let channels = 14;
    let analog = &mut c3d.analog;
    analog.labels = (1..=channels).map(|i| format!("FP{i}")).collect();
    analog.descriptions = analog.labels.clone();
    analog.units = ["N", "N", "N", "Nmm", "Nmm", "Nmm"]
        .iter()
        .chain(&["N"; 8])
        .map(|u| u.to_string())
        .collect();
    analog.scales = match storage {
        Storage::Float => vec![1.0; channels],
        Storage::Integer => [0.05, 0.05, 0.05, 10.0, 10.0, 10.0]
            .into_iter()
            .chain([0.05; 8])
            .collect(),
    };
    analog.gen_scale = 1.0;
    analog.offset = AnalogOffset::Signed(vec![0; channels]);
    analog.bits = 16;
    analog.rate = markers.rate() as f32 * per_frame as f32;
    analog.samples_per_channel_per_frame = per_frame as u16;
    analog.samples_per_frame = (per_frame * channels) as u16;
    for sample in 0..samples {
        // The .mot's 1501 rows end 9 samples before the markers' last frame does: repeat its last.
        let row = sample.min(loads.row_count() - 1);
        let value = |label: &str| loads.column(label).unwrap()[row];
        let vector = |prefix: &str| {
            Vec3::new(
                value(&format!("{prefix}x")),
                value(&format!("{prefix}y")),
                value(&format!("{prefix}z")),
            )
        };
        let mut signals = Vec::with_capacity(channels);
        for (index, (kind, (centre, origin))) in PLATES.iter().enumerate() {
            let prefix = if index == 0 {
                String::new()
            } else {
                format!("{index}_")
            };
            let force = vector(&format!("{prefix}ground_force_v"));
            let point = vector(&format!("{prefix}ground_force_p"));
            let torque = vector(&format!("{prefix}ground_torque_"));
            let (f, m) = plate_load(kind, *centre, *origin, force, point, torque);
            match kind {
                ForcePlatformType::Type2 => signals.extend([f.x, f.y, f.z, m.x, m.y, m.z]),
                _ => signals.extend(kistler_channels(*origin, f, m)),
            }
        }
        analog.push_row(signals);
    }
    c3d.forces.force_platforms = vec![
        plate(ForcePlatformType::Type2, TYPE2, 1),
        plate(ForcePlatformType::Type3, TYPE3, 7),
    ];
    c3d.write_path(out.to_path_buf()).unwrap();
}

/// The plate's parameters: corners 1 to 4 in its +x +y, −x +y, −x −y, +x −y quadrants, with its
/// x along the lab's x and its z down (so its y along the lab's −y); channels from `first`.
fn plate(kind: ForcePlatformType, (centre, origin): Geometry, first: u8) -> ForcePlatform {
    let (a, b) = HALF_SIZE;
    let corner = |sx: f64, sy: f64| {
        [
            (centre[0] + sx * a) as f32,
            (centre[1] - sy * b) as f32,
            centre[2] as f32,
        ]
    };
    let mut plate = ForcePlatform::default();
    plate.corners[0] = corner(1.0, 1.0);
    plate.corners[1] = corner(-1.0, 1.0);
    plate.corners[2] = corner(-1.0, -1.0);
    plate.corners[3] = corner(1.0, -1.0);
    *plate.origin = origin;
    let count = if kind == ForcePlatformType::Type2 {
        6
    } else {
        8
    };
    for i in 0..count {
        plate.channels[i] = first + i as u8;
    }
    plate.plate_type = kind;
    plate
}

/// The load the subject applies to the plate (the opposite of the ground reaction `force` at
/// `point` with free `torque`, OpenSim's ground, N, m, N·m), in the plate's axes: force (N) and
/// moment about the measurement origin (N·mm).
fn plate_load(
    kind: &ForcePlatformType,
    centre: [f64; 3],
    origin: [f32; 3],
    force: Vec3,
    point: Vec3,
    torque: Vec3,
) -> (Vec3, Vec3) {
    // Plate axes in the lab: x, −y, −z; R is its own transpose.
    let to_plate = |v: Vec3| Vec3::new(v.x, -v.y, -v.z);
    let origin = Vec3::new(origin[0].into(), origin[1].into(), origin[2].into());
    let to_centre = match kind {
        ForcePlatformType::Type2 => origin,
        _ => Vec3::new(0.0, 0.0, origin.z),
    };
    let measured_at = Vec3::from(centre) - to_plate(to_centre);
    let f = -to_lab(force);
    let arm = to_lab(point) * 1e3 - measured_at;
    let m = arm.cross(&f) - to_lab(torque) * 1e3;
    (to_plate(f), to_plate(m))
}

/// A four-sensor plate's channels f₁₂ f₃₄ f₁₄ f₂₃ fz₁…fz₄ (N) for force `f` and moment `m` (N·mm)
/// about its origin: Fx and Fy split to carry Mz, the vertical sensors solved with the fourth
/// combination fz₁ − fz₂ + fz₃ − fz₄ = 0.
fn kistler_channels(origin: [f32; 3], f: Vec3, m: Vec3) -> [f64; 8] {
    let (a, b) = (f64::from(origin[0]), f64::from(origin[1]));
    let d = m.z / (2.0 * b);
    let (s, u, w) = (f.z, m.x / b, m.y / a);
    [
        f.x / 2.0 - d,
        f.x / 2.0 + d,
        f.y / 2.0,
        f.y / 2.0,
        (s + u - w) / 4.0,
        (s + u + w) / 4.0,
        (s - u + w) / 4.0,
        (s - u - w) / 4.0,
    ]
}
