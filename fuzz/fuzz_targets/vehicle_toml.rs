//! Fuzz target `vehicle_toml`: see `lolnmpc_fuzz::vehicle_toml`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let _ = lolnmpc_fuzz::vehicle_toml(data);
});
