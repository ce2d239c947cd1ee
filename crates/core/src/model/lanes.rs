//! Four `f64` lanes for the generated 4-point functions (`step_sens_x4`,
//! `build/view.rs`, `LANE_VARIANT`): every SSA value of the scalar body
//! becomes a [`Lanes`] value and every op is applied lane by lane, in the
//! scalar body's order. Arithmetic (`+ - * /`, negation) maps to one IEEE op
//! per lane (never fused, never reassociated); every other op runs the
//! scalar expression on each lane. Each lane's result is therefore
//! bit-identical to the scalar function at that lane's point.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// Four `f64` lanes with lane-wise IEEE arithmetic.
pub trait Lanes:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self>
{
    /// `value` in every lane.
    fn splat(value: f64) -> Self;
    /// Lane `l` is `values[l]`.
    fn from_array(values: [f64; 4]) -> Self;
    /// The lanes as an array.
    fn to_array(self) -> [f64; 4];

    /// Lane `l` is `arrays[l][index]`.
    #[inline(always)]
    fn gather<const N: usize>(arrays: &[&[f64; N]; 4], index: usize) -> Self {
        Self::from_array([arrays[0][index], arrays[1][index], arrays[2][index], arrays[3][index]])
    }

    /// Writes lane `l` to `arrays[l][index]`.
    #[inline(always)]
    fn scatter<const N: usize>(self, arrays: &mut [&mut [f64; N]; 4], index: usize) {
        let [l0, l1, l2, l3] = self.to_array();
        arrays[0][index] = l0;
        arrays[1][index] = l1;
        arrays[2][index] = l2;
        arrays[3][index] = l3;
    }

    /// `op` on each lane.
    #[allow(dead_code, reason = "the lane form of every non-arithmetic op (sqrt, sin, pow, ...): the emitter fixture uses them all, today's models' step_sens none")]
    #[inline(always)]
    fn map(self, op: impl Fn(f64) -> f64) -> Self {
        let [l0, l1, l2, l3] = self.to_array();
        Self::from_array([op(l0), op(l1), op(l2), op(l3)])
    }

    /// `op` on each pair of lanes of `self` and `other`.
    #[allow(dead_code, reason = "as `map`")]
    #[inline(always)]
    fn zip(self, other: Self, op: impl Fn(f64, f64) -> f64) -> Self {
        let ([a0, a1, a2, a3], [b0, b1, b2, b3]) = (self.to_array(), other.to_array());
        Self::from_array([op(a0, b0), op(a1, b1), op(a2, b2), op(a3, b3)])
    }
}

/// Four lanes as a plain array, for any target: LLVM vectorises what it can.
#[derive(Debug, Clone, Copy)]
pub struct Portable4([f64; 4]);

impl Lanes for Portable4 {
    #[inline(always)]
    fn splat(value: f64) -> Self {
        Self([value; 4])
    }
    #[inline(always)]
    fn from_array(values: [f64; 4]) -> Self {
        Self(values)
    }
    #[inline(always)]
    fn to_array(self) -> [f64; 4] {
        self.0
    }
}

/// Implements a binary operator lane by lane on [`Portable4`].
macro_rules! portable_binary {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for Portable4 {
            type Output = Self;
            #[inline(always)]
            fn $method(self, other: Self) -> Self {
                let (a, b) = (self.0, other.0);
                Self([a[0] $op b[0], a[1] $op b[1], a[2] $op b[2], a[3] $op b[3]])
            }
        }
    };
}

portable_binary!(Add, add, +);
portable_binary!(Sub, sub, -);
portable_binary!(Mul, mul, *);
portable_binary!(Div, div, /);

impl Neg for Portable4 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        let a = self.0;
        Self([-a[0], -a[1], -a[2], -a[3]])
    }
}

#[cfg(target_arch = "x86_64")]
pub use avx::Avx4;

#[cfg(target_arch = "x86_64")]
mod avx {
    use std::arch::x86_64::{
        __m256d, _mm256_add_pd, _mm256_div_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_set1_pd, _mm256_storeu_pd,
        _mm256_sub_pd, _mm256_xor_pd,
    };
    use std::ops::{Add, Div, Mul, Neg, Sub};

    use super::Lanes;

    /// Four lanes in one 256-bit AVX register.
    ///
    /// Its methods execute AVX instructions: use it only inside a function
    /// compiled with `#[target_feature(enable = "avx")]` that is called
    /// after `super::super::cpu::has_avx()` said yes (the generated
    /// `*_x4_avx` variants), where each method inlines to one instruction.
    #[derive(Clone, Copy)]
    pub struct Avx4(__m256d);

