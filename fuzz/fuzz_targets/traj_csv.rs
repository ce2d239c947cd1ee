//! Fuzz target `traj_csv`: see `lolnmpc_fuzz::traj_csv`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let _ = lolnmpc_fuzz::traj_csv(data);
});
