//! Run-time CPU feature detection for the generated functions that carry an
//! AVX variant (see `build/view.rs`, `AVX_VARIANT`).

/// Whether this CPU supports AVX. `std` detects it once and caches it (a
/// relaxed atomic load afterwards); with AVX enabled at compile time
/// (`-C target-cpu=...`) it is the constant `true`.
#[cfg(target_arch = "x86_64")]
#[inline]
pub fn has_avx() -> bool {
    std::is_x86_feature_detected!("avx")
}

/// Whether this CPU supports AVX-512 F and VL (32 registers for the 256-bit
/// lanes of the `*_x4` functions). Cached by `std` as [`has_avx`].
#[cfg(target_arch = "x86_64")]
#[inline]
pub fn has_avx512vl() -> bool {
    std::is_x86_feature_detected!("avx512f") && std::is_x86_feature_detected!("avx512vl")
}