    impl Lanes for Avx4 {
        #[inline(always)]
        fn splat(value: f64) -> Self {
            // SAFETY: used only where the CPU has AVX (see the type's docs).
            Self(unsafe { _mm256_set1_pd(value) })
        }
        #[inline(always)]
        fn from_array(values: [f64; 4]) -> Self {
            // SAFETY: AVX as above; the load reads the 4 values of `values`.
            Self(unsafe { _mm256_loadu_pd(values.as_ptr()) })
        }
        #[inline(always)]
        fn to_array(self) -> [f64; 4] {
            let mut values = [0.0; 4];
            // SAFETY: AVX as above; the store writes the 4 values of `values`.
            unsafe { _mm256_storeu_pd(values.as_mut_ptr(), self.0) };
            values
        }
    }

    /// Implements a binary operator on [`Avx4`] with its AVX instruction.
    macro_rules! avx_binary {
        ($trait:ident, $method:ident, $intrinsic:ident) => {
            impl $trait for Avx4 {
                type Output = Self;
                #[inline(always)]
                fn $method(self, other: Self) -> Self {
                    // SAFETY: used only where the CPU has AVX (see the type's docs).
                    Self(unsafe { $intrinsic(self.0, other.0) })
                }
            }
        };
    }

    avx_binary!(Add, add, _mm256_add_pd);
    avx_binary!(Sub, sub, _mm256_sub_pd);
    avx_binary!(Mul, mul, _mm256_mul_pd);
    avx_binary!(Div, div, _mm256_div_pd);

    impl Neg for Avx4 {
        type Output = Self;
        /// Flips the sign bit of each lane, as scalar `-x` does (NaNs included).
        #[inline(always)]
        fn neg(self) -> Self {
            // SAFETY: used only where the CPU has AVX (see the type's docs).
            Self(unsafe { _mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)) })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Operands that exercise rounding, signed zeros, infinities and NaN.
    const VALUES: [f64; 12] =
        [0.0, -0.0, 1.0, -2.5, 1e-300, 3.0e300, f64::INFINITY, f64::NEG_INFINITY, f64::NAN, 0.1, 7.0, -1.0 / 3.0];

    /// A scalar op.
    type Op = fn(f64, f64) -> f64;

    /// Every lane op of `L` against the scalar op, bit for bit, on all pairs of `VALUES`.
    fn check<L: Lanes>() {
        for (i, &a) in VALUES.iter().enumerate() {
            let lhs = L::from_array([a, VALUES[(i + 1) % 12], VALUES[(i + 5) % 12], VALUES[(i + 7) % 12]]);
            for (j, &b) in VALUES.iter().enumerate() {
                let rhs = L::from_array([b, VALUES[(j + 3) % 12], VALUES[(j + 2) % 12], VALUES[(j + 11) % 12]]);
                let (l, r) = (lhs.to_array(), rhs.to_array());
                let cases: [(L, Op); 6] = [
                    (lhs + rhs, |a, b| a + b),
                    (lhs - rhs, |a, b| a - b),
                    (lhs * rhs, |a, b| a * b),
                    (lhs / rhs, |a, b| a / b),
                    (-lhs, |a, _| -a),
                    (lhs.zip(rhs, f64::atan2), f64::atan2),
                ];
                for (k, (found, op)) in cases.into_iter().enumerate() {
                    let found = found.to_array();
                    for lane in 0..4 {
                        assert_eq!(found[lane].to_bits(), op(l[lane], r[lane]).to_bits(), "op {k} lane {lane}: {l:?} {r:?}");
                    }
                }
            }
        }
        let mut out = [[f64::NAN; 2]; 4];
        let [o0, o1, o2, o3] = &mut out;
        let lanes = L::gather(&[&[1.0, 2.0], &[3.0, 4.0], &[5.0, 6.0], &[7.0, 8.0]], 1).map(f64::sqrt);
        lanes.scatter(&mut [o0, o1, o2, o3], 0);
        assert_eq!(out.map(|o| o[0].to_bits()), [2.0, 4.0, 6.0, 8.0].map(|v: f64| v.sqrt().to_bits()));
        assert!(out.iter().all(|o| o[1].is_nan()), "scatter writes only its index");
        assert_eq!(L::splat(-0.0).to_array().map(f64::to_bits), [(-0.0f64).to_bits(); 4]);
    }

    #[test]
    fn portable_lanes_equal_scalar_ops_bit_for_bit() {
        check::<Portable4>();
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx_lanes_equal_scalar_ops_bit_for_bit() {
        if !crate::model::cpu::has_avx() {
            println!("this CPU has no AVX: Avx4 not exercised");
            return;
        }
        /// SAFETY: called only after the AVX check above.
        #[target_feature(enable = "avx")]
        unsafe fn run() {
            check::<Avx4>();
        }
        // SAFETY: this CPU has AVX.
        unsafe { run() };
    }
}
