//! Fuzz target `ir`: see `lolnmpc_fuzz::ir`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let _ = lolnmpc_fuzz::ir(data);
});
