//! Slice -> fixed-size array conversion for the generated `Model` methods:
//! a wrong length becomes a [`DimensionError`], never a panic.

use super::DimensionError;

/// `slice` as `&[f64; N]`, or the error naming `function` and `argument`.
pub(crate) fn fixed<'a, const N: usize>(
    slice: &'a [f64],
    function: &'static str,
    argument: &'static str,
) -> Result<&'a [f64; N], DimensionError> {
    let found = slice.len();
    <&[f64; N]>::try_from(slice).map_err(|_| DimensionError { function, argument, expected: N, found })
}

/// `slice` as `&mut [f64; N]`, or the error naming `function` and `argument`.
pub(crate) fn fixed_mut<'a, const N: usize>(
    slice: &'a mut [f64],
    function: &'static str,
    argument: &'static str,
) -> Result<&'a mut [f64; N], DimensionError> {
    let found = slice.len();
    <&mut [f64; N]>::try_from(slice).map_err(|_| DimensionError { function, argument, expected: N, found })
}
