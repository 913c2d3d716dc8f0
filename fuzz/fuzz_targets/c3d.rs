//! Any bytes fed to the C3D reader give the marker and ground-reaction tables or an error, never a
//! panic.
#![no_main]

use borelli_io::c3d::{read_c3d_bytes, C3dSettings};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = read_c3d_bytes(data, "fuzz.c3d", &C3dSettings::default());
});
