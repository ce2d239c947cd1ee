//! Fuzz target `model_eval`: see `lolnmpc_fuzz::model_eval`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let _ = lolnmpc_fuzz::model_eval(data);
});
