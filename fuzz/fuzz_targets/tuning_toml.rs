//! Fuzz target `tuning_toml`: see `lolnmpc_fuzz::tuning_toml`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let _ = lolnmpc_fuzz::tuning_toml(data);
});
