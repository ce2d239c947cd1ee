//! Slice -> fixed-size array conversion for the generated `Model` methods
//! (one point, or four lanes of points): a wrong length becomes a
//! [`DimensionError`], never a panic.

use super::DimensionError;

/// `slice` as `&[f64; N]`, or the error naming `function` and `argument`.
pub fn fixed<'a, const N: usize>(
    slice: &'a [f64],
    function: &'static str,
    argument: &'static str,
) -> Result<&'a [f64; N], DimensionError> {
    let found = slice.len();
    <&[f64; N]>::try_from(slice).map_err(|_| DimensionError { function, argument, expected: N, found })
}

/// `slice` as `&mut [f64; N]`, or the error naming `function` and `argument`.
pub fn fixed_mut<'a, const N: usize>(
    slice: &'a mut [f64],
    function: &'static str,
    argument: &'static str,
) -> Result<&'a mut [f64; N], DimensionError> {
    let found = slice.len();
    <&mut [f64; N]>::try_from(slice).map_err(|_| DimensionError { function, argument, expected: N, found })
}

/// Four slices as four `&[f64; N]`, or the error naming the first of the
/// wrong length (lane by lane).
pub fn fixed_lanes<'a, const N: usize>(
    slices: [&'a [f64]; 4],
    function: &'static str,
    argument: &'static str,
) -> Result<[&'a [f64; N]; 4], DimensionError> {
    let [s0, s1, s2, s3] = slices;
    Ok([
        fixed(s0, function, argument)?,
        fixed(s1, function, argument)?,
        fixed(s2, function, argument)?,
        fixed(s3, function, argument)?,
    ])
}

/// Four mutable slices as four `&mut [f64; N]`, or the error naming the
/// first of the wrong length.
pub fn fixed_lanes_mut<'a, const N: usize>(
    slices: [&'a mut [f64]; 4],
    function: &'static str,
    argument: &'static str,
) -> Result<[&'a mut [f64; N]; 4], DimensionError> {
    let [s0, s1, s2, s3] = slices;
    Ok([
        fixed_mut(s0, function, argument)?,
        fixed_mut(s1, function, argument)?,
        fixed_mut(s2, function, argument)?,
        fixed_mut(s3, function, argument)?,
    ])
}
